// SPDX-License-Identifier: MIT
// The fast subset of the stress grid (the full grid: tests/stress/continuum_stress.py and
// docs/continuum.md): each hard case finishes with the invariants intact; never NaN, never a
// negative thickness, never silent garbage. A stop, even with a clear message, fails a case:
// each of these finishes, and must not start to stop unnoticed.
#include "continuum/time_integration.h"
#include "continuum/two_layer_model.h"

#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>
#include <stdexcept>
#include <string>

using namespace ratchet::continuum;

namespace {

constexpr double kLength = 30, kH0 = 1; // hydrostatic push scale K g H0 / L = 1/30

struct StressCase {
  double push = 1;      ///< f_s in units of K g H0 / L (f_b = 2 f_s)
  double diffusion = 0; ///< D_b = D_s
  double r = 0.5;
  unsigned int cells = 60;
  bool left_half = false, no_big = false;
  double end_time = 2e4, output_interval = 500;
  double rtol = 1e-6;
};

/// Runs the case; returns "" when it finished with every invariant intact, else the reason
/// ("stopped: ..." for a clear stop of the integrator).
std::string run(const StressCase& s, IntegrationReport* out = nullptr) {
  ClosureValues c;
  c.wall_force_small = s.push * kH0 / kLength, c.wall_force_big = 2 * c.wall_force_small;
  c.mobility_big = c.mobility_small = 1;
  c.diffusion_big = c.diffusion_small = s.diffusion;
  c.pressure_factor = s.r;
  TwoLayerModel model(kLength, s.cells, c);
  Vector h(2 * model.nodes());
  for (unsigned int i = 0; i < model.nodes(); ++i) {
    const double shape = s.left_half ? (model.node_positions()[i] < 0.5 * kLength ? 2.0 : 0.0) : 1;
    h[model.index(big_layer, i)] = s.no_big ? 0 : 0.5 * kH0 * shape;
    h[model.index(small_layer, i)] = (s.no_big ? 1.0 : 0.5) * kH0 * shape;
  }
  TimeParameters time;
  time.end_time = s.end_time, time.output_interval = s.output_interval;
  time.relative_tolerance = s.rtol, time.absolute_tolerance = 1e-3 * s.rtol;
  IntegrationReport report;
  try {
    report = integrate(model, h, time);
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    return (what.rfind("continuum:", 0) == 0 ? "stopped: " : "unclear failure: ") + what;
  }
  for (double v : h)
    if (!std::isfinite(v)) return "non-finite thickness";
  if (out) *out = report;
  const auto broken = invariant_violations(report, model.energy(h), time.relative_tolerance);
  if (!broken.empty()) return broken.front();
  return "";
}

} // namespace

TEST(ContinuumStress, WallPushOneHundredTimesTheHydrostaticScale) {
  StressCase s;
  s.push = 100;
  EXPECT_EQ(run(s), "");
}

TEST(ContinuumStress, VeryLargeDiffusion) {
  StressCase s;
  s.diffusion = 1e3;
  EXPECT_EQ(run(s), "");
}

TEST(ContinuumStress, PressureRatioAtTheEdgeOfWellPosedness) {
  StressCase s;
  s.r = 0.999;
  EXPECT_EQ(run(s), "");
}

TEST(ContinuumStress, DryHalfAndJumpAtStart) {
  StressCase s;
  s.left_half = true, s.push = 10;
  EXPECT_EQ(run(s), "");
}

TEST(ContinuumStress, AnEmptyLayer) {
  StressCase s;
  s.no_big = true;
  EXPECT_EQ(run(s), "");
}

TEST(ContinuumStress, CoarsestMeshAndVeryLongTimes) {
  StressCase s;
  // Largest step = output interval = 1e6. With 1e8, one output after a repeated error-test
  // failure showed the energy 0.14 above its steady value (caught by the energy check).
  s.cells = 10, s.end_time = 1e9, s.output_interval = 1e6;
  EXPECT_EQ(run(s), "");
}

TEST(ContinuumStress, StepCountDoesNotGrowWithTheMeshAtALooseTolerance) {
  // An implicit method's step count is set by how fast the solution changes, which converges
  // with the mesh; the mesh sets only the stiffness, which an L-stable method does not see.
  // So 8x the cells may change it by the transients' O(dy) change, not by a factor: bound 1.5.
  // (Computing each stage's f as f(z_i) instead of from the stage equation broke this: Newton's
  // leftover error times h J ~ 1/dy^2 entered the step; this test then took 1,641 steps on
  // 100 cells and 65,338 on 800, against 82 and 86.)
  StressCase s;
  s.diffusion = 0.01, s.rtol = 1e-3;
  IntegrationReport coarse, fine;
  s.cells = 100;
  ASSERT_EQ(run(s, &coarse), "");
  s.cells = 800;
  ASSERT_EQ(run(s, &fine), "");
  std::printf("steps: %ld on 100 cells, %ld on 800\n", coarse.steps, fine.steps);
  EXPECT_LT(fine.steps, 1.5 * coarse.steps);
}

TEST(ContinuumInvariants, EachBrokenBoundIsNamed) {
  IntegrationReport report;
  EXPECT_TRUE(invariant_violations(report, -1.0, 1e-6).empty());
  report.max_volume_error[small_layer] = 2e-12;
  report.min_thickness = -1e-13;
  report.max_energy_rise = 2e-6; // above rtol |E| = 1e-6
  const auto broken = invariant_violations(report, -1.0, 1e-6);
  ASSERT_EQ(broken.size(), 3u);
  EXPECT_NE(broken[0].find("small-layer volume"), std::string::npos);
  EXPECT_NE(broken[1].find("min thickness"), std::string::npos);
  EXPECT_NE(broken[2].find("energy"), std::string::npos);
  // Pushes that depend on h_b have no potential: E need not fall, so it is not checked.
  EXPECT_EQ(invariant_violations(report, -1.0, 1e-6, /*energy_dissipates*/ false).size(), 2u);
  report = IntegrationReport{};
  report.max_volume_error[big_layer] = NAN; // a NaN breaks the bound, it does not pass it
  EXPECT_EQ(invariant_violations(report, -1.0, 1e-6).size(), 1u);
}
