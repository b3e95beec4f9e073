// SPDX-License-Identifier: MIT
#pragma once
// Least-squares fits, shared by the DEM and continuum diagnostics (P' over the sections), the
// calibration (mobility and push from drifts under imposed forces) and the benchmarks
// (cost exponents).

#include <vector>

namespace ratchet {

/// Least-squares slope b of y = a + b x (QR of the 2-column design matrix); 0 for fewer than
/// two points.
double fitted_slope(const std::vector<double>& x, const std::vector<double>& y);

/// y_k ~ sum_j design[k][j] c_j, each y_k with standard error sigma_k > 0.
struct WeightedFit {
  std::vector<double> coefficients;
  /// (X^T W X)^-1, W = diag(1 / sigma^2): the coefficients' covariance if the model holds and
  /// the sigma are right.
  std::vector<std::vector<double>> covariance;
  double chi2 = 0; ///< sum of squared residuals over sigma^2
  int dof = 0;     ///< points minus coefficients
  double error(int j) const;
  /// chi2 / dof: about 1 when the model is linear and the errors right; NaN without dof.
  double reduced_chi2() const;
};

/// Weighted least squares (QR of the weighted design). Throws std::invalid_argument for
/// mismatched sizes, a sigma that is not positive and finite, fewer points than coefficients
/// or a rank-deficient design.
WeightedFit weighted_least_squares(const std::vector<std::vector<double>>& design,
                                   const std::vector<double>& y, const std::vector<double>& sigma);

} // namespace ratchet
