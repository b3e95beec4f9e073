// SPDX-License-Identifier: MIT
#pragma once
// Grain state as structure-of-arrays, so the hot loops stream contiguous memory.

#include "coupling/base/parameter_registry.h"

#include <cstdint>
#include <vector>

namespace ratchet::dem {

enum Species : std::uint8_t { small = 0, big = 1 };

/// The two species of the binary mixture. Small grains have diameter 1 and density 1.
struct SpeciesParameters {
  double size_ratio = 1.4;    ///< d_b / d_s [-]
  double density_ratio = 1.0; ///< rho_b / rho_s [-]
  int small_count = 500;      ///< n_s (default case: the paper's 5000 : 1825 mix, scaled)
  int big_count = 182;        ///< n_b

  void declare(ParameterRegistry& r);
  double diameter(Species s) const { return s == small ? 1.0 : size_ratio; }
  double mass(Species s) const;    ///< solid sphere, rho pi d^3 / 6
  double inertia(Species s) const; ///< 2/5 m r^2
};

struct GrainStore {
  std::vector<double> x, y, z;    ///< position (channel frame)
  std::vector<double> vx, vy, vz; ///< velocity (channel frame)
  std::vector<double> wx, wy, wz; ///< angular velocity
  std::vector<double> fx, fy, fz; ///< force
  std::vector<double> tx, ty, tz; ///< torque
  std::vector<double> radius, mass, inv_mass, inv_inertia;
  std::vector<Species> species;
  std::vector<std::uint32_t> id; ///< stable identity across reordering

  std::size_t size() const { return x.size(); }
  void add(const SpeciesParameters& sp, Species s, double px, double py, double pz, double pvx = 0,
           double pvy = 0, double pvz = 0);
  /// Apply a permutation: new index k holds old grain order[k].
  void reorder(const std::vector<std::uint32_t>& order);
  /// Remove grain i (swap with the last one).
  void remove(std::size_t i);
  void resize_forces();
  std::size_t count(Species s) const;
};

} // namespace ratchet::dem
