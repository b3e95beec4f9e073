// SPDX-License-Identifier: MIT
// Interfacial pressure (appendix B) on a static two-layer bed: big grains resting on a layer of
// small grains. At rest the big layer is held up by the small grains alone (no big grain
// touches the base, and dashpot-only wall friction vanishes at rest), so the vertical forces of
// big grains on small ones sum to the weight of the big grains: sum_b P_c A_b = W_b.
#include "coupling/base/least_squares.h"
#include "dem/initial_state.h"
#include "dem/interfacial_pressure.h"
#include "tests/dem/test_support.h"

#include <cmath>
#include <gtest/gtest.h>

namespace ratchet::dem {
namespace {

TEST(InterfacialPressure, BigLayerWeightIsCarriedByTheInterface) {
  ChannelParameters channel;
  channel.sections = 1;
  const ChannelGeometry geo(channel);
  SpeciesParameters sp;
  sp.small_count = 450, sp.big_count = 0;
  ContactParameters cp;
  cp.normal_stiffness = 1e5; // the balance holds for any k_n; softer is 3x cheaper
  IntegrationParameters ip;
  ShakingParameters sh;
  DemSystem sys(sp, cp, geo, ip, sh);
  InitialStateParameters init;
  insert_random(sys, sp, init); // small grains only, a loose cloud
  double top = 0;
  for (double z : sys.grains().z) top = std::max(top, z);
  // Big grains on a lattice above the cloud.
  int n_big = 0;
  for (double z = top + 1.5; n_big < 60; z += 1.5)
    for (double y = 1.0; y < geo.length() - 0.8 && n_big < 60; y += 1.5)
      for (double x = geo.x_min() + 0.8; x < geo.x_max() - 0.8 && n_big < 60; x += 1.5)
        if (geo.contains(x, y) && geo.wall_distance(x, y) > 0.75)
          sys.grains().add(sp, big, x, y, z), ++n_big;
  sys.prepare();
  init.settle_max_time = 60;
  ASSERT_TRUE(settle(sys, init).converged);
  const GrainStore& g = sys.grains();
  double w_big = 0, lowest_big = 1e9;
  for (std::size_t i = 0; i < g.size(); ++i)
    if (g.species[i] == big)
      w_big += g.mass[i], lowest_big = std::min(lowest_big, g.z[i] - g.radius[i]);
  ASSERT_GT(lowest_big, 0.05) << "a big grain reached the base: the premise does not hold";

  // Average over 20 evaluations 200 steps apart: the residual motion of a settled bed
  // (kinetic energy 1e-5 per grain) moves the instantaneous balance by well under 1 %.
  double carried = 0, profile_sum = 0;
  const int samples = 20;
  const int bins = 10;
  std::vector<double> area(bins);
  for (int b = 0; b < bins; ++b)
    area[b] = geo.area(b * geo.length() / bins, (b + 1) * geo.length() / bins);
  for (int k = 0; k < samples; ++k) {
    sys.advance(199);
    sys.step({false, true});
    const auto contacts = sys.interface_contacts();
    for (const auto& c : contacts) carried += c.force_down;
    const auto p = measure_interfacial_pressure(sys, contacts, bins);
    for (int b = 0; b < bins; ++b) profile_sum += p.collisional[b] * area[b];
  }
  carried /= samples, profile_sum /= samples;
  EXPECT_NEAR(carried, w_big, 0.01 * w_big);
  // The binned pressure integrates back to the same force (bins tile the channel exactly).
  EXPECT_NEAR(profile_sum, carried, 1e-9 * std::abs(carried));
}

TEST(ContactVirial, OfAStaticBedBalancesTheMomentOfItsWeight) {
  // The stress behind K: for a bed at rest, sum_i x_i F_i = 0 over all forces gives for the
  // pair contacts' virial W_zz = sum_i F_ij,z (z_i - z_j) = sum_i m_i g z_i - sum_base z_i F_i.
  // Small grains only: base contacts at z = r = 0.5 (less an overlap of ~1e-5) carry the whole
  // weight (dashpot-only wall friction vanishes at rest), so W_zz = g sum_i m_i (z_i - 1/2).
  // Residual motion of the settled bed (kinetic energy 1e-5 per grain): 1 %, as above.
  ChannelParameters channel;
  channel.sections = 1;
  const ChannelGeometry geo(channel);
  SpeciesParameters sp;
  sp.small_count = 400, sp.big_count = 0;
  ContactParameters cp;
  cp.normal_stiffness = 1e5;
  IntegrationParameters ip;
  ShakingParameters sh;
  DemSystem sys(sp, cp, geo, ip, sh);
  InitialStateParameters init;
  insert_random(sys, sp, init);
  sys.prepare();
  init.settle_max_time = 60;
  ASSERT_TRUE(settle(sys, init).converged);
  const GrainStore& g = sys.grains();
  double moment = 0, w_zz = 0, w_yy = 0;
  const int samples = 20;
  for (int k = 0; k < samples; ++k) {
    sys.advance(199);
    sys.step({false, true});
    const ContactVirial v = sys.contact_virial();
    EXPECT_EQ(v.zz[1] + v.zz[2] + v.yy[1] + v.yy[2], 0.0); // no big grain, no such contact
    w_zz += v.zz[0] / samples, w_yy += v.yy[0] / samples;
    for (std::size_t i = 0; i < g.size(); ++i) moment += g.mass[i] * (g.z[i] - 0.5) / samples;
  }
  EXPECT_NEAR(w_zz, moment, 0.01 * moment);
  // A granular bed at rest carries horizontal stress too, less than the vertical one.
  EXPECT_GT(w_yy, 0);
  EXPECT_LT(w_yy, w_zz);
}

TEST(InterfacialPressure, LinearFitRecoversASlope) {
  EXPECT_NEAR(fitted_slope({0.5, 1.5, 2.5, 3.5}, {1.0, 3.0, 5.0, 7.0}), 2.0, 1e-12);
  EXPECT_NEAR(fitted_slope({1, 2, 3}, {4, 4, 4}), 0.0, 1e-12);
}

} // namespace
} // namespace ratchet::dem
