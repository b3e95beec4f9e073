// SPDX-License-Identifier: MIT
#pragma once
// Binary checkpoints of a shaking run: the exact grain state (forces included, since velocity
// Verlet needs them for the next half kick), the run state and the parameters that define the
// run. A header with the payload's length and CRC-32 guards against truncated or altered files;
// reading checks the whole file before anything is restored.

#include "dem/dem_system.h"
#include "dem/run.h"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace ratchet::dem {

/// Everything a checkpoint holds, as read from the file and checked.
struct Checkpoint {
  std::string definition; ///< the parameters that define the run, "section/name = value" lines
  double time = 0, drive_start = 0, dt = 0, max_overlap = 0;
  std::uint64_t steps = 0, list_builds = 0;
  bool drive_on = false;
  std::array<std::uint64_t, 2> lost{{0, 0}};
  EnergyLedger ledger;
  StageTimes stage_seconds;
  std::vector<double> wall_push; ///< per-thread running sums (DemSystem::wall_push_state)
  GrainStore grains;             ///< kinematics, forces, species and ids; no radii or masses yet
  RunState run;
};

/// Write atomically. `definition` is stored and compared on resume.
void write_checkpoint(const std::string& path, const DemSystem& system, const RunState& state,
                      const std::string& definition);
/// Read and check the whole file: header, length, checksum, structure and values. Throws
/// std::runtime_error naming the file and what is wrong; allocates nothing the file's size does
/// not justify.
Checkpoint read_checkpoint(const std::string& path);
/// Put a checkpoint's state into a system built from the same parameters; returns the run
/// state. Throws std::runtime_error if the system does not match (another time step).
RunState restore_checkpoint(Checkpoint checkpoint, DemSystem& system);

} // namespace ratchet::dem
