// SPDX-License-Identifier: MIT
#pragma once
// The cache of calibration runs: one `ratchet dem` output folder per run, named by a hash of
// the parameters that define it (its definition: all but run/cycles, progress and threads), so
// the same run asked for again is found, and a longer one continues from its checkpoint.

#include <filesystem>
#include <string>

namespace ratchet {

/// 16 hex digits of the 64-bit FNV-1a hash of a run's definition.
std::string run_key(const std::string& definition);

struct CachedRun {
  enum class State {
    missing,  ///< nothing usable: run it afresh
    complete, ///< finished with at least the cycles asked for
    resumable ///< a checkpoint to continue from (shorter run, or killed)
  };
  State state = State::missing;
  double cycles = 0; ///< cycles of a finished run (also one to extend); 0 if none
};

/// What the folder holds for a run of `cycles` cycles: summary.json with status completed and
/// enough cycles, else checkpoint.bin, else nothing. A damaged summary counts as absent.
CachedRun inspect_cached_run(const std::filesystem::path& dir, double cycles);

} // namespace ratchet
