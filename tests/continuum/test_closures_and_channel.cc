// SPDX-License-Identifier: MIT
// Closure tables in N and taper angle (the contract with the coupling part) and the
// width-resolved channel.
#include "continuum/closures.h"
#include "continuum/time_integration.h"
#include "continuum/two_layer_model.h"
#include "tests/continuum/invariants.h"

#include <cmath>
#include <fstream>
#include <gtest/gtest.h>
#include <stdexcept>
#include <string>

using namespace ratchet::continuum;

namespace {

std::string write_table(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

/// Closure parameters with source = table, not yet loaded.
ClosureParameters table_parameters(const std::string& name, const std::string& text) {
  ClosureParameters p;
  p.source = "table";
  p.table_file = write_table(name, text);
  return p;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

/// The error message of loading a table, or "" if it loads.
std::string load_error(const std::string& text) {
  ClosureParameters p = table_parameters("closures_bad.csv", text);
  return error_of([&] { p.load(); });
}

} // namespace

TEST(ClosureTable, InterpolatesLinearlyAndKeepsUntabulatedConstants) {
  ClosureParameters p =
      table_parameters("closures_ok.csv", "# comment\n"
                                          "frequency, wall_force_big, mobility_small\n"
                                          "80, 0.01, 0.2\n"
                                          "100, 0.03, 0.6\n"
                                          "120, 0.04, 0.6\n");
  p.values.diffusion_big = 0.005;
  p.load();
  const ClosureValues v = p.at_frequency(85);
  // Linear interpolation is exact for data linear in N: a quarter of the way from 80 to 100.
  EXPECT_NEAR(v.wall_force_big, 0.015, 1e-15);
  EXPECT_NEAR(v.mobility_small, 0.3, 1e-15);
  EXPECT_EQ(v.diffusion_big, 0.005); // not in the table: the constant
  EXPECT_NEAR(p.at_frequency(120).wall_force_big, 0.04, 1e-15);
  EXPECT_NE(error_of([&] { p.at_frequency(125); }).find("shaking/frequency = 125"),
            std::string::npos);
}

// A layer's K of 0 means K (closures/earth pressure big, small): interpolated as K, not as 0.
TEST(ClosureTable, ALayersKOfZeroIsTheRowsKBeforeInterpolation) {
  ClosureParameters p =
      table_parameters("closures_layer_k.csv", "frequency, earth_pressure, earth_pressure_small\n"
                                               "80, 1.5, 0\n"
                                               "100, 1.5, 2.5\n");
  p.load();
  // Half-way between K = 1.5 (the 0) and 2.5: 2.0, where 0 taken as a number gave 1.25.
  EXPECT_NEAR(p.at_frequency(90).earth_pressure_small, 2.0, 1e-15);
  EXPECT_NEAR(p.at_frequency(80).earth_pressure_small, 1.5, 1e-15);
  // Without a K column the constant K stands in.
  ClosureParameters q = table_parameters("closures_layer_k_constant.csv",
                                         "frequency, earth_pressure_big\n80, 0\n100, 1.2\n");
  q.values.earth_pressure = 1.0;
  q.load();
  EXPECT_NEAR(q.at_frequency(90).earth_pressure_big, 1.1, 1e-15);
}

TEST(ClosureTable, BadTablesAreRejectedNamingFileAndLine) {
  EXPECT_NE(load_error("rpm, mobility_big\n80, 1\n").find("line 1"), std::string::npos);
  EXPECT_NE(load_error("frequency, mobilty_big\n80, 1\n").find("unknown column 'mobilty_big'"),
            std::string::npos);
  EXPECT_NE(load_error("frequency, mobility_big\n80, 1\n70, 2\n").find("line 3"),
            std::string::npos);
  EXPECT_NE(load_error("frequency, mobility_big\n80, x\n").find("'x' is not a number"),
            std::string::npos);
  EXPECT_NE(load_error("frequency, mobility_big\n80\n").find("line 2"), std::string::npos);
  ClosureParameters missing;
  missing.source = "table", missing.table_file = "/no/such/table.csv";
  EXPECT_NE(error_of([&] { missing.load(); }).find("/no/such/table.csv"), std::string::npos);
}

// A table in N and the taper angle: bilinear data (f = 0.001 N + 0.0002 alpha) is reproduced
// exactly between the grid points, each angle may cover its own N range, and an angle or a
// frequency outside the table is an error naming the parameter.
TEST(ClosureTable, InterpolatesInFrequencyAndTaperAngle) {
  ClosureParameters p =
      table_parameters("closures_alpha.csv", "frequency, taper_angle, wall_force_big\n"
                                             "80, 45, 0.089\n"
                                             "120, 45, 0.129\n"
                                             "90, 75, 0.105\n"
                                             "110, 75, 0.125\n");
  p.load();
  for (double alpha : {45.0, 52.0, 60.0, 75.0}) {
    p.taper_angle_deg = alpha;
    for (double n : {90.0, 101.0, 110.0})
      EXPECT_NEAR(p.at_frequency(n).wall_force_big, 0.001 * n + 0.0002 * alpha, 1e-14)
          << alpha << " degrees, " << n << " rpm";
  }
  p.taper_angle_deg = 30;
  EXPECT_NE(error_of([&] { p.at_frequency(100); }).find("channel/taper angle = 30"),
            std::string::npos);
  p.taper_angle_deg = 60; // 80 rpm is in the 45-degree rows but not in the 75-degree ones
  EXPECT_NE(error_of([&] { p.at_frequency(85); }).find("at taper angle 75"), std::string::npos);
  EXPECT_NE(
      load_error("frequency, taper_angle, mobility_big\n80, 60, 1\n90, 45, 1\n").find("line 3"),
      std::string::npos);
  EXPECT_NE(load_error("frequency, mobility_big, taper_angle\n80, 1, 60\n").find("second column"),
            std::string::npos);
}

TEST(ClosureTable, IllPosedPressureRatioAndThresholds) {
  ClosureParameters p =
      table_parameters("closures_r.csv", "frequency, pressure_factor\n80, 0.9\n120, 1.2\n");
  p.load();
  EXPECT_NO_THROW(p.at_frequency(90)); // r = 0.975
  EXPECT_NE(error_of([&] { p.at_frequency(110); }).find("ill-posed"), std::string::npos);
  ClosureParameters t;
  t.values.mobility_big = t.values.mobility_small = 1, t.values.diffusion_small = 0.1;
  t.threshold_small_rpm = 90;
  EXPECT_EQ(t.at_frequency(85).mobility_small, 0.0);
  EXPECT_EQ(t.at_frequency(85).diffusion_small, 0.0);
  EXPECT_EQ(t.at_frequency(85).mobility_big, 1.0);
  EXPECT_EQ(t.at_frequency(95).mobility_small, 1.0);
}

namespace {

/// Two sections of a sawtooth channel: W grows from 4 to 10 over each section of length 10.
ChannelProfile sawtooth() {
  ChannelProfile p;
  p.length = 20;
  p.width = [](double y) { return 4 + 0.6 * std::fmod(y, 10.0); };
  p.breaks = {10.0};
  return p;
}

/// Integrates at rtol 1e-8 until the steady stop; checks it got there with the invariants intact.
void run_to_steady_state(TwoLayerModel& model, Vector& h, double steady_tolerance) {
  TimeParameters time;
  time.end_time = 1e5, time.output_interval = 200, time.steady_tolerance = steady_tolerance;
  time.relative_tolerance = 1e-8, time.absolute_tolerance = 1e-11;
  const auto report = integrate(model, h, time);
  EXPECT_TRUE(report.steady);
  expect_invariants(report, model, h, time.relative_tolerance);
}

} // namespace

TEST(WidthResolvedChannel, AreasAndLakeAtRest) {
  const ChannelProfile p = sawtooth();
  EXPECT_NEAR(p.area(), 2 * 10 * 7.0, 1e-12 * 140);
  ClosureValues c;
  c.wall_force_big = 0.01, c.wall_force_small = 0.005, c.mobility_big = c.mobility_small = 1;
  c.pressure_factor = 0.8;
  TwoLayerModel model(p, 40, c);
  double area = 0;
  for (double a : model.node_areas()) area += a;
  EXPECT_NEAR(area, 140.0, 1e-12 * 140); // exact: W is linear inside every cell
  // Coexistence state with constant potentials: zero flux on every edge, whatever W(y).
  const double r = 0.8, lb = 2.1, ls = 2.0;
  Vector h(2 * model.nodes());
  for (unsigned int i = 0; i < model.nodes(); ++i) {
    const double y = model.node_positions()[i], a = 0.005 * y + ls, b = 0.01 * y + lb;
    h[model.index(small_layer, i)] = (a - r * b) / (1 - r);
    h[model.index(big_layer, i)] = (b - a) / (1 - r);
  }
  Vector dhdt;
  model.rhs(h, dhdt);
  EXPECT_LT(dhdt.linfty_norm(), 100 * 2.2e-16 * h.linfty_norm());
}

// Single layer in the sawtooth channel: the steady potential is still constant on the wet
// part, so h = f (y - y_c)^+ with y_c fixed by the volume int W h = V (bisection on the exact
// integral of the piecewise-quadratic W h). Second order as in the uniform channel (the
// breaks are mesh nodes); asserted as at least 2x per halving.
TEST(WidthResolvedChannel, SingleLayerReachesTheWeightedWedge) {
  const ChannelProfile p = sawtooth();
  const double f = 0.1, V = 0.5 * p.area();
  auto wet_volume = [&](double yc) {
    double v = 0;
    const int n = 200000;
    for (int k = 0; k < n; ++k) {
      const double y = (k + 0.5) * p.length / n;
      v += p.width(y) * std::max(0.0, f * (y - yc)) * p.length / n;
    }
    return v;
  };
  double lo = 0, hi = p.length;
  for (int k = 0; k < 60; ++k) (wet_volume(0.5 * (lo + hi)) > V ? lo : hi) = 0.5 * (lo + hi);
  const double yc = 0.5 * (lo + hi);
  ASSERT_GT(yc, 1.0);
  ClosureValues c;
  c.wall_force_small = f, c.mobility_small = 1, c.mobility_big = 1, c.pressure_factor = 0.5;
  double previous = 0;
  for (unsigned int cells : {20u, 40u, 80u}) {
    TwoLayerModel model(p, cells, c);
    Vector h = model.make_state(0.0, V / p.area());
    run_to_steady_state(model, h, 1e-7);
    const double error =
        l1_distance(model, h, small_layer, [&](double y) { return std::max(0.0, f * (y - yc)); }) /
        V;
    std::printf("cells %u: relative L1 error %.3e\n", cells, error);
    if (previous > 0) {
      EXPECT_GT(previous / error, 2.0) << cells << " cells";
    }
    previous = error;
  }
}

// A channel whose left half widens (W = 4 + 0.6 y) and right half is straight (W = 10), with
// the push where the walls slant: g = 2 on the left half, 0 on the right (mean 1). Single
// layer, D = 0, enough grains to stay wet: the steady potential K h - f G(y) is constant,
// G = int g, so h rises by 2 f per unit length on the left half and is flat on the right. The
// discrete steady state has the same property exactly (equal nodal potentials, G exact at
// the nodes), so the bound is the steady stop's distance to it, well below 1e-4 against a
// slope change of f = 0.1 (1.0 over the straight half) if the weight were ignored.
TEST(WidthResolvedChannel, WallPushOnlyWhereTheWallsSlant) {
  ChannelProfile p;
  p.length = 20;
  p.width = [](double y) { return y < 10 ? 4 + 0.6 * y : 10.0; };
  p.breaks = {10.0};
  p.push_weight = [](double y) { return y < 10 ? 2.0 : 0.0; };
  ClosureValues c;
  const double f = 0.1;
  c.wall_force_small = f, c.mobility_small = 1, c.mobility_big = 1, c.pressure_factor = 0.5;
  TwoLayerModel model(p, 40, c);
  Vector h = model.make_state(0.0, 3.0);
  run_to_steady_state(model, h, 1e-8);
  const auto hs = [&](unsigned int i) { return h[model.index(small_layer, i)]; };
  for (unsigned int i = 0; i < model.nodes(); ++i)
    ASSERT_GT(hs(i), 0.1) << "dry at node " << i << ": the closed form needs a wet layer";
  const unsigned int mid = model.nodes() / 2, last = model.nodes() - 1;
  ASSERT_NEAR(model.node_positions()[mid], 10.0, 1e-12);
  EXPECT_NEAR(hs(mid) - hs(0), 2 * f * 10, 1e-4);
  EXPECT_NEAR(hs(last) - hs(mid), 0.0, 1e-4);
}
