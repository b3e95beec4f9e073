// SPDX-License-Identifier: MIT
#include "dem/layer_profile.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ratchet::dem {

namespace {

constexpr double kPi = 3.14159265358979323846;

/// The kernel at y of a grain at y_grain, with its images: mirrored at y = 0 and y = L (closed,
/// two each side) or shifted by L (periodic, three each side). The first image left out lies at
/// least 4L (closed) or 3L (periodic) away, so at the widest kernel allowed, w = L/2, it weighs
/// exp(-18) = 2e-8 of the peak or less.
class AxialKernel {
public:
  AxialKernel(double length, double width, bool periodic)
      : length_(length), width_(width), periodic_(periodic) {}

  double operator()(double y, double y_grain) const {
    double sum = 0;
    if (periodic_) {
      for (int k = -3; k <= 3; ++k) sum += gauss(y - (y_grain + k * length_));
    } else {
      for (int k = -2; k <= 2; ++k)
        sum += gauss(y - (y_grain + 2 * k * length_)) + gauss(y - (-y_grain + 2 * k * length_));
    }
    return sum;
  }

private:
  double gauss(double d) const {
    const double u = d / width_;
    return std::exp(-0.5 * u * u) / (width_ * std::sqrt(2 * kPi));
  }
  double length_, width_;
  bool periodic_;
};

} // namespace

LayerProfile measure_layer_profile(const GrainStore& g, const SpeciesParameters& grains,
                                   const ChannelGeometry& geometry, const std::vector<double>& y,
                                   double kernel_width) {
  const double length = geometry.length();
  if (!(kernel_width > 0 && kernel_width <= 0.5 * length))
    throw std::invalid_argument("layer profile kernel width " + std::to_string(kernel_width) +
                                " d_s: allowed (0, L_t/2 = " + std::to_string(0.5 * length) + "]");
  const double slack = 1e-9 * length; // a model's end node may lie round-off beyond L_t
  for (double p : y)
    if (!(p >= -slack && p <= length + slack))
      throw std::invalid_argument("layer profile position " + std::to_string(p) +
                                  " d_s: allowed [0, L_t = " + std::to_string(length) + "]");
  const AxialKernel kernel(length, kernel_width, geometry.periodic());

  // The kernel-weighted base area at each y: midpoint rule on bins of at most a tenth of the
  // kernel width, each bin's area exact (the walls are polylines).
  const int bins = std::max(200, static_cast<int>(std::ceil(10 * length / kernel_width)));
  const double dy = length / bins;
  std::vector<double> bin_mid(bins), bin_area(bins);
  for (int b = 0; b < bins; ++b) {
    bin_mid[b] = (b + 0.5) * dy;
    bin_area[b] = geometry.area(b * dy, (b + 1) * dy);
  }

  LayerProfile p;
  p.y = y;
  p.kernel_width = kernel_width;
  p.h_small.assign(y.size(), 0.0);
  p.h_big.assign(y.size(), 0.0);
  p.line_small.assign(y.size(), 0.0);
  p.line_big.assign(y.size(), 0.0);
  const double volume[2] = {kPi / 6 * std::pow(grains.diameter(small), 3),
                            kPi / 6 * std::pow(grains.diameter(big), 3)};
  for (std::size_t k = 0; k < y.size(); ++k) {
    double area = 0;
    for (int b = 0; b < bins; ++b) area += kernel(y[k], bin_mid[b]) * bin_area[b];
    double v[2] = {0, 0};
    for (std::size_t i = 0; i < g.size(); ++i)
      v[g.species[i]] += volume[g.species[i]] * kernel(y[k], geometry.wrap(g.y[i]));
    p.line_small[k] = v[small], p.line_big[k] = v[big];
    p.h_small[k] = v[small] / area;
    p.h_big[k] = v[big] / area;
  }
  return p;
}

} // namespace ratchet::dem
