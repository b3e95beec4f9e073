// SPDX-License-Identifier: MIT
// The run's diagnostics are plugins: the parameters choose the paper's ones, a registered
// estimator gets its columns after them and is sampled at every row, and the forces a
// diagnostic needs are evaluated for it. Undefined values are NaN and do not stop a run.
#include "dem/initial_state.h"
#include "dem/run.h"
#include "tests/dem/test_support.h"

#include <cmath>
#include <gtest/gtest.h>

namespace ratchet::dem {
namespace {

/// Records the time and the elastic energy it is shown; needs the energy sums.
class Probe : public RunDiagnostic {
public:
  std::vector<std::string> columns(const DemSystem&) const override {
    return {"probe_time", "probe_elastic_energy"};
  }
  ForceFlags needs() const override { return {true, false}; }
  void start(DemSystem&, RunState&) override { ++starts; }
  void sample(DemSystem& system, RunState&, bool, std::vector<double>& row) override {
    row.push_back(system.time);
    row.push_back(system.elastic_energy());
  }
  int starts = 0;
};

TEST(RunDiagnostics, ParametersChooseThePapersDiagnosticsAndHealthIsAlwaysThere) {
  DiagnosticsParameters p;
  p.segregation = false, p.layerwise = false, p.pressure = false, p.energy = false;
  EXPECT_EQ(make_diagnostics(p).size(), 1u); // health
  p.segregation = p.layerwise = p.pressure = p.energy = true;
  EXPECT_EQ(make_diagnostics(p).size(), 6u); // pressure brings K (earth pressure) too
}

TEST(RunDiagnostics, ARegisteredEstimatorIsSampledAtEveryRow) {
  testing::Scene s;
  s.channel.sections = 1;
  s.species.small_count = 80, s.species.big_count = 30;
  s.integration.threads = 1;
  s.build();
  InitialStateParameters initial;
  initial.settle_max_time = 10;
  insert_random(*s.system, s.species, initial);
  s.system->prepare();
  settle(*s.system, initial);
  RunParameters run;
  run.cycles = 0.01, run.snapshot_interval = 0, run.checkpoint_interval = 0;
  run.progress_interval = 1e9;
  DiagnosticsParameters diag;
  diag.samples_per_cycle = 400;
  diag.energy = false; // only the probe asks for the energy sums
  RunObserver none;
  ShakingRun shaking(*s.system, run, diag, none);
  auto probe = std::make_unique<Probe>();
  Probe& seen = *probe;
  shaking.add_diagnostic(std::move(probe));
  shaking.start();
  shaking.run();
  EXPECT_EQ(seen.starts, 1);
  const TimeSeries& series = shaking.state().series;
  const int t = series.column("probe_time"), n = series.column("probe_elastic_energy");
  ASSERT_EQ(t, static_cast<int>(series.columns.size()) - 2) << "the probe's columns come last";
  ASSERT_EQ(n, t + 1);
  ASSERT_GE(series.rows.size(), 4u); // 0.01 cycles at 400 a cycle: the start row and 4 samples
  for (const auto& row : series.rows) {
    ASSERT_EQ(row.size(), series.columns.size());
    EXPECT_EQ(row[t], row[series.column("time")]);
    // A bed at rest on the base has compressed contacts: 1/2 k delta^2 > 0 is summed only
    // when some diagnostic asks for the energy sums, here the probe alone.
    ASSERT_GT(row[series.column("contacts")], 0);
    EXPECT_GT(row[n], 0);
  }
}

TEST(RunDiagnostics, UndefinedPressureGradientIsNaNAndTheRunGoesOn) {
  // One trapezium: one section mean, so P', its scaled value and kappa are undefined in every
  // row (NaN, null in summary.json), while the section's mean pressure is defined; the window mean
  // of a column without a finite value is NaN, and the run finishes normally.
  testing::Scene s;
  s.channel.sections = 1;
  s.species.small_count = 80, s.species.big_count = 30;
  s.integration.threads = 1;
  s.build();
  InitialStateParameters initial;
  initial.settle_max_time = 10;
  insert_random(*s.system, s.species, initial);
  s.system->prepare();
  settle(*s.system, initial);
  RunParameters run;
  run.cycles = 0.01, run.snapshot_interval = 0, run.checkpoint_interval = 0;
  run.progress_interval = 1e9;
  DiagnosticsParameters diag;
  diag.samples_per_cycle = 400;
  diag.pressure = true;
  RunObserver none;
  ShakingRun shaking(*s.system, run, diag, none);
  shaking.start();
  shaking.run();
  const TimeSeries& series = shaking.state().series;
  ASSERT_GE(series.rows.size(), 4u);
  const int section = series.column("pressure_section_0");
  ASSERT_GE(section, 0);
  EXPECT_EQ(series.column("pressure_section_1"), -1);
  for (const char* name : {"pressure_gradient", "scaled_pressure_gradient", "kappa"}) {
    SCOPED_TRACE(name);
    const int c = series.column(name);
    ASSERT_GE(c, 0);
    for (const auto& row : series.rows) EXPECT_TRUE(std::isnan(row[c])) << row[c];
    EXPECT_TRUE(std::isnan(series.window_mean(name, 0, 1)));
  }
  for (const auto& row : series.rows) EXPECT_TRUE(std::isfinite(row[section]));
}

// Transport in a periodic channel: grains moved by hand, 0.3 L_t a sample (below the L_t/2 the
// unwrapping needs), wrap through the ends as the broad search wraps them. Known answers: the
// small grains all move +v per sample, so their mean shift is k v and their spread 0; the big
// grains move +v and -v, mean 0 and variance (k v)^2. Exact up to the round-off of adding and
// wrapping numbers of size L_t: tolerance 1e-12 L_t per sample.
TEST(RunDiagnostics, AxialTransportUnwrapsAPeriodicChannel) {
  testing::Scene s;
  s.channel.periodic = true;
  s.integration.threads = 1;
  s.build_box(40, 40, 100);
  DemSystem& sys = *s.system;
  const double L = s.geometry->length();
  GrainStore& g = sys.grains();
  g.add(s.species, small, 0, 5, 3), g.add(s.species, small, 0, 25, 3);
  g.add(s.species, big, 8, 10, 3), g.add(s.species, big, -8, 30, 3);
  DiagnosticsParameters p;
  p.segregation = false, p.transport = true;
  auto diagnostics = make_diagnostics(p);
  auto& transport = *diagnostics.front();
  ASSERT_EQ(transport.columns(sys).size(), 4u);
  RunState state;
  transport.start(sys, state);
  const double v = 0.3 * L;
  for (int k = 1; k <= 7; ++k) {
    for (std::size_t i = 0; i < g.size(); ++i) {
      const double step = g.species[i] == small || g.x[i] > 0 ? v : -v;
      g.y[i] = s.geometry->wrap(g.y[i] + step);
    }
    std::vector<double> row;
    transport.sample(sys, state, true, row);
    const double tol = 1e-12 * L * k;
    EXPECT_NEAR(row[0], k * v, tol) << "small mean shift, sample " << k;
    EXPECT_NEAR(row[1], 0.0, tol) << "big mean shift";
    EXPECT_NEAR(row[2], 0.0, tol * L) << "small spread";
    EXPECT_NEAR(row[3], (k * v) * (k * v), 2 * tol * k * v) << "big spread";
  }
}

} // namespace
} // namespace ratchet::dem
