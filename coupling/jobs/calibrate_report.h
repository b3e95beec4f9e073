// SPDX-License-Identifier: MIT
#pragma once
// What `ratchet calibrate` writes: closures.csv (the table the continuum model reads),
// calibration.csv (every closure with its standard error, the cross-coupling, full-matrix
// push, free drift, measured push and linearity), runs.csv (each short run's estimates),
// calibration.h5 (the table with its provenance) and summary.json.

#include "coupling/calibration/calibration_parameters.h"
#include "coupling/calibration/calibration_point.h"
#include "coupling/calibration/closure_fit.h"
#include "coupling/jobs/output_folder.h"

#include <string>
#include <vector>

namespace ratchet {

struct CalibrationReport {
  std::string case_file; ///< empty: the embedded default case
  ParameterValues scene;
  CalibrationParameters calibration;
  std::vector<FrequencyClosures> closures; ///< one per frequency, increasing
  std::vector<CalibrationRun> runs;
  int ranks = 1;
  double wall_seconds = 0;
  std::size_t converged_count() const;
};

/// Lowest tabulated frequency from which a layer's mobility is positive by more than two
/// standard errors at every higher frequency; NaN if at none.
double fluidised_from_rpm(const std::vector<FrequencyClosures>& closures, bool big);

/// Appends to `warnings` what the user should know about the table (a closure negative beyond
/// its noise, written as 0). Throws std::runtime_error for a closure the fit left undefined.
void write_calibration_report(OutputFolder& out, const CalibrationReport& report,
                              std::vector<std::string>& warnings);

} // namespace ratchet
