// SPDX-License-Identifier: MIT
#include "coupling/base/least_squares.h"

#include <Eigen/Dense>

namespace ratchet {

double fitted_slope(const std::vector<double>& x, const std::vector<double>& y) {
  const Eigen::Index n = static_cast<Eigen::Index>(x.size());
  if (n < 2) return 0;
  Eigen::MatrixXd a(n, 2);
  Eigen::VectorXd b(n);
  for (Eigen::Index k = 0; k < n; ++k) a(k, 0) = 1.0, a(k, 1) = x[k], b(k) = y[k];
  return a.colPivHouseholderQr().solve(b)(1);
}

} // namespace ratchet
