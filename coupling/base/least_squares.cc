// SPDX-License-Identifier: MIT
#include "coupling/base/least_squares.h"

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace ratchet {

double fitted_slope(const std::vector<double>& x, const std::vector<double>& y) {
  const Eigen::Index n = static_cast<Eigen::Index>(x.size());
  if (n < 2) return 0;
  Eigen::MatrixXd a(n, 2);
  Eigen::VectorXd b(n);
  for (Eigen::Index k = 0; k < n; ++k) a(k, 0) = 1.0, a(k, 1) = x[k], b(k) = y[k];
  return a.colPivHouseholderQr().solve(b)(1);
}

double WeightedFit::error(int j) const {
  return std::sqrt(covariance.at(static_cast<std::size_t>(j)).at(static_cast<std::size_t>(j)));
}

double WeightedFit::reduced_chi2() const {
  return dof > 0 ? chi2 / dof : std::numeric_limits<double>::quiet_NaN();
}

WeightedFit weighted_least_squares(const std::vector<std::vector<double>>& design,
                                   const std::vector<double>& y, const std::vector<double>& sigma) {
  const Eigen::Index n = static_cast<Eigen::Index>(y.size());
  if (design.size() != y.size() || sigma.size() != y.size())
    throw std::invalid_argument("weighted least squares: design, values and errors differ in "
                                "length");
  const Eigen::Index p = n > 0 ? static_cast<Eigen::Index>(design[0].size()) : 0;
  if (p == 0 || n < p)
    throw std::invalid_argument("weighted least squares: " + std::to_string(n) + " points for " +
                                std::to_string(p) + " coefficients");
  Eigen::MatrixXd a(n, p);
  Eigen::VectorXd b(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const double s = sigma[static_cast<std::size_t>(k)];
    if (!(s > 0) || !std::isfinite(s))
      throw std::invalid_argument("weighted least squares: error " + std::to_string(s) +
                                  " of point " + std::to_string(k) + " is not positive");
    const auto& row = design[static_cast<std::size_t>(k)];
    if (static_cast<Eigen::Index>(row.size()) != p)
      throw std::invalid_argument("weighted least squares: design rows differ in length");
    for (Eigen::Index j = 0; j < p; ++j) a(k, j) = row[static_cast<std::size_t>(j)] / s;
    b(k) = y[static_cast<std::size_t>(k)] / s;
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a);
  if (qr.rank() < p)
    throw std::invalid_argument("weighted least squares: the design does not determine all " +
                                std::to_string(p) + " coefficients (rank " +
                                std::to_string(qr.rank()) + ")");
  const Eigen::VectorXd c = qr.solve(b);
  const Eigen::MatrixXd cov = (a.transpose() * a).inverse();
  WeightedFit f;
  f.coefficients.assign(c.data(), c.data() + p);
  f.covariance.assign(static_cast<std::size_t>(p),
                      std::vector<double>(static_cast<std::size_t>(p)));
  for (Eigen::Index i = 0; i < p; ++i)
    for (Eigen::Index j = 0; j < p; ++j)
      f.covariance[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] = cov(i, j);
  f.chi2 = (a * c - b).squaredNorm();
  f.dof = static_cast<int>(n - p);
  return f;
}

} // namespace ratchet
