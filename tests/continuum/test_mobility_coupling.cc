// SPDX-License-Identifier: MIT
// The coupled mobility matrix of the two-layer model (closures' chi) and the bottom layer's
// mobility falling with the overburden (beta): the Onsager form and the push that reproduces
// a measured free drift, the exact Jacobian of the coupled fluxes, positivity at dry nodes,
// and the steady state, which the mobilities must not change.
// (The linearised decay rates with the coupling on: test_transients.cc, cosine modes.)
#include "continuum/time_integration.h"
#include "continuum/two_layer_model.h"
#include "tests/continuum/invariants.h"

#include <cmath>
#include <gtest/gtest.h>
#include <random>

using namespace ratchet::continuum;

namespace {

ClosureValues coupled(double chi, double r = 0.8, double overburden_rate = 0) {
  ClosureValues c;
  c.wall_force_big = 0.04, c.wall_force_small = 0.01;
  c.mobility_big = 0.7, c.mobility_small = 0.2;
  c.diffusion_big = 0.03, c.diffusion_small = 0.02;
  c.pressure_factor = r, c.density_ratio = 1, c.earth_pressure = 1, c.mobility_coupling = chi;
  // The default scene's measured rate is about 1.3 / d_s about h_b = 0.73 (docs/coupling.md).
  c.small_overburden_rate = overburden_rate, c.overburden_reference_thickness = 0.7;
  return c;
}

/// Runs both closure sets from the flat bed (h_b, h_s) of a 20 d_s channel on 80 cells, to 40
/// and to 1/4 relaxation times tau (the first set's, the slower layer's): the final profiles must
/// agree within the solvers' tolerance (rtol 1e-8 of the thickness, a margin of 100 for the slow
/// final approach), sigma_s at tau/4 must differ by more than 5 %.
void expect_same_steady_state_other_transient(const ClosureValues& a, const ClosureValues& b,
                                              double hb, double hs) {
  const double L = 20;
  auto run = [&](const ClosureValues& c, double end_time, Vector& h) {
    TwoLayerModel model(L, 80, c);
    h = model.make_state(hb, hs);
    TimeParameters time;
    time.end_time = end_time, time.output_interval = end_time / 10;
    time.relative_tolerance = 1e-8, time.absolute_tolerance = 1e-11;
    const auto report = integrate(model, h, time);
    expect_invariants(report, model, h, time.relative_tolerance);
    return model.segregation_index(h);
  };
  const TwoLayerModel probe(L, 80, a);
  const Vector flat = probe.make_state(hb, hs);
  const double tau =
      std::max(probe.relaxation_time(flat, big_layer), probe.relaxation_time(flat, small_layer));
  Vector h0, h1, early0, early1;
  const double s0 = run(a, 40 * tau, h0), s1 = run(b, 40 * tau, h1);
  const double e0 = run(a, 0.25 * tau, early0), e1 = run(b, 0.25 * tau, early1);
  Vector diff = h1;
  diff -= h0;
  std::printf("steady sigma_s %.6f vs %.6f (|dh| %.2e); at tau/4 %.4f vs %.4f\n", s0, s1,
              diff.linfty_norm(), e0, e1);
  EXPECT_LT(diff.linfty_norm(), 100 * 1e-8 * h0.linfty_norm());
  EXPECT_GT(std::abs(e1 - e0), 0.05 * std::abs(e0));
}

} // namespace

// Onsager reciprocity in the model's energy variables (r mu_b, mu_s): r h_b m_bs = h_s m_sb,
// and m_bs m_sb = chi^2 m_b m_s 4 h_b h_s / (h_b + h_s)^2, for any thicknesses; and the push
// from a free drift solves M f = c. All identities: round-off tolerances.
TEST(MobilityCoupling, CrossMobilitiesAreReciprocalAndThePushGivesTheFreeDrift) {
  for (double hb : {0.1, 1.0, 3.0})
    for (double hs : {0.2, 1.0}) {
      const ClosureValues c = coupled(0.6);
      const auto [m_bs, m_sb] = c.cross_mobilities(hb, hs);
      const double r = c.pressure_ratio();
      EXPECT_NEAR(r * hb * m_bs, hs * m_sb, 1e-14);
      EXPECT_NEAR(m_bs * m_sb,
                  0.36 * c.mobility_big * c.mobility_small * 4 * hb * hs / ((hb + hs) * (hb + hs)),
                  1e-14);
      const auto [fb, fs] = c.push_for_free_drift(0.03, -0.01, hb, hs);
      EXPECT_NEAR(c.mobility_big * fb + m_bs * fs, 0.03, 1e-14);
      EXPECT_NEAR(m_sb * fb + c.mobility_small * fs, -0.01, 1e-14);
    }
  ClosureValues immobile = coupled(0.6);
  immobile.mobility_small = 0;
  EXPECT_EQ(immobile.cross_mobilities(1, 1)[0], 0.0);
  EXPECT_THROW(immobile.push_for_free_drift(0.01, 0.0, 1, 1), std::invalid_argument);
}

// The assembled Jacobian against central differences of rhs, on a rough state with both
// layers wet (no clamp active) and the coupling strong. Central differences with step
// delta err by delta^2 f'''/6 plus round-off eps |f| / delta: with delta = 1e-6 and
// |f'''| <= 2 D/(m h^3) ~ 1e3 for h >= 0.05, both are below 1e-8 of the largest entry.
// The overburden factor exp(-beta (h_b - h_ref)) adds terms of the same size for |beta| <= 2;
// pushes that depend on h_b (slopes of the default scene's size, 0.05 g/d_s, on both sides of
// h_ref) add terms linear in h, exact under central differences. The interface traction of
// K_b != K_s, (K_s - K_b) r H_b ln h_s, has third derivatives up to 2 (K_s - K_b) r H_b / h^3,
// about 6e4 for the cases below (K_s - K_b <= 2.4, h in [0.05, 1.5]): delta^2 f'''/6 ~ 1e-8,
// below the bound 1e-8 max |J| (max |J| is about 14 there).
TEST(MobilityCoupling, JacobianMatchesFiniteDifferences) {
  struct Case {
    double chi, beta, push_slope;
    bool remixing_through_coupling;
    double earth_pressure_big = 0, earth_pressure_small = 0; // 0: the common K
  };
  const Case cases[] = {{0.0, 0.0, 0.0, true},
                        {0.9, 0.0, 0.0, true},
                        {-0.5, 0.0, 0.0, true},
                        {0.0, 1.3, 0.0, true},
                        {0.9, 2.0, 0.0, true},
                        {-0.5, -0.8, 0, true},
                        {0.0, 0.0, 0.05, true},
                        {0.9, 1.3, 0.05, true},
                        {-0.5, 0.0, -0.08, true},
                        {0.9, 0.0, 0.0, false},
                        {-0.5, 2.0, 0, false},
                        {0.9, 1.3, 0.05, false},
                        // each layer its own K (the default scene's K_b ~ 1.2, K_s ~ 3.6)
                        {0.0, 0.0, 0.0, true, 1.2, 3.6},
                        {0.9, 1.3, 0.05, false, 1.2, 3.6},
                        {-0.5, 0.0, 0.0, true, 0.7, 2.5}};
  for (const auto& [chi, beta, slope, through, kb, ks] : cases) {
    ClosureValues c = coupled(chi, 0.8, beta);
    c.earth_pressure_big = kb, c.earth_pressure_small = ks;
    c.wall_force_big_slope_thin = slope, c.wall_force_big_slope_thick = -0.5 * slope;
    c.wall_force_small_slope_thin = -slope, c.wall_force_small_slope_thick = 0.7 * slope;
    TwoLayerModel model(10.0, 12, c);
    model.set_remixing_through_coupling(through);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> thickness(0.05, 1.5);
    Vector h(2 * model.nodes());
    for (auto& v : h) v = thickness(rng);
    model.assemble_jacobian(h);
    const auto& J = model.jacobian();
    double scale = 0;
    for (auto it = J.begin(); it != J.end(); ++it) scale = std::max(scale, std::abs(it->value()));
    const double delta = 1e-6;
    Vector up, down;
    double worst = 0;
    for (unsigned int col = 0; col < h.size(); ++col) {
      Vector hp = h, hm = h;
      hp[col] += delta, hm[col] -= delta;
      model.rhs(hp, up);
      model.rhs(hm, down);
      for (unsigned int row = 0; row < h.size(); ++row) {
        const double fd = (up[row] - down[row]) / (2 * delta);
        const double exact = J.el(row, col);
        worst = std::max(worst, std::abs(fd - exact));
        if (exact == 0 && fd != 0) {
          EXPECT_LT(std::abs(fd), 1e-8 * scale)
              << "entry outside the pattern: " << row << ", " << col;
        }
      }
    }
    std::printf("chi = %.1f, beta = %.1f, push slope %.2f, remixing %s, K_b %.1f, K_s %.1f: "
                "largest |J - J_fd| = %.2e of max |J| = %.2e\n",
                chi, beta, slope, through ? "through the coupling" : "own layer only",
                c.big_earth_pressure(), c.small_earth_pressure(), worst, scale);
    EXPECT_LT(worst, 1e-8 * scale)
        << "chi = " << chi << ", beta = " << beta << ", slope " << slope
        << ", remixing through the coupling " << through << ", K_b " << kb << ", K_s " << ks;
  }
}

// A node where the top layer is dry must not lose any of it, also where the small layer's
// potential drives the big one out of it through the coupling: each layer is upwinded by its
// total driving difference, so the flux out of a node carries that node's thickness. Only the
// smoothed upwind switch (|xi| < w) leaks: there the weight of the wet neighbour is at least
// -max_s s (1 - s/w)^2 / 2 = -(2/27) w, so dh_j/dt >= -(2/27) w m k h_i / M_j per edge.
TEST(MobilityCoupling, ADryNodeLosesNothingThroughTheCoupling) {
  const ClosureValues c = coupled(0.95);
  TwoLayerModel model(10.0, 40, c);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> thickness(0.0, 1.0), coin(0, 1);
  int dry_nodes = 0, leaking = 0;
  for (int trial = 0; trial < 200; ++trial) {
    Vector h(2 * model.nodes());
    for (unsigned int i = 0; i < model.nodes(); ++i) {
      h[model.index(big_layer, i)] = coin(rng) < 0.4 ? 0.0 : thickness(rng);
      // A steep bottom layer: its potential differences dominate, as where the coupling
      // would drain the top layer with a flux upwinded by its own potential alone.
      h[model.index(small_layer, i)] = 2 * thickness(rng) + (i % 2 ? 1.5 : 0);
    }
    Vector dhdt;
    model.rhs(h, dhdt);
    const double dy = model.length() / 40;
    const double k = 1 / dy, w = TwoLayerModel::kUpwindWidth * c.earth_pressure;
    for (unsigned int j = 0; j < model.nodes(); ++j) {
      if (h[model.index(big_layer, j)] != 0) continue;
      ++dry_nodes;
      double leak = 0;
      for (int side : {-1, 1}) {
        const int i = static_cast<int>(j) + side;
        if (i < 0 || i >= static_cast<int>(model.nodes())) continue;
        leak += (2.0 / 27) * w * c.mobility_big * k * h[model.index(big_layer, i)];
      }
      const double bound = leak / model.node_areas()[j];
      EXPECT_GE(dhdt[model.index(big_layer, j)], -bound) << "trial " << trial << ", node " << j;
      leaking += dhdt[model.index(big_layer, j)] < 0;
    }
  }
  EXPECT_GT(dry_nodes, 1000); // the test saw enough dry nodes to mean something
  std::printf("%d dry nodes, %d losing within the smoothed switch's leak\n", dry_nodes, leaking);
}

// At a steady state with both layers everywhere (remixing on) every edge flux vanishes, and
// since the mobility matrix is invertible there, both potentials are constant: the steady
// state minimises the energy and cannot depend on the mobilities. So runs with chi = 0 and
// chi = 0.8 must end at the same profile, within the solvers' tolerance (rtol 1e-8 of the
// thickness, a margin of 100 for the slow final approach), while their transients differ by
// far more: sigma_s at a quarter of the relaxation time moves with the coupling.
TEST(MobilityCoupling, MobilitiesChangeTheTransientNotTheSteadyState) {
  expect_same_steady_state_other_transient(coupled(0.0), coupled(0.8), 0.5, 0.5);
}

// The energy identity of the coupled scheme is not exact edge by edge where fronts form (the
// cross term's edge-mean thicknesses differ from the upwind ones), so it is checked where it
// is most at risk: remixing off, strong coupling, pushes that drive each layer dry at one end.
// Every invariant of the run (volumes, h >= 0, the energy never rising between outputs beyond
// rtol |E|) must hold, with either sign of the coupling.
// With the overburden too: the bottom layer's mobility then varies by exp(1.5 x 1) along the
// channel.
TEST(MobilityCoupling, FrontsFormWithoutBreakingAnInvariant) {
  const std::pair<double, double> cases[] = {{0.9, 0.0}, {-0.9, 0.0}, {0.9, 1.5}};
  for (const auto& [chi, beta] : cases) {
    ClosureValues c = coupled(chi, 0.9, beta);
    c.diffusion_big = c.diffusion_small = 0;
    c.wall_force_big = 0.05, c.wall_force_small = -0.02;
    TwoLayerModel model(20.0, 80, c);
    Vector h = model.make_state(0.5, 0.5);
    TimeParameters time;
    time.end_time = 2e4, time.output_interval = 500;
    time.relative_tolerance = 1e-6, time.absolute_tolerance = 1e-9;
    const auto report = integrate(model, h, time);
    double dry = 0;
    for (unsigned int i = 0; i < model.nodes(); ++i)
      dry += h[model.index(small_layer, i)] < 1e-6 || h[model.index(big_layer, i)] < 1e-6;
    std::printf("chi = %+.1f, beta = %.1f: sigma_s %.4f, %g of %u nodes with a dry layer, %ld "
                "steps\n",
                chi, beta, model.segregation_index(h), dry, model.nodes(), report.steps);
    EXPECT_GT(dry, 5) << "no front formed: the test checks nothing";
    expect_invariants(report, model, h, time.relative_tolerance);
  }
}

// On a uniform bed every edge carries the same flux, m_l f_l h_l per unit width, so the end
// nodes' rates are proportional to the mobility: with the overburden the bottom layer's are
// exp(-beta (h_b - h_ref)) times those without it, the top layer's unchanged (no coupling).
// An identity of the scheme: round-off tolerance.
TEST(MobilityCoupling, TheOverburdenScalesTheBottomLayersMobilityOnly) {
  for (double hb : {0.3, 0.7, 1.4}) {
    const TwoLayerModel plain(10.0, 20, coupled(0, 0.8, 0));
    const TwoLayerModel loaded(10.0, 20, coupled(0, 0.8, 1.3));
    const Vector h = plain.make_state(hb, 0.6);
    Vector rate0, rate1;
    plain.rhs(h, rate0);
    loaded.rhs(h, rate1);
    const double factor = std::exp(-1.3 * (hb - 0.7));
    EXPECT_NEAR(loaded.closures().small_overburden_factor(hb), factor, 1e-15 * factor);
    for (unsigned int i : {0u, plain.nodes() - 1}) {
      const double s0 = rate0[plain.index(small_layer, i)], s1 = rate1[plain.index(small_layer, i)];
      ASSERT_GT(std::abs(s0), 1e-6) << "the push moves nothing: the test checks nothing";
      EXPECT_NEAR(s1 / s0, factor, 1e-12) << "h_b = " << hb << ", node " << i;
      EXPECT_EQ(rate1[plain.index(big_layer, i)], rate0[plain.index(big_layer, i)]);
    }
  }
}

// With the coupling on, the uniform bed's rates are those of the mobility matrix with the
// overburden: the bottom layer's own mobility times phi, both cross terms times sqrt(phi)
// (so that the matrix stays symmetric), i.e. rate_b ~ m_b f_b + sqrt(phi) m_bs f_s and
// rate_s ~ phi m_s f_s + sqrt(phi) m_sb f_b, m_bs, m_sb from cross_mobilities at h_ref.
// Tolerance 1e-5: the scheme's cross terms divide by h_b + h_s + 1e-6 (kLogFloor).
TEST(MobilityCoupling, TheOverburdenScalesTheCrossMobilitiesBySqrtPhi) {
  const double hb = 1.2, hs = 0.6, beta = 1.3;
  const ClosureValues c0 = coupled(0.7, 0.8, 0), c1 = coupled(0.7, 0.8, beta);
  const TwoLayerModel plain(10.0, 20, c0), loaded(10.0, 20, c1);
  const Vector h = plain.make_state(hb, hs);
  Vector rate0, rate1;
  plain.rhs(h, rate0);
  loaded.rhs(h, rate1);
  const double phi = c1.small_overburden_factor(hb), root = std::sqrt(phi);
  const auto [m_bs, m_sb] = c0.cross_mobilities(hb, hs);
  const double fb = c0.wall_force_big, fs = c0.wall_force_small;
  const double ratio_b =
      (c0.mobility_big * fb + root * m_bs * fs) / (c0.mobility_big * fb + m_bs * fs);
  const double ratio_s =
      (phi * c0.mobility_small * fs + root * m_sb * fb) / (c0.mobility_small * fs + m_sb * fb);
  ASSERT_GT(std::abs(ratio_b - 1), 1e-2)
      << "the overburden changes nothing: the test checks nothing";
  const unsigned int i = 0;
  EXPECT_NEAR(rate1[plain.index(big_layer, i)] / rate0[plain.index(big_layer, i)], ratio_b, 1e-5);
  EXPECT_NEAR(rate1[plain.index(small_layer, i)] / rate0[plain.index(small_layer, i)], ratio_s,
              1e-5);
}

// The overburden changes the mobility matrix, not the energy, so as for chi (the test above)
// the steady state cannot depend on it; the same solver tolerances. With beta = 1.5 about
// h_ref = 0.35 the bottom layer under the flat top layer (h_b = 0.7) is exp(-0.525) = 0.59
// times as mobile, so the transient differs. (About h_ref = h_b, the heap's slower bottom
// layer and the faster one beside it nearly cancel in sigma_s: 0.5 % at tau/4.)
TEST(MobilityCoupling, TheOverburdenChangesTheTransientNotTheSteadyState) {
  ClosureValues plain = coupled(0.5, 0.8, 0), loaded = coupled(0.5, 0.8, 1.5);
  plain.overburden_reference_thickness = loaded.overburden_reference_thickness = 0.35;
  expect_same_steady_state_other_transient(plain, loaded, 0.7, 0.5);
}

// With the remixing of the own layer only, a layer's remixing drives the other layer through
// nothing: with no push and a vanishing pressure head (K = 1e-9), a bottom layer of uniform
// thickness under a top layer with a cosine bump stays put (its rate is O(K) against the top
// layer's remixing rate, O(D)), while through the coupling it is dragged by the top layer's
// remixing at O(m_sb D_b / m_b). Without coupling the two forms are the same bit for bit.
TEST(MobilityCoupling, RemixingOfTheOwnLayerOnlyDragsNothing) {
  auto rates = [](double chi, bool through, Vector& dhdt) {
    ClosureValues c = coupled(chi);
    c.wall_force_big = c.wall_force_small = 0, c.earth_pressure = 1e-9;
    TwoLayerModel model(10.0, 40, c);
    model.set_remixing_through_coupling(through);
    Vector h = model.make_state(0.5, 0.6);
    for (unsigned int i = 0; i < model.nodes(); ++i)
      h[model.index(big_layer, i)] += 0.3 * std::cos(2 * M_PI * model.node_positions()[i] / 10.0);
    model.rhs(h, dhdt);
    double big = 0, small = 0;
    for (unsigned int i = 0; i < model.nodes(); ++i) {
      big = std::max(big, std::abs(dhdt[model.index(big_layer, i)]));
      small = std::max(small, std::abs(dhdt[model.index(small_layer, i)]));
    }
    return small / big;
  };
  Vector own, through;
  const double own_ratio = rates(0.9, false, own), through_ratio = rates(0.9, true, through);
  std::printf("max |dh_s/dt| / max |dh_b/dt|: own layer only %.2e, through the coupling %.2e\n",
              own_ratio, through_ratio);
  EXPECT_LT(own_ratio, 1e-6);
  EXPECT_GT(through_ratio, 0.05);
  Vector a, b;
  rates(0.0, false, a), rates(0.0, true, b);
  for (unsigned int k = 0; k < a.size(); ++k) EXPECT_EQ(a[k], b[k]) << k;
}

// In the own-layer form the coupling's drag acts on the mechanical forces but not on the
// remixing, so the steady state depends on the mobilities: chi = 0 and chi = 0.8 run to 40
// relaxation times on a 20 d_s channel (80 cells) must both be steady (|dh/dt| below 1e-6 of
// its value at the start), keep every invariant, and differ by far more than the solvers'
// tolerance (1e-8 relative, as in expect_same_steady_state_other_transient: a margin of 100).
TEST(MobilityCoupling, InTheOwnLayerFormTheMobilitiesChangeTheSteadyState) {
  auto steady = [](const ClosureValues& c, Vector& h) {
    TwoLayerModel model(20.0, 80, c);
    model.set_remixing_through_coupling(false);
    h = model.make_state(0.5, 0.5);
    Vector rate;
    model.rhs(h, rate);
    const double start = rate.linfty_norm();
    const double tau =
        std::max(model.relaxation_time(h, big_layer), model.relaxation_time(h, small_layer));
    TimeParameters time;
    time.end_time = 40 * tau, time.output_interval = 4 * tau;
    time.relative_tolerance = 1e-8, time.absolute_tolerance = 1e-11;
    const auto report = integrate(model, h, time);
    expect_invariants(report, model, h, time.relative_tolerance);
    model.rhs(h, rate);
    EXPECT_LT(rate.linfty_norm(), 1e-6 * start) << "not steady";
    return model.segregation_index(h);
  };
  Vector h0, h1;
  const double s0 = steady(coupled(0.0), h0), s1 = steady(coupled(0.8), h1);
  Vector diff = h1;
  diff -= h0;
  std::printf("own-layer remixing, steady sigma_s: chi = 0 %.6f, chi = 0.8 %.6f (|dh| %.2e)\n", s0,
              s1, diff.linfty_norm());
  EXPECT_GT(diff.linfty_norm(), 100 * 100 * 1e-8 * h0.linfty_norm());
}
