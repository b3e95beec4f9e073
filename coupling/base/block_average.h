// SPDX-License-Identifier: MIT
#pragma once
// Means and rates of a noisy, correlated time series with block-average standard errors
// (Flyvbjerg & Petersen, J. Chem. Phys. 91, 461 (1989)): the window is cut into B contiguous
// blocks of equal length; the block values are taken as independent, so the error of their
// mean is their standard deviation over sqrt(B). That holds when a block is much longer than
// the series' correlation time; the calibration uses blocks of whole shaking cycles.

#include <cmath>
#include <limits>
#include <vector>

namespace ratchet {

struct Estimate {
  double value = std::numeric_limits<double>::quiet_NaN();
  double error = std::numeric_limits<double>::quiet_NaN(); ///< standard error
  int blocks = 0;
  /// error / |value| (infinite for a zero value).
  double relative_error() const { return error / std::abs(value); }
};

/// Mean rate dy/dx over x in [from, to]: each block's rate is the difference of y at its ends
/// (linear interpolation between samples) over its length, so the value is the window's
/// end-to-end rate. x must increase. Throws std::invalid_argument for fewer than two blocks, a
/// window not inside the samples or a block without a sample in it.
Estimate block_rate(const std::vector<double>& x, const std::vector<double>& y, double from,
                    double to, int blocks);

/// Mean of y over samples with x in [from, to), each block the mean of its samples; NaN samples
/// (an undefined quantity) are skipped, and a block with none makes the estimate NaN. Throws as
/// block_rate.
Estimate block_mean(const std::vector<double>& x, const std::vector<double>& y, double from,
                    double to, int blocks);

/// Mean and standard error of independent values (NaN for fewer than two).
Estimate mean_of(const std::vector<double>& values);

} // namespace ratchet
