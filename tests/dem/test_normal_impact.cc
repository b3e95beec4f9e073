// SPDX-License-Identifier: MIT
// Binary normal impacts against the closed form of the clamped linear spring-dashpot law
// (Schwager & Poeschel 2007): effective restitution, contact duration and peak overlap.
#include "tests/dem/test_support.h"

#include <cmath>
#include <gtest/gtest.h>
#include <vector>

namespace ratchet::dem {
namespace {

struct ImpactResult {
  double restitution = 0, duration = 0, peak_overlap = 0;
};

/// Head-on impact at relative speed v0 along y (or onto the base for a wall impact),
/// gravity off, run until the contact has ended.
ImpactResult impact(Species a, Species b, bool wall, double steps_per_collision, double v0 = 1.0) {
  testing::Scene s;
  s.integration.threads = 1;
  s.integration.steps_per_collision = steps_per_collision;
  s.build_box();
  DemSystem& sys = *s.system;
  sys.gravity = 0;
  GrainStore& g = sys.grains();
  const double ra = 0.5 * s.species.diameter(a), rb = 0.5 * s.species.diameter(b);
  if (wall) {
    g.add(s.species, a, 0, 20, ra, 0, 0, -v0);
  } else {
    g.add(s.species, a, 0, 20 - ra, 50, 0, 0.5 * v0, 0);  // just touching: the discrete
    g.add(s.species, b, 0, 20 + rb, 50, 0, -0.5 * v0, 0); // problem is then linear in v0
  }
  sys.prepare();
  auto relative = [&] {
    if (wall) return sys.grains().vz[0]; // negative while approaching
    const auto& gg = sys.grains();
    const int ia = gg.id[0] == 0 ? 0 : 1, ib = 1 - ia;
    return gg.vy[ib] - gg.vy[ia]; // negative while approaching
  };
  auto overlap = [&] {
    const auto& gg = sys.grains();
    if (wall) return gg.radius[0] - gg.z[0];
    return gg.radius[0] + gg.radius[1] - std::abs(gg.y[1] - gg.y[0]);
  };
  ImpactResult r;
  const double before = relative();
  int active = 0;
  for (int k = 0; k < 100000; ++k) {
    const double v_prev = relative();
    sys.step();
    r.peak_overlap = std::max(r.peak_overlap, overlap());
    if (relative() != v_prev) ++active; // a force acted during this step
    if (overlap() < 0 && active > 0) break;
  }
  r.restitution = -relative() / before;
  r.duration = active * sys.dt();
  return r;
}

NormalImpactTheory theory(Species a, Species b, bool wall) {
  testing::Scene s;
  s.build_box();
  const double ma = s.species.mass(a), mb = s.species.mass(b);
  const double me = wall ? ma : effective_mass(ma, mb);
  const ContactCoefficients c = make_coefficients(s.contact, me);
  return NormalImpactTheory(c.k_n, c.c_n, me);
}

struct Case {
  Species a, b;
  bool wall;
  const char* name;
};
const Case kCases[] = {{small, small, false, "small-small"},
                       {small, big, false, "small-big"},
                       {big, big, false, "big-big"},
                       {small, small, true, "small-wall"},
                       {big, big, true, "big-wall"}};

TEST(NormalImpact, ReferenceNumbersOfThePaperLaw) {
  // dem-reference.md: t_c(ss) = 1.611e-3 and e_eff = 0.80810 for nominal 0.8 with the clamp.
  const auto t = theory(small, small, false);
  EXPECT_NEAR(t.unclamped_duration(), 1.611e-3, 0.5e-6);
  EXPECT_NEAR(t.clamped_restitution(), 0.80810, 0.5e-5);
  // Without the clamp the nominal value comes back exactly.
  EXPECT_NEAR(std::exp(-t.beta * t.unclamped_duration()), 0.8, 1e-12);
}

TEST(NormalImpact, RestitutionDurationAndPeakOverlapAtDefaultStep) {
  for (const auto& c : kCases) {
    SCOPED_TRACE(c.name);
    const auto t = theory(c.a, c.b, c.wall);
    const auto r = impact(c.a, c.b, c.wall, 50);
    // Tolerances at dt = t_c(ss)/50. The clamp instant is resolved to one step, so the contact
    // duration is known to +-dt plus the start offset (+-dt). The restitution of velocity
    // Verlet with a half-step-lagged dashpot has a first-order error of about beta*dt
    // (e changes by de/dt_c * dt = -beta e dt); we allow 2 beta dt e.
    const double dt = theory(small, small, false).unclamped_duration() / 50.0;
    EXPECT_NEAR(r.restitution, t.clamped_restitution(),
                2.0 * t.beta * dt * t.clamped_restitution());
    EXPECT_NEAR(r.duration, t.clamped_duration(), 2.0 * dt);
    // Peak overlap: exact damped peak; the undamped v sqrt(m_e/k_n) bounds it from above.
    // The discrete peak is sampled once per step: error <= v0 * dt (overlap rate <= v0).
    EXPECT_NEAR(r.peak_overlap, t.peak_overlap(1.0), 1.0 * dt);
    EXPECT_LT(r.peak_overlap, 1.0 / t.omega0);
  }
}

TEST(NormalImpact, RestitutionConvergesAsTheStepShrinks) {
  // The scheme is first order in the dashpot (it sees the half-step velocity), so the error
  // obeys |e_dt - e| <= 2 beta dt e at every dt (the a-priori bound of the test above); the
  // bound shrinks with dt, so meeting it down to t_c/400 shows convergence. Small-small impacts
  // show the clean first-order rate: halving dt halves the error (ratio within [1.6, 2.4]).
  const double tc = theory(small, small, false).unclamped_duration();
  for (const auto& c : kCases) {
    SCOPED_TRACE(c.name);
    const auto t = theory(c.a, c.b, c.wall);
    const double e = t.clamped_restitution();
    std::vector<double> err;
    for (double spc : {25.0, 50.0, 100.0, 200.0, 400.0}) {
      err.push_back(std::abs(impact(c.a, c.b, c.wall, spc).restitution - e));
      EXPECT_LE(err.back(), 2.0 * t.beta * (tc / spc) * e) << "steps per collision " << spc;
    }
    if (c.a == small && c.b == small && !c.wall)
      for (std::size_t k = 1; k < err.size(); ++k) {
        EXPECT_GT(err[k - 1] / err[k], 1.6);
        EXPECT_LT(err[k - 1] / err[k], 2.4);
      }
  }
}

TEST(NormalImpact, RestitutionIndependentOfImpactSpeed) {
  // The linear law has no velocity scale: e is the same for slow and fast impacts.
  const double slow = impact(small, small, false, 50, 0.1).restitution;
  const double fast = impact(small, small, false, 50, 5.0).restitution;
  EXPECT_NEAR(slow, fast, 1e-9);
}

} // namespace
} // namespace ratchet::dem
