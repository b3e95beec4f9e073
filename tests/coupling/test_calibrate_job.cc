// SPDX-License-Identifier: MIT
// `ratchet calibrate` end to end on a tiny scene: the periodic cell's runs, the closure table
// the continuum model then reads, the cache (a rerun runs nothing and writes the same table; a
// longer frequency list runs only the new points), and the short runs' case.
#include "continuum/closures.h"
#include "coupling/calibration/calibration_point.h"
#include "coupling/io/json.h"
#include "coupling/jobs/calibrate_job.h"
#include "tests/coupling/quiet_job.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <sstream>

namespace ratchet {
namespace {

namespace fs = std::filesystem;

/// A scene of 120 + 44 grains in 1 section and soft, coarse short runs: seconds per run. The
/// numbers mean nothing; the plumbing is what is tested.
std::vector<std::string> tiny_calibration(const fs::path& cache, const std::string& rpm) {
  return {"grains/small count=120",
          "grains/big count=44",
          "channel/sections=1",
          "integration/threads=1",
          "initial state/settle max time=10",
          "calibration/frequencies=" + rpm,
          "calibration/body forces=0.1",
          "calibration/normal stiffness=1e4",
          "calibration/steps per collision=20",
          "calibration/transient cycles=0.25",
          "calibration/window cycles=1",
          "calibration/max window cycles=2",
          "calibration/block cycles=0.5",
          "calibration/cache directory=" + cache.string()};
}

int calibrate(const std::vector<std::string>& overrides, const fs::path& out) {
  CalibrateJob job;
  return testing::run_job_quietly(job, overrides, out);
}

TEST(CalibrateJob, WritesATableTheContinuumReadsAndReusesItsCache) {
  const fs::path dir = fs::path(::testing::TempDir()) / "ratchet_calibrate_job";
  fs::remove_all(dir);
  const fs::path cache = dir / "cache";
  ASSERT_EQ(calibrate(tiny_calibration(cache, "105"), dir / "a"), 0);
  // One frequency, one magnitude: the unforced run and +-F on each layer, and the overburden
  // and thin cells' unforced run and +-F on the small layer (calibration/overburden fill and
  // thin fill, default 1.6 and 0.5).
  io::Json s = io::read_json((dir / "a" / "summary.json").string());
  EXPECT_EQ(s["runs"]["total"].get<int>(), 11);
  EXPECT_EQ(s["runs"]["cached"].get<int>(), 0);
  // A window of 1 cycle cannot meet 5 %, so the runs were extended once, to the cap: made
  // in this invocation, so "ran".
  EXPECT_EQ(s["runs"]["ran"].get<int>(), 11);
  EXPECT_NEAR(s["per_frequency"][0]["window_cycles"].get<double>(), 2.0, 1e-3);

  const auto table = continuum::ClosureTable::read_csv((dir / "a" / "closures.csv").string());
  const continuum::ClosureValues v = table.at(105, 60, {});
  EXPECT_GT(v.mobility_big, 0);
  EXPECT_GT(v.mobility_small, 0);
  EXPECT_GT(v.pressure_factor, 0);
  // The overburden rate refers to the scene's cell: 44 big grains, the overburden cell 70.
  std::istringstream calibration(testing::read_text(dir / "a" / "calibration.csv"));
  std::string header, row;
  std::getline(calibration, header);
  std::getline(calibration, row);
  auto cell = [&](const std::string& name) {
    std::istringstream h(header), r(row);
    std::string a, b;
    while (std::getline(h, a, ',') && std::getline(r, b, ','))
      if (a == name) return std::stod(b);
    ADD_FAILURE() << "calibration.csv has no column " << name;
    return 0.0;
  };
  EXPECT_EQ(v.overburden_reference_thickness, cell("cell_big_thickness"));
  EXPECT_NEAR(cell("overburden_big_thickness") / cell("cell_big_thickness"), 70.0 / 44, 1e-9);
  // The table holds calibration.csv's rate, or 0 where that is undetermined (NaN).
  const double rate = cell("small_overburden_rate");
  EXPECT_EQ(v.small_overburden_rate, std::isnan(rate) ? 0.0 : rate);
  // The thin cell: 22 big grains; the pushes' slopes in the table are calibration.csv's, or 0
  // where undetermined, on both sides of h_ref.
  EXPECT_NEAR(cell("thin_cell_big_thickness") / cell("cell_big_thickness"), 22.0 / 44, 1e-9);
  const std::pair<const char*, double> slopes[] = {
      {"wall_force_big_slope_thin", v.wall_force_big_slope_thin},
      {"wall_force_small_slope_thin", v.wall_force_small_slope_thin},
      {"wall_force_big_slope_thick", v.wall_force_big_slope_thick},
      {"wall_force_small_slope_thick", v.wall_force_small_slope_thick}};
  for (const auto& [name, in_table] : slopes) {
    const double slope = cell(name);
    EXPECT_EQ(in_table, std::isnan(slope) ? 0.0 : slope) << name;
  }
  EXPECT_THROW(table.at(110, 60, {}), std::invalid_argument); // outside: an error, not a guess

  // The same calibration again: everything from the cache, the same table byte for byte.
  ASSERT_EQ(calibrate(tiny_calibration(cache, "105"), dir / "b"), 0);
  s = io::read_json((dir / "b" / "summary.json").string());
  EXPECT_EQ(s["runs"]["cached"].get<int>(), 11);
  EXPECT_EQ(testing::read_text(dir / "a" / "closures.csv"),
            testing::read_text(dir / "b" / "closures.csv"));
  // A longer list: only the new frequency's runs are made.
  ASSERT_EQ(calibrate(tiny_calibration(cache, "100, 105"), dir / "c"), 0);
  s = io::read_json((dir / "c" / "summary.json").string());
  EXPECT_EQ(s["runs"]["cached"].get<int>(), 11);
  EXPECT_EQ(s["runs"]["ran"].get<int>(), 11);
  const std::string c = testing::read_text(dir / "c" / "closures.csv"),
                    a = testing::read_text(dir / "a" / "closures.csv");
  EXPECT_NE(c.find(a.substr(a.find("\n105,"))), std::string::npos) << "the 105 rpm row changed";

  // A window of their own for the overburden and thin cells: their 6 runs continue to 3
  // cycles of averaging, the scene's 5 stay at the round's 2 and come from the cache.
  auto longer = tiny_calibration(cache, "105");
  longer.push_back("calibration/cell window cycles=3");
  ASSERT_EQ(calibrate(longer, dir / "d"), 0);
  s = io::read_json((dir / "d" / "summary.json").string());
  EXPECT_EQ(s["runs"]["cached"].get<int>(), 5);
  EXPECT_EQ(s["runs"]["extended"].get<int>(), 6);
  std::istringstream runs(testing::read_text(dir / "d" / "runs.csv"));
  std::string line;
  std::getline(runs, header);
  int cell_runs = 0;
  while (std::getline(runs, line)) {
    std::istringstream h(header), r(line);
    std::string name, value;
    double fill = 0, from = 0, to = 0, within = NAN;
    while (std::getline(h, name, ',') && std::getline(r, value, ',')) {
      if (name == "big_fill") fill = std::stod(value);
      if (name == "from_cycle") from = std::stod(value);
      if (name == "to_cycle") to = std::stod(value);
      if (name == "within_sections") within = std::stod(value);
    }
    EXPECT_NEAR(to - from, fill == 1 ? 2.0 : 3.0, 1e-3) << line; // to a time step, as above
    // Every run ends at its window, so its snapshot is there; each species' offset from a
    // section's centre lies within +-L_s/2, so their difference within +-L_s (the default
    // scene's 12.5575 d_s).
    EXPECT_TRUE(std::isfinite(within)) << line;
    EXPECT_LT(std::abs(within), 12.5575) << line;
    cell_runs += fill != 1;
  }
  EXPECT_EQ(cell_runs, 6);
}

TEST(CalibrationPoint, TheShortRunIsTheScenesPeriodicCellAtTheScenesFill) {
  const ParameterValues scene{{"channel/sections", "4"},      {"channel/sidewall file", ""},
                              {"grains/small count", "1000"}, {"grains/big count", "365"},
                              {"shaking/frequency", "105"},   {"calibration/sections", "1"}};
  CalibrationParameters c;
  const auto o = point_overrides(scene, c, {90, 0.05, 0}, 10);
  auto last = [&](const std::string& name) {
    std::string v;
    for (const auto& s : o)
      if (s.rfind(name + "=", 0) == 0) v = s.substr(name.size() + 1);
    return v;
  };
  EXPECT_EQ(last("channel/periodic"), "true");
  EXPECT_EQ(last("channel/sections"), "1");
  EXPECT_EQ(last("grains/small count"), "250"); // a quarter of the channel
  EXPECT_EQ(last("grains/big count"), "91");    // 365 / 4 = 91.25
  EXPECT_EQ(last("shaking/frequency"), "90");
  EXPECT_EQ(last("shaking/big axial body force"), "0.050000000000000003");
  EXPECT_EQ(last("initial state/source"), "layered");
  EXPECT_EQ(last("run/cycles"), "10");
  EXPECT_EQ(last("calibration/sections"), ""); // not a DEM parameter
  // The overburden cell: only the big count changes, 365 x 1.6 / 4 = 146.
  const auto thick = point_overrides(scene, c, {90, 0, 0.1, 1.6}, 10);
  std::vector<std::string> differ;
  for (std::size_t k = 0; k < o.size(); ++k)
    if (o[k] != thick[k]) differ.push_back(thick[k]);
  EXPECT_EQ(differ,
            (std::vector<std::string>{"grains/big count=146", "shaking/big axial body force=0",
                                      "shaking/small axial body force=0.10000000000000001"}));
  ParameterValues walls = scene;
  walls["channel/sidewall file"] = "walls.txt";
  EXPECT_THROW(point_overrides(walls, c, {90, 0, 0}, 10), ParameterError);
}

} // namespace
} // namespace ratchet
