// SPDX-License-Identifier: MIT
// One grain thrown at a sidewall (vertical, or slanted so that its normal is not along x) or an
// end wall, gravity and drive off, against the closed forms of the paper's law for a grain-wall
// contact (m_e = m): the clamped normal restitution, and for oblique impacts the tangential
// rebound of the dashpot-only friction capped at mu F_n (tests/dem/test_oblique_impact.cc does
// the same on the base).
//
// Derivation (as in test_oblique_impact.cc, written for a wall of inward normal n). The contact
// point moves at v_c = v - r w x n. A tangential impulse J changes v by J/m and w by
// (-r n) x J / I, I = 2/5 m r^2, hence v_c by 7/2 J/m: dv = 2/7 dv_c, dw = -5/2 (n x dv)/r. The
// normal motion is the clamped normal law alone, with normal impulse m (1 + e) v_n.
//  * Gross sliding (c_t |v_c| > mu F_n throughout): J = -mu m (1 + e) v_n t, t = v_c/|v_c|:
//    dv = -mu (1 + e) v_n t and dw = 5/2 mu (1 + e) v_n (n x t)/r, exactly, step by step.
//  * Sticking start (|v_c0| < mu v_n, as F_n(0+) = c_n v_n and c_t = c_n): the slip decays as
//    v_c0 exp(-7/2 c_t t/m) until the cap binds at t*, then slides:
//    v_c' = v_c(t*) - 7/2 mu (delta'(t*) - delta'(t_c)).
//  * Rolling without slip (w = n x v_t / r, so v_c = 0): no tangential force at all.
// Tolerances: the restitution of velocity Verlet with the half-step-lagged dashpot errs by
// about beta dt e (first order; docs/dem.md: 2.5e-3 small-wall at t_c/50), we allow 2 beta dt e;
// the sticking decay errs by about lambda dt per unit of decay, we allow 2 lambda dt |v_c0| on
// the change of v_c (and require the error to shrink with dt); identities that hold step by
// step in exact arithmetic get round-off bounds, derived where they are used.
#include "dem/contact_law.h"
#include "dem/dem_system.h"

#include <Eigen/Dense>
#include <cmath>
#include <gtest/gtest.h>
#include <limits>
#include <vector>

namespace ratchet::dem {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kEps = std::numeric_limits<double>::epsilon();
/// Direction error of a computed wall normal times r: 8 eps X with X = 45, the largest
/// coordinate at the impact points.
constexpr double kTheta = 8 * kEps * 45;

using Vec = Eigen::Vector3d;

/// Where a grain is thrown: a sidewall of the channel below (taper alpha, right or left) at
/// y = 20, or an end wall, at height 50 (walls 100 high, far from the base and the rim).
struct Wall {
  const char* name;
  double alpha_deg; ///< angle between the sidewalls and x (90: parallel to y)
  enum Kind { right, left, far_end, near_end } kind;
};

const Wall kWalls[] = {
    {"vertical right sidewall", 90, Wall::right},  {"vertical left sidewall", 90, Wall::left},
    {"60-degree right sidewall", 60, Wall::right}, {"60-degree left sidewall", 60, Wall::left},
    {"30-degree right sidewall", 30, Wall::right}, {"far end wall", 60, Wall::far_end},
    {"near end wall", 60, Wall::near_end}};

double cot(double alpha_deg) {
  return alpha_deg == 90 ? 0.0 : 1.0 / std::tan(alpha_deg * kPi / 180);
}

/// One section, sidewalls x = -+(5 + y cot alpha) for y in [0, 40], end walls at y = 0, 40.
ChannelGeometry channel(double alpha_deg) {
  const double c = cot(alpha_deg);
  return ChannelGeometry({{-5.0, 0.0}, {-5.0 - 40 * c, 40.0}}, {{5.0, 0.0}, {5.0 + 40 * c, 40.0}},
                         1, 100.0, false);
}

struct Frame {
  Vec point = Vec::Zero();  ///< a point of the wall
  Vec n = Vec::Zero();      ///< inward unit normal
  Vec across = Vec::Zero(); ///< horizontal unit tangent
};

Frame frame(const Wall& w) {
  const double a = w.alpha_deg * kPi / 180, s = std::sin(a), c = std::cos(a);
  const double x = 5 + 20 * cot(w.alpha_deg);
  switch (w.kind) {
  case Wall::right:
    return {{x, 20, 50}, {-s, c, 0}, {c, s, 0}};
  case Wall::left:
    return {{-x, 20, 50}, {s, c, 0}, {-c, s, 0}};
  case Wall::far_end:
    return {{0, 40, 50}, {0, -1, 0}, {1, 0, 0}};
  case Wall::near_end:
    return {{0, 0, 50}, {0, 1, 0}, {1, 0, 0}};
  }
  return {};
}

/// The paper's coefficients for a grain-wall contact, m_e = m (written out, not taken from the
/// production table).
struct WallLaw {
  double m, r, k, c_n, c_t, mu;
};
WallLaw wall_law(Species s) {
  const SpeciesParameters sp;
  const ContactParameters p;
  WallLaw u;
  const double d = s == small ? 1.0 : sp.size_ratio;
  u.m = (s == small ? 1.0 : sp.density_ratio) * kPi * d * d * d / 6, u.r = 0.5 * d;
  const double l = std::log(p.restitution);
  u.k = p.normal_stiffness;
  u.c_n = 2 * std::sqrt(l * l * u.m * u.k) / std::sqrt(kPi * kPi + l * l);
  u.c_t = p.tangential_ratio * u.c_n, u.mu = p.friction;
  return u;
}

struct Rebound {
  Vec v = Vec::Zero(), w = Vec::Zero(); ///< after the contact
  double e;                             ///< -v'.n / v.n
  double dt;                            ///< the time step used
  int steps;                            ///< steps with a force acting
  Frame frame;                          ///< of the wall hit
};

/// Throws a grain at the wall with normal speed vn, tangential velocity vt and spin w0, from a
/// gap of half a step's normal travel (so that the first step with overlap is the same for every
/// wall orientation, whatever the rounding of the start position), and runs until it has left.
Rebound impact(const Wall& wall, Species sp, double vn, Vec vt, Vec w0,
               double steps_per_collision = 50) {
  const ChannelGeometry geo = channel(wall.alpha_deg);
  SpeciesParameters species;
  ContactParameters contact;
  IntegrationParameters integration;
  integration.threads = 1;
  integration.steps_per_collision = steps_per_collision;
  DemSystem sys(species, contact, geo, integration, ShakingParameters{});
  sys.gravity = 0; // the drive is off in a new system
  EXPECT_FALSE(sys.drive.on);
  const Frame f = frame(wall);
  const double r = 0.5 * species.diameter(sp);
  const Vec p = f.point + (r + 0.5 * vn * sys.dt()) * f.n;
  const Vec v = vt - vn * f.n;
  GrainStore& g = sys.grains();
  g.add(species, sp, p.x(), p.y(), p.z(), v.x(), v.y(), v.z());
  g.wx[0] = w0.x(), g.wy[0] = w0.y(), g.wz[0] = w0.z();
  sys.prepare();
  Rebound out;
  out.frame = f, out.dt = sys.dt(), out.steps = 0;
  for (int k = 0; k < 100000; ++k) {
    const Vec before{g.vx[0], g.vy[0], g.vz[0]};
    sys.step();
    const Vec now{g.vx[0], g.vy[0], g.vz[0]};
    out.steps += before.x() != now.x() || before.y() != now.y() || before.z() != now.z();
    const double gap = (Vec{g.x[0], g.y[0], g.z[0]} - f.point).dot(f.n) - r;
    if (gap > 0 && now.dot(f.n) > 0) break;
  }
  out.v = {g.vx[0], g.vy[0], g.vz[0]}, out.w = {g.wx[0], g.wy[0], g.wz[0]};
  out.e = out.v.dot(f.n) / vn;
  return out;
}

TEST(WallImpact, NormalRestitutionOfSideAndEndWalls) {
  // Head-on at unit speed: e = exp(-beta t_c) of the clamped law with m_e = m, within
  // 2 beta dt e, and the contact lasts the clamped duration to +-2 dt (as in
  // test_normal_impact.cc). The rebound is along the normal: a tangential velocity and a spin
  // come only from the direction error of the computed normal, theta <= 8 eps X / r (the closest
  // point is a difference of coordinates of size X <= 45, the normal that difference over r),
  // times the normal impulse: |dv_t| <= theta (1 + e) v_n and |dw| <= 5/(2 r) theta (1 + e) v_n.
  for (const auto& wall : kWalls)
    for (Species sp : {small, big}) {
      SCOPED_TRACE(std::string(wall.name) + (sp == small ? ", small" : ", big"));
      const WallLaw u = wall_law(sp);
      const NormalImpactTheory t(u.k, u.c_n, u.m);
      const double e = t.clamped_restitution();
      const Rebound r = impact(wall, sp, 1.0, Vec::Zero(), Vec::Zero());
      EXPECT_NEAR(r.e, e, 2 * t.beta * r.dt * e);
      EXPECT_NEAR(r.steps * r.dt, t.clamped_duration(), 2 * r.dt);
      const Vec tangential = r.v - r.e * r.frame.n;
      const double round_off = kTheta / u.r * (1 + e);
      EXPECT_LE(tangential.norm(), round_off);
      EXPECT_LE(r.w.norm(), 2.5 / u.r * round_off);
    }
}

TEST(WallImpact, RestitutionIsIndependentOfTheWallOrientation) {
  // The law is rotation invariant and every impact starts half a step from contact, so the
  // discrete impacts are the same problem in rotated coordinates. They differ only by the
  // rounding of the overlap, computed from coordinates of size X <= 45: a few eps X per step on
  // an overlap of order v_n/omega_0, over the N ~ t_c/dt steps of the contact:
  // |de| <= 2 N 8 eps X omega_0 / v_n (1e-8 here).
  for (Species sp : {small, big}) {
    const WallLaw u = wall_law(sp);
    const NormalImpactTheory t(u.k, u.c_n, u.m);
    const Rebound ref = impact(kWalls[0], sp, 1.0, Vec::Zero(), Vec::Zero());
    const double N = t.clamped_duration() / ref.dt + 2;
    const double tol = 2 * N * 8 * kEps * 45 * t.omega0;
    for (const auto& wall : kWalls) {
      SCOPED_TRACE(wall.name);
      const Rebound r = impact(wall, sp, 1.0, Vec::Zero(), Vec::Zero());
      EXPECT_NEAR(r.e, ref.e, tol);
      EXPECT_EQ(r.steps, ref.steps);
    }
  }
}

/// Directions of the tangential motion tested per wall: the horizontal tangent and the
/// vertical.
std::vector<Vec> tangents(const Frame& f) {
  return {f.across, {0, 0, 1}};
}

TEST(WallImpact, GrossSlidingMatchesTheCoulombImpulse) {
  // v_n = 1, |v_t| = 10: c_t |v_c| ~ 1e3 stays far above mu F_n <= mu k_n delta_max ~ 2e2.
  // The step-by-step identity |F_t| = mu F_n makes the friction impulse mu times the discrete
  // normal impulse m (1 + e) v_n, with e measured: rounding only, N eps |v| from the N ~ 70
  // steps (2e-13) plus the normal's direction error theta = kTheta/r times |v| = 10 (3e-12):
  // 1e-10 on dv, 1e-10/r on dw.
  const WallLaw u = wall_law(small);
  const NormalImpactTheory t(u.k, u.c_n, u.m);
  for (const auto& wall : kWalls)
    for (const Vec& dir : tangents(frame(wall))) {
      SCOPED_TRACE(std::string(wall.name) + (dir.z() != 0 ? ", vertical slip" : ", horizontal"));
      const Rebound r = impact(wall, small, 1.0, 10.0 * dir, Vec::Zero());
      const double impulse = u.mu * (1 + r.e); // per unit mass, per unit v_n
      const Vec dv = r.v - 10.0 * dir - r.e * r.frame.n;
      const Vec expected_dv = -impulse * dir;
      EXPECT_NEAR(dv.x(), expected_dv.x(), 1e-10);
      EXPECT_NEAR(dv.y(), expected_dv.y(), 1e-10);
      EXPECT_NEAR(dv.z(), expected_dv.z(), 1e-10);
      const Vec expected_w = (2.5 * impulse / u.r) * r.frame.n.cross(dir);
      EXPECT_NEAR(r.w.x(), expected_w.x(), 1e-10 / u.r);
      EXPECT_NEAR(r.w.y(), expected_w.y(), 1e-10 / u.r);
      EXPECT_NEAR(r.w.z(), expected_w.z(), 1e-10 / u.r);
      EXPECT_NEAR(r.e, t.clamped_restitution(), 2 * t.beta * r.dt * t.clamped_restitution());
    }
}

/// Slip at the end of a sticking-start impact (derivation above), with the check that the
/// sliding phase indeed persists to the end of the contact.
double sticking_start_slip(double vc0, double vn, const WallLaw& u) {
  const NormalImpactTheory t(u.k, u.c_n, u.m);
  const double lambda = 3.5 * u.c_t / u.m, tc = t.clamped_duration();
  auto fn = [&](double s) { return u.k * t.overlap(s, vn) + u.c_n * t.overlap_rate(s, vn); };
  auto margin = [&](double s) { return u.mu * fn(s) - u.c_t * vc0 * std::exp(-lambda * s); };
  double a = 0.5 * tc, b = tc; // the cap binds once, late: margin > 0 at a, < 0 just before tc
  EXPECT_GT(margin(a), 0);
  EXPECT_LT(margin(b * (1 - 1e-9)), 0);
  for (int k = 0; k < 200; ++k) (margin(0.5 * (a + b)) > 0 ? a : b) = 0.5 * (a + b);
  const double ts = 0.5 * (a + b), vc_star = vc0 * std::exp(-lambda * ts);
  const double vc_end = vc_star - 3.5 * u.mu * (t.overlap_rate(ts, vn) - t.overlap_rate(tc, vn));
  double vc = vc_star; // integrate the sliding phase: it must not re-stick
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const double s = ts + (tc - ts) * (k + 0.5) / n;
    EXPECT_GE(u.c_t * vc, u.mu * fn(s) * (1 - 1e-6)) << "re-sticks at t = " << s;
    vc -= 3.5 * u.mu * fn(s) / u.m * (tc - ts) / n;
  }
  EXPECT_NEAR(vc, vc_end, 1e-6 * vc0);
  EXPECT_GT(vc_end, 0);
  return vc_end;
}

TEST(WallImpact, StickingStartDecaysThenSlides) {
  // Small incidence angle: |v_c0| = 0.1 < mu v_n = 0.3, so the contact sticks from the start.
  const WallLaw u = wall_law(small);
  const double vn = 1.0, vc0 = 0.1, lambda = 3.5 * u.c_t / u.m;
  const double vc_end = sticking_start_slip(vc0, vn, u);
  const Wall* walls[] = {&kWalls[0], &kWalls[2], &kWalls[4], &kWalls[5]};
  for (const Wall* wall : walls)
    for (const Vec& dir : tangents(frame(*wall))) {
      SCOPED_TRACE(std::string(wall->name) + (dir.z() != 0 ? ", vertical slip" : ", horizontal"));
      // The paper's dt = t_c/50, and t_c/100 and t_c/800 for the convergence check (from
      // t_c/100 on the error halves with dt; at t_c/50 the grid phase of the stick-slip
      // transition still adds a bump).
      double error[3];
      int k = 0;
      for (double spc : {50.0, 100.0, 800.0}) {
        SCOPED_TRACE(spc);
        const Rebound r = impact(*wall, small, vn, vc0 * dir, Vec::Zero(), spc);
        const Vec dv = r.v - vc0 * dir - r.e * r.frame.n;
        const Vec expected_dv = (2.0 / 7.0 * (vc_end - vc0)) * dir;
        const Vec expected_w = (-2.5 / u.r) * r.frame.n.cross(expected_dv);
        const double tol = 2 * lambda * r.dt * vc0; // on the change of v_c
        EXPECT_LE((dv - expected_dv).norm(), 2.0 / 7.0 * tol);
        EXPECT_LE((r.w - expected_w).norm(), 5.0 / 7.0 * tol / u.r);
        error[k++] = (dv - expected_dv).norm();
      }
      // Eight times smaller dt: a first-order method cuts the error eightfold; ask fourfold.
      EXPECT_LT(error[2], error[1] / 4);
    }
}

TEST(WallImpact, RollingWithoutSlipFeelsNoTangentialForce) {
  // v_c = v_t - r w x n = 0 with w = n x v_t / r. Only the direction error theta of the
  // computed normal (see the normal test) leaves a slip theta |v_t|, whose dashpot changes v_t by
  // at most 7/2 c_t theta |v_t| t_c / m ~ 1.1 theta; and the normal impulse, along the computed
  // normal, leaves theta (1 + e) v_n in the tangential plane: |dv| <= 3 theta, |dw| <= 3 theta/r.
  const WallLaw u = wall_law(small);
  for (const auto& wall : kWalls)
    for (const Vec& dir : tangents(frame(wall))) {
      SCOPED_TRACE(std::string(wall.name) + (dir.z() != 0 ? ", vertical" : ", horizontal"));
      const Frame f = frame(wall);
      const Vec vt = 1.0 * dir, w0 = (1.0 / u.r) * f.n.cross(vt);
      const Rebound r = impact(wall, small, 1.0, vt, w0);
      const Vec dv = r.v - vt - r.e * f.n;
      EXPECT_LE(dv.norm(), 3 * kTheta / u.r);
      EXPECT_LE((r.w - w0).norm(), 3 * kTheta / u.r / u.r);
    }
}

} // namespace
} // namespace ratchet::dem
