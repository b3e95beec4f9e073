// SPDX-License-Identifier: MIT
#pragma once
// `ratchet predict`: the calibrated continuum model's optimal frequency. The continuum case
// with a closure table (from `ratchet calibrate`), swept over the table's frequencies (or
// sweep/frequencies), at steady state and at an observation time, with the uncertainty from
// the closures' errors by resampling; prediction.csv, summary.json and the resampled tables.

#include "coupling/continuum_case.h"
#include "coupling/jobs/job.h"
#include "coupling/prediction/prediction.h"

#include <string>
#include <vector>

namespace ratchet {

class PredictJob : public Job {
public:
  void declare(ParameterRegistry& r) override;
  std::string prepare(const std::string& case_dir, bool resuming) override;
  std::string default_output_directory() const override { return case_.output.directory; }
  Status run(OutputFolder& out, const JobOptions& options) override;

private:
  /// The calibration's scene (parameters.prm beside the table) against this case: the channel,
  /// the grains and the drive must be the same. Throws ParameterError naming the first
  /// differences.
  void check_scene(const std::string& calibration_parameters) const;

  ContinuumCase case_;
  PredictionParameters prediction_;
  std::string table_path_, errors_path_;
  ClosureRows table_, errors_;
  std::vector<double> frequencies_;
};

} // namespace ratchet
