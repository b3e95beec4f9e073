// SPDX-License-Identifier: MIT
// `ratchet continuum`: bad input gets one clear error line and exit code 2 with no output
// folder; a run writes every output it promises; a sweep names the best frequency.
#include "continuum_job.h"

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
  const int code = run_continuum_job(o);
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
}

TEST(ContinuumJob, OneFrequencyWritesEveryOutput) {
  const Outcome o = run({}, "single");
  ASSERT_EQ(o.code, 0) << o.err;
  for (const char* f : {"parameters.prm", "summary.json", "time_series.csv", "profile.csv",
                        "fields.pvd", "fields_00000.vtu"})
    EXPECT_TRUE(fs::exists(o.dir / f)) << f;
  const std::string summary = read(o.dir / "summary.json");
  for (const char* key : {"\"segregation_index\"", "\"scaled_shift\"", "\"pressure_gradient\"",
                          "\"kappa\"", "\"time_to_steady\"", "\"max_volume_error_small\""})
    EXPECT_NE(summary.find(key), std::string::npos) << key;
  // The time series has a row per output (every 500 up to 3000: 7 rows) after two header lines.
  const std::string series = read(o.dir / "time_series.csv");
  EXPECT_EQ(std::count(series.begin(), series.end(), '\n'), 2 + 7);
}

TEST(ContinuumJob, SweepReportsTheBestFrequency) {
  const Outcome o = run({"sweep/frequencies=90, 100, 110", "output/fields=false"}, "sweep");
  ASSERT_EQ(o.code, 0) << o.err;
  const std::string csv = read(o.dir / "sweep.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);
  for (const char* sub : {"N90", "N100", "N110"})
    EXPECT_TRUE(fs::exists(o.dir / sub / "summary.json")) << sub;
  EXPECT_NE(read(o.dir / "summary.json").find("\"best_frequency_rpm\""), std::string::npos);
}

} // namespace
} // namespace ratchet
