// SPDX-License-Identifier: MIT
#include "coupling/base/block_average.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace ratchet {

namespace {

void check_window(const std::vector<double>& x, const std::vector<double>& y, double from,
                  double to, int blocks) {
  if (x.size() != y.size()) throw std::invalid_argument("block average: x and y differ in length");
  if (blocks < 2)
    throw std::invalid_argument("block average: " + std::to_string(blocks) +
                                " blocks (at least 2 for an error)");
  if (x.empty() || !(from < to) || from < x.front() || to > x.back())
    throw std::invalid_argument("block average: window [" + std::to_string(from) + ", " +
                                std::to_string(to) + "] is not inside the samples");
}

/// y at x = at by linear interpolation (x increasing, at inside).
double interpolate(const std::vector<double>& x, const std::vector<double>& y, double at) {
  auto hi = std::lower_bound(x.begin(), x.end(), at);
  const std::size_t k = static_cast<std::size_t>(hi - x.begin());
  if (k == 0) return y.front();
  if (k >= x.size()) return y.back();
  const double w = (at - x[k - 1]) / (x[k] - x[k - 1]);
  return (1 - w) * y[k - 1] + w * y[k];
}

} // namespace

Estimate mean_of(const std::vector<double>& v) {
  Estimate e;
  e.blocks = static_cast<int>(v.size());
  if (v.empty()) return e;
  double sum = 0;
  for (double a : v) sum += a;
  e.value = sum / v.size();
  if (v.size() < 2) return e;
  double ss = 0;
  for (double a : v) ss += (a - e.value) * (a - e.value);
  e.error = std::sqrt(ss / (v.size() - 1) / v.size());
  return e;
}

Estimate block_rate(const std::vector<double>& x, const std::vector<double>& y, double from,
                    double to, int blocks) {
  check_window(x, y, from, to, blocks);
  const double length = (to - from) / blocks;
  std::vector<double> rates;
  for (int b = 0; b < blocks; ++b) {
    const double x0 = from + b * length, x1 = from + (b + 1) * length;
    if (std::upper_bound(x.begin(), x.end(), x1) == std::lower_bound(x.begin(), x.end(), x0))
      throw std::invalid_argument("block average: block " + std::to_string(b) +
                                  " holds no sample (fewer samples than blocks)");
    rates.push_back((interpolate(x, y, x1) - interpolate(x, y, x0)) / length);
  }
  return mean_of(rates);
}

Estimate block_mean(const std::vector<double>& x, const std::vector<double>& y, double from,
                    double to, int blocks) {
  check_window(x, y, from, to, blocks);
  const double length = (to - from) / blocks;
  std::vector<double> sum(static_cast<std::size_t>(blocks), 0.0);
  std::vector<int> count(static_cast<std::size_t>(blocks), 0), samples(sum.size(), 0);
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (x[k] < from || x[k] >= to) continue;
    const auto b =
        std::min<std::size_t>(static_cast<std::size_t>((x[k] - from) / length), sum.size() - 1);
    ++samples[b];
    if (std::isnan(y[k])) continue;
    sum[b] += y[k];
    ++count[b];
  }
  std::vector<double> means;
  for (std::size_t b = 0; b < sum.size(); ++b) {
    if (samples[b] == 0)
      throw std::invalid_argument("block average: block " + std::to_string(b) +
                                  " holds no sample (fewer samples than blocks)");
    if (count[b] == 0) return Estimate{};
    means.push_back(sum[b] / count[b]);
  }
  return mean_of(means);
}

} // namespace ratchet
