// SPDX-License-Identifier: MIT
#pragma once
// `ratchet calibrate`: short DEM runs of the scene's periodic cell at each frequency, under
// imposed axial body forces, fitted into the closure table the continuum model reads. Runs are
// cached by a hash of their parameters; a frequency whose closures miss the target error is
// extended (its runs continue from their checkpoints) up to the cap.

#include "coupling/calibration/calibration_parameters.h"
#include "coupling/calibration/calibration_point.h"
#include "coupling/calibration/closure_fit.h"
#include "coupling/dem_case.h"
#include "coupling/jobs/job.h"

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace ratchet {

class CalibrateJob : public Job {
public:
  void declare(ParameterRegistry& r) override;
  std::string prepare(const std::string& case_dir, bool resuming) override;
  std::string default_output_directory() const override;
  Status run(OutputFolder& out, const JobOptions& options) override;
  int agree(int code) override;
  Status compute(const JobOptions& options) override;

private:
  /// Run (or continue, or find in the cache) one point; `cached_only`: another rank ran it.
  CalibrationRun run_point(const CalibrationPoint& p, double cycles, bool cached_only);
  /// The rounds of runs and fits, spread over the ranks; fills plan_ on every rank.
  void calibrate(const JobOptions& options);
  void calibrate_rounds(const JobOptions& options);

  struct Frequency {
    double rpm = 0, window = 0; ///< window: the averaging window of its runs [cycles]
    std::vector<CalibrationPoint> points;
    std::vector<CalibrationRun> runs;
    FrequencyClosures closures;
    bool done = false;
  };
  std::vector<Frequency> plan_;
  /// Shaking cycles of point p's run in f's current round: the transient plus f's window, or
  /// for the overburden and thin cells at least calibration/cell window cycles.
  double cycles_of(const Frequency& f, const CalibrationPoint& p) const;
  /// What each run (by cache key) cost in this invocation, over all rounds.
  struct RunTotals {
    double seconds = 0, cycles_run = 0;
    bool ran = false, extended = false;
  };
  std::map<std::string, RunTotals> totals_;

  DemCase scene_;
  CalibrationParameters calibration_;
  ParameterValues scene_values_;
  CellLayers cell_;                     ///< the periodic cell's layer thicknesses
  double overburden_big_thickness_ = 0; ///< h_b of the overburden cell [d_s]
  double thin_big_thickness_ = 0;       ///< h_b of the thin cell [d_s]
};

} // namespace ratchet
