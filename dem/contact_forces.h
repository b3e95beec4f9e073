// SPDX-License-Identifier: MIT
#pragma once
// What the contact force stages share (pair_forces.h, wall_forces.h): contact coefficients,
// per-thread accumulators and the flags of a force evaluation.
// Each thread owns a contiguous range of grains and accumulates contact forces in a private
// buffer; forces on grains of another thread's range stay there until the owner adds them in a
// fixed order (deterministic).

#include "dem/broad_search.h"
#include "dem/channel_geometry.h"
#include "dem/contact_law.h"
#include "dem/grain_store.h"
#include "dem/packed_state.h"

#include <cstdint>
#include <vector>

namespace ratchet::dem {

/// Contact coefficients per contact type; pair index is species_i + species_j.
struct ContactTable {
  ContactCoefficients pair[3];
  ContactCoefficients wall[2];
  double inv_min_diameter[3] = {1, 1, 1}; ///< 1 / (smaller diameter) per pair type
  ContactTable() = default;
  ContactTable(const ContactParameters& p, const SpeciesParameters& sp);
};

/// A big-small contact with the big grain above: one term of the interfacial pressure.
struct InterfaceContact {
  std::uint32_t small_grain, big_grain;
  double y, z;       ///< contact point
  double force_down; ///< vertical force of the big grain on the small one, downward positive
};

/// Per-thread accumulators, including the forces on other threads' grains.
struct ThreadScratch {
  /// Contact loads by grain index. The thread's own range is moved into the GrainStore (and
  /// zeroed) at the end of its force phase; [lo, hi) holds loads on other threads' grains.
  std::vector<GrainLoad> load;
  std::uint32_t lo = 0, hi = 0;
  double dissipation = 0;       ///< energy dissipated in contacts this step / dt
  double elastic = 0;           ///< 1/2 k delta^2 summed over contacts
  double wall_force_x = 0;      ///< sum of wall forces along x (lab-frame wall power / V)
  double base_force_z = 0;      ///< sum of base-plane forces along z
  double max_overlap = 0;       ///< largest overlap / diameter of the smaller partner
  double wall_push[2] = {0, 0}; ///< axial (y) force of side and end walls per species, summed
  std::uint64_t pair_contacts = 0, wall_contacts = 0;
  std::vector<InterfaceContact> interface;
  /// Contact virial sum F_i (x_i - x_j) over the pair contacts of a sampling step, yy and zz
  /// components, by pair class (ContactVirial): the contact part of the bed's stress.
  double virial_yy[3] = {0, 0, 0}, virial_zz[3] = {0, 0, 0};
  // Per-contact buffers of the batched pair kernel: the pair, its separation x_i - x_j, the
  // force F on i and F x n (the torque on either grain over its radius).
  std::vector<std::uint32_t> contact_i, contact_j;
  std::vector<std::int32_t> contact_type;
  std::vector<double> cdx, cdy, cdz, cfx, cfy, cfz, ccx, ccy, ccz;
  // ... and its kinematics: v_i - v_j, r_i w_i + r_j w_j, r_i + r_j.
  std::vector<double> cvx, cvy, cvz, cax, cay, caz, crs;
  void resize(std::size_t n);
  void clear_scratch(); ///< zero the loads on other threads' grains
};

struct ForceFlags {
  bool energy = false;   ///< accumulate dissipation and wall power
  bool pressure = false; ///< record big-on-small interface contacts and the contact virial
};

/// The contact virial of a sampling step by pair class: small-small, small-big, big-big.
struct ContactVirial {
  double yy[3] = {0, 0, 0}, zz[3] = {0, 0, 0};
};

} // namespace ratchet::dem
