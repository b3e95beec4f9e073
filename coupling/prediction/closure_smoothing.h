// SPDX-License-Identifier: MIT
#pragma once
// Closures smoothed in N: each closure of a calibrated table, measured independently at each
// frequency with its standard error, replaced by the lowest-degree polynomial in N that
// describes it within those errors (weighted least squares; chi2/dof <= 1 + 2 sqrt(2/dof),
// about the 95th percentile of chi2/dof for a right model), or kept as measured where no
// polynomial up to the maximum degree does (a closure that changes faster than that, such as
// one crossing the fluidisation threshold). Pooling the frequencies cuts the noise that
// independent short runs leave in each closure; the resampled tables are smoothed the same
// way, so that the uncertainty band is that of the smoothed model.

#include "coupling/prediction/prediction.h"

#include <string>
#include <vector>

namespace ratchet {

/// How one closure was smoothed: the polynomial's degree (-1: kept as measured) and the fit's
/// chi2 / dof (NaN where none was tried).
struct SmoothedClosure {
  std::string name;
  int degree = -1;
  double reduced_chi2 = 0;
};

/// `table` smoothed in N, each closure with its standard errors from `errors` (the same
/// layout, read_closure_errors), polynomials of degree at most `max_degree` (0-3) with at
/// least 2 degrees of freedom; the results kept physical as `resample` keeps its draws
/// (`density_ratio`: rho_b / rho_s). A closure with an error that is not positive (exact, or
/// undetermined) stays as measured. `report`, when given, receives one entry per closure.
ClosureRows smooth_in_frequency(const ClosureRows& table, const ClosureRows& errors, int max_degree,
                                double density_ratio,
                                std::vector<SmoothedClosure>* report = nullptr);

} // namespace ratchet
