// SPDX-License-Identifier: MIT
// `ratchet verify`: the seeds' statistics and the final sigma_s of a run, and the job on a
// small scene: the DEM mean is that of its runs, a rerun finds every run in the cache and
// gives the same table, and a table without its calibration's scene is a parameter error.
#include "coupling/io/json.h"
#include "coupling/jobs/verify_job.h"
#include "coupling/verification/verification.h"
#include "tests/coupling/calibration_folder.h"
#include "tests/coupling/quiet_job.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <sstream>

namespace ratchet {
namespace {

namespace fs = std::filesystem;

TEST(Verification, SeedStatisticsAndTheFinalSigmaAreTheirDefinitions) {
  // Mean 2, sample variance ((1)^2 + 0 + (1)^2) / 2 = 1, error 1/sqrt(3): exact.
  const SeedStatistics s = seed_statistics({1.0, 2.0, 3.0});
  EXPECT_DOUBLE_EQ(s.mean, 2.0);
  EXPECT_DOUBLE_EQ(s.sd, 1.0);
  EXPECT_DOUBLE_EQ(s.error, 1.0 / std::sqrt(3.0));
  EXPECT_EQ(s.seeds, 3);
  EXPECT_TRUE(std::isnan(seed_statistics({0.4}).error));
  // sigma_s = cycle: the mean over the last cycle before 10 is the mean of 9.0, 9.5 and 10.
  dem::TimeSeries t;
  t.columns = {"cycle", "sigma_s"};
  for (double c = 0; c <= 10.01; c += 0.5) t.rows.push_back({c, c});
  EXPECT_NEAR(final_segregation(t, 10, 1), 9.5, 1e-12);
  EXPECT_THROW(final_segregation(t, 30, 1), std::runtime_error);
}

int verify(const std::vector<std::string>& overrides, const fs::path& out) {
  VerifyJob job;
  return testing::run_job_quietly(job, overrides, out);
}

// A scene of 40 + 15 grains, one cycle per run, 2 frequencies x 2 seeds: a few seconds.
TEST(VerifyJob, ComparesTheModelWithFullRunsAndFindsThemAgain) {
  const fs::path dir = fs::path(::testing::TempDir()) / "ratchet_verify_job";
  fs::remove_all(dir);
  const fs::path table = testing::write_calibration(dir / "calibration");
  const std::vector<std::string> scene{"grains/small count=40", "grains/big count=15"};
  {
    std::ofstream prm(dir / "calibration" / "parameters.prm");
    prm << "subsection grains\n  set small count = 40\n  set big count = 15\nend\n";
  }
  std::vector<std::string> o = scene;
  for (const std::string& s :
       std::vector<std::string>{"closures/source=table", "closures/table file=" + table.string(),
                                "prediction/resamples=0", "prediction/observation cycles=1",
                                "time/end time=20000", "sweep/frequencies=100, 110",
                                "verification/seeds=2", "verification/averaging cycles=0.25",
                                "verification/cache directory=" + (dir / "cache").string()})
    o.push_back(s);
  ASSERT_EQ(verify(o, dir / "out"), 0);
  const io::Json s = io::read_json((dir / "out" / "summary.json").string());
  ASSERT_TRUE(s.contains("verification"));
  EXPECT_EQ(s["verification"]["runs"]["total"].get<int>(), 4);
  EXPECT_EQ(s["verification"]["runs"]["ran"].get<int>(), 4);
  EXPECT_EQ(s["verification"]["normal_stiffness"].get<double>(), 1e5); // the calibration's

  // verification.csv: each frequency's DEM mean is the mean of its two runs.
  std::istringstream runs(testing::read_text(dir / "out" / "verification_runs.csv"));
  std::string line;
  std::getline(runs, line);
  std::map<double, std::vector<double>> sigma;
  while (std::getline(runs, line)) {
    double rpm, seed, value;
    char comma;
    std::istringstream row(line);
    row >> rpm >> comma >> seed >> comma >> value;
    sigma[rpm].push_back(value);
  }
  ASSERT_EQ(sigma.size(), 2u);
  std::istringstream table_rows(testing::read_text(dir / "out" / "verification.csv"));
  std::getline(table_rows, line);
  int rows = 0;
  while (std::getline(table_rows, line)) {
    double rpm, mean;
    char comma;
    std::istringstream row(line);
    row >> rpm >> comma >> mean;
    ASSERT_EQ(sigma[rpm].size(), 2u);
    EXPECT_NEAR(mean, 0.5 * (sigma[rpm][0] + sigma[rpm][1]), 1e-7 * (1 + std::abs(mean)));
    ++rows;
  }
  EXPECT_EQ(rows, 2);
  // history.csv: one line per frequency and whole cycle, both curves finite.
  std::istringstream history(testing::read_text(dir / "out" / "history.csv"));
  std::getline(history, line);
  int cycles = 0;
  while (std::getline(history, line)) {
    double rpm, cycle, model, dem;
    char comma;
    std::istringstream row(line);
    row >> rpm >> comma >> cycle >> comma >> model >> comma >> dem;
    EXPECT_TRUE(std::isfinite(model) && std::isfinite(dem)) << line;
    ++cycles;
  }
  EXPECT_EQ(cycles, 2);

  // A rerun finds every run and gives the same comparison.
  const std::string first = testing::read_text(dir / "out" / "verification.csv");
  ASSERT_EQ(verify(o, dir / "again"), 0);
  EXPECT_EQ(testing::read_text(dir / "again" / "verification.csv"), first);
  const io::Json again = io::read_json((dir / "again" / "summary.json").string());
  EXPECT_EQ(again["verification"]["runs"]["ran"].get<int>(), 0);

  // Without the calibration's scene beside the table: a parameter error, nothing written.
  fs::remove(dir / "calibration" / "parameters.prm");
  EXPECT_EQ(verify(o, dir / "bad"), 2);
  EXPECT_FALSE(fs::exists(dir / "bad"));
}

} // namespace
} // namespace ratchet
