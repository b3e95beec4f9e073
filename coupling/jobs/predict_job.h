// SPDX-License-Identifier: MIT
#pragma once
// `ratchet predict`: the calibrated continuum model's optimal frequency. The continuum case
// with a closure table (from `ratchet calibrate`), swept over the table's frequencies (or
// sweep/frequencies), at steady state and at an observation time, with the uncertainty from
// the closures' errors by resampling; prediction.csv, summary.json and the resampled tables.

#include "coupling/continuum_case.h"
#include "coupling/io/json.h"
#include "coupling/jobs/job.h"
#include "coupling/prediction/closure_smoothing.h"
#include "coupling/prediction/prediction.h"

#include <map>
#include <string>
#include <vector>

namespace ratchet {

class PredictJob : public Job {
public:
  void declare(ParameterRegistry& r) override;
  std::string prepare(const std::string& case_dir, bool resuming) override;
  std::string default_output_directory() const override { return case_.output.directory; }
  Status run(OutputFolder& out, const JobOptions& options) override;

protected:
  /// The curves of the last run(): the nominal table's and each resample's.
  PredictedCurve nominal_;
  std::vector<PredictedCurve> resampled_;
  double nominal_seconds_ = 0; ///< wall time of the nominal curve
  io::Json summary_;           ///< what run() writes as summary.json
  /// False: run() leaves summary.json to the caller (a verification writes it at its end, so
  /// that a killed one does not look completed).
  bool write_summary_ = true;
  const ContinuumCase& continuum_case() const { return case_; }
  const std::vector<double>& frequencies() const { return frequencies_; }
  const PredictionParameters& prediction() const { return prediction_; }
  const std::string& table_path() const { return table_path_; }
  /// Every parameter of a calibration's parameters.prm (defaults for what it does not set),
  /// as name -> value. Throws ParameterError when it cannot be read.
  static std::map<std::string, std::string> calibration_parameters(const std::string& path);
  /// The scene parameters (channel, grains, the drive's amplitude and d_s) of `values` that
  /// differ from this job's, "name is A here, B <there>; ...", at most three; empty: none.
  std::string scene_differences(const std::map<std::string, std::string>& values,
                                const std::string& there) const;

private:
  /// The calibration's scene (parameters.prm beside the table) against this case: the channel,
  /// the grains and the drive must be the same. Throws ParameterError naming the first
  /// differences.
  void check_scene(const std::string& calibration_parameters) const;

  ContinuumCase case_;
  PredictionParameters prediction_;
  std::string table_path_, errors_path_;
  ClosureRows table_, errors_;
  /// With prediction/smoothing: the smoothed table at the table's frequencies (what the
  /// resamples are drawn around; the table itself without), at every frequency run, and how
  /// each closure was smoothed.
  ClosureRows centre_, smoothed_rows_;
  std::vector<SmoothedClosure> smoothed_;
  std::vector<double> frequencies_;
};

} // namespace ratchet
