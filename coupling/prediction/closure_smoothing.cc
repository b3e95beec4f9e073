// SPDX-License-Identifier: MIT
#include "coupling/prediction/closure_smoothing.h"

#include "coupling/base/least_squares.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ratchet {

ClosureRows smooth_in_frequency(const ClosureRows& table, const ClosureRows& errors, int max_degree,
                                double density_ratio, std::vector<SmoothedClosure>* report) {
  if (max_degree < 0 || max_degree > 3)
    throw std::invalid_argument("closure smoothing: maximum degree " + std::to_string(max_degree) +
                                " (allowed: 0-3)");
  if (errors.rpm != table.rpm || errors.values.size() != table.values.size())
    throw std::invalid_argument("closure smoothing: the errors are not the table's frequencies");
  ClosureRows smoothed = table;
  if (report) report->clear();
  const std::size_t n = table.rpm.size();
  if (n == 0) return smoothed;
  // N scaled to about [-1/2, 1/2]: a well-conditioned design for the low powers.
  const auto [lo, hi] = std::minmax_element(table.rpm.begin(), table.rpm.end());
  const double centre = 0.5 * (*lo + *hi), span = *hi > *lo ? *hi - *lo : 1.0;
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
      std::vector<std::vector<double>> design(n, std::vector<double>(degree + 1));
      for (std::size_t r = 0; r < n; ++r) {
        const double x = (table.rpm[r] - centre) / span;
        for (int j = 0; j <= degree; ++j) design[r][j] = std::pow(x, j);
      }
      const WeightedFit fit = weighted_least_squares(design, y, sigma);
      entry.reduced_chi2 = fit.reduced_chi2();
      if (!(entry.reduced_chi2 <= 1 + 2 * std::sqrt(2.0 / dof))) continue;
      entry.degree = degree;
      for (std::size_t r = 0; r < n; ++r) {
        double v = 0;
        for (int j = 0; j <= degree; ++j) v += fit.coefficients[j] * design[r][j];
        smoothed.values[r][c] = physical_closure(table.columns[c], v, density_ratio);
      }
      break;
    }
    if (report) report->push_back(entry);
  }
  return smoothed;
}

} // namespace ratchet
