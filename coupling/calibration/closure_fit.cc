// SPDX-License-Identifier: MIT
#include "coupling/calibration/closure_fit.h"

#include "continuum/closures.h"
#include "coupling/base/least_squares.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>

namespace ratchet {

namespace {

/// Standard error of g(theta) by linear propagation, sqrt(J C J^T), with J by central
/// differences (theta's entries are of order one or smaller; steps relative to their size).
double propagated_error(const std::function<double(const std::vector<double>&)>& g,
                        const std::vector<double>& theta,
                        const std::vector<std::vector<double>>& covariance) {
  const std::size_t n = theta.size();
  std::vector<double> jac(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double h = 1e-6 * std::max(1e-3, std::abs(theta[i]));
    auto up = theta, down = theta;
    up[i] += h, down[i] -= h;
    jac[i] = (g(up) - g(down)) / (2 * h);
  }
  double var = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) var += jac[i] * covariance[i][j] * jac[j];
  return std::sqrt(std::max(0.0, var));
}

struct DriftFit {
  Estimate intercept, own, cross; ///< c_l, m_ll, m_l(other)
  std::vector<double> theta;      ///< c, m_b-force, m_s-force
  std::vector<std::vector<double>> covariance;
  double linearity = 0;
};

/// u = c + m_F_b F_b + m_F_s F_s for one layer; errors inflated by sqrt(reduced chi^2) when
/// that exceeds one (a nonlinearity or underestimated block errors widens the bars).
DriftFit fit_drift(const std::vector<CalibrationPoint>& points,
                   const std::vector<PointMeasurement>& measured, bool big) {
  std::vector<std::vector<double>> design;
  std::vector<double> y, sigma;
  for (std::size_t k = 0; k < points.size(); ++k) {
    const Estimate& u = big ? measured[k].drift_big : measured[k].drift_small;
    design.push_back({1.0, points[k].force_big, points[k].force_small});
    y.push_back(u.value);
    sigma.push_back(u.error);
  }
  const WeightedFit f = weighted_least_squares(design, y, sigma);
  const double inflation = f.dof > 0 ? std::sqrt(std::max(1.0, f.reduced_chi2())) : 1.0;
  DriftFit d;
  d.theta = f.coefficients;
  d.covariance = f.covariance;
  for (auto& row : d.covariance)
    for (auto& c : row) c *= inflation * inflation;
  auto est = [&](int j) {
    return Estimate{
        d.theta[static_cast<std::size_t>(j)],
        std::sqrt(d.covariance[static_cast<std::size_t>(j)][static_cast<std::size_t>(j)]),
        static_cast<int>(points.size())};
  };
  d.intercept = est(0);
  d.own = est(big ? 1 : 2);
  d.cross = est(big ? 2 : 1);
  d.linearity = f.reduced_chi2();
  return d;
}

/// u = c + a F_s for one layer over runs that force the small layer only, errors inflated as
/// fit_drift's. `at` prefixes messages.
WeightedFit fit_small_force_line(const std::vector<CalibrationPoint>& points,
                                 const std::vector<PointMeasurement>& measured, bool big,
                                 const std::string& at) {
  std::vector<std::vector<double>> design;
  std::vector<double> y, sigma;
  for (std::size_t k = 0; k < points.size(); ++k) {
    const Estimate& u = big ? measured[k].drift_big : measured[k].drift_small;
    design.push_back({1.0, points[k].force_small});
    y.push_back(u.value);
    sigma.push_back(u.error);
  }
  WeightedFit f;
  try {
    f = weighted_least_squares(design, y, sigma);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(at + e.what());
  }
  const double inflation = f.dof > 0 ? std::sqrt(std::max(1.0, f.reduced_chi2())) : 1.0;
  for (auto& row : f.covariance)
    for (auto& v : row) v *= inflation * inflation;
  return f;
}

/// The pushes {f_b, f_s} that give the free drifts c_b, c_s with the model's matrix at
/// thicknesses (hb, hs), mobilities m_b, m_s, coupling chi (clamped to the gradient-flow limit)
/// and r; NaN where the matrix is singular (a layer that does not move).
double model_push(double c_b, double c_s, double m_b, double m_s, double chi, double r, double hb,
                  double hs, int layer) {
  continuum::ClosureValues v;
  v.mobility_big = m_b, v.mobility_small = m_s;
  v.mobility_coupling = std::clamp(chi, -1.0, 1.0);
  v.pressure_factor = r, v.density_ratio = 1;
  try {
    return v.push_for_free_drift(c_b, c_s, hb, hs)[static_cast<std::size_t>(layer)];
  } catch (const std::invalid_argument&) {
    return std::numeric_limits<double>::quiet_NaN();
  }
}

/// chi of the model's matrix from the scene fit's theta = (c_b, m_bb, m_bs, c_s, m_sb, m_ss)
/// at the cell's thicknesses: m_bs m_sb = chi^2 m_b m_s 4 h_b h_s / (h_b + h_s)^2, 0 when the
/// cross terms differ in sign.
double model_coupling(const std::vector<double>& t, double hb, double hs) {
  const double product = t[2] * t[4];
  if (!(product > 0) || !(t[1] > 0) || !(t[5] > 0)) return 0.0;
  const double shape = (hb + hs) / (2 * std::sqrt(hb * hs));
  return (t[2] > 0 ? 1 : -1) * std::sqrt(product / (t[1] * t[5])) * shape;
}

} // namespace

FrequencyClosures fit_closures(double rpm, const std::vector<CalibrationPoint>& points,
                               const std::vector<PointMeasurement>& measured,
                               const CellLayers& cell, double target_relative_error) {
  if (points.size() != measured.size() || points.size() < 3)
    throw std::invalid_argument("calibration at " + std::to_string(rpm) +
                                " rpm: fewer than three runs to fit");
  FrequencyClosures c;
  c.rpm = rpm;
  c.runs = static_cast<int>(points.size());
  c.window_cycles = measured.front().to_cycle - measured.front().from_cycle;
  DriftFit b, s;
  try {
    b = fit_drift(points, measured, true);
    s = fit_drift(points, measured, false);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("calibration at " + std::to_string(rpm) + " rpm: " + e.what());
  }
  c.free_drift_big = b.intercept;
  c.free_drift_small = s.intercept;
  c.mobility_big = b.own;
  c.mobility_small = s.own;
  c.cross_big_small = b.cross;
  c.cross_small_big = s.cross;
  c.linearity_big = b.linearity;
  c.linearity_small = s.linearity;

  // All six coefficients in one vector with a block-diagonal covariance (independent fits):
  // theta = (c_b, m_bb, m_bs, c_s, m_sb, m_ss).
  std::vector<double> theta = b.theta;
  theta.insert(theta.end(), s.theta.begin(), s.theta.end());
  std::vector<std::vector<double>> cov(6, std::vector<double>(6, 0.0));
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      cov[i][j] = b.covariance[i][j], cov[i + 3][j + 3] = s.covariance[i][j];
  auto estimate = [&](const std::function<double(const std::vector<double>&)>& g) {
    return Estimate{g(theta), propagated_error(g, theta, cov), c.runs};
  };
  c.fit_coefficients = theta, c.fit_covariance = cov;
  c.diagonal_push_big = estimate([](const std::vector<double>& t) { return t[0] / t[1]; });
  c.diagonal_push_small = estimate([](const std::vector<double>& t) { return t[3] / t[5]; });
  // M f = c with the measured M = [[m_bb, m_bs], [m_sb, m_ss]] (Cramer's rule).
  c.matrix_push_big = estimate([](const std::vector<double>& t) {
    return (t[0] * t[5] - t[2] * t[3]) / (t[1] * t[5] - t[2] * t[4]);
  });
  c.matrix_push_small = estimate([](const std::vector<double>& t) {
    return (t[1] * t[3] - t[4] * t[0]) / (t[1] * t[5] - t[2] * t[4]);
  });

  // Remixing, pressure and K describe the unforced bed: from its run. (Under an imposed
  // force the layers shear and remix more; that run-to-run spread is not an error of them.)
  bool unforced = false;
  for (std::size_t k = 0; k < points.size(); ++k)
    if (points[k].force_big == 0 && points[k].force_small == 0) {
      const PointMeasurement& m = measured[k];
      c.diffusion_big = m.diffusion_big, c.diffusion_small = m.diffusion_small;
      c.pressure = m.pressure;
      c.push_big = m.push_big, c.push_small = m.push_small;
      c.earth_pressure = m.earth_pressure;
      c.earth_pressure_small = m.earth_pressure_small;
      c.earth_pressure_big = m.earth_pressure_big;
      unforced = true;
    }
  if (!unforced)
    throw std::invalid_argument("calibration at " + std::to_string(rpm) +
                                " rpm: no run without an imposed force");
  const double weight = cell.big_weight_per_area();
  c.pressure_factor =
      Estimate{c.pressure.value / weight, c.pressure.error / weight, c.pressure.blocks};

  // The model's matrix: chi from m_bs m_sb = chi^2 m_b m_s 4 h_b h_s / (h_b + h_s)^2 (no
  // symmetric coupling when the measured cross terms differ in sign), with r as the table
  // holds it (kappa_P at most the limit r <= 1). kappa_P's error is not propagated into the
  // push (a few per cent against the drifts' tens).
  const double hb = cell.big_thickness, hs = cell.small_thickness;
  c.big_thickness = hb, c.small_thickness = hs;
  const double r = std::min(c.pressure_factor.value * cell.density_ratio, 1.0);
  const double shape = (hb + hs) / (2 * std::sqrt(hb * hs));
  auto chi_of = [hb, hs](const std::vector<double>& t) { return model_coupling(t, hb, hs); };
  // chi = sqrt(q) shape with q = m_bs m_sb / (m_bb m_ss): linear propagation through the
  // square root fails near q = 0 (zero error where the cross terms differ in sign, an infinite
  // one where one of them vanishes). So q, smooth in the coefficients, carries the error and
  // chi's is half the spread of sqrt over q +- its error.
  const Estimate q = estimate([](const std::vector<double>& t) {
    return t[1] > 0 && t[5] > 0 ? t[2] * t[4] / (t[1] * t[5]) : 0.0;
  });
  auto root = [shape](double x) { return shape * std::sqrt(std::max(x, 0.0)); };
  c.mobility_coupling =
      Estimate{chi_of(theta), 0.5 * (root(q.value + q.error) - root(q.value - q.error)), c.runs};
  auto push = [&, r](const std::vector<double>& t, int layer) {
    return model_push(t[0], t[3], t[1], t[5], chi_of(t), r, hb, hs, layer);
  };
  c.wall_force_big = estimate([&](const std::vector<double>& t) { return push(t, 0); });
  c.wall_force_small = estimate([&](const std::vector<double>& t) { return push(t, 1); });
  c.reciprocity =
      estimate([&, r](const std::vector<double>& t) { return r * hb * t[2] / (hs * t[4]); });

  const std::pair<const char*, const Estimate*> tabulated[] = {
      {"wall_force_big", &c.wall_force_big},      {"wall_force_small", &c.wall_force_small},
      {"mobility_big", &c.mobility_big},          {"mobility_small", &c.mobility_small},
      {"diffusion_big", &c.diffusion_big},        {"diffusion_small", &c.diffusion_small},
      {"pressure_factor", &c.pressure_factor},    {"earth_pressure", &c.earth_pressure},
      {"mobility_coupling", &c.mobility_coupling}};
  c.worst_relative_error = 0;
  for (const auto& [name, e] : tabulated) {
    if (e == &c.earth_pressure && std::isnan(e->value)) continue; // not measured: not tabulated
    // chi is bounded by 1: its error relative to that range (a relative one would never be
    // met by uncoupled layers, chi ~ 0).
    const double relative = e == &c.mobility_coupling ? e->error : e->relative_error();
    const double r = std::isfinite(relative) ? relative : INFINITY;
    if (r >= c.worst_relative_error || c.worst_closure.empty())
      c.worst_relative_error = r, c.worst_closure = name;
  }
  c.converged = c.worst_relative_error <= target_relative_error;
  return c;
}

void fit_overburden(FrequencyClosures& c, const std::vector<CalibrationPoint>& points,
                    const std::vector<PointMeasurement>& measured, double big_thickness) {
  const std::string at = "calibration at " + std::to_string(c.rpm) + " rpm, overburden cell: ";
  const PointMeasurement* unforced = nullptr;
  for (std::size_t k = 0; k < points.size(); ++k)
    if (points[k].force_small == 0 && points[k].force_big == 0) unforced = &measured[k];
  if (!unforced) throw std::invalid_argument(at + "no run without an imposed force");
  // A misfit beyond the block errors widens the bar (in the covariance already).
  const WeightedFit f = fit_small_force_line(points, measured, false, at);
  c.overburden_big_thickness = big_thickness;
  c.overburden_mobility_small = {f.coefficients[1], std::sqrt(f.covariance[1][1]),
                                 static_cast<int>(points.size())};
  c.overburden_diffusion_small = unforced->diffusion_small;
  const double c0 = f.coefficients[0], m0 = f.coefficients[1];
  c.overburden_free_drift_small = {c0, std::sqrt(f.covariance[0][0]),
                                   static_cast<int>(points.size())};
  // c/m by linear propagation with the fit's covariance of (c, m).
  const double var = f.covariance[0][0] / (m0 * m0) +
                     c0 * c0 * f.covariance[1][1] / std::pow(m0, 4) -
                     2 * c0 * f.covariance[0][1] / std::pow(m0, 3);
  c.overburden_diagonal_push_small = {c0 / m0, std::sqrt(std::max(0.0, var)),
                                      static_cast<int>(points.size())};
  const Estimate &m = c.mobility_small, &m2 = c.overburden_mobility_small;
  const Estimate &d = c.diffusion_small, &d2 = c.overburden_diffusion_small;
  // The two cells are independent runs: relative errors add in quadrature.
  auto quadrature = [](double a, double b) { return std::sqrt(a * a + b * b); };
  // Only where both mobilities stand above their noise (two standard errors, as
  // fluidised_from_rpm): below the small layer's fluidisation both are noise, and the log of
  // their ratio any number.
  if (m.value - 2 * m.error > 0 && m2.value - 2 * m2.error > 0) {
    const double dh = big_thickness - c.big_thickness;
    c.small_overburden_rate = {std::log(m.value / m2.value) / dh,
                               quadrature(m.relative_error(), m2.relative_error()) / std::abs(dh),
                               c.runs + m2.blocks};
    if (d.value > 0 && d2.value > 0) {
      const double ratio = (d2.value / m2.value) / (d.value / m.value);
      c.overburden_remixing_ratio = {
          ratio,
          ratio * std::sqrt(std::pow(m.relative_error(), 2) + std::pow(m2.relative_error(), 2) +
                            std::pow(d.relative_error(), 2) + std::pow(d2.relative_error(), 2)),
          c.runs + m2.blocks};
    }
  }
}

ThicknessCell fit_thickness_cell(const FrequencyClosures& c, const CellLayers& cell,
                                 const std::vector<CalibrationPoint>& points,
                                 const std::vector<PointMeasurement>& measured,
                                 double big_thickness, const std::string& name) {
  const std::string at = "calibration at " + std::to_string(c.rpm) + " rpm, " + name + ": ";
  if (c.fit_coefficients.size() != 6 || c.fit_covariance.size() != 6)
    throw std::invalid_argument(at + "the scene's fit is missing");
  const WeightedFit b = fit_small_force_line(points, measured, true, at);
  const WeightedFit s = fit_small_force_line(points, measured, false, at);
  // theta = the scene's 6 coefficients, then the cell's (c_b', a_b, c_s', m_s'): independent
  // fits, a block-diagonal covariance.
  std::vector<double> theta = c.fit_coefficients;
  theta.insert(theta.end(), b.coefficients.begin(), b.coefficients.end());
  theta.insert(theta.end(), s.coefficients.begin(), s.coefficients.end());
  std::vector<std::vector<double>> cov(10, std::vector<double>(10, 0.0));
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) cov[i][j] = c.fit_covariance[i][j];
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      cov[6 + i][6 + j] = b.covariance[i][j], cov[8 + i][8 + j] = s.covariance[i][j];
  const int runs = static_cast<int>(points.size());
  auto estimate = [&](const std::function<double(const std::vector<double>&)>& g) {
    return Estimate{g(theta), propagated_error(g, theta, cov), c.runs + runs};
  };
  const double r = std::min(c.pressure_factor.value * cell.density_ratio, 1.0);
  const double hb = c.big_thickness, hs = c.small_thickness, hb2 = big_thickness;
  auto push_there = [&](const std::vector<double>& t, int layer) {
    return model_push(t[6], t[8], t[1], t[9], model_coupling(t, hb, hs), r, hb2, hs, layer);
  };
  auto push_here = [&](const std::vector<double>& t, int layer) {
    return model_push(t[0], t[3], t[1], t[5], model_coupling(t, hb, hs), r, hb, hs, layer);
  };
  ThicknessCell cell_fit;
  cell_fit.big_thickness = big_thickness;
  cell_fit.free_drift_big = {theta[6], std::sqrt(cov[6][6]), runs};
  cell_fit.free_drift_small = {theta[8], std::sqrt(cov[8][8]), runs};
  cell_fit.mobility_small = {theta[9], std::sqrt(cov[9][9]), runs};
  // As for the overburden rate: only where the small layer's mobility stands above its noise
  // (two standard errors); below its fluidisation the push of a layer that hardly moves is
  // noise over noise.
  const Estimate& m_s = cell_fit.mobility_small;
  if (!(m_s.value - 2 * m_s.error > 0) || !(std::abs(hb - hb2) > 0)) return cell_fit;
  Estimate* push[2] = {&cell_fit.wall_force_big, &cell_fit.wall_force_small};
  Estimate* slope[2] = {&cell_fit.slope_big, &cell_fit.slope_small};
  for (int layer = 0; layer < 2; ++layer) {
    *push[layer] = estimate([&](const std::vector<double>& t) { return push_there(t, layer); });
    *slope[layer] = estimate([&](const std::vector<double>& t) {
      return (push_here(t, layer) - push_there(t, layer)) / (hb - hb2);
    });
  }
  return cell_fit;
}

} // namespace ratchet
