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

#include "continuum/closures.h"
#include "coupling/base/parameter_registry.h"
#include "coupling/io/json.h"

#include <string>
#include <vector>

namespace ratchet {

struct ClosureRows; // coupling/prediction/prediction.h, which includes this header

/// Whether and how a job smooths its closure tables; declared in the job's own section
/// (prediction/, design sweep/), so that each job documents it where its other settings are.
struct SmoothingParameters {
  std::string mode = "polynomial"; ///< none | polynomial
  int degree = 2;                  ///< the polynomials' highest degree
  bool on() const { return mode != "none"; }
  /// "smoothing" and "smoothing degree" in the registry's current section, `section`.
  void declare(ParameterRegistry& r, const std::string& section);
};

/// How one closure was smoothed: the polynomial's degree (-1: kept as measured) and the fit's
/// chi2 / dof (NaN where none was tried).
struct SmoothedClosure {
  std::string name;
  int degree = -1;
  double reduced_chi2 = 0;
  /// {closure, degree, reduced_chi2 (null: none tried)}, as summary.json lists it.
  io::Json json() const;
};

/// `table` smoothed in N, each closure with its standard errors from `errors` (the same
/// layout, read_closure_errors), polynomials of degree at most `max_degree` (0-3) with at
/// least 2 degrees of freedom; the results kept physical as `resample` keeps its draws
/// (`density_ratio`: rho_b / rho_s). A closure with an error that is not positive (exact, or
/// undetermined) stays as measured. `report`, when given, receives one entry per closure.
/// The result has a row at each of the table's frequencies and at each of `at` inside their
/// range, so that the model between the table's frequencies sees the polynomial, not a line
/// between its nodes (a closure kept as measured is that line there). Throws
/// std::invalid_argument for a degree outside 0-3, errors of other frequencies, or frequencies
/// that do not increase.
ClosureRows smooth_in_frequency(const ClosureRows& table, const ClosureRows& errors, int max_degree,
                                double density_ratio,
                                std::vector<SmoothedClosure>* report = nullptr,
                                const std::vector<double>& at = {});

/// One resampled table of the smoothed model, a parametric bootstrap: drawn by `resample`
/// around `centre`, the smoothed table at the measured frequencies (smooth_in_frequency of the
/// measurements without `at`), then smoothed as the measurements were, with rows at `at`.
/// Drawing around the measurements instead would add each draw's scatter to theirs, so that
/// the chi2 test would turn down the polynomial that describes the measurements more often
/// and the band would lean to that of the table as measured. A closure kept as measured
/// is drawn around its measurements, as without smoothing.
ClosureRows resample_smoothed(const ClosureRows& centre, const ClosureRows& errors,
                              const continuum::ClosureValues& constants, unsigned long long seed,
                              int max_degree, const std::vector<double>& at = {},
                              std::vector<SmoothedClosure>* report = nullptr);

} // namespace ratchet
