// SPDX-License-Identifier: MIT
#pragma once
// The DEM side of a verification, as the comparison uses it: per frequency the seeds'
// statistics at the observation time, sigma_s(t) cycle by cycle and the layer profiles at the
// model's nodes; and a record of each full run. `ratchet verify` measures it from its full
// runs, or reads it back from an earlier verification's folder (verification/dem reference),
// so that a changed model is checked against the same DEM in seconds, without the runs.

#include "coupling/verification/verification.h"

#include <string>
#include <vector>

namespace ratchet {

struct DemFrequency {
  double rpm = 0;
  SeedStatistics sigma, small_centroid, big_centroid, pressure_gradient, kappa;
  SeedStatistics between, within; ///< the separation split of the final checkpoints
  /// sigma_s averaged over cycle k (k = 1, 2, ...; index k - 1): the seeds' mean and its error.
  std::vector<double> history_mean, history_error;
  /// The layer profiles at the model's nodes y (empty: none): the seeds' mean of the grain
  /// volume per length over the model's width W(y) (the model's h) with its error, and of the
  /// local thickness (volume over the kernel-weighted base area).
  std::vector<double> y, h_big, h_big_error, h_small, h_small_error, local_h_big, local_h_small;
  std::vector<double> width; ///< the W(y) that h_big, h_small are over
};

struct DemRunRecord {
  double rpm = 0;
  int seed = 0;
  double sigma = 0;
  std::string source;    ///< ran, extended, cached; or reference when read back
  double seconds = 0;    ///< its recorded cost, wall time on its threads
  double cycles_run = 0; ///< cycles this call ran
  std::string key;       ///< its cache key
  double pressure_gradient = 0, kappa = 0;
};

struct DemSide {
  std::vector<DemFrequency> frequencies;
  std::vector<DemRunRecord> runs;
  /// The frequency's entry (to the 8 digits a CSV holds), or nullptr.
  const DemFrequency* find(double rpm) const;
};

/// The DEM side of the verification written in `folder` (its verification.csv,
/// verification_runs.csv, history.csv and profiles.csv), each run's source set to
/// "reference". Throws std::runtime_error naming the file, and the line or column, that cannot
/// be read.
DemSide read_dem_side(const std::string& folder);

/// The DEM side of runs observed for `reference_cycles` as it is at an earlier whole cycle
/// `cycles`: sigma_s there is its history's (the seeds' mean over that cycle and its error;
/// for a one-cycle averaging window the runs' own value but for the sample at the cycle's
/// start, which the history leaves out; the sd is the error times sqrt(seeds)), and its
/// history ends there. What only the final checkpoints give (centroids, the separation
/// split, the profiles, P' and kappa, each run's sigma_s) is not known then (NaN, no
/// profile). Each run's cost is scaled to the cycles kept, cycles / reference_cycles of it.
DemSide shortened(const DemSide& side, double reference_cycles, int cycles);

} // namespace ratchet
