// SPDX-License-Identifier: MIT
#pragma once
// Verification of the calibrated model against full DEM: the full runs of the calibrated
// scene (several seeds per frequency), sigma_s measured at the observation time, and the
// seeds' statistics the model's sigma_s(N) is compared with.

#include "coupling/base/parameter_registry.h"
#include "coupling/calibration/calibration_point.h"
#include "dem/run.h"

#include <string>
#include <vector>

namespace ratchet {

struct VerificationParameters {
  int seeds = 2;               ///< full runs per frequency (initial state/seed = 1 ... seeds)
  double normal_stiffness = 0; ///< k_n of the runs; 0: the calibration's
  int steps_per_collision = 0; ///< dt = t_c / this; 0: the calibration's
  double averaging_cycles = 1; ///< sigma_s averaged over the last this many cycles
  std::string cache_directory = "ratchet-verification-cache";
  void declare(ParameterRegistry& r);
};

/// The overrides of one full run: every parameter of the calibrated scene (the calibration's
/// parameters.prm less its calibration section), at `rpm`, initial state/seed = `seed`,
/// `cycles` long, with the given k_n and steps per collision, checkpoints every 5 cycles and no
/// particle snapshots.
std::vector<std::string> full_run_overrides(const ParameterValues& scene, double rpm, int seed,
                                            double cycles, double normal_stiffness,
                                            int steps_per_collision);

/// sigma_s of a run at `end_cycle`: the mean over its samples in the last `averaging` cycles
/// (the bed sloshes, so sigma_s oscillates within a cycle). Throws std::runtime_error when the
/// series has no sigma_s there.
double final_segregation(const dem::TimeSeries& series, double end_cycle, double averaging);

/// Mean, sample standard deviation and standard error of the mean of the seeds' values (sd and
/// error NaN for one seed).
struct SeedStatistics {
  double mean = 0, sd = 0, error = 0;
  int seeds = 0;
};
SeedStatistics seed_statistics(const std::vector<double>& values);

} // namespace ratchet
