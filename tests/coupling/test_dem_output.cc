// SPDX-License-Identifier: MIT
// What `ratchet dem` writes is consistent with itself: summary.json parses and agrees with the
// time series it summarises, the CSV has one row per sample, and every XDMF step points at a
// snapshot that exists, holds every grain and carries the step's time.
#include "coupling/io/hdf5_output.h"
#include "coupling/io/json.h"
#include "coupling/jobs/dem_job.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <regex>
#include <sstream>

namespace ratchet {
namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(DemOutput, SummarySeriesAndSnapshotsAgree) {
  const fs::path dir = fs::path(::testing::TempDir()) / "ratchet_dem_output";
  fs::remove_all(dir);
  DemJob job;
  JobOptions o;
  o.overrides = {"channel/sections=1",
                 "grains/small count=60",
                 "grains/big count=20",
                 "initial state/settle max time=2",
                 "run/cycles=0.02",
                 "run/snapshot interval=0.005",
                 "diagnostics/samples per cycle=400",
                 "diagnostics/average from cycle=0.01",
                 "integration/threads=1"};
  o.output_dir = dir.string();
  o.quiet = true;
  ::testing::internal::CaptureStdout();
  ASSERT_EQ(run_job(job, o), 0);
  ::testing::internal::GetCapturedStdout();

  const io::Json s = io::read_json((dir / "summary.json").string());
  EXPECT_EQ(s["status"], "completed");
  const std::size_t grains = s["grains"]["total"];
  EXPECT_EQ(grains,
            s["grains"]["small"].get<std::size_t>() + s["grains"]["big"].get<std::size_t>());
  EXPECT_EQ(grains, 80u);
  // The run takes a whole number of steps: cycles are 0.02 to within half a step.
  const double dt = s["dt"], cycle_steps = 2 * M_PI / (s["omega"].get<double>() * dt);
  EXPECT_NEAR(s["cycles"].get<double>(), 0.02, 0.5 / cycle_steps);

  // The CSV: a header naming time, cycle and every column summarised; a row per sample: the
  // start row, one every round(cycle_steps / 400) steps, and the last step if it falls between.
  std::istringstream csv(read(dir / "time_series.csv"));
  std::string line;
  std::getline(csv, line);
  std::vector<std::string> columns;
  for (std::stringstream h(line); std::getline(h, line, ',');) columns.push_back(line);
  ASSERT_GE(columns.size(), 3u);
  EXPECT_EQ(columns[0], "time");
  EXPECT_EQ(columns[1], "cycle");
  EXPECT_EQ(s["final"].size(), columns.size() - 2);
  std::vector<std::vector<double>> rows;
  while (std::getline(csv, line)) {
    std::vector<double> row;
    for (std::stringstream r(line); std::getline(r, line, ',');) row.push_back(std::stod(line));
    ASSERT_EQ(row.size(), columns.size());
    rows.push_back(row);
  }
  const long total = s["shaking_steps"], every = std::lround(cycle_steps / 400);
  ASSERT_EQ(static_cast<long>(rows.size()), 1 + total / every + (total % every != 0));
  // final = last row; window_mean(sigma_s) = mean over the rows with cycle in [0.01, 0.02].
  const int sigma = 2;
  ASSERT_EQ(columns[sigma], "sigma_s");
  // Tolerance: the CSV holds 10 significant digits of each value.
  EXPECT_NEAR(s["final"]["sigma_s"].get<double>(), rows.back()[sigma], 1e-9);
  double sum = 0;
  int n = 0;
  for (const auto& r : rows)
    if (r[1] >= 0.01 - 1e-9) sum += r[sigma], ++n;
  EXPECT_NEAR(s["window_mean"]["sigma_s"].get<double>(), sum / n, 1e-9);

  // XDMF: a step per snapshot (start, 3 intervals, final), times strictly increasing, each file
  // present with every grain and the same time.
  const std::string xdmf = read(dir / "particles.xdmf");
  const std::regex step("<Time Value=\"([^\"]+)\"/>\\s*<Topology TopologyType=\"Polyvertex\" "
                        "NumberOfElements=\"(\\d+)\"[^>]*><DataItem[^>]*>([^:<]+):");
  double last = -1;
  int steps = 0;
  for (auto it = std::sregex_iterator(xdmf.begin(), xdmf.end(), step); it != std::sregex_iterator();
       ++it, ++steps) {
    const double t = std::stod((*it)[1]);
    EXPECT_GT(t, last) << "two XDMF steps at one time";
    last = t;
    EXPECT_EQ(std::stoul((*it)[2]), grains);
    const fs::path h5 = dir / (*it)[3].str();
    ASSERT_TRUE(fs::exists(h5)) << h5;
    EXPECT_EQ(io::read_snapshot_size(h5.string()), grains);
    EXPECT_EQ(io::read_snapshot_time(h5.string()), t); // XDMF times carry every digit
  }
  EXPECT_EQ(steps, 5);
}

} // namespace
} // namespace ratchet
