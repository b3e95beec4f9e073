// SPDX-License-Identifier: MIT
// The layer thickness profile h_l(y) (dem/layer_profile.h) on constructed beds whose answer is
// known: one grain (a Gaussian of its volume), a bed of uniform thickness in a straight and in a
// sawtooth channel (h exactly that thickness), and the volume each species has (the profile
// integrates to it, grains at the end walls and across a periodic seam included).
//
// Tolerances. In a straight channel the base-area integral of the kernel is a midpoint sum of a
// Gaussian on bins of a tenth of its width or less, which for a Gaussian (reflected images
// included) is exact to far below round-off (Poisson summation: error ~ exp(-2 pi^2 100)), so
// one grain's profile matches the closed form to 1e-12 relative. In a sawtooth channel the
// width jumps at the steps and kinks along the slants: the midpoint rule then errs by about
// (dy/w)^2 / 24 = 4e-4 relative where a jump lies inside the kernel; the checks use 2e-3. The
// grains of a uniform bed sit at the quantiles of the base area, 0.005-0.026 d_s apart against a
// kernel of 1 d_s, which adds at most (0.026)^2 / 24 ~ 3e-5. Integrals of h over y are trapezoid
// sums on a grid of 0.02 d_s: error (0.02 / w)^2 / 12 * int |h''| ~ 1e-4 relative; checked to 1e-3.
#include "dem/layer_profile.h"

#include <cmath>
#include <gtest/gtest.h>
#include <stdexcept>
#include <vector>

namespace ratchet::dem {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// Straight walls x = +-width/2 from y = 0 to `length`.
ChannelGeometry straight_channel(double width, double length, bool periodic) {
  return ChannelGeometry({{-width / 2, 0}, {-width / 2, length}},
                         {{width / 2, 0}, {width / 2, length}}, 1, 40, periodic);
}

std::vector<double> grid(double length, double spacing) {
  std::vector<double> y;
  const int n = static_cast<int>(std::lround(length / spacing));
  for (int k = 0; k <= n; ++k) y.push_back(length * k / n);
  return y;
}

double trapezoid(const std::vector<double>& y, const std::vector<double>& f) {
  double s = 0;
  for (std::size_t k = 1; k < y.size(); ++k) s += 0.5 * (f[k] + f[k - 1]) * (y[k] - y[k - 1]);
  return s;
}

double grain_volume(const SpeciesParameters& sp, Species s) {
  return kPi / 6 * std::pow(sp.diameter(s), 3);
}

TEST(LayerProfile, OneGrainIsAGaussianOfItsVolumeOverTheWidth) {
  const ChannelGeometry geo = straight_channel(6.0, 30.0, false);
  SpeciesParameters sp;
  GrainStore g;
  g.add(sp, big, 0.0, 15.0, 1.0);
  const double w = 1.5;
  const LayerProfile p = measure_layer_profile(g, sp, geo, {12.0, 15.0, 16.0}, w);
  const double v = grain_volume(sp, big);
  for (std::size_t k = 0; k < p.y.size(); ++k) {
    const double u = (p.y[k] - 15.0) / w;
    const double expected = v * std::exp(-0.5 * u * u) / (w * std::sqrt(2 * kPi)) / 6.0;
    EXPECT_NEAR(p.h_big[k], expected, 1e-12 * v) << "y = " << p.y[k];
    EXPECT_EQ(p.h_small[k], 0.0);
  }
}

/// n grains of species s at the quantiles of the base area: a bed of uniform thickness
/// n V / A in any channel.
void add_uniform_bed(GrainStore& g, const SpeciesParameters& sp, Species s, int n,
                     const ChannelGeometry& geo) {
  const double total = geo.area(0, geo.length());
  for (int k = 0; k < n; ++k) {
    const double target = (k + 0.5) / n * total;
    double lo = 0, hi = geo.length();
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      (geo.area(0, mid) < target ? lo : hi) = mid;
    }
    g.add(sp, s, 0.0, 0.5 * (lo + hi), 1.0);
  }
}

TEST(LayerProfile, AUniformBedHasItsThicknessInAStraightAndASawtoothChannel) {
  ChannelParameters c; // the default two-section, 60-degree channel: width 7 to 21.5
  const ChannelGeometry sawtooth(c);
  const ChannelGeometry straight = straight_channel(7.0, sawtooth.length(), false);
  SpeciesParameters sp;
  for (const ChannelGeometry* geo : {&straight, &sawtooth}) {
    GrainStore g;
    const int n_small = 5000, n_big = 2000;
    add_uniform_bed(g, sp, small, n_small, *geo);
    add_uniform_bed(g, sp, big, n_big, *geo);
    const double area = geo->area(0, geo->length());
    const double h_small = n_small * grain_volume(sp, small) / area;
    const double h_big = n_big * grain_volume(sp, big) / area;
    const LayerProfile p = measure_layer_profile(g, sp, *geo, grid(geo->length(), 0.25), 1.0);
    for (std::size_t k = 0; k < p.y.size(); ++k) {
      EXPECT_NEAR(p.h_small[k], h_small, 2e-3 * h_small) << "y = " << p.y[k];
      EXPECT_NEAR(p.h_big[k], h_big, 2e-3 * h_big) << "y = " << p.y[k];
    }
  }
}

TEST(LayerProfile, IntegratesToEachSpeciesVolumeAtEndWallsAndAcrossAPeriodicSeam) {
  SpeciesParameters sp;
  for (bool periodic : {false, true}) {
    const double W = 5.0, L = 20.0;
    const ChannelGeometry geo = straight_channel(W, L, periodic);
    GrainStore g;
    // Grains within a kernel width of both ends, and one mid-channel.
    for (double y : {0.3, 0.7, 19.5, 19.9}) g.add(sp, small, 0.0, y, 0.5);
    for (double y : {0.8, 10.0, 19.2}) g.add(sp, big, 0.0, y, 1.5);
    const std::vector<double> y = grid(L, 0.02);
    const LayerProfile p = measure_layer_profile(g, sp, geo, y, 1.0);
    std::vector<double> a_small, a_big;
    for (std::size_t k = 0; k < y.size(); ++k) {
      a_small.push_back(p.h_small[k] * W);
      a_big.push_back(p.h_big[k] * W);
    }
    EXPECT_NEAR(trapezoid(y, a_small), 4 * grain_volume(sp, small), 1e-3 * grain_volume(sp, small))
        << (periodic ? "periodic" : "closed");
    EXPECT_NEAR(trapezoid(y, a_big), 3 * grain_volume(sp, big), 1e-3 * grain_volume(sp, big))
        << (periodic ? "periodic" : "closed");
    // The two ends: closed walls mirror the weight back (the profile rises towards the grains
    // at y = 0.3 and 0.7, slope zero at the wall); a periodic seam joins both ends.
    if (periodic) {
      EXPECT_NEAR(p.h_small.front(), p.h_small.back(), 1e-12);
    } else {
      EXPECT_NEAR(p.h_small[1], p.h_small[0], 1e-3 * p.h_small[0]);
    }
  }
}

TEST(LayerProfile, RejectsAKernelWiderThanHalfTheChannelAndPointsOutsideIt) {
  const ChannelGeometry geo = straight_channel(5.0, 20.0, false);
  SpeciesParameters sp;
  GrainStore g;
  EXPECT_THROW(measure_layer_profile(g, sp, geo, {1.0}, 0.0), std::invalid_argument);
  EXPECT_THROW(measure_layer_profile(g, sp, geo, {1.0}, 10.5), std::invalid_argument);
  EXPECT_THROW(measure_layer_profile(g, sp, geo, {20.5}, 1.0), std::invalid_argument);
  EXPECT_NO_THROW(measure_layer_profile(g, sp, geo, {0.0, 20.0}, 10.0));
}

} // namespace
} // namespace ratchet::dem
