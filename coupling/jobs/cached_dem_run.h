// SPDX-License-Identifier: MIT
#pragma once
// One `ratchet dem` run kept in a cache folder named by its definition's hash
// (calibration/run_cache.h): found when it has finished, continued from its checkpoint when it
// is shorter or was killed, else run afresh. Its own output goes to log.txt in its folder. The
// calibration's short runs and the verification's full ones are run this way.

#include <filesystem>
#include <string>
#include <vector>

namespace ratchet {

struct CachedDemRun {
  std::string key; ///< the folder is CACHE/run-<key>
  std::filesystem::path dir;
  std::string source;    ///< "ran", "extended" (continued) or "cached"
  double seconds = 0;    ///< wall time spent on it in this call
  double cycles_run = 0; ///< shaking cycles run for it in this call
  /// What the run cost, as its summary.json records it (all its parts, also when it was found
  /// in the cache) [s on its threads].
  double recorded_seconds = 0;
  std::vector<std::string> warnings; ///< from its summary.json (settling not converged, ...)
};

/// The cache key and folder of the run that `overrides` (every parameter it sets;
/// "section/name=value") define. Throws ParameterError when they are not a valid DEM case.
CachedDemRun locate_cached_dem(const std::vector<std::string>& overrides,
                               const std::string& cache_directory);

/// The shaking cycles run_cached_dem would run for the run of `overrides`, `cycles` long: 0
/// when the cache has it, the difference when it extends a shorter finished run, all of them
/// otherwise (a killed run's checkpoint counts as nothing: its cycle is not read here).
double cycles_to_run(const std::vector<std::string>& overrides, const std::string& cache_directory,
                     double cycles);

/// Finds, continues or runs the run of `overrides`, `cycles` cycles long (its run/cycles).
/// `cached_only`: another MPI rank ran it, so it must be there. Throws std::runtime_error
/// naming `label` ("calibration run at N = 105 rpm, ...") and the run's log when it fails.
CachedDemRun run_cached_dem(const std::vector<std::string>& overrides,
                            const std::string& cache_directory, double cycles, bool cached_only,
                            const std::string& label);

} // namespace ratchet
