// SPDX-License-Identifier: MIT
// `ratchet predict`: the optimum of a sampled curve, the resampling of a closure table within
// its errors, the smoothing in N, and the job on a table with errors (its answer, its files,
// its bad inputs).
#include "continuum/closures.h"
#include "coupling/io/json.h"
#include "coupling/jobs/predict_job.h"
#include "coupling/prediction/closure_smoothing.h"
#include "coupling/prediction/prediction.h"
#include "tests/coupling/calibration_folder.h"
#include "tests/coupling/quiet_job.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <random>
#include <sstream>

namespace ratchet {
namespace {

namespace fs = std::filesystem;

TEST(Prediction, BestFrequencyIsTheVertexOfTheParabolaThroughTheLargestValue) {
  // sigma = 1 - (N - 103.7)^2 / 400 sampled every 5 rpm: the parabola through three samples of
  // a parabola is exact, also on an uneven grid.
  std::vector<double> n{80, 85, 90, 95, 100, 106, 110, 120}, s;
  for (double x : n) s.push_back(1 - (x - 103.7) * (x - 103.7) / 400);
  EXPECT_NEAR(best_frequency(n, s), 103.7, 1e-9);
  // A monotone curve: the end point, not an extrapolation.
  EXPECT_EQ(best_frequency({80, 90, 100}, {0.1, 0.2, 0.3}), 100);
  EXPECT_EQ(best_frequency({80, 90, 100}, {0.3, 0.2, 0.1}), 80);
}

ClosureRows small_table() {
  ClosureRows t;
  t.columns = {"wall_force_big", "mobility_small", "pressure_factor"};
  t.rpm = {100, 110};
  t.values = {{0.05, 0.01, 0.99}, {0.06, 0.2, 0.98}};
  return t;
}

TEST(Prediction, ResamplesDrawWithinTheErrorsAndStayPhysical) {
  const ClosureRows t = small_table();
  ClosureRows e = t;
  e.values = {{0, 0, 0}, {0, 0, 0}};
  EXPECT_EQ(resample(t, e, continuum::ClosureValues{}, 1).values, t.values); // no error, no change
  // Errors far larger than the values: many draws would be negative or kappa_P > 1 (r > 1 for
  // equal densities); none is.
  e.values = {{0.01, 0.5, 0.5}, {0.01, 0.5, 0.5}};
  double sum = 0, sum2 = 0;
  const int draws = 2000;
  for (int k = 0; k < draws; ++k) {
    const ClosureRows r = resample(t, e, continuum::ClosureValues{}, k);
    for (const auto& row : r.values) {
      EXPECT_GE(row[1], 0.0);
      EXPECT_GE(row[2], 0.0);
      EXPECT_LE(row[2], 1.0);
    }
    const double d = r.values[0][0] - t.values[0][0];
    sum += d, sum2 += d * d;
  }
  // The unclipped column: mean 0 and standard deviation 0.01 (within 4 standard errors).
  EXPECT_NEAR(sum / draws, 0, 4 * 0.01 / std::sqrt(draws));
  EXPECT_NEAR(std::sqrt(sum2 / draws), 0.01, 4 * 0.01 / std::sqrt(2.0 * draws));
}

// Each layer's K is drawn from a stream of its own: a table that has those columns draws
// every other closure exactly as the same table without them (so adding the columns to a
// calibration does not move the common-K model's uncertainty band).
TEST(Prediction, EachLayersKDrawsLeaveTheOtherClosuresAsTheyWere) {
  const ClosureRows t = small_table();
  ClosureRows e = t;
  e.values = {{0.01, 0.05, 0.05}, {0.01, 0.05, 0.05}};
  ClosureRows tk = t, ek = e;
  tk.columns.insert(tk.columns.begin() + 1, {"earth_pressure_big", "earth_pressure_small"});
  ek.columns = tk.columns;
  for (std::size_t r = 0; r < t.values.size(); ++r) {
    tk.values[r].insert(tk.values[r].begin() + 1, {1.2, 3.0});
    ek.values[r].insert(ek.values[r].begin() + 1, {0.1, 0.2});
  }
  for (unsigned long long seed : {1ULL, 7ULL, 12345ULL}) {
    const ClosureRows a = resample(t, e, continuum::ClosureValues{}, seed);
    const ClosureRows b = resample(tk, ek, continuum::ClosureValues{}, seed);
    for (std::size_t r = 0; r < a.values.size(); ++r) {
      EXPECT_EQ(b.values[r][0], a.values[r][0]);
      EXPECT_EQ(b.values[r][3], a.values[r][1]);
      EXPECT_EQ(b.values[r][4], a.values[r][2]);
      EXPECT_NE(b.values[r][1], tk.values[r][1]); // the K_l are drawn too
    }
  }
}

TEST(Prediction, ResamplesWithFreeDriftErrorsKeepTheFreeDriftWhereItsErrorIsZero) {
  // Drawing (c, M) instead of (f, M): with no error on the free drifts c = M f, every draw's
  // push reproduces them with the drawn matrix, M' f' = c, coupled (chi != 0) or not. The
  // matrix is the model's (ClosureValues::cross_mobilities) at the cell's thicknesses.
  for (double chi : {0.0, 0.6}) {
    ClosureRows t;
    t.columns = {"wall_force_big", "wall_force_small", "mobility_big",
                 "mobility_small", "pressure_factor",  "mobility_coupling"};
    t.rpm = {100};
    t.values = {{0.04, 0.05, 0.6, 0.4, 0.9, chi}};
    ClosureRows e = t;
    e.values = {{0.01, 0.01, 0.1, 0.1, 0.05, 0.1}};
    e.columns.insert(e.columns.end(), {"free_drift_big", "free_drift_small", "cell_big_thickness",
                                       "cell_small_thickness"});
    e.values[0].insert(e.values[0].end(), {0.0, 0.0, 1.2, 0.8});
    continuum::ClosureValues nominal;
    nominal.wall_force_big = 0.04, nominal.wall_force_small = 0.05;
    nominal.mobility_big = 0.6, nominal.mobility_small = 0.4;
    nominal.pressure_factor = 0.9, nominal.mobility_coupling = chi;
    const auto x = nominal.cross_mobilities(1.2, 0.8);
    const double c[2] = {0.6 * 0.04 + x[0] * 0.05, x[1] * 0.04 + 0.4 * 0.05};
    int checked = 0;
    for (int k = 0; k < 200; ++k) {
      const ClosureRows r = resample(t, e, continuum::ClosureValues{}, k);
      const auto& v = r.values[0];
      if (!(v[2] > 0 && v[3] > 0)) continue;
      continuum::ClosureValues drawn = nominal;
      drawn.mobility_big = v[2], drawn.mobility_small = v[3];
      drawn.pressure_factor = v[4], drawn.mobility_coupling = v[5];
      EXPECT_LE(std::abs(v[5]), 1.0);
      const auto y = drawn.cross_mobilities(1.2, 0.8);
      EXPECT_NEAR(v[2] * v[0] + y[0] * v[1], c[0], 1e-12) << "chi = " << chi;
      EXPECT_NEAR(y[1] * v[0] + v[3] * v[1], c[1], 1e-12) << "chi = " << chi;
      ++checked;
    }
    EXPECT_GT(checked, 150);
  }
}

// The overburden columns' errors: the reference thickness is exact (no _error column needed,
// error 0), an undetermined rate or push slope (NaN in calibration.csv, 0 in the table) is not
// resampled, and a NaN error beside a tabulated non-zero value is an error, not a silent 0.
TEST(Prediction, OverburdenErrorsAreReadOrRejected) {
  const fs::path dir = fs::path(::testing::TempDir()) / "ratchet_overburden_errors";
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const std::string rate :
       {"small_overburden_rate", "wall_force_small_slope_thin", "wall_force_big_slope_thick"}) {
    ClosureRows t;
    t.columns = {"mobility_small", rate, "overburden_reference_thickness"};
    t.rpm = {100, 110};
    t.values = {{0.1, 0.0, 0.73}, {0.2, 1.3, 0.73}};
    auto write = [&](const std::string& second_rate_error) {
      std::ofstream(dir / "calibration.csv")
          << "frequency,mobility_small,mobility_small_error," << rate << "," << rate
          << "_error\n100,0.1,0.01,nan,nan\n110,0.2,0.01,1.3," << second_rate_error << "\n";
      return (dir / "calibration.csv").string();
    };
    const ClosureRows e = read_closure_errors(write("0.2"), t);
    EXPECT_EQ(e.values[0][1], 0.0) << rate; // undetermined: not resampled
    EXPECT_EQ(e.values[1][1], 0.2) << rate;
    EXPECT_EQ(e.values[0][2], 0.0) << rate; // the reference thickness: exact
    EXPECT_EQ(e.values[1][2], 0.0) << rate;
    EXPECT_THROW(read_closure_errors(write("nan"), t), std::invalid_argument) << rate;
  }
}

// Smoothing in N on a table with known truth: 11 frequencies, each closure drawn about its
// true curve with its standard error sigma (a fixed seed).
TEST(ClosureSmoothing, KeepsWhatAPolynomialDescribesAndOnlyThat) {
  ClosureRows t, e;
  t.columns = e.columns = {"wall_force_big", "mobility_small", "diffusion_big", "mobility_big"};
  std::mt19937_64 rng(7);
  std::normal_distribution<double> z(0.0, 1.0);
  const double sigma = 0.002;
  auto quadratic = [](double n) { return 0.02 + 4e-4 * (n - 80) + 1e-5 * (n - 105) * (n - 105); };
  // mobility_small: a step (a fluidisation threshold) no quadratic describes within 0.002;
  // diffusion_big: exact (error 0), so not weighable; mobility_big: a line through 0 at
  // 80 rpm, its noisy values below 0 there kept physical (>= 0) after the fit.
  for (double n = 80; n <= 130; n += 5) {
    t.rpm.push_back(n);
    e.rpm.push_back(n);
    t.values.push_back({quadratic(n) + sigma * z(rng), n < 105 ? 0.01 : 0.3, 0.05,
                        1e-3 * (n - 80) + sigma * z(rng)});
    e.values.push_back({sigma, sigma, 0.0, sigma});
  }
  std::vector<SmoothedClosure> report;
  const ClosureRows s = smooth_in_frequency(t, e, 2, 1.0, &report);
  ASSERT_EQ(report.size(), 4u);
  // The quadratic: degree 1 or 2 (a line misses its curvature, 1e-5 x 25^2 = 6e-3 = 3 sigma,
  // by chance only), and closer to the truth than the measurements: a fit of p <= 3
  // coefficients to n = 11 points has an expected rms error sigma sqrt(p/n) <= 0.52 sigma,
  // against sigma for the raw values; checked below 0.8 sigma, and each point within 3 of the
  // fit's own error sigma sqrt(p/n) of about 2 sigma sqrt(3/11).
  EXPECT_GE(report[0].degree, 1);
  double raw = 0, fit = 0;
  for (std::size_t r = 0; r < t.rpm.size(); ++r) {
    const double truth = quadratic(t.rpm[r]);
    raw += std::pow(t.values[r][0] - truth, 2) / t.rpm.size();
    fit += std::pow(s.values[r][0] - truth, 2) / t.rpm.size();
    EXPECT_NEAR(s.values[r][0], truth, 3 * 2 * sigma * std::sqrt(3.0 / 11)) << t.rpm[r];
  }
  EXPECT_LT(std::sqrt(fit), 0.8 * sigma);
  EXPECT_LT(fit, raw);
  // The step stays as measured, the exact closure too.
  EXPECT_EQ(report[1].degree, -1);
  EXPECT_GT(report[1].reduced_chi2, 10);
  EXPECT_EQ(report[2].degree, -1);
  for (std::size_t r = 0; r < t.rpm.size(); ++r) {
    EXPECT_EQ(s.values[r][1], t.values[r][1]);
    EXPECT_EQ(s.values[r][2], t.values[r][2]);
    EXPECT_GE(s.values[r][3], 0.0);
  }
  EXPECT_GE(report[3].degree, 1);
  // Rows at more frequencies: inside the range one each (102.5; 85 is the table's, 140 beyond
  // it, never extrapolated), the table's rows unchanged by them (the fit is the table's), the
  // polynomial at 102.5 as close to the truth as at the nodes, the step as the model
  // interpolates it, on the line between its neighbours (0.01 at 100, 0.3 at 105 rpm).
  const ClosureRows more = smooth_in_frequency(t, e, 2, 1.0, nullptr, {140, 102.5, 85});
  ASSERT_EQ(more.rpm.size(), t.rpm.size() + 1);
  ASSERT_EQ(more.rpm[5], 102.5);
  for (std::size_t r = 0; r < t.rpm.size(); ++r) {
    const std::size_t m = r < 5 ? r : r + 1;
    EXPECT_EQ(more.rpm[m], t.rpm[r]);
    EXPECT_EQ(more.values[m], s.values[r]) << t.rpm[r];
  }
  EXPECT_NEAR(more.values[5][0], quadratic(102.5), 3 * 2 * sigma * std::sqrt(3.0 / 11));
  EXPECT_NEAR(more.values[5][1], 0.155, 1e-15);
  // Degree 0 only: the line is then no polynomial the closure fits, and stays as measured.
  EXPECT_EQ(smooth_in_frequency(t, e, 0, 1.0).values[5][3], t.values[5][3]);
  EXPECT_THROW(smooth_in_frequency(t, e, 4, 1.0), std::invalid_argument);
}

// The smoothed model's uncertainty is a parametric bootstrap: tables drawn around the
// smoothed one have the measurements' scatter about a polynomial, so the chi2 test keeps the
// polynomial in about 95 % of them (its threshold is about the 95th percentile). Drawn around
// the measurements, a draw adds its scatter to theirs (chi2/dof about 1 + the measurements'
// own, against a threshold of 1 + 2 sqrt(2/8) = 2 at degree 2) and keeps it less often.
TEST(ClosureSmoothing, ResamplesOfTheSmoothedModelKeepItsPolynomial) {
  ClosureRows t, e;
  t.columns = e.columns = {"wall_force_big"};
  std::mt19937_64 rng(11);
  std::normal_distribution<double> z(0.0, 1.0);
  const double sigma = 0.002;
  for (double n = 80; n <= 130; n += 5) {
    t.rpm.push_back(n), e.rpm.push_back(n);
    t.values.push_back({0.02 + 4e-4 * (n - 80) + 1e-5 * (n - 105) * (n - 105) + sigma * z(rng)});
    e.values.push_back({sigma});
  }
  std::vector<SmoothedClosure> report;
  const ClosureRows centre = smooth_in_frequency(t, e, 2, 1.0, &report);
  ASSERT_GE(report[0].degree, 0);
  continuum::ClosureValues constants;
  const int draws = 40;
  int kept = 0, kept_around_measurements = 0;
  for (int k = 0; k < draws; ++k) {
    resample_smoothed(centre, e, constants, 1000 + k, 2, {}, &report);
    kept += report[0].degree >= 0;
    smooth_in_frequency(resample(t, e, constants, 1000 + k), e, 2, 1.0, &report);
    kept_around_measurements += report[0].degree >= 0;
  }
  // Binomial(40, 0.95): 38 +- 1.4, so at least 32 by far.
  EXPECT_GE(kept, 32) << kept;
  EXPECT_LT(kept_around_measurements, kept);
}

int predict(const std::vector<std::string>& overrides, const fs::path& out) {
  PredictJob job;
  return testing::run_job_quietly(job, overrides, out);
}

TEST(PredictJob, AnswersWithAnOptimumAndItsSpreadAndRejectsBadInputs) {
  const fs::path dir = fs::path(::testing::TempDir()) / "ratchet_predict_job";
  fs::remove_all(dir);
  const fs::path table = testing::write_calibration(dir / "calibration");
  const std::vector<std::string> base{"closures/source=table",
                                      "closures/table file=" + table.string(),
                                      "prediction/resamples=4", "time/end time=20000"};
  ASSERT_EQ(predict(base, dir / "out"), 0);
  const io::Json s = io::read_json((dir / "out" / "summary.json").string());
  EXPECT_EQ(s["resamples"]["completed"].get<int>(), 4);
  const double best = s["optimal_frequency_steady"]["nominal"].get<double>();
  EXPECT_GE(best, 90);
  EXPECT_LE(best, 120);
  EXPECT_TRUE(s["optimal_frequency_steady"].contains("resampled_sd"));
  EXPECT_TRUE(fs::exists(dir / "out" / "prediction.csv"));
  EXPECT_TRUE(fs::exists(dir / "out" / "resamples" / "closures_0003.csv"));
  // P' and kappa at the observation time too (the default case has two sections: a fit).
  {
    std::istringstream csv(testing::read_text(dir / "out" / "prediction.csv"));
    std::string header, row;
    std::getline(csv, header);
    EXPECT_NE(header.find(",pressure_gradient_observed,kappa_observed"), std::string::npos);
    while (std::getline(csv, row)) {
      const std::string last = row.substr(row.rfind(',') + 1);
      EXPECT_NE(last, "nan") << row;
    }
  }

  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> o = base;
    o.insert(o.end(), extra.begin(), extra.end());
    return predict(o, dir / "bad");
  };
  // A frequency outside the table: an error, never an extrapolation.
  EXPECT_EQ(with({"sweep/frequencies=85, 100"}), 2);
  // No table at all.
  EXPECT_EQ(predict({"prediction/resamples=0"}, dir / "bad"), 2);
  // An empty table.
  std::ofstream(dir / "empty.csv") << "";
  EXPECT_EQ(with({"closures/table file=" + (dir / "empty.csv").string()}), 2);
  // Resampling without errors.
  fs::copy_file(table, dir / "alone.csv");
  EXPECT_EQ(with({"closures/table file=" + (dir / "alone.csv").string()}), 2);
  // ... and smoothing without errors (the default smooths: prediction/smoothing = none).
  EXPECT_EQ(with({"closures/table file=" + (dir / "alone.csv").string(), "prediction/resamples=0"}),
            2);
  EXPECT_EQ(with({"closures/table file=" + (dir / "alone.csv").string(), "prediction/resamples=0",
                  "prediction/smoothing=none"}),
            0);
  // Smoothing (the default): the smoothed table beside the prediction, what was smoothed in
  // summary.json.
  ASSERT_EQ(with({}), 0);
  {
    const io::Json smoothed = io::read_json((dir / "bad" / "summary.json").string());
    EXPECT_EQ(smoothed["smoothing"]["mode"], "polynomial");
    EXPECT_FALSE(smoothed["smoothing"]["closures"].empty());
    EXPECT_TRUE(fs::exists(dir / "bad" / "closures_smoothed.csv"));
    fs::remove_all(dir / "bad");
  }
  // A table calibrated for another channel: the calibration's parameters.prm beside it.
  std::ofstream(dir / "calibration" / "parameters.prm")
      << "subsection channel\n  set taper angle = 45\nend\n";
  EXPECT_EQ(with({}), 2);
  EXPECT_EQ(with({"channel/taper angle=45"}), 0);
  EXPECT_EQ(with({"channel/taper angle=45.0"}), 0); // the same number, spelled otherwise
  EXPECT_EQ(with({"channel/taper angle=45.001"}), 2);
}

} // namespace
} // namespace ratchet
