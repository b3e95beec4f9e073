// SPDX-License-Identifier: MIT
// Regression tier: small DEM and continuum cases run through their jobs, their summary.json and
// time_series.csv compared with the references stored beside this file. The tolerances are the
// width of a change that means something, not of round-off:
// - continuum: relative 1e-7. Round-off (another compiler, a reordered LU) changes the adaptive
//   step sequence and moves sigma_s by about 1e-9; any change to the model or its numerics moves
//   it by about the integrator's tolerance (rtol 1e-6) or more.
// - DEM: relative 1e-6 on a loose bed falling for 0.02 cycles (few contacts, so round-off of the
//   SIMD and scalar kernels is not amplified by collisions far beyond 1e-12), absolute 1e-9 for
//   values near zero.
// Timings, versions and thread counts are not compared.
#include "coupling/io/json.h"
#include "coupling/jobs/continuum_job.h"
#include "coupling/jobs/dem_job.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <set>
#include <sstream>

namespace ratchet {
namespace {

namespace fs = std::filesystem;

struct RegressionCase {
  std::string name, command;
  std::vector<std::string> overrides;
  std::vector<std::string> files; ///< .json compared key by key, .csv cell by cell
  double rtol, atol;
};

void PrintTo(const RegressionCase& c, std::ostream* os) {
  *os << c.name;
}

const fs::path references = fs::path(RATCHET_SOURCE_DIR) / "tests" / "regression";
/// Keys and columns that are timings or describe the build, not the results.
const std::set<std::string> not_compared{"wall_seconds", "stage_seconds", "ratchet_version",
                                         "particle_steps_per_second", "threads"};

void compare(const io::Json& got, const io::Json& want, const RegressionCase& c,
             const std::string& where) {
  if (want.is_object()) {
    ASSERT_TRUE(got.is_object()) << where;
    for (const auto& [key, value] : want.items()) {
      if (not_compared.count(key)) continue;
      ASSERT_TRUE(got.contains(key)) << where << "/" << key << " missing";
      compare(got[key], value, c, where + "/" + key);
    }
    EXPECT_EQ(got.size(), want.size()) << where << ": keys added or removed";
  } else if (want.is_number_float() || (want.is_number() && got.is_number_float())) {
    const double a = got.get<double>(), b = want.get<double>();
    EXPECT_NEAR(a, b, c.atol + c.rtol * std::abs(b)) << c.name << where;
  } else {
    EXPECT_EQ(got, want) << c.name << where;
  }
}

std::vector<std::vector<std::string>> read_csv(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

void compare_series(const fs::path& got, const fs::path& want, const RegressionCase& c) {
  const auto a = read_csv(got), b = read_csv(want);
  ASSERT_EQ(a.size(), b.size()) << c.name << ": rows of the time series";
  for (std::size_t r = 0; r < b.size(); ++r) {
    ASSERT_EQ(a[r].size(), b[r].size()) << c.name << ": row " << r;
    for (std::size_t k = 0; k < b[r].size(); ++k) {
      if (r == 0) {
        EXPECT_EQ(a[r][k], b[r][k]) << c.name << ": header";
        continue;
      }
      if (not_compared.count(b[0][k])) continue;
      const double x = std::stod(a[r][k]), y = std::stod(b[r][k]);
      if (std::isnan(y)) {
        EXPECT_TRUE(std::isnan(x)) << c.name << ": row " << r << " column " << b[0][k];
        continue;
      }
      EXPECT_NEAR(x, y, c.atol + c.rtol * std::abs(y))
          << c.name << ": row " << r << " column " << b[0][k];
    }
  }
}

class Regression : public ::testing::TestWithParam<RegressionCase> {};

TEST_P(Regression, MatchesTheStoredReference) {
  const RegressionCase& c = GetParam();
  const fs::path out = fs::path(::testing::TempDir()) / ("ratchet_regression_" + c.name);
  fs::remove_all(out);
  JobOptions o;
  o.overrides = c.overrides;
  o.output_dir = out.string();
  o.quiet = true;
  std::unique_ptr<Job> job;
  if (c.command == "dem")
    job = std::make_unique<DemJob>();
  else
    job = std::make_unique<ContinuumJob>();
  ::testing::internal::CaptureStdout();
  const int code = run_job(*job, o);
  ::testing::internal::GetCapturedStdout();
  ASSERT_EQ(code, 0);
  const fs::path ref = references / c.name;
  if (std::getenv("RATCHET_REGENERATE_REFERENCES")) {
    fs::create_directories(ref);
    for (const std::string& f : c.files) {
      fs::create_directories((ref / f).parent_path());
      fs::copy_file(out / f, ref / f, fs::copy_options::overwrite_existing);
    }
    GTEST_SKIP() << "references of " << c.name << " rewritten";
  }
  for (const std::string& f : c.files) {
    ASSERT_TRUE(fs::exists(ref / f)) << ref / f << ": no reference, run regenerate.sh";
    if (fs::path(f).extension() == ".json")
      compare(io::read_json((out / f).string()), io::read_json((ref / f).string()), c, f);
    else
      compare_series(out / f, ref / f, c);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, Regression,
    ::testing::Values(RegressionCase{"dem_falling_bed",
                                     "dem",
                                     {"channel/sections=1", "grains/small count=60",
                                      "grains/big count=20", "initial state/settle=false",
                                      "run/cycles=0.02", "diagnostics/samples per cycle=200",
                                      "diagnostics/energy=true", "diagnostics/pressure=true",
                                      "integration/threads=1", "output/snapshots=false",
                                      "run/checkpoint interval=0"},
                                     {"summary.json", "time_series.csv", "pressure_profile.csv"},
                                     1e-6,
                                     1e-9},
                      RegressionCase{"continuum_default",
                                     "continuum",
                                     {"output/fields=false"},
                                     {"summary.json", "time_series.csv", "profile.csv"},
                                     1e-7,
                                     1e-12},
                      RegressionCase{"continuum_width_resolved_sweep",
                                     "continuum",
                                     {"model/geometry=width resolved", "sweep/frequencies=95, 115",
                                      "time/end time=20000", "output/fields=false"},
                                     {"summary.json", "sweep.csv", "N95/summary.json",
                                      "N115/summary.json", "N115/time_series.csv"},
                                     1e-7,
                                     1e-12}),
    [](const ::testing::TestParamInfo<RegressionCase>& info) { return info.param.name; });

} // namespace
} // namespace ratchet
