// SPDX-License-Identifier: MIT
#pragma once
// Straight-line fits, shared by the DEM and continuum diagnostics (P' over the sections) and
// the benchmarks (cost exponents).

#include <vector>

namespace ratchet {

/// Least-squares slope b of y = a + b x (QR of the 2-column design matrix); 0 for fewer than
/// two points.
double fitted_slope(const std::vector<double>& x, const std::vector<double>& y);

} // namespace ratchet
