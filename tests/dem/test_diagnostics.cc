// SPDX-License-Identifier: MIT
// The DEM diagnostics (section 4 and appendix B of the paper) on constructed states whose
// answers follow by hand: segregation index, scaled axial shift, the R_s count, layerwise index,
// energies, the health check and the interfacial pressure with its gradient.
//
// Tolerances: every expected value is a short sum or ratio of exactly representable inputs
// (grain positions on grids of 1/8 d_s, bin edges at multiples of 2.5 d_s), so production and
// hand computation differ only by rounding: at most a few eps (2.2e-16) per operation relative
// to the magnitudes summed. Sums of n <= 100 terms thus agree to n eps ~ 2e-14 relative; the
// checks use 1e-12 (relative to the largest magnitude involved) unless stated otherwise.
#include "dem/diagnostics.h"
#include "dem/interfacial_pressure.h"
#include "tests/dem/test_support.h"

#include <cmath>
#include <gtest/gtest.h>
#include <limits>
#include <vector>

namespace ratchet::dem {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTol = 1e-12;

/// A regular channel of two sections of L_s = 10 (L_t = 20), l_w = 7, alpha = 60 degrees.
ChannelParameters two_sections(bool periodic = false) {
  ChannelParameters c;
  c.sections = 2;
  c.section_length = 10.0;
  c.lower_width = 7.0;
  c.taper_angle_deg = 60.0;
  c.periodic = periodic;
  return c;
}

/// n grains of one species on y = y0 + (k + 1/2) (y1 - y0)/n, at height z, on the axis.
void add_row(GrainStore& g, const SpeciesParameters& sp, Species s, int n, double y0, double y1,
             double z) {
  for (int k = 0; k < n; ++k) g.add(sp, s, 0.0, y0 + (k + 0.5) * (y1 - y0) / n, z);
}

// ----- Segregation --------------------------------------------------------------------------

TEST(Segregation, FullySeparatedBedHasIndexOne) {
  // All small grains in the first half, all big in the second, each evenly spread: the
  // centroids are L/4 and 3L/4, so sigma_s = 2 (3L/4 - L/4)/L = 1; reversed it is -1.
  const ChannelGeometry geo(two_sections());
  const double L = geo.length();
  SpeciesParameters sp;
  sp.density_ratio = 3.0; // centroids are per species: the density ratio must not matter
  GrainStore g;
  add_row(g, sp, small, 40, 0, L / 2, 0.5);
  add_row(g, sp, big, 20, L / 2, L, 0.7);
  const auto s = measure_segregation(g, geo, {}, 1);
  EXPECT_NEAR(s.small_centroid, L / 4, kTol * L);
  EXPECT_NEAR(s.big_centroid, 3 * L / 4, kTol * L);
  EXPECT_NEAR(s.sigma, 1.0, kTol);
  EXPECT_EQ(s.small_in_last_section, 0u);

  GrainStore r;
  add_row(r, sp, big, 20, 0, L / 2, 0.7);
  add_row(r, sp, small, 40, L / 2, L, 0.5);
  EXPECT_NEAR(measure_segregation(r, geo, {}, 1).sigma, -1.0, kTol);
  // Small grains in the second half, of which the last section is all: 40 of them.
  EXPECT_EQ(measure_segregation(r, geo, {}, 1).small_in_last_section, 40u);
}

TEST(Segregation, MixedBedHasIndexZeroAndHalfTheSmallGrainsInTheLastSection) {
  // Both species evenly over the whole channel: equal centroids L/2, sigma_s = 0. Small grains
  // at (k + 1/2) L/40: those with k >= 20 lie in the last section [L - L_s, L]: 20.
  const ChannelGeometry geo(two_sections());
  const double L = geo.length();
  SpeciesParameters sp;
  GrainStore g;
  add_row(g, sp, small, 40, 0, L, 0.5);
  add_row(g, sp, big, 16, 0, L, 1.5);
  const auto s = measure_segregation(g, geo, {}, 1);
  EXPECT_NEAR(s.small_centroid, L / 2, kTol * L);
  EXPECT_NEAR(s.big_centroid, L / 2, kTol * L);
  EXPECT_NEAR(s.sigma, 0.0, kTol);
  EXPECT_EQ(s.small_in_last_section, 20u);
}

TEST(Segregation, ScaledAxialShift) {
  // ybar_s(psi) = (L_t - y_s)/L_s with y_s the axial position with psi percent of the small
  // grains to its right: the m-th largest small-grain position, m = ceil(psi n_s / 100), so that
  // fewer than psi percent lie strictly to its right ("ybar_s = r: less than psi percent of the
  // small grains lie in the rightmost r trapeziums"). 40 small grains at y_k = (k + 1/2)/4,
  // k = 0..39 (the first half of L_t = 20).
  const ChannelGeometry geo(two_sections());
  const double L = geo.length(), Ls = geo.section_length();
  SpeciesParameters sp;
  GrainStore g;
  add_row(g, sp, small, 40, 0, L / 2, 0.5);
  add_row(g, sp, big, 3, L / 2, L, 0.7); // big grains do not enter
  const std::vector<double> psi{0.01, 6, 11, 50, 100};
  // m = 1, ceil(2.4) = 3, ceil(4.4) = 5, 20, 40: y = (39.5, 37.5, 35.5, 20.5, 0.5)/4.
  const double y_s[] = {39.5 / 4, 37.5 / 4, 35.5 / 4, 20.5 / 4, 0.5 / 4};
  const auto s = measure_segregation(g, geo, psi, 1);
  ASSERT_EQ(s.scaled_shift.size(), psi.size());
  for (std::size_t k = 0; k < psi.size(); ++k) {
    SCOPED_TRACE(psi[k]);
    EXPECT_NEAR(s.scaled_shift[k], (L - y_s[k]) / Ls, kTol);
    // The defining property, counted directly.
    const double ys = L - s.scaled_shift[k] * Ls;
    int right = 0, at_or_right = 0;
    for (std::size_t i = 0; i < g.size(); ++i)
      if (g.species[i] == small) right += g.y[i] > ys + 1e-9, at_or_right += g.y[i] > ys - 1e-9;
    EXPECT_LT(right, psi[k] / 100 * 40);
    EXPECT_GE(at_or_right, psi[k] / 100 * 40);
  }
  // It grows with psi (the paper's observation for any bed).
  for (std::size_t k = 1; k < psi.size(); ++k) EXPECT_GT(s.scaled_shift[k], s.scaled_shift[k - 1]);
}

TEST(Segregation, LayerwiseIndexAndAbsentSpecies) {
  // Layers one d_s high from z = 0. Layer 0: separated (sigma^l = 1); layer 1: small grains
  // only (NaN); layer 2: both species on the same axial positions (0); layer 3: empty (NaN).
  // Grains below z = 0 or above the last layer are in no layer.
  const ChannelGeometry geo(two_sections());
  const double L = geo.length();
  SpeciesParameters sp;
  GrainStore g;
  add_row(g, sp, small, 10, 0, L / 2, 0.5);
  add_row(g, sp, big, 10, L / 2, L, 0.75);
  add_row(g, sp, small, 8, 0, L, 1.5);
  add_row(g, sp, small, 8, 0, L, 2.25);
  add_row(g, sp, big, 8, 0, L, 2.75);
  g.add(sp, big, 0, 0.5, 4.5);  // above the 4 layers
  g.add(sp, big, 0, 0.5, -0.5); // below the base: no layer either
  const auto s = measure_segregation(g, geo, {}, 4);
  ASSERT_EQ(s.layer_sigma.size(), 4u);
  EXPECT_NEAR(s.layer_sigma[0], 1.0, kTol);
  EXPECT_TRUE(std::isnan(s.layer_sigma[1]));
  EXPECT_NEAR(s.layer_sigma[2], 0.0, kTol);
  EXPECT_TRUE(std::isnan(s.layer_sigma[3]));

  // A species absent from the whole bed: its centroid, sigma_s and (for small grains) the
  // scaled shift are NaN.
  GrainStore only_small, only_big;
  add_row(only_small, sp, small, 5, 0, L, 0.5);
  add_row(only_big, sp, big, 5, 0, L, 0.7);
  const auto a = measure_segregation(only_small, geo, {5}, 1);
  EXPECT_TRUE(std::isnan(a.big_centroid));
  EXPECT_TRUE(std::isnan(a.sigma));
  EXPECT_NEAR(a.small_centroid, L / 2, kTol * L);
  const auto b = measure_segregation(only_big, geo, {5}, 1);
  EXPECT_TRUE(std::isnan(b.small_centroid));
  EXPECT_TRUE(std::isnan(b.sigma));
  ASSERT_EQ(b.scaled_shift.size(), 1u);
  EXPECT_TRUE(std::isnan(b.scaled_shift[0]));
  EXPECT_EQ(b.small_in_last_section, 0u);
}

TEST(Segregation, PeriodicChannelWrapsAxialPositions) {
  // In a periodic channel y is taken modulo L_t: a small grain at L_t + 2.5 counts at 2.5.
  const ChannelGeometry geo(two_sections(true));
  const double L = geo.length();
  SpeciesParameters sp;
  GrainStore g;
  g.add(sp, small, 0, L + 2.5, 0.5);
  g.add(sp, small, 0, -L + 2.5, 0.5); // also at 2.5
  g.add(sp, big, 0, 7.5, 0.7);
  const auto s = measure_segregation(g, geo, {50}, 1);
  EXPECT_NEAR(s.small_centroid, 2.5, kTol * L);
  EXPECT_NEAR(s.sigma, 2.0 * (7.5 - 2.5) / L, kTol);
  EXPECT_NEAR(s.layer_sigma[0], 2.0 * (7.5 - 2.5) / L, kTol);
  EXPECT_NEAR(s.scaled_shift[0], (L - 2.5) / geo.section_length(), kTol);
}

// ----- Energy and health --------------------------------------------------------------------

TEST(Energy, LabFrameKineticRotationalPotentialAndElastic) {
  // Lab frame: the channel moves at V = A w cos(w t), so a grain's lab velocity is v + V e_x.
  // E_k = sum m |v + V e_x|^2 / 2, E_r = sum I |w|^2 / 2 with I = 2/5 m r^2, E_p = sum m g z
  // (g = 1), elastic = sum k delta^2 / 2 over the contacts of the last evaluation with energy
  // on: here one pair overlapping by 0.01 and one grain on the base overlapping by 0.02.
  testing::Scene s;
  s.species.density_ratio = 2.0;
  s.integration.threads = 1;
  s.build_box();
  DemSystem& sys = *s.system;
  sys.drive.on = true;
  sys.time = 3.0, sys.drive_start = 1.0;
  struct G {
    Species s;
    double x, y, z, vx, vy, vz, wx, wy, wz;
  };
  const G grains[] = {{small, 0, 10, 3, 1.0, -2.0, 0.5, 3.0, 0.0, -1.0},
                      {big, 5, 12, 2, -0.5, 0.25, 1.0, 0.0, 2.0, 0.5},
                      {small, -5, 20, 5, 0, 0, 0, 0, 0, 0},
                      {small, -5, 20.99, 5, 0, 0, 0, 0, 0, 0},   // overlaps the previous by 0.01
                      {big, 3, 25, 0.68, 0.125, 0, 0, 0, 0, 0}}; // overlaps the base by 0.02
  for (const auto& q : grains) {
    sys.grains().add(s.species, q.s, q.x, q.y, q.z, q.vx, q.vy, q.vz);
    sys.grains().wx.back() = q.wx, sys.grains().wy.back() = q.wy, sys.grains().wz.back() = q.wz;
  }
  sys.prepare();
  sys.evaluate_forces({true, false});
  const double V = sys.drive.amplitude * sys.drive.omega * std::cos(sys.drive.omega * 2.0);
  ASSERT_GT(std::abs(V), 0.1); // the frame motion matters at this phase
  double kt = 0, kr = 0, pot = 0;
  for (const auto& q : grains) {
    const double d = q.s == small ? 1.0 : s.species.size_ratio;
    const double m = (q.s == small ? 1.0 : s.species.density_ratio) * kPi * d * d * d / 6;
    const double I = 0.4 * m * 0.25 * d * d;
    kt += 0.5 * m * ((q.vx + V) * (q.vx + V) + q.vy * q.vy + q.vz * q.vz);
    kr += 0.5 * I * (q.wx * q.wx + q.wy * q.wy + q.wz * q.wz);
    pot += m * q.z;
  }
  const double k = s.contact.normal_stiffness;
  const double elastic = 0.5 * k * (0.01 * 0.01 + 0.02 * 0.02);
  const EnergyState e = measure_energy(sys);
  EXPECT_NEAR(e.kinetic_translational, kt, kTol * kt);
  EXPECT_NEAR(e.kinetic_rotational, kr, kTol * kr);
  EXPECT_NEAR(e.potential, pot, kTol * pot);
  // The overlaps come from coordinates of size 21 rounded at eps: |d delta| <= 2 eps 21, so
  // k delta^2/2 is known to 2 |d delta|/delta = 2e-12 relative; allow 1e-11.
  EXPECT_NEAR(e.elastic, elastic, 1e-11 * elastic);
  EXPECT_NEAR(e.total(), kt + kr + pot + elastic, 1e-11 * (kt + kr + pot + elastic));
  EXPECT_EQ(sys.contacts(), 2u);

  // Drive off: the lab frame is the channel frame.
  sys.drive.on = false;
  double kt0 = 0;
  for (const auto& q : grains) {
    const double d = q.s == small ? 1.0 : s.species.size_ratio;
    const double m = (q.s == small ? 1.0 : s.species.density_ratio) * kPi * d * d * d / 6;
    kt0 += 0.5 * m * (q.vx * q.vx + q.vy * q.vy + q.vz * q.vz);
  }
  EXPECT_NEAR(measure_energy(sys).kinetic_translational, kt0, kTol * kt0);
}

TEST(Energy, PotentialUsesTheSystemsGravity) {
  // E_p = sum m g z with the g the integrator applies (DemSystem::gravity): 0 with gravity off,
  // halved at g = 1/2. Without it the balance of a test run without gravity drifts by the
  // grains' m z. Tolerance: two products of exact inputs, kTol relative.
  testing::Scene s;
  s.integration.threads = 1;
  s.build_box();
  DemSystem& sys = *s.system;
  sys.grains().add(s.species, small, 0, 10, 3);
  sys.grains().add(s.species, big, 5, 12, 2.5);
  sys.prepare();
  const double mz = sys.grains().mass[0] * 3 + sys.grains().mass[1] * 2.5;
  EXPECT_NEAR(measure_energy(sys).potential, mz, kTol * mz);
  sys.gravity = 0.5;
  EXPECT_NEAR(measure_energy(sys).potential, 0.5 * mz, kTol * mz);
  sys.gravity = 0;
  EXPECT_EQ(measure_energy(sys).potential, 0.0);
}

TEST(Health, AllFiniteFlagsNaNAndInfinityInAnyPositionOrVelocity) {
  SpeciesParameters sp;
  GrainStore g;
  for (int k = 0; k < 5; ++k) g.add(sp, k % 2 ? big : small, k, 2.0 * k, 0.5, 1.0, -1.0, 0.0);
  g.wz[2] = 3.0;
  EXPECT_TRUE(all_finite(g));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> GrainStore::*fields[] = {&GrainStore::x,  &GrainStore::y,  &GrainStore::z,
                                               &GrainStore::vx, &GrainStore::vy, &GrainStore::vz,
                                               &GrainStore::wx, &GrainStore::wy, &GrainStore::wz};
  for (auto field : fields)
    for (double bad : {nan, inf, -inf}) {
      GrainStore h = g;
      (h.*field)[3] = bad;
      EXPECT_FALSE(all_finite(h)) << bad;
    }
  // Two opposite infinities must not cancel.
  GrainStore h = g;
  h.x[1] = inf, h.vx[1] = -inf;
  EXPECT_FALSE(all_finite(h));
  EXPECT_TRUE(all_finite(GrainStore{})); // an empty bed is healthy
}

TEST(Health, AGrainWithANonFinitePositionIsAFailureNotALoss) {
  // A NaN position is "outside the channel" too; removing it as lost would hide a broken
  // state. The rebuild must throw and keep the grain; a grain really outside is counted lost.
  testing::Scene s;
  s.integration.threads = 1;
  s.build_box();
  DemSystem& sys = *s.system;
  sys.grains().add(s.species, small, 0, 10, 3);
  sys.grains().add(s.species, small, 0, 12, 3);
  sys.prepare();
  sys.grains().z[1] = -10; // below the floor: lost
  sys.rebuild();
  EXPECT_EQ(sys.lost[small], 1u);
  EXPECT_EQ(sys.grains().size(), 1u);
  sys.grains().x[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(sys.rebuild(), std::runtime_error);
  EXPECT_EQ(sys.lost[small], 1u);
  EXPECT_EQ(sys.grains().size(), 1u);
}

TEST(Health, LargeFiniteValuesAreHealthy) {
  // Finite values whose sum overflows to infinity: each value is finite, so is the state.
  SpeciesParameters sp;
  GrainStore g;
  const double large = 0.75 * std::numeric_limits<double>::max();
  for (int k = 0; k < 4; ++k) g.add(sp, small, large, large, large, large, large, large);
  ASSERT_TRUE(std::isinf(g.x[0] + g.y[0] + g.z[0]));
  EXPECT_TRUE(all_finite(g));
}

// ----- Interfacial pressure (appendix B) ------------------------------------------------------

/// Three sections of L_s = 10, l_w = 7, alpha = 60: bins of 2.5 at 4 per section. A bin
/// [y0, y0 + 2.5) inside a section has the trapezium area 2.5 (l_w + (u_w - l_w) y_c / L_s),
/// y_c the bin centre measured from the section start, u_w = l_w + 2 L_s cot(alpha).
struct PressureScene {
  testing::Scene s;
  static constexpr int kBinsPerSection = 4;
  double lw = 7, Ls = 10, uw = 0;
  PressureScene() {
    s.channel.sections = 3;
    s.channel.section_length = Ls;
    s.channel.lower_width = lw;
    s.channel.taper_angle_deg = 60;
    s.integration.threads = 1;
    s.build();
    uw = lw + 2 * Ls / std::tan(kPi / 3);
  }
  double bin_centre(int b) const { return (b + 0.5) * Ls / kBinsPerSection; }
  double bin_area(int b) const {
    const double y_local = std::fmod(bin_centre(b), Ls);
    return Ls / kBinsPerSection * (lw + (uw - lw) * y_local / Ls);
  }
  int bins() const { return 3 * kBinsPerSection; }
};

TEST(InterfacialPressureProfile, LinearPressureRampGivesItsSlope) {
  // One big-on-small contact per bin carrying P(y_b) A_b with P(y) = P0 + s y: the collisional
  // pressure is P(y_b) in each bin; grains at rest give no kinetic part; the section mean of
  // four bins symmetric about the section centre is P(centre); the fit returns s exactly (three
  // collinear points). Scaled gradient s/(A w^2) (rho_s = 1), kappa its inverse.
  PressureScene p;
  DemSystem& sys = *p.s.system;
  GrainStore& g = sys.grains();
  const double P0 = 5.0, slope = 2.0;
  std::vector<InterfaceContact> contacts;
  for (int b = 0; b < p.bins(); ++b) {
    const double y = p.bin_centre(b);
    const auto i_small = static_cast<std::uint32_t>(g.size());
    g.add(p.s.species, small, 0, y, 0.6);
    g.add(p.s.species, big, 0, y, 1.45);
    contacts.push_back({i_small, i_small + 1, y, 1.0, (P0 + slope * y) * p.bin_area(b)});
  }
  const PressureProfile prof = measure_interfacial_pressure(sys, contacts, p.kBinsPerSection);
  ASSERT_EQ(prof.collisional.size(), static_cast<std::size_t>(p.bins()));
  const double p_max = P0 + slope * 30;
  for (int b = 0; b < p.bins(); ++b) {
    SCOPED_TRACE(b);
    EXPECT_NEAR(prof.bin_y[b], p.bin_centre(b), kTol);
    EXPECT_NEAR(prof.collisional[b], P0 + slope * p.bin_centre(b), kTol * p_max);
    EXPECT_EQ(prof.kinetic[b], 0.0);
  }
  ASSERT_EQ(prof.section_mean.size(), 3u);
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(prof.section_mean[k], P0 + slope * (k + 0.5) * 10, kTol * p_max);
  // Slope from three exact section means: rounding of eps p_max over the section spacing.
  EXPECT_NEAR(prof.gradient, slope, kTol * p_max);
  const double a_omega2 = sys.drive.amplitude * sys.drive.omega * sys.drive.omega;
  EXPECT_NEAR(prof.scaled_gradient, slope / a_omega2, kTol * p_max / a_omega2);
  // kappa = 1/scaled gradient: the same relative error as the gradient, kTol p_max / s.
  EXPECT_NEAR(prof.kappa, a_omega2 / slope, kTol * p_max / slope * a_omega2 / slope);
}

TEST(InterfacialPressureProfile, KineticPartIsTheVerticalVelocityVarianceOfTheLayer) {
  // Bin 0 holds three contacts at z = 1 (interface height 1). The kinetic part is
  // sigma^k_zz = sum m (v_z - <v_z>)^2 / V_b over the distinct contacting grains within 1/2 of
  // the interface, <v_z> their mass-weighted mean, V_b = A_b x 1. Grain 4 (z = 2) is outside
  // the layer and does not count; grain 1 is in two contacts and counts once.
  PressureScene p;
  DemSystem& sys = *p.s.system;
  GrainStore& g = sys.grains();
  struct G {
    Species s;
    double z, vx, vz;
  };
  const G layer[] = {{small, 0.7, 0.5, 0.3},
                     {big, 1.4, -1.0, 0.2},
                     {small, 0.8, 0.0, -0.1},
                     {small, 0.9, 2.0, 0.5},
                     {big, 2.0, 0.0, 4.0}};
  for (const auto& q : layer) g.add(p.s.species, q.s, 0, 1.0, q.z, q.vx, 0.25, q.vz);
  const std::vector<InterfaceContact> contacts{
      {0, 1, 1.0, 1.0, 3.0}, {2, 1, 1.5, 1.0, 2.0}, {3, 4, 0.5, 1.0, 1.0}};
  const PressureProfile prof = measure_interfacial_pressure(sys, contacts, p.kBinsPerSection);
  double mass = 0, momentum = 0;
  for (int i = 0; i < 4; ++i) mass += g.mass[i], momentum += g.mass[i] * layer[i].vz;
  const double mean = momentum / mass;
  double szz = 0;
  for (int i = 0; i < 4; ++i) szz += g.mass[i] * (layer[i].vz - mean) * (layer[i].vz - mean);
  const double A0 = p.bin_area(0);
  EXPECT_NEAR(prof.kinetic[0], szz / A0, kTol * szz / A0);
  EXPECT_NEAR(prof.collisional[0], 6.0 / A0, kTol * 6.0 / A0);
  for (int b = 1; b < p.bins(); ++b) EXPECT_EQ(prof.collisional[b] + prof.kinetic[b], 0.0);
  // P_t = P_c + sigma^k_zz enters the section mean (of four bins).
  EXPECT_NEAR(prof.section_mean[0], (6.0 + szz) / A0 / 4, kTol * (6.0 + szz) / A0);
  EXPECT_EQ(prof.section_mean[1], 0.0);
  // Means (0 and 2) at the first two of three sections: slope -mean_0 / (2 L_s) by least
  // squares: x = (5, 15, 25), y = (m, 0, 0), slope = sum (x - 15) y / sum (x - 15)^2.
  EXPECT_NEAR(prof.gradient, -prof.section_mean[0] * 10 / 200, kTol * prof.section_mean[0]);
}

TEST(InterfacialPressureProfile, NoContactsGiveZeroPressureAndUndefinedKappa) {
  // Without interface contacts every bin is empty: P = 0 and the fit of three zero section
  // means is P' = 0 exactly; kappa = A omega^2 / P' is undefined: NaN (null in summary.json),
  // not a number that reads as a measurement.
  PressureScene p;
  const PressureProfile prof = measure_interfacial_pressure(*p.s.system, {}, p.kBinsPerSection);
  for (int b = 0; b < p.bins(); ++b) EXPECT_EQ(prof.collisional[b] + prof.kinetic[b], 0.0);
  EXPECT_EQ(prof.gradient, 0.0);
  EXPECT_EQ(prof.scaled_gradient, 0.0);
  EXPECT_TRUE(std::isnan(prof.kappa)) << prof.kappa;
}

TEST(InterfacialPressureProfile, OneSectionHasNoGradient) {
  // A single trapezium gives one section mean: a line through one point has no slope, so P',
  // its scaled value and kappa are NaN; the bins and the section mean are still measured.
  PressureScene p;
  p.s.channel.sections = 1;
  p.s.build();
  DemSystem& sys = *p.s.system;
  GrainStore& g = sys.grains();
  g.add(p.s.species, small, 0, 1.25, 0.6);
  g.add(p.s.species, big, 0, 1.25, 1.45);
  const std::vector<InterfaceContact> contacts{{0, 1, 1.25, 1.0, 3.0 * p.bin_area(0)}};
  const PressureProfile prof = measure_interfacial_pressure(sys, contacts, p.kBinsPerSection);
  ASSERT_EQ(prof.section_mean.size(), 1u);
  EXPECT_NEAR(prof.collisional[0], 3.0, kTol * 3.0);
  EXPECT_NEAR(prof.section_mean[0], 3.0 / 4, kTol * 3.0);
  EXPECT_TRUE(std::isnan(prof.gradient)) << prof.gradient;
  EXPECT_TRUE(std::isnan(prof.scaled_gradient)) << prof.scaled_gradient;
  EXPECT_TRUE(std::isnan(prof.kappa)) << prof.kappa;
}

} // namespace
} // namespace ratchet::dem
