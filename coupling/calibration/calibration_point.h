// SPDX-License-Identifier: MIT
#pragma once
// One short calibration run: the axially periodic cell of the scene at one frequency, started
// layered, with an imposed axial body force on one layer; its DEM case (as parameter
// overrides of the scene) and what it measures (drift, remixing, wall push, interfacial
// pressure, each with a block-average standard error).

#include "coupling/base/block_average.h"
#include "coupling/calibration/calibration_parameters.h"
#include "dem/run.h"

#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace ratchet {

struct CalibrationPoint {
  double rpm = 0;
  double force_big = 0, force_small = 0; ///< imposed axial body force per unit mass [g]
  double big_fill = 1;       ///< big-grain count relative to the scene's (1: the scene's fill)
  std::string label() const; ///< "N = 105 rpm, F_b = +0.02, F_s = 0" (", big fill x1.6")
  bool overburden() const { return big_fill != 1; }
};

/// The runs of one frequency: unforced, then each magnitude with both signs on the big layer,
/// then on the small one; then, for each big fill of `other_fills` (0s skipped), that cell's:
/// unforced and the largest magnitude of both signs on the small layer.
std::vector<CalibrationPoint> design_points(double rpm, const std::vector<double>& magnitudes,
                                            const std::vector<double>& other_fills = {});

/// Parameter values "section/name" -> value, as a job's definition lists them
/// (definition_values in coupling/jobs/job.h).
using ParameterValues = std::map<std::string, std::string>;

/// The DEM case of a point as --set overrides: every parameter of the scene (calibration/*
/// dropped), then the periodic cell (calibration/sections, grain counts scaled to keep the fill
/// per unit area, the big count also by the point's big_fill), the layered start, the point's
/// frequency and forces, the short runs' k_n and dt, the diagnostics the closures need and nothing
/// else, and `cycles` shaking cycles. Throws ParameterError for a scene the cell cannot be cut from
/// (a sidewall file).
std::vector<std::string> point_overrides(const ParameterValues& scene,
                                         const CalibrationParameters& c, const CalibrationPoint& p,
                                         double cycles);

/// Estimates of one run over its averaging window. Velocities in sqrt(g d_s), remixing in
/// d_s sqrt(g d_s), forces per unit mass in g, pressure in rho_s g d_s.
struct PointMeasurement {
  Estimate drift_big, drift_small;         ///< mean axial velocity of each species
  Estimate diffusion_big, diffusion_small; ///< D = (d/dt of the drift-corrected MSD) / 2
  Estimate push_big, push_small;           ///< axial wall push per unit mass
  Estimate pressure;                       ///< interfacial pressure, mean over the sections
  /// K = sigma_yy / sigma_zz of the whole bed and per layer (NaN where not measured).
  Estimate earth_pressure, earth_pressure_small, earth_pressure_big;
  double from_cycle = 0, to_cycle = 0;
};

/// One short run as the report lists it.
struct CalibrationRun {
  CalibrationPoint point;
  PointMeasurement measured;
  std::string key;       ///< cache folder: run-<key>
  std::string source;    ///< "ran", "extended" (continued from its checkpoint) or "cached"
  double seconds = 0;    ///< wall time spent on it in this process
  double cost = 0;       ///< wall time of the run itself (its summary.json), also when cached
  double cycles_run = 0; ///< shaking cycles run for it in this process
  std::vector<std::string> warnings; ///< from its summary.json (settling not converged, ...)
  /// y_b^c - y_s^c within the cell's sections at its end [d_s]: a snapshot of the structure a
  /// section holds (verification.h, SeparationSplit); NaN where its checkpoint lies elsewhere.
  double within_sections = NAN;
};

/// The time-series columns measure_point reads (for a cell of `sections` sections), and the
/// earth-pressure columns it reads where a run has them (runs made before they existed have
/// not).
std::vector<std::string> measured_columns(int sections);
const std::vector<std::string>& earth_pressure_columns();

/// Block averages over cycles [from_cycle, to_cycle] of a run's series, blocks of whole
/// block_cycles (as many as fit, at least two); K where the series has its columns. Throws
/// std::invalid_argument when the series does not cover the window or lacks a column.
PointMeasurement measure_point(const dem::TimeSeries& series, int sections, double from_cycle,
                               double to_cycle, double block_cycles);

} // namespace ratchet
