// SPDX-License-Identifier: MIT
#include "coupling/prediction/prediction.h"

#include "continuum/closures.h"
#include "coupling/base/input_file.h"
#include "coupling/continuum_run.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>

namespace ratchet {

void PredictionParameters::declare(ParameterRegistry& r) {
  RegistrySection s(r, "prediction");
  r.add("observation cycles", observation_cycles, "cycles", 0, 1e7,
        "Shaking cycles after the start at which sigma_s is also reported (the DEM and the "
        "paper report a finite time; the steady state may be far later).");
  r.add("resamples", resamples, "-", 0, 10000,
        "Closure tables drawn within their standard errors (around the smoothed table with "
        "prediction/smoothing = polynomial) for the uncertainty of sigma_s(N) and N_opt; 0 "
        "gives the nominal prediction only. Needs the errors file.");
  r.add("seed", seed, "-", 0, 2147483647, "Seed of the resampling.");
  r.add_text("errors file", errors_file,
             "calibration.csv of 'ratchet calibrate' with the closures' standard errors; empty: "
             "calibration.csv beside closures/table file. Without errors, resamples must be "
             "0 and smoothing none.");
  smoothing.declare(r, "prediction");
}

namespace {

/// Header and numeric rows of a CSV file ('#' comments).
ClosureRows read_numeric_csv(const std::string& what, const std::string& path) {
  std::ifstream in = open_input_file(what, path);
  ClosureRows t;
  std::string line;
  int number = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++number;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
    const auto cells = split_csv(line);
    if (!header) {
      if (cells.empty() || cells[0] != "frequency")
        throw std::invalid_argument(what + ", line " + std::to_string(number) +
                                    ": the first column must be 'frequency'");
      t.columns.assign(cells.begin() + 1, cells.end());
      header = true;
      continue;
    }
    if (cells.size() != t.columns.size() + 1)
      throw std::invalid_argument(what + ", line " + std::to_string(number) + ": " +
                                  std::to_string(cells.size()) + " values, expected " +
                                  std::to_string(t.columns.size() + 1));
    std::vector<double> row;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      char* end = nullptr;
      const double v = std::strtod(cells[c].c_str(), &end);
      if (cells[c].empty() || *end != '\0')
        throw std::invalid_argument(what + ", line " + std::to_string(number) + ": '" + cells[c] +
                                    "' is not a number");
      row.push_back(v);
    }
    t.rpm.push_back(row[0]);
    t.values.emplace_back(row.begin() + 1, row.end());
  }
  if (t.rpm.empty()) throw std::invalid_argument(what + ": no rows");
  return t;
}

} // namespace

ClosureRows read_closure_rows(const std::string& path) {
  ClosureRows t = read_numeric_csv("closures/table file = " + path, path);
  if (std::find(t.columns.begin(), t.columns.end(), "taper_angle") != t.columns.end())
    throw std::invalid_argument("closures/table file = " + path +
                                ": a table with taper angles cannot be resampled yet");
  return t;
}

ClosureRows read_closure_errors(const std::string& path, const ClosureRows& table) {
  const std::string what = "prediction/errors file = " + path;
  const ClosureRows all = read_numeric_csv(what, path);
  if (all.rpm != table.rpm)
    throw std::invalid_argument(what + ": its frequencies differ from the closure table's");
  ClosureRows e;
  e.columns = table.columns;
  e.rpm = table.rpm;
  e.values.assign(table.rpm.size(), std::vector<double>(table.columns.size(), 0.0));
  for (std::size_t c = 0; c < table.columns.size(); ++c) {
    // The reference thickness of the overburden rate is the calibration cell's: exact.
    if (table.columns[c] == "overburden_reference_thickness") continue;
    const auto it = std::find(all.columns.begin(), all.columns.end(), table.columns[c] + "_error");
    if (it == all.columns.end())
      throw std::invalid_argument(what + " has no column " + table.columns[c] + "_error");
    const auto k = static_cast<std::size_t>(it - all.columns.begin());
    for (std::size_t r = 0; r < table.rpm.size(); ++r) {
      double v = all.values[r][k];
      // An undetermined overburden rate or push slope (a small layer that hardly moves in one
      // of the cells) is tabulated as 0 and not resampled.
      const std::string& name = table.columns[c];
      const bool may_be_undetermined =
          name == "small_overburden_rate" ||
          (name.rfind("wall_force_", 0) == 0 && name.find("_slope_") != std::string::npos);
      if (std::isnan(v) && may_be_undetermined && table.values[r][c] == 0) v = 0;
      if (!(v >= 0) || !std::isfinite(v))
        throw std::invalid_argument(what + ": " + table.columns[c] + "_error at " +
                                    std::to_string(table.rpm[r]) +
                                    " rpm is not a finite "
                                    "number >= 0");
      e.values[r][c] = v;
    }
  }
  // The free drifts' errors, when the calibration has them and the table both layers' push
  // and mobility: resample then draws (c_l, m_ll), nearly independent, instead of the
  // anti-correlated (f_l, m_ll). With them the cell's thicknesses (values, not errors), at
  // which the push f = M^-1 c of a coupled table holds.
  const auto has = [](const std::vector<std::string>& columns, const std::string& name) {
    return std::find(columns.begin(), columns.end(), name) != columns.end();
  };
  bool pairs = true;
  for (const char* layer : {"big", "small"})
    pairs = pairs && has(all.columns, std::string("free_drift_") + layer + "_error") &&
            has(table.columns, std::string("wall_force_") + layer) &&
            has(table.columns, std::string("mobility_") + layer);
  if (!pairs) return e;
  if (has(table.columns, "mobility_coupling") &&
      !(has(all.columns, "cell_big_thickness") && has(all.columns, "cell_small_thickness")))
    throw std::invalid_argument(what + ": a table with mobility_coupling needs the columns "
                                       "cell_big_thickness and cell_small_thickness here (the "
                                       "thicknesses its push refers to); calibrate again");
  const std::pair<const char*, const char*> extra[] = {
      {"free_drift_big", "free_drift_big_error"},
      {"free_drift_small", "free_drift_small_error"},
      {"cell_big_thickness", "cell_big_thickness"},
      {"cell_small_thickness", "cell_small_thickness"}};
  for (const auto& [name, source] : extra) {
    if (!has(all.columns, source)) continue; // thicknesses: only needed with a coupling
    const auto k = static_cast<std::size_t>(
        std::find(all.columns.begin(), all.columns.end(), source) - all.columns.begin());
    e.columns.push_back(name);
    for (std::size_t r = 0; r < table.rpm.size(); ++r) e.values[r].push_back(all.values[r][k]);
  }
  return e;
}

namespace {

/// The closures of one row of a table (columns it lacks keep the case's constants).
continuum::ClosureValues row_values(const ClosureRows& t, std::size_t r,
                                    const continuum::ClosureValues& constants) {
  continuum::ClosureValues v = constants;
  for (std::size_t c = 0; c < t.columns.size(); ++c)
    if (double* field = continuum::closure_value(v, t.columns[c])) *field = t.values[r][c];
  return v;
}

} // namespace

double physical_closure(const std::string& name, double v, double density_ratio) {
  if (name.rfind("mobility", 0) == 0 || name.rfind("diffusion", 0) == 0) v = std::max(0.0, v);
  // The model's limit r = kappa_P rho_b / rho_s <= 1, as the calibration writes the table.
  if (name == "pressure_factor") v = std::clamp(v, 0.0, 1.0 / density_ratio);
  if (name == "mobility_coupling") v = std::clamp(v, -1.0, 1.0);
  return v;
}

ClosureRows resample(const ClosureRows& table, const ClosureRows& errors,
                     const continuum::ClosureValues& constants, unsigned long long seed) {
  const double density_ratio = constants.density_ratio;
  std::mt19937_64 rng(seed);
  // Each layer's K from a stream of its own, so that a table with those columns draws every
  // other closure as one without them does (they are used only with model/earth pressure =
  // per layer).
  std::mt19937_64 rng_layer_k(seed ^ 0x9e3779b97f4a7c15ULL);
  // (each stream its own distribution: a normal distribution keeps the spare of each pair)
  std::normal_distribution<double> z(0.0, 1.0), z_layer_k(0.0, 1.0);
  auto column = [](const ClosureRows& t, const std::string& name) {
    const auto it = std::find(t.columns.begin(), t.columns.end(), name);
    return it == t.columns.end() ? -1 : static_cast<int>(it - t.columns.begin());
  };
  ClosureRows t = table;
  for (std::size_t r = 0; r < t.rpm.size(); ++r) {
    for (std::size_t c = 0; c < t.columns.size(); ++c) {
      double& v = t.values[r][c];
      const std::string& name = t.columns[c];
      const bool layer_k = name == "earth_pressure_big" || name == "earth_pressure_small";
      v += errors.values[r][c] * (layer_k ? z_layer_k(rng_layer_k) : z(rng));
      v = physical_closure(name, v, density_ratio);
    }
    // With the free drifts' errors: f = M^-1 c from the drawn c and the drawn mobility matrix
    // (m_b, m_s, chi; the drawn f above is replaced), c being the nominal table's own free
    // drift M f. A layer drawn immobile is not coupled: it keeps the nominal push (it does not
    // move), the other gets c_l / m_ll.
    const int ec[2] = {column(errors, "free_drift_big"), column(errors, "free_drift_small")};
    const int f[2] = {column(t, "wall_force_big"), column(t, "wall_force_small")};
    if (ec[0] < 0 || ec[1] < 0 || f[0] < 0 || f[1] < 0) continue;
    const int hb = column(errors, "cell_big_thickness"),
              hs = column(errors, "cell_small_thickness");
    const double h[2] = {hb < 0 ? 1.0 : errors.values[r][hb], hs < 0 ? 1.0 : errors.values[r][hs]};
    continuum::ClosureValues nominal = row_values(table, r, constants);
    continuum::ClosureValues drawn = row_values(t, r, constants);
    const auto cross = nominal.cross_mobilities(h[0], h[1]);
    const double c[2] = {nominal.mobility_big * nominal.wall_force_big +
                             cross[0] * nominal.wall_force_small + errors.values[r][ec[0]] * z(rng),
                         cross[1] * nominal.wall_force_big +
                             nominal.mobility_small * nominal.wall_force_small +
                             errors.values[r][ec[1]] * z(rng)};
    double push[2] = {table.values[r][f[0]], table.values[r][f[1]]};
    const double m[2] = {drawn.mobility_big, drawn.mobility_small};
    if (m[0] > 0 && m[1] > 0) {
      try {
        const auto p = drawn.push_for_free_drift(c[0], c[1], h[0], h[1]);
        push[0] = p[0], push[1] = p[1];
      } catch (const std::invalid_argument&) {
      } // |chi| = 1 at equal thicknesses: no unique push; the nominal one stays
    } else {
      for (int l = 0; l < 2; ++l)
        if (m[l] > 0) push[l] = c[l] / m[l];
    }
    for (int l = 0; l < 2; ++l) t.values[r][f[l]] = std::clamp(push[l], -100.0, 100.0);
  }
  return t;
}

std::string closure_rows_csv(const ClosureRows& t) {
  std::ostringstream s;
  s << "frequency";
  for (const auto& c : t.columns) s << "," << c;
  s << "\n";
  char text[40];
  for (std::size_t r = 0; r < t.rpm.size(); ++r) {
    std::snprintf(text, sizeof text, "%.17g", t.rpm[r]);
    s << text;
    for (double v : t.values[r]) {
      std::snprintf(text, sizeof text, "%.17g", v);
      s << "," << text;
    }
    s << "\n";
  }
  return s.str();
}

double percentile(std::vector<double> v, double q) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double at = q * (v.size() - 1);
  const std::size_t k = static_cast<std::size_t>(at);
  return k + 1 < v.size() ? v[k] + (at - k) * (v[k + 1] - v[k]) : v.back();
}

double best_frequency(const std::vector<double>& rpm, const std::vector<double>& sigma) {
  std::size_t k = 0;
  for (std::size_t i = 1; i < sigma.size(); ++i)
    if (sigma[i] > sigma[k]) k = i;
  if (rpm.empty()) return std::numeric_limits<double>::quiet_NaN();
  if (k == 0 || k + 1 >= rpm.size()) return rpm[k];
  // Vertex of the parabola through (k-1, k, k+1), on a possibly uneven grid.
  const double x0 = rpm[k - 1], x1 = rpm[k], x2 = rpm[k + 1];
  const double y0 = sigma[k - 1], y1 = sigma[k], y2 = sigma[k + 1];
  const double d = (x0 - x1) * (x0 - x2) * (x1 - x2);
  const double a = (x2 * (y1 - y0) + x1 * (y0 - y2) + x0 * (y2 - y1)) / d;
  const double b = (x2 * x2 * (y0 - y1) + x1 * x1 * (y2 - y0) + x0 * x0 * (y1 - y2)) / d;
  if (!(a < 0)) return x1;
  return std::clamp(-b / (2 * a), x0, x2);
}

PredictedCurve predict_curve(const ContinuumCase& c, const std::vector<double>& frequencies,
                             double observation_cycles,
                             const std::function<void(const PredictedPoint&)>& progress) {
  PredictedCurve curve;
  std::vector<double> steady, observed;
  for (double rpm : frequencies) {
    const ContinuumResult r = run_continuum(c, rpm);
    PredictedPoint p;
    p.rpm = rpm;
    p.sigma_steady = r.final.segregation_index;
    p.shift_steady = r.final.scaled_shift;
    p.pressure_gradient = r.final.pressure_gradient;
    p.kappa = r.final.kappa;
    p.steady = r.report.steady;
    dem::ShakingParameters shaking = c.experiment.shaking;
    shaking.frequency_rpm = rpm;
    const double t = observation_cycles * shaking.period();
    if (p.steady && t >= r.report.time) {
      p.sigma_observed = p.sigma_steady; // after the steady stop nothing changes
      p.pressure_gradient_observed = p.pressure_gradient, p.kappa_observed = p.kappa;
      p.observed_profile = r.profile;
    } else {
      // A second run that ends exactly at t_obs (no steady stop, one output).
      ContinuumCase to_t = c;
      to_t.time.end_time = t;
      to_t.time.output_interval = t;
      to_t.time.steady_tolerance = 0;
      if (t > 0) {
        ContinuumResult observed = run_continuum(to_t, rpm);
        p.sigma_observed = observed.final.segregation_index;
        p.pressure_gradient_observed = observed.final.pressure_gradient;
        p.kappa_observed = observed.final.kappa;
        p.observed_profile = std::move(observed.profile);
      }
    }
    curve.points.push_back(p);
    steady.push_back(std::isfinite(p.sigma_steady) ? p.sigma_steady : -1.0);
    observed.push_back(std::isfinite(p.sigma_observed) ? p.sigma_observed : -1.0);
    if (progress) progress(p);
  }
  curve.best_steady = best_frequency(frequencies, steady);
  curve.best_observed = best_frequency(frequencies, observed);
  return curve;
}

} // namespace ratchet
