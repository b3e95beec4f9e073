// SPDX-License-Identifier: MIT
// Steady states of the two-layer model with remixing off, against closed forms
// (../shared/reference/continuum-model.md, section 3.4): the discrete lake at rest stays put,
// and the time-dependent solver converges to the single-layer wedge at the observed order.
#include "time_integration.h"
#include "two_layer_model.h"

#include <cmath>
#include <gtest/gtest.h>

using namespace ratchet::continuum;

namespace {

ClosureValues closures(double f_big, double f_small, double r) {
  ClosureValues c;
  c.wall_force_big = f_big, c.wall_force_small = f_small;
  c.mobility_big = c.mobility_small = 1.0;
  c.pressure_factor = r, c.density_ratio = 1.0, c.earth_pressure = 1.0;
  return c;
}

} // namespace

// Coexistence zone of the KKT state: with heads a = f_s y + l_s, b = f_b y + l_b,
//   h_s = (a - r b)/(1 - r),  h_b = (b - a)/(1 - r)   (K g = 1),
// both potentials are constant, so every edge flux vanishes: the semi-discrete right-hand side
// is zero to round-off (100 eps on the layer scale). ARKode then keeps the state within its
// own error control: Newton stops once the stage correction is below a fraction of the
// tolerance, so the integrated state may move by O(rtol), never more (measured: 6.5e-7 at
// rtol 1e-6, 1.6e-10 at rtol 1e-9 over t = 1e4).
TEST(ContinuumSteadyState, LakeAtRestInTheCoexistenceZoneStaysPut) {
  const double L = 30, r = 0.8, fb = 0.01, fs = 0.005, lb = 2.1, ls = 2.0;
  TwoLayerModel model(L, 60, closures(fb, fs, r));
  Vector h(2 * model.nodes());
  for (unsigned int i = 0; i < model.nodes(); ++i) {
    const double y = model.node_positions()[i], a = fs * y + ls, b = fb * y + lb;
    h[model.index(small_layer, i)] = (a - r * b) / (1 - r);
    h[model.index(big_layer, i)] = (b - a) / (1 - r);
  }
  ASSERT_GT(model.min_thickness(h), 0.1); // the whole channel is in the coexistence zone
  Vector dhdt;
  model.rhs(h, dhdt);
  EXPECT_LT(dhdt.linfty_norm(), 100 * 2.2e-16 * h.linfty_norm());
  const Vector h0 = h;
  TimeParameters time;
  time.end_time = 1e4, time.output_interval = 1e3;
  time.relative_tolerance = 1e-9, time.absolute_tolerance = 1e-12;
  const auto report = integrate(model, h, time);
  Vector diff = h;
  diff -= h0;
  EXPECT_LT(diff.linfty_norm(), 10 * time.relative_tolerance * h0.linfty_norm());
  EXPECT_LT(report.max_volume_error[0], 1e-12);
  EXPECT_LT(report.max_volume_error[1], 1e-12);
  EXPECT_LE(report.max_energy_rise, 1e-12 * std::abs(model.energy(h0))); // round-off of the sum
}

// Single layer, D = 0: the steady state is the wedge h = (f/Kg)(y - y_c)^+ with
// y_c = L - sqrt(2 V Kg / f). Started flat, the solver must reach it; the L1 error of the
// nodal profile falls at first order in the mesh size (the contact line sits inside a cell,
// where Q1 with lumped mass is first-order accurate), so halving the cells must cut the error
// by at least 2^0.8.
TEST(ContinuumSteadyState, SingleLayerConvergesToTheWedgeAtFirstOrder) {
  const double L = 20, f = 0.1, H0 = 0.5, V = H0 * L;
  const double yc = L - std::sqrt(2 * V / f);
  double previous = 0;
  for (unsigned int cells : {40u, 80u, 160u}) {
    TwoLayerModel model(L, cells, closures(0.0, f, 0.5));
    Vector h = model.make_state(0.0, H0);
    TimeParameters time;
    time.end_time = 1e5, time.output_interval = 1e3, time.steady_tolerance = 1e-6;
    time.relative_tolerance = 1e-8, time.absolute_tolerance = 1e-11;
    const auto report = integrate(model, h, time);
    EXPECT_TRUE(report.steady) << cells << " cells";
    EXPECT_LT(report.max_volume_error[1], 1e-12);
    EXPECT_GE(report.min_thickness, -1e-14);
    double error = 0;
    const double dy = L / cells;
    for (unsigned int i = 0; i < model.nodes(); ++i) {
      const double y = model.node_positions()[i];
      const double exact = std::max(0.0, f * (y - yc));
      error +=
          std::abs(h[model.index(small_layer, i)] - exact) * (y == 0 || y == L ? 0.5 * dy : dy);
    }
    error /= V;
    std::printf("cells %u: relative L1 error %.3e, %ld steps to t = %.3g\n", cells, error,
                report.steps, report.time);
    if (previous > 0) {
      EXPECT_GT(previous / error, std::pow(2.0, 0.8)) << cells << " cells";
    }
    previous = error;
  }
}
