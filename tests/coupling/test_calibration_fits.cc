// SPDX-License-Identifier: MIT
// The calibration's estimators and fits on constructed data with known answers: block-average
// rates of a random walk (drift and remixing), weighted least squares against its closed
// form, and the closure fit as a round trip (drifts made from known mobilities and forces, plus
// noise of known size, give them back within their stated errors), also for the rate at which
// the small layer's mobility falls under a thicker big layer and for the pushes' slopes in h_b
// from a thinner cell.
#include "continuum/closures.h"
#include "coupling/base/block_average.h"
#include "coupling/base/least_squares.h"
#include "coupling/calibration/closure_fit.h"

#include <cmath>
#include <gtest/gtest.h>
#include <random>

namespace ratchet {
namespace {

/// n walkers, steps of dt with drift v and diffusion D: the mean displacement and the variance
/// about the mean at each step, as the transport diagnostic reports them.
struct Walk {
  std::vector<double> t, mean, variance;
};
Walk random_walk(int walkers, int steps, double dt, double v, double d, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> step(0.0, std::sqrt(2 * d * dt));
  std::vector<double> x(static_cast<std::size_t>(walkers), 0.0);
  Walk w;
  for (int k = 0; k <= steps; ++k) {
    double s = 0, ss = 0;
    for (double xi : x) s += xi;
    const double m = s / walkers;
    for (double xi : x) ss += (xi - m) * (xi - m);
    w.t.push_back(k * dt);
    w.mean.push_back(m);
    w.variance.push_back(ss / walkers);
    for (auto& xi : x) xi += v * dt + step(rng);
  }
  return w;
}

TEST(CalibrationEstimators, BlockRatesOfARandomWalkGiveDriftAndDiffusion) {
  // Exact: the mean moves at v, the variance grows at 2 D. The block errors are estimates
  // themselves: over many walks the z-scores (estimate - truth) / error must have a standard
  // deviation near one (10 blocks: the error's own relative scatter is about 1/sqrt(2 x 9),
  // so over 40 walks the sample standard deviation of z lies in [0.6, 1.5] with margin).
  const double v = 0.3, d = 0.05;
  double zv2 = 0, zd2 = 0;
  const int walks = 40;
  for (int r = 0; r < walks; ++r) {
    const Walk w = random_walk(200, 2000, 0.01, v, d, 100 + r);
    const Estimate drift = block_rate(w.t, w.mean, 0, 20, 10);
    const Estimate msd = block_rate(w.t, w.variance, 0, 20, 10);
    ASSERT_GT(drift.error, 0);
    zv2 += std::pow((drift.value - v) / drift.error, 2);
    zd2 += std::pow((msd.value / 2 - d) / (msd.error / 2), 2);
  }
  EXPECT_GT(std::sqrt(zv2 / walks), 0.6);
  EXPECT_LT(std::sqrt(zv2 / walks), 1.5);
  EXPECT_GT(std::sqrt(zd2 / walks), 0.6);
  EXPECT_LT(std::sqrt(zd2 / walks), 1.5);
}

TEST(CalibrationEstimators, BlockRateOfALineIsExactAndBlockMeanSkipsUndefinedSamples) {
  std::vector<double> x, y, z;
  for (int k = 0; k <= 100; ++k) {
    x.push_back(0.1 * k);
    y.push_back(2 + 0.5 * x.back());
    z.push_back(k % 7 == 0 ? NAN : (k % 2 ? 1.0 : 3.0));
  }
  const Estimate r = block_rate(x, y, 1.05, 9.05, 4); // block edges between samples
  EXPECT_NEAR(r.value, 0.5, 1e-12);
  EXPECT_NEAR(r.error, 0, 1e-12);
  const Estimate m = block_mean(x, z, 0, 10, 5);
  EXPECT_NEAR(m.value, 2.0, 0.15); // alternating 1 and 3, NaN left out
  EXPECT_TRUE(std::isfinite(m.error));
  EXPECT_THROW(block_rate(x, y, 0, 20, 4), std::invalid_argument);   // beyond the samples
  EXPECT_THROW(block_rate(x, y, 0, 10, 1), std::invalid_argument);   // no error from one block
  EXPECT_THROW(block_rate(x, y, 0, 0.15, 4), std::invalid_argument); // blocks without samples
}

TEST(CalibrationEstimators, WeightedLeastSquaresMatchesTheClosedFormOfALine) {
  // y = a + b x, equal errors s: var(b) = s^2 / sum (x - xbar)^2, var(a) = s^2 (1/n + xbar^2 /
  // sum (x - xbar)^2); exact data give chi^2 = 0.
  std::vector<std::vector<double>> design;
  std::vector<double> y, sigma;
  const double s = 0.2;
  double sxx = 0, xbar = 0;
  for (int k = 0; k < 6; ++k) xbar += k / 6.0;
  for (int k = 0; k < 6; ++k) {
    design.push_back({1.0, double(k)});
    y.push_back(1.5 - 0.25 * k);
    sigma.push_back(s);
    sxx += (k - xbar) * (k - xbar);
  }
  const WeightedFit f = weighted_least_squares(design, y, sigma);
  EXPECT_NEAR(f.coefficients[0], 1.5, 1e-12);
  EXPECT_NEAR(f.coefficients[1], -0.25, 1e-12);
  EXPECT_NEAR(f.error(1), s / std::sqrt(sxx), 1e-12);
  EXPECT_NEAR(f.error(0), s * std::sqrt(1.0 / 6 + xbar * xbar / sxx), 1e-12);
  EXPECT_NEAR(f.chi2, 0, 1e-20);
  EXPECT_EQ(f.dof, 4);
  sigma[2] = 0;
  EXPECT_THROW(weighted_least_squares(design, y, sigma), std::invalid_argument);
  sigma[2] = s;
  for (auto& row : design) row[1] = 2.0; // the slope is not determined
  EXPECT_THROW(weighted_least_squares(design, y, sigma), std::invalid_argument);
}

/// Measurements a continuum with mobility matrix M and pushes f would give at the points:
/// u = M (f + F), each drift with noise of standard deviation `noise` and that error.
std::vector<PointMeasurement> synthetic(const std::vector<CalibrationPoint>& points,
                                        const double m[2][2], const double f[2], double noise,
                                        std::mt19937_64& rng) {
  std::normal_distribution<double> e(0.0, noise);
  std::vector<PointMeasurement> out;
  for (const auto& p : points) {
    const double fb = f[0] + p.force_big, fs = f[1] + p.force_small;
    PointMeasurement mm;
    mm.drift_big = {m[0][0] * fb + m[0][1] * fs + e(rng), noise, 8};
    mm.drift_small = {m[1][0] * fb + m[1][1] * fs + e(rng), noise, 8};
    mm.diffusion_big = {0.04 + e(rng) * 0.1, noise * 0.1, 8};
    mm.diffusion_small = {0.02 + e(rng) * 0.1, noise * 0.1, 8};
    mm.pressure = {0.7 + e(rng), noise, 8};
    mm.push_big = mm.push_small = {0.01, 0.001, 8};
    mm.from_cycle = 1, mm.to_cycle = 9;
    out.push_back(mm);
  }
  return out;
}

TEST(CalibrationFit, RecoversKnownMobilitiesForcesAndCrossCouplingWithinTheirErrors) {
  // Round trip: with the design of `ratchet calibrate` (unforced, +-0.05 and +-0.1 g on each
  // layer), drifts from a known M and f plus Gaussian noise. Each recovered closure's z-score
  // must be small, and over many repetitions their RMS near one: the stated errors are right.
  // Tolerances: 4 sigma on each single fit (1 in 16,000 per check), RMS z over 200 fits within
  // [0.8, 1.2] (its sampling scatter is about 1/sqrt(400) = 0.05).
  // The bed: the model's Onsager-symmetric matrix with chi = 0.5 at h_b = 0.7/0.95 (so that
  // the pressure 0.7 gives kappa_P = 0.95 = r) and h_s = 1.1.
  const CellLayers cell{0.7 / 0.95, 1.1, 1.0};
  continuum::ClosureValues model;
  model.mobility_big = 0.45, model.mobility_small = 0.30, model.mobility_coupling = 0.5;
  model.pressure_factor = 0.95;
  const auto cross = model.cross_mobilities(cell.big_thickness, cell.small_thickness);
  const double m[2][2] = {{0.45, cross[0]}, {cross[1], 0.30}}, f[2] = {0.06, 0.045};
  const auto points = design_points(105, {0.05, 0.1});
  ASSERT_EQ(points.size(), 9u);
  std::mt19937_64 rng(7);
  constexpr int kClosures = 9;
  double z2[kClosures] = {};
  const int fits = 200;
  for (int r = 0; r < fits; ++r) {
    const auto measured = synthetic(points, m, f, 0.003, rng);
    const FrequencyClosures c = fit_closures(105, points, measured, cell, 0.05);
    // The model's push is the true f; the diagonal one reproduces the free drift alone.
    const double truth[kClosures] = {m[0][0], m[1][1], m[0][1],
                                     m[1][0], f[0],    f[1],
                                     0.5,     1.0,     (m[0][0] * f[0] + m[0][1] * f[1]) / m[0][0]};
    const Estimate* got[kClosures] = {
        &c.mobility_big,      &c.mobility_small, &c.cross_big_small,
        &c.cross_small_big,   &c.wall_force_big, &c.wall_force_small,
        &c.mobility_coupling, &c.reciprocity,    &c.diagonal_push_big};
    for (int k = 0; k < kClosures; ++k) {
      const double z = (got[k]->value - truth[k]) / got[k]->error;
      ASSERT_LT(std::abs(z), 4) << "closure " << k << " fit " << r;
      z2[k] += z * z;
    }
    EXPECT_NEAR(c.pressure_factor.value, 0.95, 4 * c.pressure_factor.error);
    EXPECT_NEAR(c.matrix_push_big.value, f[0], 4 * c.matrix_push_big.error);
    EXPECT_NEAR(c.matrix_push_small.value, f[1], 4 * c.matrix_push_small.error);
  }
  for (int k = 0; k < kClosures; ++k) {
    EXPECT_GT(std::sqrt(z2[k] / fits), 0.8) << "closure " << k;
    EXPECT_LT(std::sqrt(z2[k] / fits), 1.2) << "closure " << k;
  }
}

TEST(CalibrationFit, ConvergesOnlyWhenEveryTabulatedClosureMeetsTheTarget) {
  const double m[2][2] = {{0.45, 0}, {0, 0.30}}, f[2] = {0.06, 0.045};
  const auto points = design_points(105, {0.05, 0.1});
  std::mt19937_64 rng(3);
  const auto quiet = synthetic(points, m, f, 1e-5, rng);
  EXPECT_TRUE(fit_closures(105, points, quiet, CellLayers{}, 0.05).converged);
  const auto noisy = synthetic(points, m, f, 0.02, rng);
  const FrequencyClosures c = fit_closures(105, points, noisy, CellLayers{}, 0.05);
  EXPECT_FALSE(c.converged);
  EXPECT_GT(c.worst_relative_error, 0.05);
  EXPECT_FALSE(c.worst_closure.empty());
  EXPECT_THROW(fit_closures(105, {points[0], points[1]}, {quiet[0], quiet[1]}, CellLayers{}, 0.05),
               std::invalid_argument);
}

// The overburden cell's design: the unforced run and the largest magnitude of both signs on
// the small layer, at the given big fill; the scene's runs are unchanged before them.
TEST(CalibrationFit, TheOverburdenCellAddsThreeSmallLayerRuns) {
  const auto plain = design_points(105, {0.05, 0.1});
  const auto points = design_points(105, {0.05, 0.1}, {1.6});
  ASSERT_EQ(points.size(), plain.size() + 3);
  for (std::size_t k = 0; k < plain.size(); ++k) {
    EXPECT_FALSE(points[k].overburden());
    EXPECT_EQ(points[k].label(), plain[k].label());
  }
  const double forces[3] = {0, 0.1, -0.1};
  for (int k = 0; k < 3; ++k) {
    const CalibrationPoint& p = points[plain.size() + static_cast<std::size_t>(k)];
    EXPECT_EQ(p.big_fill, 1.6);
    EXPECT_EQ(p.force_big, 0);
    EXPECT_EQ(p.force_small, forces[k]);
    EXPECT_NE(p.label().find("big fill x1.6"), std::string::npos);
  }
}

// Round trip of the overburden rate: drifts from m_s at h_b = 0.73 and m_s exp(-beta dh) at
// h_b' = 1.17 (beta = 1.3, the default scene's size), remixing scaled the same way, plus noise.
// beta = ln(m_s / m_s') / dh carries the quadrature of both relative errors; at 5-10 % relative
// errors the logarithm is linear to a few per cent, so the same tolerances as the fit above:
// 4 sigma on each fit, RMS z over 200 fits in [0.8, 1.2]; the remixing ratio within 4 sigma of 1.
TEST(CalibrationFit, RecoversTheOverburdenRateWithinItsError) {
  const CellLayers cell{0.73, 0.73, 1.0};
  const double thick = 1.17, beta = 1.3, factor = std::exp(-beta * (thick - 0.73));
  const double m[2][2] = {{0.6, 0}, {0, 0.45}}, f[2] = {0.05, 0.03};
  const double m_thick[2][2] = {{0.6, 0}, {0, 0.45 * factor}};
  const auto all = design_points(120, {0.05, 0.1}, {1.6});
  std::vector<CalibrationPoint> scene(all.begin(), all.end() - 3), over(all.end() - 3, all.end());
  std::mt19937_64 rng(5);
  double z2 = 0;
  const int fits = 200;
  for (int r = 0; r < fits; ++r) {
    FrequencyClosures c = fit_closures(120, scene, synthetic(scene, m, f, 0.002, rng), cell, 0.05);
    auto measured = synthetic(over, m_thick, f, 0.002, rng);
    for (auto& mm : measured)
      mm.diffusion_small.value *= factor, mm.diffusion_small.error *= factor;
    fit_overburden(c, over, measured, thick);
    EXPECT_EQ(c.overburden_big_thickness, thick);
    const double z = (c.small_overburden_rate.value - beta) / c.small_overburden_rate.error;
    ASSERT_LT(std::abs(z), 4) << "fit " << r;
    z2 += z * z;
    EXPECT_NEAR(c.overburden_remixing_ratio.value, 1, 4 * c.overburden_remixing_ratio.error);
    // Uncoupled, so the push without coupling is the true one.
    EXPECT_NEAR(c.overburden_diagonal_push_small.value, f[1],
                4 * c.overburden_diagonal_push_small.error);
  }
  EXPECT_GT(std::sqrt(z2 / fits), 0.8);
  EXPECT_LT(std::sqrt(z2 / fits), 1.2);

  // A small layer that does not move under the overburden: no rate, not a guess.
  const double stuck[2][2] = {{0.6, 0}, {0, -0.01}};
  FrequencyClosures c = fit_closures(120, scene, synthetic(scene, m, f, 1e-5, rng), cell, 0.05);
  fit_overburden(c, over, synthetic(over, stuck, f, 1e-5, rng), thick);
  EXPECT_TRUE(std::isnan(c.small_overburden_rate.value));
  // Nor one whose mobility is within its noise (m_s' = 0.002, errors about 0.01).
  const double noise_level[2][2] = {{0.6, 0}, {0, 0.002}};
  fit_overburden(c, over, synthetic(over, noise_level, f, 0.002, rng), thick);
  EXPECT_LT(c.overburden_mobility_small.value - 2 * c.overburden_mobility_small.error, 0);
  EXPECT_TRUE(std::isnan(c.small_overburden_rate.value));
  // Without its unforced run the overburden cell is not fitted.
  EXPECT_THROW(
      fit_overburden(c, {over[1], over[2]}, synthetic({over[1], over[2]}, m, f, 1e-5, rng), thick),
      std::invalid_argument);
}

// Round trip of a cell of another fill (calibration/thin fill): the coupled bed of the first
// round trip at h_b = 0.37 with known pushes f' = (0.03, 0.04) g, m_s' = 0.5, drifts u' = M'
// (f' + F) with M' the model's matrix there (m_b, chi and r the scene's, as the fit assumes);
// the scene at h_b = 0.73 with f = (0.06, 0.02). The fit must give f' back, and the slopes (f -
// f') / dh, within their errors (which propagate the scene's fit and the cell's together).
// The cell's fits have 1 degree of freedom, the scene's 6, and both errors are Birge-scaled by
// sqrt(max(1, chi^2/dof)): that alone makes the RMS z sqrt(E[1/max(1, chi^2/dof)]) = 0.92 and
// 0.94 (Monte Carlo), 0.88-0.91 measured over 4,000 fits. So: 4.5 sigma per fit (1 in 150,000
// per check, 4,000 checks) and RMS z over 1,000 fits in [0.8, 1.05] (its sampling scatter is
// about 0.9/sqrt(2,000) = 0.02). A cell whose small layer does not move has no push: NaN, not
// a guess.
TEST(CalibrationFit, RecoversThePushesOfAThinnerCellAndTheirSlopes) {
  const CellLayers cell{0.73, 0.73, 1.0};
  const double thin = 0.37;
  continuum::ClosureValues scene;
  scene.mobility_big = 0.6, scene.mobility_small = 0.45, scene.mobility_coupling = 0.5;
  scene.pressure_factor = 0.7 / cell.big_weight_per_area(); // what the synthetic pressure gives
  continuum::ClosureValues there = scene;
  there.mobility_small = 0.5;
  const auto cross = scene.cross_mobilities(0.73, 0.73),
             cross_thin = there.cross_mobilities(thin, 0.73);
  const double m[2][2] = {{0.6, cross[0]}, {cross[1], 0.45}}, f[2] = {0.06, 0.02};
  const double m_thin[2][2] = {{0.6, cross_thin[0]}, {cross_thin[1], 0.5}},
               f_thin[2] = {0.03, 0.04};
  const auto all = design_points(120, {0.05, 0.1}, {thin / 0.73});
  std::vector<CalibrationPoint> scene_points(all.begin(), all.end() - 3),
      thin_points(all.end() - 3, all.end());
  std::mt19937_64 rng(9);
  double z2[4] = {0, 0, 0, 0};
  const int fits = 1000;
  for (int r = 0; r < fits; ++r) {
    FrequencyClosures c =
        fit_closures(120, scene_points, synthetic(scene_points, m, f, 0.002, rng), cell, 0.05);
    const ThicknessCell t = fit_thickness_cell(
        c, cell, thin_points, synthetic(thin_points, m_thin, f_thin, 0.002, rng), thin, "thin");
    ASSERT_EQ(t.big_thickness, thin);
    const Estimate* got[4] = {&t.wall_force_big, &t.wall_force_small, &t.slope_big, &t.slope_small};
    const double truth[4] = {f_thin[0], f_thin[1], (f[0] - f_thin[0]) / (0.73 - thin),
                             (f[1] - f_thin[1]) / (0.73 - thin)};
    for (int k = 0; k < 4; ++k) {
      const double z = (got[k]->value - truth[k]) / got[k]->error;
      ASSERT_LT(std::abs(z), 4.5) << "fit " << r << ", estimate " << k;
      z2[k] += z * z;
    }
  }
  for (int k = 0; k < 4; ++k) {
    std::printf("estimate %d: RMS z %.3f over %d fits\n", k, std::sqrt(z2[k] / fits), fits);
    EXPECT_GT(std::sqrt(z2[k] / fits), 0.8) << "estimate " << k;
    EXPECT_LT(std::sqrt(z2[k] / fits), 1.05) << "estimate " << k;
  }
  // A small layer that hardly moves there (m_s' = 0 within its noise): below the two-error
  // gate, so no pushes and no slopes.
  FrequencyClosures c =
      fit_closures(120, scene_points, synthetic(scene_points, m, f, 1e-5, rng), cell, 0.05);
  const double stuck[2][2] = {{0.6, 0}, {0, 0}};
  const ThicknessCell t = fit_thickness_cell(
      c, cell, thin_points, synthetic(thin_points, stuck, f_thin, 1e-5, rng), thin, "thin");
  EXPECT_TRUE(std::isnan(t.wall_force_small.value));
  EXPECT_TRUE(std::isnan(t.slope_big.value));
  EXPECT_TRUE(std::isnan(t.slope_small.value));
  EXPECT_FALSE(std::isnan(t.free_drift_big.value)); // the drifts themselves are measured
}

} // namespace
} // namespace ratchet
