// SPDX-License-Identifier: MIT
#pragma once
// `ratchet verify`: the calibrated model's prediction (as `ratchet predict`) checked against
// full DEM of the calibrated scene at the same frequencies, several seeds each, at the
// observation time: verification.csv (DEM mean and scatter beside the model's value and band),
// verification_runs.csv, history.csv (sigma_s(t) of both), and the comparison in summary.json. The
// full runs are cached like the calibration's, so a rerun or a killed verification continues;
// or their DEM side is read back from an earlier verification (verification/dem reference).

#include "coupling/calibration/calibration_point.h"
#include "coupling/jobs/cached_dem_run.h"
#include "coupling/jobs/predict_job.h"
#include "coupling/verification/dem_side.h"
#include "coupling/verification/verification.h"

#include <string>
#include <vector>

namespace ratchet {

class VerifyJob : public PredictJob {
public:
  void declare(ParameterRegistry& r) override;
  std::string prepare(const std::string& case_dir, bool resuming) override;
  Status run(OutputFolder& out, const JobOptions& options) override;
  int agree(int code) override;
  Status compute(const JobOptions& options) override;

private:
  struct FullRun {
    double rpm = 0;
    int seed = 0;
    CachedDemRun run;
    dem::TimeSeries series;                      ///< its cycle, sigma_s and centroid columns
    double sigma = 0;                            ///< sigma_s at the observation time
    double small_centroid = 0, big_centroid = 0; ///< y_s^c, y_b^c there
    PressureMeasure pressure;                    ///< P', kappa there (verification/pressure)
  };
  /// The full runs, dealt round-robin to the MPI ranks; every rank returns all of them (the
  /// others' read from the cache). Progress lines on rank 0.
  std::vector<FullRun> run_dem(const JobOptions& options);
  std::vector<FullRun> run_dem_on_ranks(const JobOptions& options);
  /// The DEM side of the comparison from the full runs: the seeds' statistics per frequency,
  /// sigma_s(t) cycle by cycle, and the profiles of each run's final checkpoint coarse-grained
  /// at the model's nodes (its grain volume per length over the model's width, the model's own
  /// definition of h; and the DEM's local thickness, volume over the kernel-weighted base area).
  DemSide measured_dem_side(const std::vector<FullRun>& runs) const;
  /// history.csv: sigma_s(t) per frequency, cycle by cycle, model against the seeds' mean.
  std::string history_csv(const DemSide& dem) const;
  /// profiles.csv: h_b(y), h_s(y) per frequency at the observation time, the model's against
  /// the seeds' mean, and each frequency's rms difference per layer [d_s] (NaN where there is
  /// no profile).
  std::string profiles_csv(const DemSide& dem, std::vector<double>& rms_big,
                           std::vector<double>& rms_small) const;
  /// The reference's DEM side (verification/dem reference) at this verification's
  /// frequencies, checked against it: the observation time, each run's cache key (its DEM
  /// inputs), every cycle and profile node present; its settings become verification_.
  /// A reference observed longer gives sigma_s at this observation time from its history
  /// alone (`shortened`). Throws ParameterError naming the parameter and what differs.
  DemSide read_reference();
  void check_output_directory(const std::filesystem::path& dir) const override;

  VerificationParameters verification_;
  ParameterValues scene_; ///< the calibration's parameters.prm
  double normal_stiffness_ = 0;
  int steps_per_collision_ = 0;
  DemSide reference_; ///< read in prepare() when there is a reference
  /// The reference's observation time [cycles] where it is longer than this one's; else 0.
  double reference_cycles_ = 0;
};

} // namespace ratchet
