// SPDX-License-Identifier: MIT
// `ratchet continuum`: bad input gets one clear error line and exit code 2 with no output
// folder; a run writes every output it promises; a sweep names the best frequency.
#include "coupling/continuum_case.h"
#include "coupling/io/json.h"
#include "coupling/io/parameter_file.h"
#include "coupling/jobs/continuum_job.h"

#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <sstream>
#include <string>

namespace ratchet {
namespace {

namespace fs = std::filesystem;

struct Outcome {
  int code;
  std::string err;
  fs::path dir;
};

Outcome run(std::vector<std::string> overrides, const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("ratchet_continuum_" + name);
  fs::remove_all(dir);
  JobOptions o;
  o.overrides = std::move(overrides);
  o.overrides.push_back("time/end time=3000"); // short: the tests check plumbing, not physics
  o.output_dir = dir.string();
  o.quiet = true;
  ::testing::internal::CaptureStderr();
  ::testing::internal::CaptureStdout();
  ContinuumJob job;
  const int code = run_job(job, o);
  ::testing::internal::GetCapturedStdout();
  return {code, ::testing::internal::GetCapturedStderr(), dir};
}

void expect_clear_error(const Outcome& o, std::initializer_list<const char*> words) {
  EXPECT_EQ(o.code, 2);
  EXPECT_FALSE(fs::exists(o.dir)) << "an output folder was left behind";
  EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
  for (const char* w : words)
    EXPECT_NE(o.err.find(w), std::string::npos) << "'" << w << "' missing in: " << o.err;
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(ContinuumJob, BadInputIsRejectedClearly) {
  expect_clear_error(run({"closures/pressure factor=1.2"}, "r"),
                     {"closures/pressure factor", "1.2", "ill-posed"});
  expect_clear_error(run({"channel/periodic=true"}, "periodic"), {"channel/periodic"});
  expect_clear_error(run({"closures/source=table", "closures/table file=/no/table.csv"}, "table"),
                     {"/no/table.csv"});
  expect_clear_error(run({"model/cells per section=0"}, "cells"), {"model/cells per section", "0"});
  expect_clear_error(run({"sweep/frequencies=90, x"}, "sweep"), {"sweep/frequencies", "x"});
  expect_clear_error(run({"sweep/frequencies=100, 90"}, "unsorted"),
                     {"sweep/frequencies", "100, 90", "increase strictly"});
  expect_clear_error(run({"model/refinements=13"}, "refine"), {"model/refinements", "13"});
  // K_s not given (0) is K = 1, below the given K_b: the message gives both.
  expect_clear_error(
      run({"closures/earth pressure big=1.2"}, "per_layer"),
      {"model/earth pressure", "earth pressure small = 0 (that is, K = 1)", "big = 1.2 "});
  expect_clear_error(
      run({"model/earth pressure=per layer", "closures/earth pressure big=2",
           "closures/earth pressure small=1"},
          "per_layer_inverted"),
      {"model/earth pressure", "earth pressure small = 1 ", "big = 2 ", "K_s >= K_b"});
  // 100000 cells x 2 sections (the default experiment) x 2^4 = 3.2 million > 2 million.
  expect_clear_error(run({"model/cells per section=100000", "model/refinements=4"}, "huge"),
                     {"model/refinements", "3200000", "2000000"});
}

// With the common K the per-layer K are not used: values that `per layer` refuses run.
TEST(ContinuumJob, TheCommonEarthPressureIgnoresThePerLayerOnes) {
  const Outcome o = run({"model/earth pressure=common", "closures/earth pressure big=2",
                         "closures/earth pressure small=1"},
                        "common_ignores");
  EXPECT_EQ(o.code, 0) << o.err;
}

// Each layer's K defaults to K: per layer (the default) without them is the common model, the
// same run to the last digit; with them it is another run.
TEST(ContinuumJob, PerLayerWithoutEachLayersKIsTheCommonModel) {
  const Outcome per_layer = run({}, "per_layer_default"),
                common = run({"model/earth pressure=common"}, "common_default"),
                own = run({"closures/earth pressure small=1.5"}, "per_layer_own");
  ASSERT_EQ(per_layer.code, 0) << per_layer.err;
  ASSERT_EQ(common.code, 0) << common.err;
  ASSERT_EQ(own.code, 0) << own.err;
  const std::string series = read(per_layer.dir / "time_series.csv");
  EXPECT_FALSE(series.empty());
  EXPECT_EQ(series, read(common.dir / "time_series.csv"));
  EXPECT_NE(read(own.dir / "time_series.csv"), series);
}

TEST(ContinuumJob, OneFrequencyWritesEveryOutput) {
  const Outcome o = run({}, "single");
  ASSERT_EQ(o.code, 0) << o.err;
  for (const char* f : {"parameters.prm", "summary.json", "time_series.csv", "profile.csv",
                        "fields.pvd", "fields_00000.vtu"})
    EXPECT_TRUE(fs::exists(o.dir / f)) << f;
  const io::Json summary = io::read_json((o.dir / "summary.json").string());
  EXPECT_EQ(summary["status"], "completed");
  EXPECT_EQ(summary["invariants"]["all_hold"], true);
  EXPECT_TRUE(summary["invariants"]["broken"].is_array() &&
              summary["invariants"]["broken"].empty());
  // sigma_s is bounded by +-1 (both centroids inside [0, L_t]); psi = 2.5, 5, 10, 15 by default.
  EXPECT_LE(std::abs(summary["segregation_index"].get<double>()), 1.0);
  EXPECT_EQ(summary["scaled_shift"].size(), 4u);
  for (const char* key : {"pressure_gradient", "kappa", "time_to_steady", "steps"})
    EXPECT_TRUE(summary.contains(key)) << key;
  // The time series has a row per output (every 500 up to 3000: 7 rows) after two header lines.
  const std::string series = read(o.dir / "time_series.csv");
  EXPECT_EQ(std::count(series.begin(), series.end(), '\n'), 2 + 7);
}

TEST(ContinuumJob, RefinementsHalveEveryCell) {
  const Outcome o = run({"channel/sections=5", "model/cells per section=3", "model/refinements=2",
                         "output/fields=false"},
                        "refinements");
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(io::read_json((o.dir / "summary.json").string())["cells"], 3 * 5 * 4);
}

TEST(ContinuumJob, SweepReportsTheBestFrequency) {
  const Outcome o = run({"sweep/frequencies=90, 100, 110", "output/fields=false"}, "sweep");
  ASSERT_EQ(o.code, 0) << o.err;
  const std::string csv = read(o.dir / "sweep.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);
  // The best N is the argmax of sigma_s over the frequencies' own summaries.
  double best_rpm = 0, best_sigma = -2;
  for (double rpm : {90, 100, 110}) {
    const io::Json one = io::read_json(
        (o.dir / ("N" + std::to_string(static_cast<int>(rpm))) / "summary.json").string());
    EXPECT_EQ(one["frequency_rpm"], rpm);
    if (one["segregation_index"].get<double>() > best_sigma)
      best_sigma = one["segregation_index"], best_rpm = rpm;
  }
  const io::Json sweep = io::read_json((o.dir / "summary.json").string());
  EXPECT_EQ(sweep["best_frequency_rpm"], best_rpm);
  EXPECT_EQ(sweep["best_segregation_index"], best_sigma);
  EXPECT_EQ(sweep["frequencies"], 3);
}

/// The width-resolved channel of a case (layout etc. as overrides), prepared.
continuum::ChannelProfile width_resolved(std::vector<std::string> overrides) {
  io::ParameterFile file;
  ContinuumCase c;
  c.declare(file);
  overrides.push_back("model/geometry=width resolved");
  for (const auto& o : overrides) file.apply_override(o);
  c.prepare("");
  return c.profile();
}

// The push acts where the sidewalls slant, in proportion to W' (continuum_case.cc), with mean
// 1. On the paper's channels every stretch widens alike, so g = 1 to round-off; on a polyline
// with a straight stretch g = 0 there and L / (slanted length) elsewhere, exactly (W is linear
// between vertices); walls that do not widen the channel on balance are rejected.
TEST(ContinuumCase, WallPushActsOnTheSlantedSidewalls) {
  for (const char* layout : {"regular", "staggered"}) {
    const continuum::ChannelProfile p = width_resolved({std::string("channel/layout=") + layout});
    for (int k = 1; k < 200; ++k) {
      const double y = p.length * (k + 0.37) / 201;
      EXPECT_NEAR(p.push_weight(y), 1.0, 1e-9) << layout << " at y = " << y;
    }
  }
  const fs::path walls = fs::path(::testing::TempDir()) / "ratchet_half_straight.txt";
  std::ofstream(walls) << "left -2 0\nleft -5 10\nleft -5 20\nright 2 0\nright 5 10\nright 5 20\n";
  const continuum::ChannelProfile p =
      width_resolved({"channel/layout=polyline file", "channel/sidewall file=" + walls.string(),
                      "channel/sections=2"});
  EXPECT_NEAR(p.push_weight(3.0), 2.0, 1e-12);  // slanted half: L / (L/2)
  EXPECT_NEAR(p.push_weight(15.0), 0.0, 1e-12); // straight half: no push
  std::ofstream(walls) << "left -2 0\nleft -2 20\nright 2 0\nright 2 20\n";
  try {
    width_resolved({"channel/layout=polyline file", "channel/sidewall file=" + walls.string(),
                    "channel/sections=2"});
    ADD_FAILURE() << "a straight channel was accepted";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("model/geometry"), std::string::npos) << e.what();
  }
}

} // namespace
} // namespace ratchet
