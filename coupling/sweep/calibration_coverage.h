// SPDX-License-Identifier: MIT
#pragma once
// Which design points the calibrations cover. Each closure table comes with the scene it was
// calibrated for (the calibration's parameters.prm beside it). Tables whose scenes differ only
// in the taper angle form one family, merged into one table with a taper_angle column and
// interpolated linearly in alpha and N; a design point is covered when one family's scene is
// the design's (channel, grains, grains per base area, drive; the number of sections is free,
// the closures being local) and its table spans the point's N and alpha. Never extrapolated.

#include "continuum/closures.h"
#include "coupling/experiment.h"
#include "coupling/prediction/closure_smoothing.h"

#include <string>
#include <vector>

namespace ratchet {

/// One calibration as the sweep reads it.
struct CalibratedScene {
  std::string table_path;
  Experiment experiment; ///< the calibrated scene (internal units)
};

/// Reads each table's scene from parameters.prm beside it. Throws ParameterError naming the
/// table when it has no parameters.prm or that cannot be read.
std::vector<CalibratedScene> read_calibrated_scenes(const std::vector<std::string>& tables);

/// "" when `a` and `b` are the same scene apart from the taper angle and the number of
/// sections, else the first difference ("grains/size ratio is 1.8 here, 1.4 in the
/// calibration"). Grains per base area are the same when they differ by no more than the
/// rounding of both counts to whole grains (0.5/n each).
std::string scene_difference(const Experiment& a, const Experiment& b);

/// The parameter settings ("section/name=value", lengths in d_s) that make a calibration's
/// scene `e`: every parameter scene_difference compares, the taper angle, the sections and the
/// grain counts.
std::vector<std::string> scene_settings(const Experiment& e);

/// Tables of one scene at one or more taper angles.
struct CalibrationFamily {
  Experiment scene;                 ///< of its first table
  std::vector<std::string> tables;  ///< as given
  std::vector<double> taper_angles; ///< the distinct angles, increasing
  continuum::ClosureTable table;    ///< merged, with a taper_angle column
  std::string merged_csv;           ///< that table as CSV (written beside the results)
  /// Closures some of its tables lack, left out of the merged table (the case's constants
  /// stand in for them at every angle).
  std::vector<std::string> dropped_columns;
  /// How each closure was smoothed in N at each angle (empty: not smoothed).
  struct AngleSmoothing {
    double taper_angle;
    std::vector<SmoothedClosure> closures;
  };
  std::vector<AngleSmoothing> smoothing;
};

/// The families of the scenes; tables of one scene at one angle add their frequencies, and
/// the merged table keeps the closures all of them have. With `smoothing` on, each angle's
/// closures are smoothed in N over all its frequencies (smooth_in_frequency) with the errors
/// of calibration.csv beside each table, and tabulated also at each of `frequencies` inside
/// the angle's range (the sweep's, so that it sees the polynomial there). Throws
/// ParameterError when two tables of one family hold the same angle and frequency, or errors
/// to smooth with are missing.
std::vector<CalibrationFamily> calibration_families(const std::vector<CalibratedScene>& scenes,
                                                    const SmoothingParameters& smoothing,
                                                    const std::vector<double>& frequencies = {});

/// Whether a design point (its experiment, the frequency) is covered: the index of its family
/// and "" , or -1 and why not.
struct Coverage {
  int family = -1;
  std::string reason;
};
Coverage coverage(const std::vector<CalibrationFamily>& families, const Experiment& design,
                  double rpm);

} // namespace ratchet
