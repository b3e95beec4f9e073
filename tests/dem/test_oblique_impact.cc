// SPDX-License-Identifier: MIT
// Oblique impacts of a sphere on the base (a wall), gravity off, for the paper's dashpot-only
// tangential law F_t = -c_t v_c capped at mu F_n (v_c: slip velocity of the contact point).
//
// Derivation. For a solid sphere (I = 2/5 m r^2) on a wall, a tangential impulse J changes the
// centre velocity by J/m and r*omega by -5/2 J/m, so the slip v_c = v_x - r w_y changes by
// 7/2 J/m: dv_x = 2/7 dv_c and dw_y = -5/7 dv_c / r. Normal motion is the clamped normal law
// alone (the normal and tangential parts decouple), with overlap delta(t) and
// m delta'' = -F_n, so the normal impulse is m (1 + e) v_n.
//  * Gross sliding (c_t |v_c| > mu F_n throughout): J = -mu m (1 + e) v_n sgn(v_c), hence
//    dv_x = -mu (1 + e) v_n and dw_y = 5/2 mu (1 + e) v_n / r.
//  * Sticking start (|v_c0| < mu v_n, since F_n(0+) = c_n v_n and c_t = c_n): while
//    c_t |v_c| <= mu F_n the slip decays as v_c0 exp(-7/2 c_t t / m). F_n falls to zero at the
//    end of contact, so at some t* the cap binds; from then on the sphere slides with
//    dv_c/dt = -7/2 mu F_n / m, i.e. v_c' = v_c(t*) - 7/2 mu (delta'(t*) - delta'(t_c)).
//    The test checks on a fine grid that sliding indeed persists after t*.
#include "tests/dem/test_support.h"

#include <cmath>
#include <gtest/gtest.h>

namespace ratchet::dem {
namespace {

struct Rebound {
  double vx, wy, vz;
};

Rebound oblique_impact(double vx0, double vn, double steps_per_collision) {
  testing::Scene s;
  s.integration.threads = 1;
  s.integration.steps_per_collision = steps_per_collision;
  s.build_box();
  DemSystem& sys = *s.system;
  sys.gravity = 0;
  sys.grains().add(s.species, small, 0, 20, 0.5, vx0, 0, -vn);
  sys.prepare();
  for (int k = 0; k < 100000; ++k) {
    sys.step();
    if (sys.grains().z[0] > 0.5 && sys.grains().vz[0] > 0) break;
  }
  return {sys.grains().vx[0], sys.grains().wy[0], sys.grains().vz[0]};
}

struct WallContact {
  double m, r, mu;
  ContactCoefficients c;
};
WallContact small_wall() {
  testing::Scene s;
  WallContact u;
  u.m = s.species.mass(small), u.r = 0.5, u.mu = s.contact.friction;
  u.c = make_coefficients(s.contact, u.m);
  return u;
}

TEST(ObliqueImpact, GrossSlidingMatchesCoulombImpulse) {
  const WallContact u = small_wall();
  const double vn = 1.0, vx0 = 10.0; // c_t |v_c| stays far above mu F_n (see derivation)
  const Rebound r = oblique_impact(vx0, vn, 50);
  const double e = r.vz / vn; // the discrete normal impulse is exactly m (vn + vz')
  // Exact identities of the discrete scheme while sliding: friction impulse = mu * normal.
  EXPECT_NEAR(r.vx - vx0, -u.mu * (1 + e) * vn, 1e-9);
  EXPECT_NEAR(r.wy, 2.5 * u.mu * (1 + e) * vn / u.r, 1e-8);
  // And the normal part is the clamped law (tolerance of the normal impact tests).
  const NormalImpactTheory t(u.c.k_n, u.c.c_n, u.m);
  const double dt = 1.611e-3 / 50;
  EXPECT_NEAR(e, t.clamped_restitution(), 2 * t.beta * dt * t.clamped_restitution());
}

double sticking_start_theory(double vc0, double vn, const WallContact& u) {
  const NormalImpactTheory t(u.c.k_n, u.c.c_n, u.m);
  const double lambda = 3.5 * u.c.c_t / u.m;
  auto fn = [&](double s) { return u.c.k_n * t.overlap(s, vn) + u.c.c_n * t.overlap_rate(s, vn); };
  auto stick_margin = [&](double s) {
    return u.mu * fn(s) - u.c.c_t * vc0 * std::exp(-lambda * s);
  };
  const double tc = t.clamped_duration();
  // Bisection for t*, the last zero of the stick margin before the end of contact.
  double a = 0.5 * tc, b = tc;
  EXPECT_GT(stick_margin(a), 0);
  for (int k = 0; k < 200; ++k) {
    const double m = 0.5 * (a + b);
    (stick_margin(m) > 0 ? a : b) = m;
  }
  const double ts = 0.5 * (a + b);
  const double vc_star = vc0 * std::exp(-lambda * ts);
  const double vc_end = vc_star - 3.5 * u.mu * (t.overlap_rate(ts, vn) - t.overlap_rate(tc, vn));
  // Check that sliding persists: integrate the sliding phase and verify c_t v_c >= mu F_n.
  double vc = vc_star;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const double s = ts + (tc - ts) * (k + 0.5) / n;
    EXPECT_GE(u.c.c_t * vc, u.mu * fn(s) * (1 - 1e-6)) << "re-sticks at t = " << s;
    vc -= 3.5 * u.mu * fn(s) / u.m * (tc - ts) / n;
  }
  EXPECT_NEAR(vc, vc_end, 1e-6 * vc0);
  EXPECT_GT(vc_end, 0); // the slip never reverses
  return vc_end;
}

TEST(ObliqueImpact, StickingStartMatchesExponentialDecayThenSlide) {
  const WallContact u = small_wall();
  const double vn = 1.0, vc0 = 0.1; // |v_c0| < mu v_n: sticks from the start
  const double vc_end = sticking_start_theory(vc0, vn, u);
  const double dvx = 2.0 / 7.0 * (vc_end - vc0), dwy = -5.0 / 7.0 * (vc_end - vc0) / u.r;
  // The slip decays at rate lambda = 7/2 c_t/m; a first-order scheme errs by about
  // lambda dt per unit of decay, so at dt the tolerance on the change of v_c is
  // 2 lambda dt |v_c0| (and it must shrink with dt: checked at dt/8).
  const double lambda = 3.5 * u.c.c_t / u.m;
  double error[2], *err = error;
  for (double spc : {50.0, 400.0}) {
    SCOPED_TRACE(spc);
    const double dt = 1.611e-3 / spc;
    const Rebound r = oblique_impact(vc0, vn, spc);
    const double tol = 2.0 * lambda * dt * vc0;
    EXPECT_NEAR(r.vx - vc0, dvx, 2.0 / 7.0 * tol);
    EXPECT_NEAR(r.wy, dwy, 5.0 / 7.0 * tol / u.r);
    *err++ = std::abs(r.vx - vc0 - dvx);
  }
  // Eight times smaller dt: a first-order method cuts the error eightfold; ask for fourfold.
  EXPECT_LT(error[1], error[0] / 4);
}

TEST(ObliqueImpact, NoSlipMeansNoTangentialForce) {
  // A sphere rolling without slip (v_x = r w_y) feels no tangential force at impact.
  testing::Scene s;
  s.integration.threads = 1;
  s.build_box();
  DemSystem& sys = *s.system;
  sys.gravity = 0;
  sys.grains().add(s.species, small, 0, 20, 0.5, 1.0, 0, -1.0);
  sys.grains().wy[0] = 1.0 / 0.5;
  sys.prepare();
  for (int k = 0; k < 1000; ++k) sys.step();
  EXPECT_DOUBLE_EQ(sys.grains().vx[0], 1.0);
  EXPECT_DOUBLE_EQ(sys.grains().wy[0], 2.0);
}

} // namespace
} // namespace ratchet::dem
