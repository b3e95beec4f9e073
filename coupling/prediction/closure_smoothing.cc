// SPDX-License-Identifier: MIT
#include "coupling/prediction/closure_smoothing.h"

#include "coupling/base/least_squares.h"
#include "coupling/base/parameter_error.h"
#include "coupling/prediction/prediction.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ratchet {

void SmoothingParameters::declare(ParameterRegistry& r, const std::string& section) {
  r.add_choice("smoothing", mode, {"none", "polynomial"},
               "polynomial: each closure replaced by the lowest-degree polynomial in N (up to "
               "smoothing degree, with 2 degrees of freedom left) that describes it within its "
               "errors (weighted least squares, chi2/dof <= 1 + 2 sqrt(2/dof)), or kept as "
               "measured where none does; pools the independent short runs' noise (on the shipped "
               "scenes the verification's max |z| falls and its rms falls or stays: "
               "docs/coupling.md). "
               "Needs the closures' errors: calibration.csv beside each table (predict: or "
               "prediction/errors file). none: each closure as measured at each N, linear "
               "between.");
  r.add("smoothing degree", degree, "-", 0, 3,
        "Highest polynomial degree of " + section + "/smoothing = polynomial.");
}

io::Json SmoothedClosure::json() const {
  return {
      {"closure", name},
      {"degree", degree},
      {"reduced_chi2", std::isfinite(reduced_chi2) ? io::Json(reduced_chi2) : io::Json(nullptr)}};
}

ClosureRows smooth_in_frequency(const ClosureRows& table, const ClosureRows& errors, int max_degree,
                                double density_ratio, std::vector<SmoothedClosure>* report,
                                const std::vector<double>& at) {
  if (max_degree < 0 || max_degree > 3)
    throw std::invalid_argument("closure smoothing: maximum degree " + std::to_string(max_degree) +
                                " (allowed: 0-3)");
  if (errors.rpm != table.rpm || errors.values.size() != table.values.size())
    throw std::invalid_argument("closure smoothing: the errors are not the table's frequencies");
  const auto repeat = std::adjacent_find(table.rpm.begin(), table.rpm.end(),
                                         [](double a, double b) { return !(a < b); });
  if (repeat != table.rpm.end())
    throw std::invalid_argument("closure smoothing: the table's frequencies do not increase (" +
                                format_number(*repeat) + " rpm, then " +
                                format_number(*(repeat + 1)) + ")");
  if (errors.columns.size() < table.columns.size() ||
      !std::equal(table.columns.begin(), table.columns.end(), errors.columns.begin()))
    throw std::invalid_argument("closure smoothing: the errors are not the table's closures");
  if (report) report->clear();
  const std::size_t n = table.rpm.size();
  if (n == 0) return table;
  const double lo = table.rpm.front(), hi = table.rpm.back();
  // The rows: the table's and each of `at` inside its range (never extrapolated).
  ClosureRows smoothed{table.columns, table.rpm, {}};
  for (double rpm : at)
    if (rpm >= lo && rpm <= hi && std::none_of(table.rpm.begin(), table.rpm.end(), [&](double t) {
          return std::abs(t - rpm) <= 1e-9 * std::max(1.0, t);
        }))
      smoothed.rpm.push_back(rpm);
  std::sort(smoothed.rpm.begin(), smoothed.rpm.end());
  smoothed.rpm.erase(std::unique(smoothed.rpm.begin(), smoothed.rpm.end()), smoothed.rpm.end());
  // Each row as measured, linear between the table's frequencies (as the model interpolates).
  for (double rpm : smoothed.rpm) {
    const std::size_t k = std::min<std::size_t>(
        n - 1, static_cast<std::size_t>(std::lower_bound(table.rpm.begin(), table.rpm.end(), rpm) -
                                        table.rpm.begin()));
    if (table.rpm[k] == rpm || k == 0) {
      smoothed.values.push_back(table.values[k]);
      continue;
    }
    const double w = (rpm - table.rpm[k - 1]) / (table.rpm[k] - table.rpm[k - 1]);
    std::vector<double> row(table.columns.size());
    for (std::size_t c = 0; c < row.size(); ++c)
      row[c] = (1 - w) * table.values[k - 1][c] + w * table.values[k][c];
    smoothed.values.push_back(row);
  }
  // N scaled to about [-1/2, 1/2]: a well-conditioned design for the low powers.
  const double centre = 0.5 * (lo + hi), span = hi > lo ? hi - lo : 1.0;
  auto powers = [&](double rpm, int degree) {
    std::vector<double> p(degree + 1);
    for (int j = 0; j <= degree; ++j) p[j] = std::pow((rpm - centre) / span, j);
    return p;
  };
  for (std::size_t c = 0; c < table.columns.size(); ++c) {
    SmoothedClosure entry{table.columns[c], -1, NAN};
    std::vector<double> y(n), sigma(n);
    bool weighable = true;
    for (std::size_t r = 0; r < n; ++r) {
      y[r] = table.values[r][c];
      sigma[r] = c < errors.values[r].size() ? errors.values[r][c] : 0;
      weighable = weighable && std::isfinite(y[r]) && sigma[r] > 0 && std::isfinite(sigma[r]);
    }
    for (int degree = 0; weighable && degree <= max_degree; ++degree) {
      const int dof = static_cast<int>(n) - degree - 1;
      if (dof < 2) break;
      std::vector<std::vector<double>> design;
      for (double rpm : table.rpm) design.push_back(powers(rpm, degree));
      const WeightedFit fit = weighted_least_squares(design, y, sigma);
      entry.reduced_chi2 = fit.reduced_chi2();
      if (!(entry.reduced_chi2 <= 1 + 2 * std::sqrt(2.0 / dof))) continue;
      entry.degree = degree;
      for (std::size_t r = 0; r < smoothed.rpm.size(); ++r) {
        const std::vector<double> p = powers(smoothed.rpm[r], degree);
        double v = 0;
        for (int j = 0; j <= degree; ++j) v += fit.coefficients[j] * p[j];
        smoothed.values[r][c] = physical_closure(table.columns[c], v, density_ratio);
      }
      break;
    }
    if (report) report->push_back(entry);
  }
  return smoothed;
}

ClosureRows resample_smoothed(const ClosureRows& centre, const ClosureRows& errors,
                              const continuum::ClosureValues& constants, unsigned long long seed,
                              int max_degree, const std::vector<double>& at,
                              std::vector<SmoothedClosure>* report) {
  return smooth_in_frequency(resample(centre, errors, constants, seed), errors, max_degree,
                             constants.density_ratio, report, at);
}

} // namespace ratchet
