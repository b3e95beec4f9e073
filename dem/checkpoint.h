// SPDX-License-Identifier: MIT
#pragma once
// Binary checkpoints of a shaking run: the exact grain state (forces included, since velocity
// Verlet needs them for the next half kick) and the run state. Written atomically.

#include "dem/dem_system.h"
#include "dem/run.h"

#include <string>

namespace ratchet::dem {

void write_checkpoint(const std::string& path, const DemSystem& system, const RunState& state);
/// Restores grains, clock, ledger and run state into a system built from the same parameters.
/// Throws std::runtime_error on a missing, truncated or foreign file.
RunState read_checkpoint(const std::string& path, DemSystem& system);

} // namespace ratchet::dem
