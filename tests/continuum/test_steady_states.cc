// SPDX-License-Identifier: MIT
// Steady states of the two-layer model with remixing off, against closed forms
// (../shared/reference/continuum-model.md, section 3.4): the discrete lake at rest stays put,
// and the time-dependent solver converges to the single-layer wedge and to the two-layer
// three-zone state at the observed order.
#include "continuum/time_integration.h"
#include "continuum/two_layer_model.h"
#include "tests/continuum/invariants.h"

#include <cmath>
#include <functional>
#include <gtest/gtest.h>
#include <vector>

using namespace ratchet::continuum;

namespace {

ClosureValues closures(double f_big, double f_small, double r) {
  ClosureValues c;
  c.wall_force_big = f_big, c.wall_force_small = f_small;
  c.mobility_big = c.mobility_small = 1.0;
  c.pressure_factor = r, c.density_ratio = 1.0, c.earth_pressure = 1.0;
  return c;
}

/// Relative L1 errors of layer l's steady state against `exact` on 40, 80 and 160 cells: the
/// model with closures `c` on [0, L], started flat at (hb, hs), must reach the steady stop
/// and keep the invariants on each.
std::vector<double> steady_errors_by_resolution(const ClosureValues& c, double L, double hb,
                                                double hs, Layer l,
                                                const std::function<double(double)>& exact) {
  const double V = (l == big_layer ? hb : hs) * L;
  std::vector<double> errors;
  for (unsigned int cells : {40u, 80u, 160u}) {
    TwoLayerModel model(L, cells, c);
    Vector h = model.make_state(hb, hs);
    TimeParameters time;
    time.end_time = 1e5, time.output_interval = 1e3, time.steady_tolerance = 1e-6;
    time.relative_tolerance = 1e-8, time.absolute_tolerance = 1e-11;
    const auto report = integrate(model, h, time);
    EXPECT_TRUE(report.steady) << cells << " cells";
    expect_invariants(report, model, h, time.relative_tolerance);
    const double error = l1_distance(model, h, l, exact) / V;
    std::printf("cells %u: relative L1 error %.3e, %ld steps to t = %.3g\n", cells, error,
                report.steps, report.time);
    errors.push_back(error);
  }
  return errors;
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

// Why second order for these piecewise-linear steady states: on every wet edge the discrete
// steady state has equal potentials at both ends, and the potentials are linear in h and y, so
// the nodal values are exactly those of a piecewise-linear profile of the same form. Only the
// cells holding a kink or a contact line differ, by O(dy) over a length O(dy), and the
// multipliers that fix the volumes shift by O(dy^2): the L1 error is O(dy^2). Where the kinks
// fall inside their cells changes the constant from mesh to mesh, so the test asserts the
// order over the whole range (>= 1.8) and at least first order on every halving.
static void expect_second_order(const std::vector<double>& errors) {
  for (std::size_t k = 1; k < errors.size(); ++k)
    EXPECT_GT(errors[k - 1] / errors[k], 2.0) << "halving " << k;
  const double order = std::log2(errors.front() / errors.back()) / (errors.size() - 1);
  std::printf("observed order over the range: %.2f\n", order);
  EXPECT_GT(order, 1.8);
}

// Single layer, D = 0: the steady state is the wedge h = (f/Kg)(y - y_c)^+ with
// y_c = L - sqrt(2 V Kg / f). Started flat, the solver must reach it at second order.
TEST(ContinuumSteadyState, SingleLayerConvergesToTheWedgeAtSecondOrder) {
  const double L = 20, f = 0.1, H0 = 0.5, V = H0 * L;
  const double yc = L - std::sqrt(2 * V / f);
  expect_second_order(
      steady_errors_by_resolution(closures(0.0, f, 0.5), L, 0.0, H0, small_layer,
                                  [&](double y) { return std::max(0.0, f * (y - yc)); }));
}

// A push that grows with the layer's thickness, f(h) = f + s (h - h_ref) (wall force big slope
// thick, h > h_ref everywhere), has no potential; the steady state of one layer (K g = 1, D =
// 0) still has zero flux, so dh/dy = f(h): h = h_ref - f/s + A e^(s y), A set by the volume.
// The discrete zero-flux condition across an edge, h_j - h_i = dy f((h_i + h_j)/2), is the
// midpoint rule for that ODE: second order, as for the wedge.
TEST(ContinuumSteadyState, ThicknessDependentPushGivesTheExponentialProfileAtSecondOrder) {
  const double L = 20, f = 0.05, s = 0.05, h_ref = 0.2, H0 = 1.0, V = H0 * L;
  const double shift = h_ref - f / s; // h = shift + A e^(s y)
  const double A = (V - shift * L) * s / (std::exp(s * L) - 1);
  ASSERT_GT(shift + A, h_ref); // the profile stays on the thick side of h_ref
  ClosureValues c = closures(f, 0.0, 0.5);
  c.wall_force_big_slope_thick = s, c.overburden_reference_thickness = h_ref;
  expect_second_order(steady_errors_by_resolution(
      c, L, H0, 0.0, big_layer, [&](double y) { return shift + A * std::exp(s * y); }));
}

namespace {

/// The KKT state of section 3.4 (K g = 1, D = 0) for heads a = f_s y + l_s, b = f_b y + l_b:
/// zone S (a >= b): h_s = a+; zone C (r b < a < b): h_s = (a - r b)/(1 - r),
/// h_b = (b - a)/(1 - r); zone B (a <= r b): h_b = b+.
struct ThreeZoneState {
  double fb, fs, r, ls = 0, lb = 0;
  void at(double y, double& hs, double& hb) const {
    const double a = fs * y + ls, b = fb * y + lb;
    if (a >= b)
      hs = std::max(a, 0.0), hb = 0;
    else if (a > r * b)
      hs = (a - r * b) / (1 - r), hb = (b - a) / (1 - r);
    else
      hs = 0, hb = std::max(b, 0.0);
  }
  /// Volumes by the midpoint rule on 1e5 points (error ~1e-10 of the volume at the kinks).
  void volumes(double L, double& vs, double& vb) const {
    const int n = 100000;
    vs = vb = 0;
    for (int k = 0; k < n; ++k) {
      double hs, hb;
      at((k + 0.5) * L / n, hs, hb);
      vs += hs * L / n, vb += hb * L / n;
    }
  }
  /// The multipliers for given volumes: nested bisection (each volume grows with its own
  /// multiplier).
  void fit(double L, double Vs, double Vb) {
    auto bisect = [](double lo, double hi, const std::function<bool(double)>& too_small) {
      for (int k = 0; k < 60; ++k) (too_small(0.5 * (lo + hi)) ? lo : hi) = 0.5 * (lo + hi);
      return 0.5 * (lo + hi);
    };
    auto fit_small = [&] {
      ls = bisect(-10, 10, [&](double l) {
        ls = l;
        double vs, vb;
        volumes(L, vs, vb);
        return vs < Vs;
      });
    };
    lb = bisect(-10, 10, [&](double l) {
      lb = l;
      fit_small();
      double vs, vb;
      volumes(L, vs, vb);
      return vb < Vb;
    });
    fit_small();
  }
};

} // namespace

// Two layers, D = 0, r = 0.7, f_b = 0.08 > f_s / r: the steady state has a small-only zone on
// the left, a coexistence zone with a sloping interface, and a big-only zone on the right
// (edges at y = 16.95 and 24.19 of L = 30). Started from flat layers the solver must reach it.
// The profile is piecewise linear: second order, as for the wedge.
TEST(ContinuumSteadyState, TwoLayersConvergeToTheThreeZoneState) {
  const double L = 30, H0 = 0.5;
  ThreeZoneState exact{0.08, 0.02, 0.7};
  exact.fit(L, H0 * L, H0 * L);
  const double y1 = (exact.ls - exact.lb) / (exact.fb - exact.fs);
  const double y2 = (exact.ls - exact.r * exact.lb) / (exact.r * exact.fb - exact.fs);
  ASSERT_GT(y1, 1.0);
  ASSERT_LT(y2, L - 1.0);
  ASSERT_LT(y1, y2); // all three zones inside the channel
  std::vector<double> errors;
  for (unsigned int cells : {30u, 60u, 120u}) {
    TwoLayerModel model(L, cells, closures(exact.fb, exact.fs, exact.r));
    Vector h = model.make_state(H0, H0);
    TimeParameters time;
    time.end_time = 1e6, time.output_interval = 500, time.steady_tolerance = 1e-6;
    time.relative_tolerance = 1e-7, time.absolute_tolerance = 1e-10;
    const auto report = integrate(model, h, time);
    EXPECT_TRUE(report.steady) << cells << " cells";
    expect_invariants(report, model, h, time.relative_tolerance);
    auto exact_layer = [&](Layer l) {
      return [&exact, l](double y) {
        double hs, hb;
        exact.at(y, hs, hb);
        return l == small_layer ? hs : hb;
      };
    };
    const double error = (l1_distance(model, h, small_layer, exact_layer(small_layer)) +
                          l1_distance(model, h, big_layer, exact_layer(big_layer))) /
                         (2 * H0 * L);
    std::printf("cells %u: relative L1 error %.3e (%ld steps, %ld failed, t = %.3g)\n", cells,
                error, report.steps, report.failed_steps, report.time);
    errors.push_back(error);
  }
  expect_second_order(errors);
}

// Each layer pushed back by its own K (closures earth_pressure_big/small) and the bottom one by
// the interface traction: uncoupled layers with the same push f and the same remixing weight
// w = D/m have zero fluxes where (r = 1)
//   w (ln h_b)' = f - K_b H',   (w + (K_s - K_b) h_b) (ln h_s)' = f - K_s H',
// so on every edge w d ln h_b - (w + (K_s - K_b) h_b) d ln h_s - (K_s - K_b) dH = 0, h_b at the
// edge's mean. The scheme holds that relation edge by edge (a zero upwinded flux between wet
// nodes needs a zero potential difference); what is left comes from the steady stop (1e-9)
// and the solver tolerance: below 1e-7. With one K the layers keep their ratio and sigma_s = 0;
// with K_s > K_b the pile holds the small layer back more and the big one ends downstream
// (sigma_s > 0), on 40 and 80 cells within 10 % (only H's quadrature differs). K_s < K_b is
// rejected: there the interface traction would be anti-diffusive.
TEST(ContinuumSteadyState, EachLayersOwnEarthPressureSetsTheirRatioAlongThePile) {
  const double L = 20, f = 0.04, w = 0.1; // both layers stay wet: ln h is smooth
  auto make = [&](double kb, double ks) {
    ClosureValues c = closures(f, f, 1.0);
    c.mobility_big = 0.6, c.mobility_small = 0.3;
    c.diffusion_big = w * c.mobility_big, c.diffusion_small = w * c.mobility_small;
    c.earth_pressure_big = kb, c.earth_pressure_small = ks;
    return c;
  };
  auto steady = [&](double kb, double ks, unsigned int cells, double& defect) {
    TwoLayerModel model(L, cells, make(kb, ks));
    EXPECT_EQ(model.is_gradient_flow(), kb == ks);
    Vector h = model.make_state(0.6, 0.7);
    TimeParameters time;
    time.end_time = 1e6, time.output_interval = 1e4, time.steady_tolerance = 1e-9;
    time.relative_tolerance = 1e-9, time.absolute_tolerance = 1e-12;
    const auto report = integrate(model, h, time);
    EXPECT_TRUE(report.steady) << kb << " " << ks << ", " << cells << " cells";
    expect_invariants(report, model, h, time.relative_tolerance);
    auto ln = [](double v) { return std::log(v + TwoLayerModel::kLogFloor); };
    defect = 0;
    for (unsigned int i = 0; i + 1 < model.nodes(); ++i) {
      const double bi = h[model.index(big_layer, i)], bj = h[model.index(big_layer, i + 1)];
      const double si = h[model.index(small_layer, i)], sj = h[model.index(small_layer, i + 1)];
      const double r = w * (ln(bi) - ln(bj)) -
                       (w + (ks - kb) * 0.5 * (bi + bj)) * (ln(si) - ln(sj)) -
                       (ks - kb) * (bi + si - bj - sj);
      defect = std::max(defect, std::abs(r));
    }
    return model.segregation_index(h);
  };
  double d_common, d_coarse, d_fine;
  const double common = steady(2.0, 2.0, 80, d_common);
  const double coarse = steady(1.0, 1.5, 40, d_coarse), fine = steady(1.0, 1.5, 80, d_fine);
  std::printf("steady sigma_s: one K %.2e (defect %.2e); K_b 1, K_s 1.5: %.4f on 80 cells "
              "(defect %.2e), %.4f on 40 (defect %.2e)\n",
              common, d_common, fine, d_fine, coarse, d_coarse);
  EXPECT_LT(std::abs(common), 1e-6);
  EXPECT_GT(fine, 0.05);
  for (double d : {d_common, d_coarse, d_fine}) EXPECT_LT(d, 1e-7);
  EXPECT_NEAR(coarse, fine, 0.1 * fine);
  EXPECT_THROW(TwoLayerModel(L, 40, make(1.5, 1.0)), std::invalid_argument);
}
