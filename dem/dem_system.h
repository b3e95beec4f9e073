// SPDX-License-Identifier: MIT
#pragma once
// One DEM system: grains, channel, contact law and drive, advanced by velocity Verlet.

#include "coupling/base/parameter_registry.h"
#include "dem/broad_search.h"
#include "dem/channel_geometry.h"
#include "dem/contact_forces.h"
#include "dem/contact_law.h"
#include "dem/grain_store.h"
#include "dem/packed_state.h"
#include "dem/shaking.h"

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

namespace ratchet::dem {

struct IntegrationParameters {
  double steps_per_collision = 50.0; ///< dt = t_c(small-small) / this
  double skin = 0.15;                ///< Verlet skin [d_s]
  int threads = 0;                   ///< OpenMP threads, 0 = one per 3000 grains (max all)

  void declare(ParameterRegistry& r);
};

/// Cumulative energy flows in the lab frame (the channel moves, the grains see its walls move).
struct EnergyLedger {
  double dissipated = 0; ///< in contacts (normal dashpot, clamp, tangential dashpot)
  double wall_work = 0;  ///< done by the moving base, side and end walls
  double body_work = 0;  ///< done by the extra axial body forces
};

/// Wall-clock seconds per pipeline stage.
struct StageTimes {
  double broad_search = 0, pair_forces = 0, wall_forces = 0, integration = 0;
};

/// What the end of a step reports back to the time loop.
struct FinishResult {
  double max_d2 = 0;     ///< largest squared displacement since the last list build
  double body_power = 0; ///< power of the extra axial body force, after the first kick
};

class DemSystem {
public:
  DemSystem(const SpeciesParameters& species, const ContactParameters& contact,
            const ChannelGeometry& geometry, const IntegrationParameters& integration,
            const ShakingParameters& shaking);

  GrainStore& grains() { return grains_; }
  const GrainStore& grains() const { return grains_; }
  const ChannelGeometry& geometry() const { return geometry_; }
  const ContactTable& contact_table() const { return table_; }
  const SpeciesParameters& species() const { return species_; }
  const NeighbourList& neighbours() const { return nl_; }

  /// Small-small contact duration t_c = pi/omega (unclamped law), and the time step.
  double collision_time() const { return collision_time_; }
  double dt() const { return dt_; }
  void set_dt(double dt) { dt_ = dt; }
  int threads() const { return threads_; }

  double time = 0;         ///< simulation time [sqrt(d_s/g)]
  std::uint64_t steps = 0; ///< steps taken
  double drive_start = 0;  ///< time at which shaking phase 0 is
  double gravity = 1.0;    ///< along -z in units of g (tests may switch it off)
  Drive drive;             ///< channel motion; off while settling
  EnergyLedger ledger;
  std::array<std::uint64_t, 2> lost{{0, 0}}; ///< grains that left the channel, per species

  /// Call after changing grains: rebuild lists and evaluate forces at the current state.
  void prepare();
  /// One velocity-Verlet step.
  void step(ForceFlags flags = {});
  /// n steps in one parallel region; flags.pressure applies to the last step only if
  /// pressure_on_last is set.
  void advance(std::uint64_t n, ForceFlags flags = {}, bool pressure_on_last = false);
  /// Rebuild neighbour lists now (also sorts the grains in memory).
  void rebuild();
  /// Recompute forces at the current state without moving (e.g. to read energies).
  void evaluate_forces(ForceFlags flags);

  double drive_time() const { return time - drive_start; }
  double frame_velocity() const { return drive.velocity(drive_time()); }
  /// Largest overlap / diameter since the last reset.
  double max_overlap() const;
  void reset_max_overlap();
  void restore_max_overlap(double m); ///< from a checkpoint
  /// Axial force of the side and end walls (not the base) per unit mass on each species,
  /// averaged over the steps since the last call: the period-averaged wall push of the
  /// closures (use a periodic channel to exclude end walls). Resets the running sums.
  std::array<double, 2> take_wall_push();
  /// Per-thread running sums and their step count, for exact checkpoints.
  std::vector<double> wall_push_state() const;
  void restore_wall_push_state(const std::vector<double>& s);
  std::uint64_t contacts() const; ///< pair + wall contacts in the last force evaluation
  double base_force() const;      ///< vertical force of the base on the grains, last evaluation
  double elastic_energy() const;  ///< 1/2 k delta^2 of all contacts, last evaluation with energy
  /// Interface contacts recorded in the last force evaluation with flags.pressure.
  std::vector<InterfaceContact> interface_contacts() const;
  /// The pair contacts' virial at the last force evaluation with the pressure flag.
  ContactVirial contact_virial() const;
  const StageTimes& stage_times() const { return times_; }
  /// Stage times and list builds of the earlier parts of a resumed run.
  void restore_bookkeeping(const StageTimes& times, std::size_t list_builds);

private:
  void rebuild_team();                            ///< by every thread of a team
  void force_phase(int thread, ForceFlags flags); ///< contact loads of the own range
  void reduce_phase(int thread);                  ///< add other threads' scratch
  /// Total forces, then kicks: 0 (forces only), 1 (closing half kick, the last step) or 2
  /// (closing and opening half kicks, and the drift); the GrainStore is updated unless 2.
  FinishResult finish_phase(int thread, double at_time, ForceFlags flags, int kicks);
  void remove_lost_grains();
  void throw_if_nonfinite() const; ///< after a parallel region: no exception may leave one

  SpeciesParameters species_;
  const ChannelGeometry& geometry_;
  ContactTable table_;
  GrainStore grains_;
  NeighbourList nl_;
  PackedState packed_;
  BroadSearch search_;
  std::vector<ThreadScratch> scratch_;
  std::array<double, 2> axial_force_{{0, 0}};
  std::uint64_t wall_push_steps_ = 0;
  std::int64_t nonfinite_grain_ = -1; ///< id of a grain found with a NaN position, or -1
  double collision_time_ = 0, dt_ = 0, skin_ = 0;
  int threads_ = 1;
  StageTimes times_;
};

} // namespace ratchet::dem
