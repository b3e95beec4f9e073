// SPDX-License-Identifier: MIT
#pragma once
// The optimal-frequency prediction of the calibrated continuum model: sigma_s(N), ybar_s(N,
// psi), P'(N) and kappa(N) at steady state and at an observation time in cycles, N_opt, and
// their uncertainty from the closure errors, propagated by resampling the table: each
// resample draws every tabulated closure at every frequency from a normal distribution with
// its standard error (independently) around the table (or, smoothed, around the smoothed
// table: closure_smoothing.h) and reruns the sweep.

#include "coupling/base/parameter_registry.h"
#include "coupling/continuum_case.h"
#include "coupling/continuum_run.h"
#include "coupling/prediction/closure_smoothing.h"

#include <cmath>
#include <functional>
#include <string>
#include <vector>

namespace ratchet {

struct PredictionParameters {
  double observation_cycles = 60; ///< when sigma_s is also reported, as the DEM reports it
  int resamples = 16;             ///< resampled tables for the uncertainty (0: none)
  int seed = 1;                   ///< of the resampling
  std::string errors_file;        ///< calibration.csv; empty: the one beside the table
  SmoothingParameters smoothing;  ///< the closures smoothed in N
  void declare(ParameterRegistry& r);
};

/// One frequency of a sweep.
struct PredictedPoint {
  double rpm = 0;
  double sigma_steady = 0, sigma_observed = 0; ///< sigma_s at steady state / t_obs
  std::vector<double> shift_steady;            ///< ybar_s(psi) at steady state
  double pressure_gradient = 0, kappa = 0;     ///< P', kappa at steady state
  /// P', kappa at the observation time (what a DEM run of that length measures).
  double pressure_gradient_observed = NAN, kappa_observed = NAN;
  bool steady = false;
  LayerProfile observed_profile; ///< h_b(y), h_s(y) at t_obs
};

struct PredictedCurve {
  std::vector<PredictedPoint> points;
  double best_steady = 0, best_observed = 0; ///< N_opt of each sigma_s(N)
};

/// A closure table as numbers: the column names after `frequency` and one row per frequency.
struct ClosureRows {
  std::vector<std::string> columns;
  std::vector<double> rpm;
  std::vector<std::vector<double>> values;
};
/// Reads a table without taper_angle (comments and header as ClosureTable). Throws
/// std::invalid_argument naming the file.
ClosureRows read_closure_rows(const std::string& path);
/// The standard error of each closure of `table` at each of its frequencies, from the
/// `<name>_error` columns of calibration.csv (the same frequencies), followed, where it has
/// them and the table has both layers' push and mobility, by the free drifts' errors (columns
/// free_drift_big, free_drift_small) and the calibration cell's layer thicknesses (values:
/// cell_big_thickness, cell_small_thickness). Throws
/// std::invalid_argument naming the file and what does not match.
ClosureRows read_closure_errors(const std::string& path, const ClosureRows& table);
/// One resample: each value plus its error times a standard normal draw, kept physical
/// (`constants`: the case's closures, for what the table lacks, and the layers' density ratio):
/// mobilities, remixing >= 0, and kappa_P in [0, rho_s/rho_b] (the model's limit r <= 1, as
/// the calibration writes the table), |mobility_coupling| <= 1. When `errors` holds the free
/// drifts (from calibration.csv), the push is f = M^-1 c from the drawn free drifts c and the
/// drawn mobility matrix M (m_b, m_s and chi at the cell's thicknesses), nearly independent
/// draws, as the calibration derives it.
ClosureRows resample(const ClosureRows& table, const ClosureRows& errors,
                     const continuum::ClosureValues& constants, unsigned long long seed);
/// A closure value kept physical, as `resample` keeps its draws: mobilities and remixing >= 0,
/// kappa_P in [0, 1 / density_ratio], |mobility_coupling| <= 1; others as they are.
double physical_closure(const std::string& name, double value, double density_ratio);
std::string closure_rows_csv(const ClosureRows& t);

/// The q-quantile (0 <= q <= 1) of the finite values, linearly interpolated; NaN if none.
double percentile(std::vector<double> values, double q);

/// N_opt of a sampled curve: the largest value, refined by the parabola through it and its
/// neighbours (kept within them); an end point stays.
double best_frequency(const std::vector<double>& rpm, const std::vector<double>& sigma);

/// The sweep of a prepared case over `frequencies` (observation at `observation_cycles`).
/// `progress` is called after each frequency. Throws std::runtime_error when a run fails.
PredictedCurve predict_curve(const ContinuumCase& c, const std::vector<double>& frequencies,
                             double observation_cycles,
                             const std::function<void(const PredictedPoint&)>& progress = {});

} // namespace ratchet
