// SPDX-License-Identifier: MIT
// An independent O(N^2) oracle for the whole contact pipeline (broad search, fine search, pair,
// sidewall, end-wall, rim and base forces, torques, body forces, thread reduction), written
// from the paper's contact law (appendix A) and the channel definition of docs/dem.md, sharing
// no code with the production kernels: it reads only the grain state and the parameters.
//
// This file is compiled twice (tests/dem/CMakeLists.txt): dem_oracle_native_tests links the
// production library ratchet_dem (-march=native: the AVX-512 kernels where the CPU has them),
// dem_oracle_scalar_tests links ratchet_dem_scalar (same sources without -march: the scalar
// kernels). Both must agree with the oracle.
//
// The law, per contact, with n the unit normal from the partner (or wall) to the grain, delta the
// overlap and u the velocity of the grain's contact point relative to the partner's:
//   F_n = max(0, k_n delta - c_n u.n),  c_n = 2 sqrt(ln^2 e m_e k_n) / sqrt(pi^2 + ln^2 e),
//   F_t = -min(c_t |u_t|, mu F_n) u_t/|u_t|,  c_t = (tangential ratio) c_n, no history,
// m_e = m_i m_j/(m_i + m_j) for a pair and m_i for a wall; contact points at -r n from the centre
// (lever arm = radius). Walls: polygon segments (one force per touched face; a vertex only where
// no adjacent face and no other segment gives it), the rim at the wall height for grains above
// it, the base plane z = 0. Body forces: -m g z, the drive's m A w^2 sin(w t) along x and the
// axial forces per species along y.
//
// Tolerance (derived, per grain and component). Oracle and production evaluate the same formulas
// in different operation orders (and with FMA contraction in the native build). Each contact
// force is a chain of ~20 floating-point operations from the coordinates; every step commits at
// most one rounding of eps (2.2e-16) relative to the magnitude it handles. The magnitudes are:
// the overlap, obtained from coordinates of size <= X (X = channel length + width + bed height:
// a subtraction of coordinates rounds at eps X), times k_n; the dashpot terms c |u|; and the
// force itself (normal direction, Coulomb cap, clamp: all continuous in their inputs, so a
// branch taken differently near its threshold still changes the force only by the rounding).
// So per contact |dF| <= K eps (k_n X + (c_n + c_t) |u| + |F|) with K = 32 (20 operations in
// each of the two implementations, rounded up). Summing n_c contacts in another order adds
// n_c eps sum |F_c|, and the body forces add a few eps |F_body|. Torques carry the lever arm r.
// With X ~ 40, k_n = 1e6 and ~6 contacts a grain this is ~2e-6 absolute on forces of 1e2-1e5
// (the observed differences are ~300 times smaller): far below any change of the law (1 % more
// friction moves sliding contacts by 1e3 tolerances or more; SensitivityOfTheOracle checks it).
// The contact count is compared exactly: a contact is decided by d < r_i + r_j, and in these
// random states no distance lies within rounding of its threshold.
#include "dem/dem_system.h"
#include "dem/initial_state.h"
#include "tests/dem/test_support.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <gtest/gtest.h>
#include <limits>
#include <map>
#include <utility>
#include <vector>

// The build names the library and the test suite (ctest names must differ between the two
// executables).
#ifndef RATCHET_ORACLE_PATH
#define RATCHET_ORACLE_PATH "unknown"
#endif
#ifndef RATCHET_ORACLE_SUITE
#define RATCHET_ORACLE_SUITE ContactOracle
#endif

namespace ratchet::dem {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kOps = 32; // K above: operations per contact force, both implementations

using Vec = Eigen::Vector3d;

// ----- The law, from the paper ------------------------------------------------------------

struct Law {
  double k, c_n, c_t, mu;
};

Law paper_law(const ContactParameters& p, double m_e, double friction_factor = 1.0) {
  const double l = std::log(p.restitution);
  const double c_n =
      2.0 * std::sqrt(l * l * m_e * p.normal_stiffness) / std::sqrt(kPi * kPi + l * l);
  return {p.normal_stiffness, c_n, p.tangential_ratio * c_n, friction_factor * p.friction};
}

enum class Regime { sticking, sliding, clamped };

struct LawResult {
  Vec f = Vec::Zero();
  Regime regime;
};

LawResult law_force(const Law& c, Vec n, double delta, Vec u) {
  const double un = u.dot(n);
  const double spring_dashpot = c.k * delta - c.c_n * un;
  const double fn = std::max(0.0, spring_dashpot);
  const Vec ut = u - un * n;
  const double slip = ut.norm();
  const double viscous = c.c_t * slip, coulomb = c.mu * fn;
  LawResult r;
  r.f = fn * n;
  if (slip > 0) r.f = r.f - (std::min(viscous, coulomb) / slip) * ut;
  r.regime = spring_dashpot <= 0 ? Regime::clamped
             : viscous > coulomb ? Regime::sliding
                                 : Regime::sticking;
  return r;
}

// ----- The channel, from its definition (docs/dem.md, regular layout) ----------------------

struct Point {
  double x, y;
};
struct Segment {
  Point a, b;
};

struct OracleChannel {
  std::vector<Segment> walls;
  double length = 0, height = 0;
  bool periodic = false;
};

/// Regular layout: in each section the width grows linearly from l_w to u_w, then steps back.
OracleChannel oracle_channel(const ChannelParameters& c) {
  const double lw = c.lower_width, Ls = c.section_length;
  const double uw = lw + 2.0 * Ls / std::tan(c.taper_angle_deg * kPi / 180.0);
  const int n = c.sections;
  auto wall = [&](double sign) {
    std::vector<Point> p;
    if (c.periodic) { // the step at y = 0 belongs to the periodic wall
      p.push_back({sign * 0.5 * uw, 0.0});
      p.push_back({sign * 0.5 * lw, 0.0});
    } else {
      p.push_back({sign * 0.5 * lw, 0.0});
    }
    for (int k = 1; k < n; ++k) {
      p.push_back({sign * 0.5 * uw, k * Ls});
      p.push_back({sign * 0.5 * lw, k * Ls});
    }
    p.push_back({sign * 0.5 * uw, n * Ls});
    return p;
  };
  OracleChannel ch;
  ch.length = n * Ls, ch.height = c.wall_height, ch.periodic = c.periodic;
  for (double sign : {-1.0, 1.0}) {
    const auto p = wall(sign);
    for (std::size_t k = 0; k + 1 < p.size(); ++k) ch.walls.push_back({p[k], p[k + 1]});
  }
  if (!c.periodic) {
    ch.walls.push_back({{-0.5 * uw, ch.length}, {0.5 * uw, ch.length}}); // far end wall
    ch.walls.push_back({{0.5 * lw, 0.0}, {-0.5 * lw, 0.0}});             // near end wall
  }
  return ch;
}

// ----- The brute-force evaluation ----------------------------------------------------------

struct Grain {
  Vec p = Vec::Zero(), v = Vec::Zero(), w = Vec::Zero();
  double r, m;
  Species s;
};

struct Body {
  double gravity = 1, frame_acceleration = 0, axial[2] = {0, 0};
};

struct Interface {
  double y, z, force_down, ambiguity; ///< ambiguity: the contact point is defined to +-delta/2
  double bound;                       ///< round-off bound of force_down
};

struct Oracle {
  std::vector<Vec> f, t;
  std::vector<double> bound_sum, force_sum; ///< per grain: sum of contact bounds, sum |F_c|
  std::vector<int> contacts_of;
  std::vector<double> body; ///< |body force| per grain
  std::size_t pairs = 0, walls = 0, vertices = 0, rims = 0, base = 0;
  std::size_t regime[3] = {0, 0, 0};
  double elastic = 0, elastic_bound = 0, base_force = 0, base_bound = 0;
  double max_overlap = 0;
  double X = 0; ///< coordinate scale of the round-off bounds
  /// Smallest |distance - contact distance| over all pairs, wall features and the base: the
  /// contact count is exact only if no decision lies within rounding of its threshold.
  double threshold_margin = 1e300;
  std::map<std::pair<std::uint32_t, std::uint32_t>, Interface> interface; ///< (small, big)
};

struct OracleInput {
  std::vector<Grain> grains;
  OracleChannel channel;
  ContactParameters contact;
  SpeciesParameters species;
  Body body;
  double friction_factor = 1.0; ///< for the sensitivity check only
};

double species_mass(const SpeciesParameters& sp, Species s) {
  const double d = s == small ? 1.0 : sp.size_ratio;
  return (s == small ? 1.0 : sp.density_ratio) * kPi * d * d * d / 6.0;
}

Oracle brute_force(const OracleInput& in) {
  const auto& g = in.grains;
  const std::size_t n = g.size();
  const OracleChannel& ch = in.channel;
  const double L = ch.length;
  // Coordinate scale X of the tolerance: every coordinate difference the law needs is a
  // difference of numbers no larger than this.
  double X = L;
  double x_extent = 0, z_top = 0;
  for (const auto& s : ch.walls) x_extent = std::max({x_extent, std::abs(s.a.x), std::abs(s.b.x)});
  for (const auto& q : g) z_top = std::max(z_top, std::abs(q.p.z()));
  X += 2 * x_extent + z_top + ch.height;

  Oracle o;
  o.X = X;
  o.f.assign(n, Vec::Zero()), o.t.assign(n, Vec::Zero());
  o.bound_sum.assign(n, 0), o.force_sum.assign(n, 0), o.contacts_of.assign(n, 0);
  o.body.assign(n, 0);
  auto book = [&](std::size_t i, const Law& c, Vec u, const LawResult& r) {
    const double fmag = r.f.norm();
    o.bound_sum[i] += c.k * X + (c.c_n + c.c_t) * u.norm() + fmag;
    o.force_sum[i] += fmag;
    ++o.contacts_of[i];
  };
  auto book_contact = [&](const Law& c, const LawResult& r, double delta) {
    ++o.regime[static_cast<int>(r.regime)];
    o.elastic += 0.5 * c.k * delta * delta;
    o.elastic_bound += c.k * delta * X; // from the rounding of delta, eps X
  };

  // Pairs, every one of them.
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      Vec d = g[i].p - g[j].p;
      if (ch.periodic) { // minimum image along y
        if (d.y() > 0.5 * L) d.y() -= L;
        if (d.y() < -0.5 * L) d.y() += L;
      }
      const double dist = d.norm(), reach = g[i].r + g[j].r;
      o.threshold_margin = std::min(o.threshold_margin, std::abs(dist - reach));
      if (!(dist < reach)) continue;
      const Vec nrm = (1.0 / dist) * d; // from j to i
      const double delta = reach - dist;
      const Vec ci = g[i].v + g[i].w.cross(-g[i].r * nrm); // contact point velocities
      const Vec cj = g[j].v + g[j].w.cross(g[j].r * nrm);
      const Vec u = ci - cj;
      const double m_e = g[i].m * g[j].m / (g[i].m + g[j].m);
      const Law c = paper_law(in.contact, m_e, in.friction_factor);
      const LawResult r = law_force(c, nrm, delta, u);
      o.f[i] = o.f[i] + r.f, o.f[j] = o.f[j] - r.f;
      o.t[i] = o.t[i] + (-g[i].r * nrm).cross(r.f);
      o.t[j] = o.t[j] + (g[j].r * nrm).cross(-r.f);
      book(i, c, u, r), book(j, c, u, r), book_contact(c, r, delta);
      ++o.pairs;
      o.max_overlap = std::max(o.max_overlap, delta / (2.0 * std::min(g[i].r, g[j].r)));
      if (g[i].s != g[j].s) {
        const std::size_t b = g[i].s == big ? i : j, s = g[i].s == big ? j : i;
        if (g[b].p.z() > g[s].p.z()) {          // a big grain above a small one
          const Vec n_sb = b == i ? nrm : -nrm; // from the small grain to the big one
          const Vec at = g[s].p + (g[s].r - 0.5 * delta) * n_sb; // middle of the overlap
          const double down = -(s == i ? r.f.z() : -r.f.z());    // on the small one, downward
          o.interface[{
            static_cast<std::uint32_t>(s), static_cast<std::uint32_t>(b)}] = {
              at.y(), at.z(), down, 0.5 * delta,
              kOps * kEps * (c.k * X + (c.c_n + c.c_t) * u.norm() + r.f.norm())};
        }
      }
    }

  // Side walls, end walls and their rim: every segment, every periodic image.
  std::vector<double> images{0.0};
  if (ch.periodic) images.insert(images.end(), {-L, L});
  auto same = [](Point a, Point b) { return std::hypot(a.x - b.x, a.y - b.y) < 1e-9; };
  for (std::size_t i = 0; i < n; ++i) {
    const Grain& q = g[i];
    const Law c = paper_law(in.contact, q.m, in.friction_factor); // a wall: m_e = m_i
    struct Touch {
      Vec e = Vec::Zero();
      bool vertex;
      Point where; ///< the vertex, unwrapped to the grain's frame
      std::size_t segment;
      double shift;
    };
    std::vector<Touch> touches;
    for (double shift : images)
      for (std::size_t w = 0; w < ch.walls.size(); ++w) {
        const Segment& s = ch.walls[w];
        const double py = q.p.y() - shift;
        const double tx = s.b.x - s.a.x, ty = s.b.y - s.a.y;
        double u = ((q.p.x() - s.a.x) * tx + (py - s.a.y) * ty) / (tx * tx + ty * ty);
        const bool vertex = u <= 0 || u >= 1;
        u = std::clamp(u, 0.0, 1.0);
        const Point cp{s.a.x + u * tx, s.a.y + u * ty};
        const Vec e{q.p.x() - cp.x, py - cp.y, q.p.z() > ch.height ? q.p.z() - ch.height : 0.0};
        o.threshold_margin = std::min(o.threshold_margin, std::abs(e.norm() - q.r));
        if (e.dot(e) < q.r * q.r) touches.push_back({e, vertex, {cp.x, cp.y + shift}, w, shift});
      }
    for (std::size_t a = 0; a < touches.size(); ++a) {
      const Touch& t = touches[a];
      if (t.vertex) {
        bool shadowed = false;
        for (std::size_t b = 0; b < touches.size(); ++b) {
          if (b == a) continue;
          const Touch& o2 = touches[b];
          const Segment& s = ch.walls[o2.segment];
          const bool adjacent =
              same({s.a.x, s.a.y + o2.shift}, t.where) || same({s.b.x, s.b.y + o2.shift}, t.where);
          if (!o2.vertex && adjacent) shadowed = true; // a face of the joint gives it
          if (o2.vertex && b < a && same(o2.where, t.where)) shadowed = true; // counted once
        }
        if (shadowed) continue;
        ++o.vertices;
      }
      const double dist = t.e.norm(), delta = q.r - dist;
      const Vec nrm = (1.0 / dist) * t.e;
      const Vec u = q.v + q.w.cross(-q.r * nrm);
      const LawResult r = law_force(c, nrm, delta, u);
      o.f[i] = o.f[i] + r.f;
      o.t[i] = o.t[i] + (-q.r * nrm).cross(r.f);
      book(i, c, u, r), book_contact(c, r, delta);
      ++o.walls;
      if (t.e.z() > 0) ++o.rims;
      o.max_overlap = std::max(o.max_overlap, delta / (2.0 * q.r));
    }
    // The base plane.
    o.threshold_margin = std::min(o.threshold_margin, std::abs(q.p.z() - q.r));
    if (q.p.z() < q.r) {
      const Vec nrm{0, 0, 1};
      const double delta = q.r - q.p.z();
      const Vec u = q.v + q.w.cross(-q.r * nrm);
      const LawResult r = law_force(c, nrm, delta, u);
      o.f[i] = o.f[i] + r.f;
      o.t[i] = o.t[i] + (-q.r * nrm).cross(r.f);
      book(i, c, u, r), book_contact(c, r, delta);
      ++o.base;
      o.base_force += r.f.z();
      o.base_bound += kOps * kEps * (c.k * X + (c.c_n + c.c_t) * u.norm() + r.f.norm());
      o.max_overlap = std::max(o.max_overlap, delta / (2.0 * q.r));
    }
    // Body forces.
    const Vec body{q.m * in.body.frame_acceleration, q.m * in.body.axial[q.s],
                   -q.m * in.body.gravity};
    o.f[i] = o.f[i] + body;
    o.body[i] = body.norm();
  }
  return o;
}

// ----- Production side ---------------------------------------------------------------------

OracleInput snapshot(const testing::Scene& s) {
  const DemSystem& sys = *s.system;
  const GrainStore& g = sys.grains();
  OracleInput in;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const Species sp = g.species[i];
    in.grains.push_back({{g.x[i], g.y[i], g.z[i]},
                         {g.vx[i], g.vy[i], g.vz[i]},
                         {g.wx[i], g.wy[i], g.wz[i]},
                         0.5 * (sp == small ? 1.0 : s.species.size_ratio),
                         species_mass(s.species, sp),
                         sp});
  }
  in.channel = oracle_channel(s.channel);
  in.contact = s.contact;
  in.species = s.species;
  in.body.gravity = sys.gravity;
  const double t = sys.time - sys.drive_start;
  in.body.frame_acceleration = sys.drive.on ? sys.drive.amplitude * sys.drive.omega *
                                                  sys.drive.omega * std::sin(sys.drive.omega * t)
                                            : 0.0;
  in.body.axial[small] = s.shaking.small_axial_force;
  in.body.axial[big] = s.shaking.big_axial_force;
  return in;
}

struct Mismatch {
  int grains = 0;       ///< grains with a force or torque component outside its tolerance
  double worst = 0;     ///< largest |error| / tolerance over all components
  double max_force = 0; ///< scale, for the log
};

/// Compares the production forces and torques with the oracle's; with `report`, one gtest
/// failure per mismatched grain (the first few).
Mismatch compare_loads(const GrainStore& g, const OracleInput& in, const Oracle& o, bool report) {
  Mismatch m;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double tol_f =
        kEps * (kOps * o.bound_sum[i] + o.contacts_of[i] * o.force_sum[i] + 4.0 * o.body[i]) +
        std::numeric_limits<double>::min();
    const double tol_t = in.grains[i].r * tol_f;
    const double fp[3] = {g.fx[i], g.fy[i], g.fz[i]}, tp[3] = {g.tx[i], g.ty[i], g.tz[i]};
    const double fo[3] = {o.f[i].x(), o.f[i].y(), o.f[i].z()},
                 to[3] = {o.t[i].x(), o.t[i].y(), o.t[i].z()};
    double worst = 0;
    for (int k = 0; k < 3; ++k) {
      worst = std::max({worst, std::abs(fp[k] - fo[k]) / tol_f, std::abs(tp[k] - to[k]) / tol_t});
      m.max_force = std::max(m.max_force, std::abs(fo[k]));
    }
    if (!(worst <= 1.0)) { // also catches NaN
      ++m.grains;
      if (report && m.grains <= 5)
        ADD_FAILURE() << "grain " << i << " (id " << g.id[i] << ", " << o.contacts_of[i]
                      << " contacts): F = (" << fp[0] << ", " << fp[1] << ", " << fp[2]
                      << "), oracle (" << fo[0] << ", " << fo[1] << ", " << fo[2] << "); T = ("
                      << tp[0] << ", " << tp[1] << ", " << tp[2] << "), oracle (" << to[0] << ", "
                      << to[1] << ", " << to[2] << "); tolerance " << tol_f << " / " << tol_t;
    }
    m.worst = std::max(m.worst, worst);
  }
  return m;
}

/// The full comparison of one state: loads with the plain and the sampling flags, contact
/// count, interface contacts, elastic energy, base force and largest overlap.
Oracle check_against_oracle(testing::Scene& s) {
  DemSystem& sys = *s.system;
  std::printf("[ oracle   ] DEM library: %s kernels, %d thread(s)\n", RATCHET_ORACLE_PATH,
              sys.threads());
  sys.reset_max_overlap();
  sys.evaluate_forces({});
  const OracleInput in = snapshot(s);
  const Oracle o = brute_force(in);
  const GrainStore& g = sys.grains();
  EXPECT_EQ(g.size(), in.grains.size());

  const Mismatch plain = compare_loads(g, in, o, true);
  EXPECT_EQ(plain.grains, 0) << "of " << g.size() << " grains";
  std::printf("[ oracle   ] %zu grains: %zu pair, %zu wall (%zu vertex, %zu rim), %zu base "
              "contacts; regimes stick/slide/clamped %zu/%zu/%zu; worst error/tolerance %.2g "
              "(largest force %.3g); closest distance to a contact threshold %.2g\n",
              g.size(), o.pairs, o.walls, o.vertices, o.rims, o.base, o.regime[0], o.regime[1],
              o.regime[2], plain.worst, plain.max_force, o.threshold_margin);
  // The count must match exactly: no contact decision within 1e-12 of its threshold (over ten
  // times the rounding of a distance, 8 eps X ~ 7e-14).
  EXPECT_GT(o.threshold_margin, 1e-12) << "a distance at its contact threshold: change the seed";
  EXPECT_EQ(sys.contacts(), o.pairs + o.walls + o.base);
  // The largest overlap is one rounded overlap over a diameter: K eps X / d_s.
  EXPECT_NEAR(sys.max_overlap(), o.max_overlap, kOps * kEps * o.X);

  // Sampling flags: the same loads, plus the energy and the interface contacts.
  sys.evaluate_forces({true, true});
  const Mismatch sampled = compare_loads(g, in, o, true);
  EXPECT_EQ(sampled.grains, 0) << "with energy and pressure flags";
  EXPECT_EQ(sys.contacts(), o.pairs + o.walls + o.base);
  const std::size_t n_contacts = o.pairs + o.walls + o.base;
  EXPECT_NEAR(sys.elastic_energy(), o.elastic,
              kOps * kEps * o.elastic_bound + n_contacts * kEps * o.elastic);
  EXPECT_NEAR(sys.base_force(), o.base_force,
              o.base_bound + o.base * kEps * std::abs(o.base_force));
  const auto interface = sys.interface_contacts();
  EXPECT_EQ(interface.size(), o.interface.size());
  int unmatched = 0;
  for (const auto& c : interface) {
    auto it = o.interface.find({c.small_grain, c.big_grain});
    if (it == o.interface.end()) {
      if (++unmatched <= 5)
        ADD_FAILURE() << "interface contact small " << c.small_grain << " big " << c.big_grain
                      << " is not a big-above-small contact of the oracle";
      continue;
    }
    const Interface& e = it->second;
    double dy = c.y - e.y;
    if (in.channel.periodic) dy -= in.channel.length * std::round(dy / in.channel.length);
    EXPECT_LE(std::abs(dy), e.ambiguity + 1e-12);
    EXPECT_LE(std::abs(c.z - e.z), e.ambiguity + 1e-12);
    EXPECT_NEAR(c.force_down, e.force_down, e.bound);
  }
  EXPECT_EQ(unmatched, 0);
  return o;
}

// ----- Scenes ------------------------------------------------------------------------------

/// splitmix64: a fully specified generator, so the scenes are the same everywhere.
struct Rng {
  std::uint64_t state;
  double uniform(double a, double b) {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return a + (b - a) * static_cast<double>(z >> 11) * 0x1.0p-53;
  }
};

/// A dense random bed with overlaps up to 0.15 d_s against grains, walls, rim and base, with
/// grains placed on purpose at tooth tips (vertex contacts), in concave corners (two faces)
/// and above the rim; random velocities and angular velocities.
void random_bed(testing::Scene& s, std::uint64_t seed, int attempts, double v_max, double w_max) {
  const ChannelParameters& c = s.channel;
  const ChannelGeometry& geo = *s.geometry;
  const double lw = c.lower_width, Ls = c.section_length, L = geo.length(), H = c.wall_height;
  const double uw = c.upper_width();
  struct Placed {
    Species s;
    Vec p = Vec::Zero();
  };
  std::vector<Placed> placed;
  for (int k = c.periodic ? 0 : 1; k < c.sections; ++k) { // tooth tips (+-l_w/2, k L_s)
    const double y = k > 0 ? k * Ls - 0.2 : L - 0.2;
    placed.push_back({small, {0.5 * lw - 0.35, y, 1.0}});
    placed.push_back({small, {-0.5 * lw + 0.35, y, 1.0}});
  }
  // Concave corners (+-u_w/2, k L_s) of a slanted wall and a step (or the far end wall): a
  // grain 0.42 from both faces, on the bisector.
  const double alpha = c.taper_angle_deg * kPi / 180.0, h = 0.42;
  const double inset = h / std::tan(alpha) + h / std::sin(alpha);
  for (int k = 1; k <= c.sections; ++k) {
    placed.push_back({small, {0.5 * uw - inset, k * Ls - h, 1.6}});
    placed.push_back({small, {-0.5 * uw + inset, k * Ls - h, 1.6}});
  }
  for (int k = 0; k < c.sections; ++k) { // above the rim, mid-section
    const double y = (k + 0.5) * Ls;
    placed.push_back({small, {geo.right_x(y) - 0.25, y, H + 0.35}});
    placed.push_back({big, {geo.left_x(y) + 0.3, y, H + 0.55}});
  }
  Rng rng{seed};
  const double max_overlap = 0.15;
  for (int a = 0; a < attempts; ++a) {
    const Species sp = rng.uniform(0, 1) < 0.3 ? big : small;
    const double r = 0.5 * s.species.diameter(sp);
    const Vec p{rng.uniform(geo.x_min(), geo.x_max()), rng.uniform(0, L),
                rng.uniform(r - 0.1, H + 0.6)};
    if (!geo.contains(p.x(), p.y()) || geo.wall_distance(p.x(), p.y()) < r - max_overlap) continue;
    bool ok = true;
    for (const auto& q : placed) {
      Vec d = p - q.p;
      if (c.periodic) d.y() -= L * std::round(d.y() / L);
      if (d.norm() < r + 0.5 * s.species.diameter(q.s) - max_overlap) ok = false;
    }
    if (ok) placed.push_back({sp, p});
  }
  GrainStore& g = s.system->grains();
  for (const auto& q : placed) {
    g.add(s.species, q.s, q.p.x(), q.p.y(), q.p.z(), rng.uniform(-v_max, v_max),
          rng.uniform(-v_max, v_max), rng.uniform(-v_max, v_max));
    g.wx.back() = rng.uniform(-w_max, w_max);
    g.wy.back() = rng.uniform(-w_max, w_max);
    g.wz.back() = rng.uniform(-w_max, w_max);
  }
  s.system->prepare();
}

void small_channel(testing::Scene& s, int sections, double taper, bool periodic) {
  s.channel.sections = sections;
  s.channel.section_length = 6.0;
  s.channel.lower_width = 4.0;
  s.channel.taper_angle_deg = taper;
  s.channel.wall_height = 3.0;
  s.channel.periodic = periodic;
}

// Closed channel, soft contacts and fast grains so that all three regimes of the law occur in
// numbers (sticking, Coulomb sliding, clamped normal force); unequal densities, c_t != c_n, a
// drive at a nonzero phase and axial body forces.
TEST(RATCHET_ORACLE_SUITE, RandomDenseBedClosedChannelAllRegimes) {
  testing::Scene s;
  small_channel(s, 3, 60.0, false);
  s.species.density_ratio = 2.0;
  s.contact.normal_stiffness = 1e4;
  s.contact.restitution = 0.5;
  s.contact.friction = 0.5;
  s.contact.tangential_ratio = 0.8;
  s.shaking.small_axial_force = 0.1;
  s.shaking.big_axial_force = -0.2;
  s.integration.threads = 1;
  s.build();
  s.system->drive.on = true;
  s.system->time = 0.37, s.system->drive_start = 0.05;
  random_bed(s, 11, 30000, 8.0, 16.0);
  const Oracle o = check_against_oracle(s);
  // Premises: the scene exercises what it is meant to.
  EXPECT_GT(o.pairs, 300u);
  EXPECT_GT(o.walls, 40u);
  EXPECT_GE(o.vertices, 2u);
  EXPECT_GE(o.rims, 4u);
  EXPECT_GT(o.base, 20u);
  for (int r = 0; r < 3; ++r) EXPECT_GE(o.regime[r], 10u) << "regime " << r;
  EXPECT_GT(o.interface.size(), 10u);
}

// Periodic channel at the paper's law (k_n = 1e6, e = 0.8, mu = 0.3, c_t = c_n), contacts
// across the periodic seam (pairs and wall images), on two threads: loads on grains of the other
// thread's range go through the reduction.
TEST(RATCHET_ORACLE_SUITE, RandomDenseBedPeriodicChannelTwoThreads) {
  testing::Scene s;
  small_channel(s, 3, 45.0, true);
  s.integration.threads = 2;
  s.build();
  random_bed(s, 5, 30000, 1.0, 2.0);
  const Oracle o = check_against_oracle(s);
  EXPECT_EQ(s.system->threads(), 2);
  EXPECT_GT(o.pairs, 400u);
  EXPECT_GT(o.walls, 40u);
  EXPECT_GE(o.vertices, 3u);
  EXPECT_GT(o.base, 20u);
  // Contacts across the seam: some grain pair or wall image at y = 0 / L_t.
  const GrainStore& g = s.system->grains();
  int near_seam = 0;
  for (std::size_t i = 0; i < g.size(); ++i)
    near_seam += (g.y[i] < 0.5 || g.y[i] > s.geometry->length() - 0.5) && o.contacts_of[i] > 0;
  EXPECT_GT(near_seam, 5);
}

// A bed settled from a random loose cloud by dem::settle: the state the runs start from
// (lasting contacts, nearly at rest), evaluated with the drive on.
TEST(RATCHET_ORACLE_SUITE, SettledBed) {
  testing::Scene s;
  small_channel(s, 2, 60.0, false);
  s.channel.wall_height = 10.0;
  s.species.small_count = 180, s.species.big_count = 70;
  s.contact.normal_stiffness = 1e4; // settling cost scales with sqrt(k_n); the law is the same
  s.integration.threads = 1;
  s.build();
  InitialStateParameters init;
  init.seed = 3;
  init.insertion_packing = 0.4;
  init.settle_max_time = 10.0;
  insert_random(*s.system, s.species, init);
  s.system->prepare();
  settle(*s.system, init);
  s.system->drive.on = true;
  const Oracle o = check_against_oracle(s);
  EXPECT_EQ(s.system->grains().size(), 250u) << "grains were lost while settling";
  EXPECT_GT(o.pairs, 250u);
  EXPECT_GT(o.base, 30u);
  EXPECT_GT(o.walls, 20u);
}

// The oracle can tell a different law: 1 % more friction moves the loads of the grains with
// sliding contacts far outside the tolerance.
TEST(RATCHET_ORACLE_SUITE, SensitivityOfTheOracle) {
  testing::Scene s;
  small_channel(s, 2, 60.0, false);
  s.contact.normal_stiffness = 1e4;
  s.integration.threads = 1;
  s.build();
  random_bed(s, 11, 8000, 6.0, 12.0);
  s.system->evaluate_forces({});
  OracleInput in = snapshot(s);
  EXPECT_EQ(compare_loads(s.system->grains(), in, brute_force(in), false).grains, 0);
  in.friction_factor = 1.01;
  const Mismatch m = compare_loads(s.system->grains(), in, brute_force(in), false);
  EXPECT_GT(m.grains, 10);
  EXPECT_GT(m.worst, 1e3);
}

} // namespace
} // namespace ratchet::dem
