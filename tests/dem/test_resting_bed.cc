// SPDX-License-Identifier: MIT
// A resting bed: the base carries the weight, and without driving the mechanical energy only
// falls, with the dissipation booked by the ledger closing the balance.
#include "dem/diagnostics.h"
#include "dem/initial_state.h"
#include "dem/run.h"
#include "tests/dem/test_support.h"

#include <cmath>
#include <gtest/gtest.h>

namespace ratchet::dem {
namespace {

/// One default (half-scale) section with a randomly inserted, unsettled bed.
struct Bed : testing::Scene {
  Bed(int n_small, int n_big) {
    channel.sections = 1;
    species.small_count = n_small, species.big_count = n_big;
    build();
    InitialStateParameters init;
    insert_random(*system, species, init);
    system->prepare();
  }
};

double total_weight(const GrainStore& g) {
  double w = 0;
  for (double m : g.mass) w += m;
  return w; // g = 1
}

TEST(RestingBed, BaseForceEqualsWeight) {
  Bed bed(150, 55);
  DemSystem& sys = *bed.system;
  InitialStateParameters init;
  const auto settled = settle(sys, init);
  ASSERT_TRUE(settled.converged);
  // Newton over a window T: mean base force - W = dP_z/T - mean vertical sidewall force.
  // The sidewall force on a grain is its dashpot -c_t v_z (no tangential spring), whose time
  // integral is -c_t dz for that grain, so |mean sidewall force| <= c_t,max sum|dz_i| / T.
  const GrainStore& g = sys.grains();
  auto momentum_z = [&] {
    double p = 0;
    for (std::size_t i = 0; i < g.size(); ++i) p += g.mass[i] * g.vz[i];
    return p;
  };
  sys.advance(100000); // let the last settling motion die out
  std::vector<double> z0(g.size());
  for (std::size_t i = 0; i < g.size(); ++i) z0[g.id[i]] = g.z[i];
  const double p1 = momentum_z();
  // The base force of every step enters the mean, so step one at a time.
  double base = 0;
  for (int k = 0; k < 20000; ++k) {
    sys.step();
    base += sys.base_force();
  }
  const double T = 20000 * sys.dt();
  const double p2 = momentum_z();
  double sum_dz = 0; // over grains that can touch a sidewall
  for (std::size_t i = 0; i < g.size(); ++i)
    if (bed.geometry->wall_distance(g.x[i], g.y[i]) < g.radius[i] + 0.05)
      sum_dz += std::abs(g.z[i] - z0[g.id[i]]);
  const double W = total_weight(g);
  const double c_t = sys.contact_table().wall[big].c_t;
  const double bound = std::abs(p2 - p1) / T + c_t * sum_dz / T + 1e-9 * W;
  EXPECT_NEAR(base * sys.dt() / T, W, bound);
  // The check is sharp enough to catch a base force counted twice or not at all.
  EXPECT_LT(bound, 0.05 * W);
}

TEST(RestingBed, MechanicalEnergyNeverGrowsWithoutDriving) {
  Bed bed(150, 55);
  DemSystem& sys = *bed.system;
  // A loose cloud collapsing under gravity: E = KE + PE + elastic must fall monotonically
  // apart from the integrator's O(dt^2) energy error on the contacts in flight. We allow
  // each sample 1e-6 of the initial potential energy, far below the energy dissipated
  // between samples while the bed is moving.
  sys.evaluate_forces({true, false});
  double e_prev = measure_energy(sys).total();
  const double e0 = e_prev, pe0 = measure_energy(sys).potential;
  double worst_rise = 0;
  for (int k = 0; k < 200; ++k) {
    sys.advance(2000, {true, false});
    const double e = measure_energy(sys).total();
    worst_rise = std::max(worst_rise, e - e_prev);
    e_prev = e;
  }
  EXPECT_LT(worst_rise, 1e-6 * pe0);
  // The ledger closes the balance: E(t) - E(0) + dissipated = 0 (no driving, no walls moving),
  // to first order in dt; we require 1 % of the dissipated energy.
  const double residual = e_prev - e0 + sys.ledger.dissipated;
  EXPECT_LT(std::abs(residual), 0.01 * sys.ledger.dissipated);
  EXPECT_GT(sys.ledger.dissipated, 0.0);
  EXPECT_EQ(sys.ledger.wall_work, 0.0);
}

TEST(RestingBed, ShakenEnergyBalanceCloses) {
  Bed bed(150, 55);
  DemSystem& sys = *bed.system;
  InitialStateParameters init;
  settle(sys, init);
  sys.drive_start = sys.time;
  sys.drive.on = true;
  sys.evaluate_forces({true, false});
  const double e0 = measure_energy(sys).total();
  const double d0 = sys.ledger.dissipated;
  sys.advance(static_cast<std::uint64_t>(0.5 * bed.shaking.period() / sys.dt()), {true, false});
  const auto e = measure_energy(sys);
  const double in = sys.ledger.wall_work, out = sys.ledger.dissipated - d0;
  // Lab frame: E(t) - E(0) = W_walls - D. Both sides are accumulated by first-order rules
  // (rectangle rule for the wall power, half-step velocities in the dashpots), so the
  // residual is O(dt) relative to the flows; 2 % of the energy passed through. (Over the
  // first half cycle the channel decelerates and turns, so the walls take energy out: in < 0.)
  const double residual = e.total() - e0 - in + out;
  EXPECT_GT(std::abs(in), 0.0);
  EXPECT_LT(std::abs(residual), 0.02 * (std::abs(in) + out));
}

} // namespace
} // namespace ratchet::dem
