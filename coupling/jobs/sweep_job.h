// SPDX-License-Identifier: MIT
#pragma once
// `ratchet sweep`: the calibrated continuum model over a design space (N x taper angle x
// offset x sections x fill x size ratio). Each design point is covered by a calibration or
// reported as not (never extrapolated); the covered ones run as `ratchet predict` runs one
// frequency. sweep.csv (every point), designs.csv (per design its N_opt and best sigma_s),
// the best design, the paper's findings checked on the covered designs, and
// calibrate_missing.sh for what no calibration covers.

#include "coupling/continuum_case.h"
#include "coupling/jobs/job.h"
#include "coupling/prediction/prediction.h"
#include "coupling/sweep/calibration_coverage.h"
#include "coupling/sweep/design_space.h"

#include <filesystem>
#include <string>
#include <vector>

namespace ratchet {

class SweepJob : public Job {
public:
  void declare(ParameterRegistry& r) override;
  std::string prepare(const std::string& case_dir, bool resuming) override;
  std::string default_output_directory() const override { return case_.output.directory; }
  Status run(OutputFolder& out, const JobOptions& options) override;
  int agree(int code) override;
  Status compute(const JobOptions& options) override;

private:
  /// The model over every covered design, dealt round-robin to the MPI ranks; every rank
  /// ends with every curve.
  void run_designs(const JobOptions& options);
  void run_designs_on_ranks(const JobOptions& options);
  /// A design with its experiment and, per frequency, its coverage.
  struct DesignPoints {
    Design design;
    Experiment experiment;
    std::vector<Coverage> coverage; ///< one per frequencies_ entry
    PredictedCurve curve;           ///< over the covered frequencies (after run)
    int family() const;             ///< of its covered points (-1: none)
  };
  /// The frequencies of `p` that a calibration covers.
  std::vector<double> covered_frequencies(const DesignPoints& p) const;
  /// sigma_s and N_opt by design sweep/objective (observed or steady).
  double objective_sigma(const PredictedPoint& q) const;
  double objective_best(const PredictedCurve& c) const;
  /// calibrate_missing.sh for an output folder `folder` (absolute).
  std::string missing_calibrations_script(const std::filesystem::path& folder) const;

  ContinuumCase case_;
  DesignSpaceParameters design_;
  std::vector<std::string> tables_;
  std::vector<CalibrationFamily> families_;
  std::vector<double> frequencies_;
  std::vector<DesignPoints> designs_;
  int covered_points_ = 0, outside_points_ = 0;
};

} // namespace ratchet
