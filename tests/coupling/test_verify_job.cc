// SPDX-License-Identifier: MIT
// `ratchet verify`: the seeds' statistics and the final sigma_s of a run, and the job on a
// small scene: the DEM mean is that of its runs, a rerun finds every run in the cache and
// gives the same table, the DEM side read back from a verification gives its comparison
// again (also at an earlier cycle of a longer one, by sigma_s alone), and a table without its
// calibration's scene is a parameter error.
#include "coupling/io/json.h"
#include "coupling/jobs/verify_job.h"
#include "coupling/verification/dem_side.h"
#include "coupling/verification/verification.h"
#include "tests/coupling/calibration_folder.h"
#include "tests/coupling/quiet_job.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <map>
#include <set>
#include <sstream>

namespace ratchet {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = 3.14159265358979323846;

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
  EXPECT_NEAR(final_value(t, "sigma_s", 10, 1), 9.5, 1e-12);
  EXPECT_THROW(final_value(t, "sigma_s", 30, 1), std::runtime_error);
  // P' = 0.03 + 0.01 cycle: its mean over cycles [8, 10] is 0.12; kappa is 1 / the mean scaled
  // gradient (half of P' here: 1 / 0.06), not the mean of 1 / scaled. Without the columns: NaN.
  EXPECT_TRUE(std::isnan(final_pressure(t, 10, 2).gradient));
  t.columns.insert(t.columns.end(), {"pressure_gradient", "scaled_pressure_gradient"});
  for (auto& row : t.rows)
    row.insert(row.end(), {0.03 + 0.01 * row[0], 0.5 * (0.03 + 0.01 * row[0])});
  const PressureMeasure p = final_pressure(t, 10, 2);
  EXPECT_NEAR(p.gradient, 0.12, 1e-12);
  EXPECT_NEAR(p.kappa, 1 / 0.06, 1e-9);
}

// Sections of 10 d_s. Big volume at 8 and 18, small at 2 and 12: both species sit alike
// between the sections (0) and 3 - (-3) = 6 apart within them. All big in the second
// section's centre and all small in the first's: 10 between, 0 within. Any points: the parts
// sum to the centroid difference.
TEST(Verification, TheSeparationSplitsIntoBetweenAndWithinTheSections) {
  SeparationSplit s = separation_split({8, 18}, {1, 1}, {2, 12}, {1, 1}, 10);
  EXPECT_NEAR(s.between, 0, 1e-12);
  EXPECT_NEAR(s.within, 6, 1e-12);
  s = separation_split({15}, {2}, {5}, {1}, 10);
  EXPECT_NEAR(s.between, 10, 1e-12);
  EXPECT_NEAR(s.within, 0, 1e-12);
  const std::vector<double> yb{0.5, 3.7, 11.2, 19.9, 14.1}, vb{1, 2.7, 0.4, 1.3, 2};
  const std::vector<double> ys{1.1, 9.9, 10.1, 16.6}, vs{2, 1, 1.5, 0.7};
  auto centroid = [](const std::vector<double>& y, const std::vector<double>& v) {
    double m = 0, w = 0;
    for (std::size_t k = 0; k < y.size(); ++k) m += y[k] * v[k], w += v[k];
    return m / w;
  };
  s = separation_split(yb, vb, ys, vs, 10);
  EXPECT_NEAR(s.between + s.within, centroid(yb, vb) - centroid(ys, vs), 1e-12);
  EXPECT_TRUE(std::isnan(separation_split({}, {}, ys, vs, 10).between));
}

// A profile on [0, 20], nodes every dy = 0.5 (one on the section boundary at 10), width 2:
// h_b = a on the first section, a + b (y - 10) on the second; h_s uniform. By the trapezoid
// rule (exact for the linear volumes) V_0 = 10 a W, V_1 = 10 (a + 5 b) W, and the second
// section's moment about its centre is that of (y - 15) h_b, b L^3/12, plus the rule's error
// (dy^2/12) int 2 b = 20 b dy^2/12, times W. The small layer has no offset and sits at 10.
// The parts sum to the difference of profile_centroid's centroids.
TEST(Verification, AProfilesSeparationSplitsByTheTrapezoidRule) {
  const double a = 0.8, b = 0.05, dy = 0.5, W = 2;
  LayerProfile p;
  for (int k = 0; k <= 40; ++k) {
    const double y = k * dy;
    p.y.push_back(y);
    p.width.push_back(W);
    p.h_big.push_back(y <= 10 ? a : a + b * (y - 10));
    p.h_small.push_back(0.5);
  }
  const double v0 = 10 * a * W, v1 = 10 * (a + 5 * b) * W;
  const double moment = (b * 1000 / 12 + 20 * b * dy * dy / 12) * W;
  const SeparationSplit s = profile_separation_split(p, 10);
  EXPECT_NEAR(s.between, (5 * v0 + 15 * v1) / (v0 + v1) - 10, 1e-8);
  EXPECT_NEAR(s.within, moment / (v0 + v1), 1e-8);
  EXPECT_NEAR(s.between + s.within,
              profile_centroid(p.y, p.h_big, p.width) - profile_centroid(p.y, p.h_small, p.width),
              1e-8);
}

// Two seeds observed for 3 cycles, read at cycle 2: sigma_s is the history's cycle 2 (its
// sd the error times sqrt(2), the seeds' definition), the history ends there, what only the
// final checkpoints give is unknown, and each run costs 2/3 of its recorded seconds.
TEST(Verification, AnEarlierCycleOfALongerDemSideIsItsHistorysSigmaAlone) {
  DemSide side;
  DemFrequency f;
  f.rpm = 110;
  f.sigma = {0.4, 0.1, 0.07, 2};
  f.small_centroid = f.big_centroid = f.between = f.within = f.kappa = {1, 1, 1, 2};
  f.history_mean = {0.1, 0.25, 0.4};
  f.history_error = {0.01, 0.03, 0.07};
  f.y = {0, 1}, f.h_big = f.h_small = f.width = {1, 1};
  side.frequencies.push_back(f);
  side.runs.push_back({110, 1, 0.33, "reference", 30, 3, "k1", 0.2, 5});
  const DemSide at2 = shortened(side, 3, 2);
  ASSERT_EQ(at2.frequencies.size(), 1u);
  const DemFrequency& g = at2.frequencies[0];
  EXPECT_EQ(g.sigma.mean, 0.25);
  EXPECT_EQ(g.sigma.error, 0.03);
  EXPECT_DOUBLE_EQ(g.sigma.sd, 0.03 * std::sqrt(2.0));
  EXPECT_EQ(g.sigma.seeds, 2);
  EXPECT_EQ(g.history_mean, (std::vector<double>{0.1, 0.25}));
  EXPECT_EQ(g.history_error, (std::vector<double>{0.01, 0.03}));
  EXPECT_TRUE(std::isnan(g.small_centroid.mean) && std::isnan(g.between.mean) &&
              std::isnan(g.kappa.mean));
  EXPECT_TRUE(g.y.empty() && g.h_big.empty() && g.width.empty());
  ASSERT_EQ(at2.runs.size(), 1u);
  EXPECT_DOUBLE_EQ(at2.runs[0].seconds, 20);
  EXPECT_TRUE(std::isnan(at2.runs[0].sigma) && std::isnan(at2.runs[0].pressure_gradient));
  EXPECT_EQ(at2.runs[0].key, "k1");
  EXPECT_THROW(shortened(side, 3, 4), std::invalid_argument);
  EXPECT_THROW(shortened(side, 3, 0), std::invalid_argument);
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
  for (const std::string& s : std::vector<std::string>{
           "closures/source=table", "closures/table file=" + table.string(),
           "prediction/resamples=0", "prediction/observation cycles=1", "time/end time=20000",
           "sweep/frequencies=100, 110", "verification/seeds=2",
           "verification/averaging cycles=0.25", "model/cells per section=40",
           "verification/pressure=true", "verification/pressure averaging cycles=0.5",
           "verification/cache directory=" + (dir / "cache").string()})
    o.push_back(s);
  ASSERT_EQ(verify(o, dir / "out"), 0);
  const io::Json s = io::read_json((dir / "out" / "summary.json").string());
  ASSERT_TRUE(s.contains("verification"));
  EXPECT_EQ(s["verification"]["runs"]["total"].get<int>(), 4);
  EXPECT_EQ(s["verification"]["runs"]["ran"].get<int>(), 4);
  EXPECT_EQ(s["verification"]["normal_stiffness"].get<double>(), 1e5); // the calibration's

  // verification.csv: each frequency's DEM mean of sigma_s and of P' is the mean of its two
  // runs'; the model's P' is the prediction's at the observation time.
  auto cells = [](const std::string& line) {
    std::vector<std::string> v;
    std::stringstream in(line);
    for (std::string cell; std::getline(in, cell, ',');) v.push_back(cell);
    return v;
  };
  std::istringstream runs(testing::read_text(dir / "out" / "verification_runs.csv"));
  std::string line;
  std::getline(runs, line);
  std::map<double, std::vector<double>> sigma, gradient;
  while (std::getline(runs, line)) {
    const auto v = cells(line);
    ASSERT_EQ(v.size(), 9u) << line;
    sigma[std::stod(v[0])].push_back(std::stod(v[2]));
    gradient[std::stod(v[0])].push_back(std::stod(v[7]));
    EXPECT_TRUE(std::isfinite(std::stod(v[7]))) << "no P' measured: " << line;
  }
  ASSERT_EQ(sigma.size(), 2u);
  std::map<double, double> model_gradient;
  {
    std::istringstream p(testing::read_text(dir / "out" / "prediction.csv"));
    std::getline(p, line);
    const auto header = cells(line);
    const auto at = std::find(header.begin(), header.end(), "pressure_gradient_observed");
    ASSERT_NE(at, header.end());
    while (std::getline(p, line)) {
      const auto v = cells(line);
      model_gradient[std::stod(v[0])] = std::stod(v[static_cast<std::size_t>(at - header.begin())]);
    }
  }
  std::istringstream table_rows(testing::read_text(dir / "out" / "verification.csv"));
  std::getline(table_rows, line);
  EXPECT_EQ(cells(line).size(), 30u);
  int rows = 0;
  while (std::getline(table_rows, line)) {
    const auto v = cells(line);
    const double rpm = std::stod(v[0]), mean = std::stod(v[1]), dem_p = std::stod(v[18]);
    ASSERT_EQ(sigma[rpm].size(), 2u);
    EXPECT_NEAR(mean, 0.5 * (sigma[rpm][0] + sigma[rpm][1]), 1e-7 * (1 + std::abs(mean)));
    EXPECT_NEAR(dem_p, 0.5 * (gradient[rpm][0] + gradient[rpm][1]), 1e-7 * (1 + std::abs(dem_p)));
    EXPECT_NEAR(std::stod(v[20]), model_gradient[rpm], 1e-7 * (1 + std::abs(model_gradient[rpm])));
    // The model's split sums to its centroid difference (the same trapezoid rule; the nodes
    // nudged by 1e-9 of a cell, the CSV's 8 digits).
    EXPECT_NEAR(std::stod(v[28]) + std::stod(v[29]), std::stod(v[15]) - std::stod(v[12]),
                1e-6 * (1 + std::abs(std::stod(v[15]))));
    EXPECT_TRUE(std::isfinite(std::stod(v[24])) && std::isfinite(std::stod(v[26]))) << line;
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
  // profiles.csv: at each frequency the DEM's and the model's h_l(y) hold the same grain
  // volume, n_l pi d_l^3 / 6: int h W dy by the trapezoid rule on the model's nodes, exact for
  // the model's P1 field with constant W, and for the DEM's Gaussian-smoothed one within
  // (dy / w)^2 / 12 relative (dy <= 0.5 d_s, kernel w = 2 d_s: 5e-3; checked to 1e-2).
  {
    std::istringstream p(testing::read_text(dir / "out" / "profiles.csv"));
    std::getline(p, line);
    std::map<double, std::vector<std::vector<double>>> by_rpm;
    while (std::getline(p, line)) {
      std::vector<double> v;
      std::stringstream cells(line);
      for (std::string cell; std::getline(cells, cell, ',');) v.push_back(std::stod(cell));
      ASSERT_EQ(v.size(), 11u) << line;
      by_rpm[v[0]].push_back(v);
    }
    ASSERT_EQ(by_rpm.size(), 2u);
    const double volume[2] = {15 * kPi / 6 * std::pow(1.4, 3), 40 * kPi / 6}; // big, small
    for (const auto& [rpm, rows] : by_rpm) {
      ASSERT_GT(rows.size(), 10u);
      double model[2] = {0, 0}, dem[2] = {0, 0};
      for (std::size_t k = 1; k < rows.size(); ++k) {
        const double dy = rows[k][1] - rows[k - 1][1];
        EXPECT_GT(dy, 0);
        EXPECT_LE(dy, 0.5);
        for (int l = 0; l < 2; ++l) {
          const int m = 3 + l, d = 5 + 2 * l; // model_h_big/small, dem_h_big/small
          model[l] += 0.5 * dy * (rows[k][m] * rows[k][2] + rows[k - 1][m] * rows[k - 1][2]);
          dem[l] += 0.5 * dy * (rows[k][d] * rows[k][2] + rows[k - 1][d] * rows[k - 1][2]);
        }
      }
      for (int l = 0; l < 2; ++l) {
        EXPECT_NEAR(model[l], volume[l], 1e-6 * volume[l]) << rpm << " rpm, layer " << l;
        EXPECT_NEAR(dem[l], volume[l], 1e-2 * volume[l]) << rpm << " rpm, layer " << l;
      }
    }
  }

  // A rerun finds every run and gives the same comparison.
  const std::string first = testing::read_text(dir / "out" / "verification.csv");
  ASSERT_EQ(verify(o, dir / "again"), 0);
  EXPECT_EQ(testing::read_text(dir / "again" / "verification.csv"), first);
  const io::Json again = io::read_json((dir / "again" / "summary.json").string());
  EXPECT_EQ(again["verification"]["runs"]["ran"].get<int>(), 0);

  // The DEM side read back from the first verification (verification/dem reference) gives
  // its comparison again without the runs. Its DEM numbers pass once more through the CSVs'
  // 8 significant digits, which reprint as they were: every cell is the first's, except those
  // that subtract the DEM from the model (difference, z, the profiles' rms), which agree to
  // 1e-6 (1 + |x|) (a 5e-9 relative change of the DEM mean over a scatter of 1e-2 or more).
  std::vector<std::string> referenced = o;
  referenced.push_back("verification/dem reference=" + (dir / "out").string());
  referenced.push_back("verification/cache directory=" + (dir / "no-cache").string());
  ASSERT_EQ(verify(referenced, dir / "referenced"), 0);
  EXPECT_FALSE(fs::exists(dir / "no-cache"));
  auto same_cells = [&](const std::string& file, const std::set<std::string>& close,
                        const std::set<std::string>& skipped) {
    std::istringstream a(testing::read_text(dir / "out" / file)),
        b(testing::read_text(dir / "referenced" / file));
    std::string line_a, line_b;
    ASSERT_TRUE(std::getline(a, line_a) && std::getline(b, line_b));
    ASSERT_EQ(line_a, line_b) << file;
    const auto header = cells(line_a);
    int lines = 0;
    while (std::getline(a, line_a)) {
      ASSERT_TRUE(std::getline(b, line_b)) << file << " has fewer lines";
      const auto x = cells(line_a), y = cells(line_b);
      ASSERT_EQ(x.size(), y.size()) << file;
      for (std::size_t k = 0; k < x.size(); ++k) {
        if (skipped.count(header[k])) continue;
        if (close.count(header[k]) && x[k] != "nan")
          EXPECT_NEAR(std::stod(y[k]), std::stod(x[k]), 1e-6 * (1 + std::abs(std::stod(x[k]))))
              << file << ", " << header[k];
        else
          EXPECT_EQ(y[k], x[k]) << file << ", " << header[k] << ": " << line_a;
      }
      ++lines;
    }
    EXPECT_FALSE(std::getline(b, line_b)) << file << " has more lines";
    EXPECT_GT(lines, 0) << file;
  };
  same_cells("verification.csv", {"difference", "z", "profile_rms_big", "profile_rms_small"}, {});
  same_cells("history.csv", {}, {});
  same_cells("profiles.csv", {}, {});
  same_cells("prediction.csv", {}, {});
  same_cells("verification_runs.csv", {}, {"source", "cycles_run"});
  {
    const io::Json r = io::read_json((dir / "referenced" / "summary.json").string());
    EXPECT_EQ(r["verification"]["runs"]["total"].get<int>(), 4);
    EXPECT_EQ(r["verification"]["runs"]["ran"].get<int>(), 0);
    EXPECT_EQ(r["verification"]["dem_reference"].get<std::string>(), (dir / "out").string());
    for (const char* key : {"rms_difference", "max_abs_z", "dem_seconds"})
      EXPECT_NEAR(r["verification"][key].get<double>(), s["verification"][key].get<double>(),
                  1e-6 * (1 + std::abs(s["verification"][key].get<double>())))
          << key;
    EXPECT_NE(testing::read_text(dir / "referenced" / "report.md").find("read back from"),
              std::string::npos);
  }
  // One of its frequencies: that one's runs alone.
  {
    std::vector<std::string> one = referenced;
    one.push_back("sweep/frequencies=110");
    ASSERT_EQ(verify(one, dir / "one"), 0);
    const io::Json r = io::read_json((dir / "one" / "summary.json").string());
    EXPECT_EQ(r["verification"]["runs"]["total"].get<int>(), 2);
  }
  // A reference observed longer (its summary says 2 cycles averaged over 1, its history has a
  // second cycle, its first cycle's mean and error made distinct): read at cycle 1, the DEM's
  // sigma_s is that history line and nothing else of the DEM is compared; the model's side is
  // unchanged.
  {
    const fs::path longer = dir / "longer";
    fs::copy(dir / "out", longer, fs::copy_options::recursive);
    io::Json j = io::read_json((longer / "summary.json").string());
    j["verification"]["cycles"] = 2.0;
    j["verification"]["averaging_cycles"] = 1.0; // its history's window (this scene's is 0.25)
    std::ofstream(longer / "summary.json") << j.dump(2) << "\n";
    std::istringstream in(testing::read_text(dir / "out" / "history.csv"));
    std::ostringstream history;
    std::getline(in, line);
    history << line << "\n";
    while (std::getline(in, line)) {
      const auto v = cells(line); // frequency, cycle 1, model, DEM mean, DEM error
      history << v[0] << ",1," << v[2] << ",0.123,0.0456\n"
              << v[0] << ",2," << v[2] << ",0.5,0.01\n";
    }
    std::ofstream(longer / "history.csv") << history.str();
    std::vector<std::string> early = o;
    early.push_back("verification/dem reference=" + longer.string());
    ASSERT_EQ(verify(early, dir / "early"), 0);
    std::istringstream a(testing::read_text(dir / "out" / "verification.csv")),
        b(testing::read_text(dir / "early" / "verification.csv"));
    std::string line_a, line_b;
    std::getline(a, line_a), std::getline(b, line_b);
    int compared = 0;
    while (std::getline(a, line_a) && std::getline(b, line_b)) {
      const auto x = cells(line_a), y = cells(line_b);
      EXPECT_EQ(y[1], "0.123") << line_b;
      EXPECT_EQ(y[2], "0.0456") << line_b;
      EXPECT_EQ(y[5], x[5]) << "the model's sigma_s at 1 cycle";
      EXPECT_NEAR(std::stod(y[8]), std::stod(x[5]) - 0.123, 1e-7);
      for (int k : {10, 13, 16, 17, 18, 24, 26}) EXPECT_EQ(y[k], "nan") << k << ": " << line_b;
      ++compared;
    }
    EXPECT_EQ(compared, 2);
    const io::Json r = io::read_json((dir / "early" / "summary.json").string());
    EXPECT_EQ(r["verification"]["dem_reference_cycles"].get<double>(), 2.0);
    EXPECT_EQ(r["verification"]["cycles"].get<double>(), 1.0);
    EXPECT_NEAR(r["verification"]["dem_seconds"].get<double>(),
                0.5 * s["verification"]["dem_seconds"].get<double>(),
                1e-6 * s["verification"]["dem_seconds"].get<double>());
    // Its history ends at the cycle compared; not a whole cycle, or a reference averaged over
    // another window than one cycle, is a parameter error.
    std::istringstream h(testing::read_text(dir / "early" / "history.csv"));
    int lines = 0;
    while (std::getline(h, line)) ++lines;
    EXPECT_EQ(lines, 1 + 2);
    std::vector<std::string> half = early;
    half.push_back("prediction/observation cycles=1.5");
    EXPECT_EQ(verify(half, dir / "bad"), 2);
    EXPECT_FALSE(fs::exists(dir / "bad"));
    j["verification"]["averaging_cycles"] = 0.5;
    std::ofstream(longer / "summary.json") << j.dump(2) << "\n";
    EXPECT_EQ(verify(early, dir / "bad"), 2);
    EXPECT_FALSE(fs::exists(dir / "bad"));
  }
  // A calibration of another contact law: its runs' cache keys are not the reference's.
  {
    fs::copy(dir / "calibration", dir / "friction");
    std::ofstream(dir / "friction" / "parameters.prm", std::ios::app)
        << "subsection contact\n  set friction = 0.6\nend\n";
    std::vector<std::string> b = referenced;
    b.push_back("closures/table file=" + (dir / "friction" / table.filename()).string());
    EXPECT_EQ(verify(b, dir / "bad"), 2);
    EXPECT_FALSE(fs::exists(dir / "bad"));
  }
  // Its own folder as the output: refused before anything is removed.
  EXPECT_EQ(verify(referenced, dir / "out"), 2);
  EXPECT_TRUE(fs::exists(dir / "out" / "verification.csv"));
  // A reference that cannot serve: a parameter error naming it, nothing written.
  for (const std::string& bad : std::vector<std::string>{
           "verification/dem reference=" + (dir / "nowhere").string(),     // no such folder
           "verification/dem reference=" + (dir / "calibration").string(), // not a verification
           "prediction/observation cycles=0.5", // not a whole cycle of its 1
           "sweep/frequencies=100, 105",        // 105 rpm is not in it
           "model/cells per section=20"}) {     // its profiles are at other nodes
    std::vector<std::string> b = referenced;
    b.push_back(bad); // the last --set of a parameter holds
    EXPECT_EQ(verify(b, dir / "bad"), 2) << bad;
    EXPECT_FALSE(fs::exists(dir / "bad")) << bad;
  }

  // A pressure window longer than the runs: a parameter error before any run.
  std::vector<std::string> long_window = o;
  long_window.push_back("verification/pressure averaging cycles=2");
  EXPECT_EQ(verify(long_window, dir / "bad"), 2);
  EXPECT_FALSE(fs::exists(dir / "bad"));

  // Without the calibration's scene beside the table: a parameter error, nothing written.
  fs::remove(dir / "calibration" / "parameters.prm");
  EXPECT_EQ(verify(o, dir / "bad"), 2);
  EXPECT_FALSE(fs::exists(dir / "bad"));
}

} // namespace
} // namespace ratchet
