// SPDX-License-Identifier: MIT
// `ratchet sweep`: designs scale their grains as the paper does, calibrations of one scene at
// two taper angles merge into one table interpolated in alpha, a design point is covered or
// says why not, the paper's findings are judged on constructed curves, and the job gives at
// the calibrated design exactly what `ratchet predict` gives, lists what it cannot run, and
// rejects bad input.
#include "continuum/closures.h"
#include "coupling/base/parameter_error.h"
#include "coupling/io/json.h"
#include "coupling/jobs/predict_job.h"
#include "coupling/jobs/sweep_job.h"
#include "coupling/prediction/closure_smoothing.h"
#include "coupling/prediction/prediction.h"
#include "coupling/sweep/calibration_coverage.h"
#include "coupling/sweep/design_space.h"
#include "coupling/sweep/paper_findings.h"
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

/// The paper's 60-degree DEM channel (appendix A): l_w = 14, L_s = 25.115, 5 sections,
/// 5000 + 1825 grains.
Experiment paper_channel() {
  Experiment e;
  e.channel.lower_width = 14, e.channel.section_length = 25.115, e.channel.sections = 5;
  e.channel.taper_angle_deg = 60;
  e.grains.small_count = 5000, e.grains.big_count = 1825;
  return e;
}

TEST(DesignSpace, GrainsScaleWithTheBaseAreaAsThePaperScalesThem) {
  // Appendix A keeps section length, lower width and fill and lists [n_s, n_b] = [6865, 2505]
  // at 45 degrees and [3640, 1330] at 75. It rounds to about ten grains, hence 10.
  const Experiment base = paper_channel();
  Design d{45, 0, 1, 1.4, 5};
  Experiment e = design_experiment(base, d);
  EXPECT_NEAR(e.grains.small_count, 6865, 10);
  EXPECT_NEAR(e.grains.big_count, 2505, 10);
  d.taper_angle = 75;
  e = design_experiment(base, d);
  EXPECT_NEAR(e.grains.small_count, 3640, 10);
  EXPECT_NEAR(e.grains.big_count, 1330, 10);
  // Section 4's nine-section 45-degree channel scales with the length: 9/5 of 45 degrees'.
  d = {45, 0, 1, 1.4, 9};
  e = design_experiment(base, d);
  EXPECT_NEAR(e.grains.small_count, 6865 * 9 / 5.0, 18);
  EXPECT_EQ(e.channel.sections, 9);
  // Fill doubles the grains; an offset makes the channel staggered; the base is unchanged.
  d = {60, 3, 2, 1.4, 5};
  e = design_experiment(base, d);
  EXPECT_EQ(e.grains.small_count, 10000);
  EXPECT_EQ(e.channel.layout, "staggered");
  EXPECT_EQ(e.channel.offset, 3);
  EXPECT_EQ(design_experiment(base, {60, 0, 1, 1.4, 5}).grains.big_count, 1825);
  // Another size ratio keeps each species' volume: 1825 x 1.4^3 = 5008 small-grain volumes of
  // big grains, at s_r = 1.86 in 1825 (1.4 / 1.86)^3 = 778.2 grains (778 whole); the small
  // grains stay.
  e = design_experiment(base, {60, 0, 1, 1.86, 5});
  EXPECT_EQ(e.grains.small_count, 5000);
  EXPECT_EQ(e.grains.big_count, 778);
  EXPECT_NEAR(e.grains.big_count * std::pow(1.86, 3), 1825 * std::pow(1.4, 3),
              0.5 * std::pow(1.86, 3));
}

TEST(DesignSpace, TheGridIsEveryCombinationAndRejectsFractionalSections) {
  DesignSpaceParameters p;
  const Experiment base = paper_channel();
  EXPECT_EQ(design_grid(p, base).size(), 1u); // the base design alone
  p.taper_angles = {45, 60, 75}, p.sections = {2, 5}, p.size_ratios = {1.4, 1.8};
  const auto grid = design_grid(p, base);
  ASSERT_EQ(grid.size(), 12u);
  EXPECT_EQ(grid.back().taper_angle, 75);
  EXPECT_EQ(grid.back().size_ratio, 1.8);
  p.sections = {2.5};
  EXPECT_THROW(design_grid(p, base), ParameterError);
}

/// A calibration folder of the default scene at `alpha` (grains scaled to keep the fill), the
/// shared made-up closures with the wall push times `push`; returns the table's path.
fs::path calibration_at(const fs::path& dir, double alpha, double push, int big_extra = 0) {
  const fs::path table = testing::write_calibration(dir);
  const Experiment e = design_experiment(Experiment{}, {alpha, 0, 1, 1.4, 2});
  std::ofstream(dir / "parameters.prm")
      << "subsection channel\n  set taper angle = " << alpha << "\nend\n"
      << "subsection grains\n  set small count = " << e.grains.small_count
      << "\n  set big count = " << e.grains.big_count + big_extra << "\nend\n";
  if (push != 1) { // scale both pushes
    std::ifstream in(table);
    std::stringstream out;
    std::string line;
    std::getline(in, line);
    out << line << "\n";
    while (std::getline(in, line)) {
      std::stringstream cells(line);
      std::string c;
      for (int k = 0; std::getline(cells, c, ','); ++k)
        out << (k ? "," : "") << (k == 1 || k == 2 ? std::stod(c) * push : std::stod(c));
      out << "\n";
    }
    in.close();
    std::ofstream(table) << out.str();
  }
  return table;
}

TEST(CalibrationCoverage, TablesAtTwoAnglesInterpolateAndEveryMissIsNamed) {
  const fs::path dir = fs::path(::testing::TempDir()) / "ratchet_sweep_coverage";
  fs::remove_all(dir);
  const fs::path t60 = calibration_at(dir / "a60", 60, 1), t75 = calibration_at(dir / "a75", 75, 2);
  const SmoothingParameters raw{"none", 2}; // the tables as measured
  const auto families =
      calibration_families(read_calibrated_scenes({t75.string(), t60.string()}), raw);
  ASSERT_EQ(families.size(), 1u); // one scene, two angles
  EXPECT_EQ(families[0].taper_angles, (std::vector<double>{60, 75}));
  // Linear in alpha: half-way the push is the mean of 1x and 2x the 60-degree table's.
  const double f60 = families[0].table.at(105, 60, {}).wall_force_big;
  EXPECT_NEAR(families[0].table.at(105, 67.5, {}).wall_force_big, 1.5 * f60, 1e-12 * f60);
  EXPECT_NEAR(families[0].table.at(105, 75, {}).wall_force_big, 2 * f60, 1e-12 * f60);

  // At a tabulated angle only its own frequencies apply, not its neighbour's.
  const auto t = continuum::ClosureTable::read_text(
      "frequency,taper_angle,mobility_big\n100,60,1\n130,60,1\n80,75,2\n130,75,2\n", "t");
  EXPECT_EQ(t.at(90, 75, {}).mobility_big, 2);
  EXPECT_THROW(t.at(90, 70, {}), std::invalid_argument);
  EXPECT_THROW(t.at(90, 60, {}), std::invalid_argument);

  const Experiment base;
  auto covers = [&](const Design& d, double rpm) {
    return coverage(families, design_experiment(base, d), rpm);
  };
  EXPECT_EQ(covers({67.5, 0, 1, 1.4, 2}, 100).family, 0);
  EXPECT_EQ(covers({60, 0, 1, 1.4, 7}, 100).family, 0); // sections are free: local closures
  const Coverage below = covers({60, 0, 1, 1.4, 2}, 85);
  EXPECT_EQ(below.family, -1);
  EXPECT_NE(below.reason.find("shaking/frequency = 85"), std::string::npos) << below.reason;
  EXPECT_NE(covers({45, 0, 1, 1.4, 2}, 100).reason.find("taper angle = 45"), std::string::npos);
  EXPECT_NE(covers({60, 0, 1, 1.8, 2}, 100).reason.find("grains/size ratio"), std::string::npos);
  EXPECT_NE(covers({60, 0, 1.5, 1.4, 2}, 100).reason.find("per base area"), std::string::npos);
  EXPECT_NE(covers({60, 4, 1, 1.4, 2}, 100).reason.find("channel/layout"), std::string::npos);

  // The fill is the same within the rounding of the counts to whole grains, not beyond.
  const Experiment a75 = design_experiment(base, {75, 0, 1, 1.4, 2});
  EXPECT_EQ(scene_difference(a75, base), "");
  Experiment staggered0 = base;
  staggered0.channel.layout = "staggered"; // with offset 0: the regular channel
  EXPECT_EQ(scene_difference(staggered0, base), "");
  Experiment more = a75;
  more.grains.big_count += 2; // 1.5 % more big grains: beyond 0.5/132 + 0.5/182
  EXPECT_NE(scene_difference(more, base), "");

  // A second table of one scene and angle adds its frequencies (here 125 rpm to 90-120).
  {
    const fs::path more = calibration_at(dir / "a60more", 60, 1);
    std::ifstream in(more);
    std::string header, row;
    std::getline(in, header);
    std::getline(in, row);
    in.close();
    std::ofstream(more) << header << "\n125" << row.substr(row.find(',')) << "\n";
    const auto wider =
        calibration_families(read_calibrated_scenes({t60.string(), more.string()}), raw);
    ASSERT_EQ(wider.size(), 1u);
    EXPECT_EQ(coverage(wider, base, 125).family, 0);
    EXPECT_EQ(coverage(wider, base, 122).family, 0);
    EXPECT_EQ(coverage(families, base, 125).family, -1);
  }
  // Two tables of one scene and angle; a table without its parameters.prm; other columns.
  EXPECT_THROW(calibration_families(read_calibrated_scenes({t60.string(), t60.string()}), raw),
               ParameterError);
  fs::create_directories(dir / "bare");
  fs::copy_file(t60, dir / "bare" / "closures.csv");
  EXPECT_THROW(read_calibrated_scenes({(dir / "bare" / "closures.csv").string()}), ParameterError);
  // A table with fewer closures: the family keeps only those all its tables have.
  const fs::path narrow = calibration_at(dir / "narrow", 75, 1);
  std::ofstream(narrow) << "frequency,wall_force_big\n90,0.01\n120,0.02\n";
  const auto common =
      calibration_families(read_calibrated_scenes({t60.string(), narrow.string()}), raw);
  ASSERT_EQ(common.size(), 1u);
  EXPECT_EQ(common[0].dropped_columns.size(), 6u); // all but wall_force_big
  continuum::ClosureValues constants;
  constants.mobility_big = 123;
  EXPECT_EQ(common[0].table.at(100, 60, constants).mobility_big, 123);
  EXPECT_NEAR(common[0].table.at(90, 75, constants).wall_force_big, 0.01, 1e-15);
}

/// Sets one closure of a table written by calibration_at (column 1: wall_force_big) at `rpm`.
void set_closure(const fs::path& table, double rpm, std::size_t column, double value) {
  std::istringstream in(testing::read_text(table));
  std::ostringstream out;
  std::string line;
  std::getline(in, line);
  out << line << "\n";
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream row(line);
    for (std::string c; std::getline(row, c, ',');) cells.push_back(c);
    if (std::stod(cells[0]) == rpm) cells.at(column) = std::to_string(value);
    for (std::size_t k = 0; k < cells.size(); ++k) out << (k ? "," : "") << cells[k];
    out << "\n";
  }
  std::ofstream(table) << out.str();
}

/// The merged table's rows at one taper angle, as numbers (frequency first).
std::vector<std::vector<double>> merged_rows(const CalibrationFamily& f, double angle) {
  std::istringstream in(f.merged_csv);
  std::string line;
  std::getline(in, line); // header
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::stringstream row(line);
    for (std::string c; std::getline(row, c, ',');) v.push_back(std::strtod(c.c_str(), nullptr));
    if (v.at(1) != angle) continue;
    v.erase(v.begin() + 1); // the angle
    rows.push_back(v);
  }
  return rows;
}

TEST(CalibrationCoverage, EachAngleIsSmoothedInNOverItsTablesAsPredictSmoothsOne) {
  const fs::path dir = fs::path(::testing::TempDir()) / "ratchet_sweep_smoothing";
  fs::remove_all(dir);
  const fs::path t60 = calibration_at(dir / "a60", 60, 1), t75 = calibration_at(dir / "a75", 75, 2);
  // calibration_folder.h: wall_force_big = 0.02 (N - 80)/40 with an error of 5 %. At 105 rpm
  // the truth is 0.0125 +- 0.000625; one measurement there three errors off.
  const double truth = 0.0125, error = 0.000625;
  set_closure(t60, 105, 1, truth + 3 * error);
  const SmoothingParameters smooth; // the default: polynomial, degree 2
  ASSERT_TRUE(smooth.on());
  const auto scenes = read_calibrated_scenes({t60.string(), t75.string()});
  const auto families = calibration_families(scenes, smooth);
  ASSERT_EQ(families.size(), 1u);
  ASSERT_EQ(families[0].smoothing.size(), 2u); // each angle on its own
  EXPECT_EQ(families[0].smoothing[0].taper_angle, 60);
  EXPECT_EQ(families[0].smoothing[0].closures.size(), 7u);

  // At 60 degrees the family holds exactly what predict makes of the table (one angle, one
  // table: the same fit of the same numbers).
  const ClosureRows rows = read_closure_rows(t60.string());
  const ClosureRows predicts = smooth_in_frequency(
      rows, read_closure_errors((dir / "a60" / "calibration.csv").string(), rows), smooth.degree,
      scenes[0].experiment.grains.density_ratio);
  const auto merged = merged_rows(families[0], 60);
  ASSERT_EQ(merged.size(), rows.rpm.size());
  for (std::size_t r = 0; r < merged.size(); ++r) {
    EXPECT_EQ(merged[r][0], rows.rpm[r]);
    for (std::size_t c = 0; c < rows.columns.size(); ++c)
      EXPECT_EQ(merged[r][c + 1], predicts.values[r][c]) << rows.columns[c] << " " << rows.rpm[r];
  }
  // At a frequency between the table's (102.5 rpm, as a sweep/frequencies entry) the family
  // holds predict's polynomial there too, and no row at 140 (beyond the table).
  {
    const auto between = calibration_families(scenes, smooth, {102.5, 140});
    const ClosureRows at = smooth_in_frequency(
        rows, read_closure_errors((dir / "a60" / "calibration.csv").string(), rows), smooth.degree,
        scenes[0].experiment.grains.density_ratio, nullptr, {102.5, 140});
    const auto with = merged_rows(between[0], 60);
    ASSERT_EQ(with.size(), rows.rpm.size() + 1);
    ASSERT_EQ(at.rpm.size(), with.size());
    for (std::size_t r = 0; r < with.size(); ++r) {
      EXPECT_EQ(with[r][0], at.rpm[r]);
      for (std::size_t c = 0; c < rows.columns.size(); ++c)
        EXPECT_EQ(with[r][c + 1], at.values[r][c]) << rows.columns[c] << " " << at.rpm[r];
    }
  }
  // The outlier is pulled to the line through the other six: a linear fit moves it by its
  // leverage (about 1/7 + 0.02 at the middle of seven points) times 3 errors, so it ends
  // within one error of the truth; as measured it stays 3 off.
  const double smoothed = families[0].table.at(105, 60, {}).wall_force_big;
  EXPECT_LT(std::abs(smoothed - truth), error) << smoothed;
  const auto raw = calibration_families(scenes, SmoothingParameters{"none", 2});
  EXPECT_NEAR(raw[0].table.at(105, 60, {}).wall_force_big, truth + 3 * error, 1e-9);

  // A second table at 60 degrees (125 rpm, on the truth) is smoothed with the first: one fit
  // over the eight frequencies, which moves the 105-rpm value (one more point to pool).
  {
    const fs::path more = calibration_at(dir / "a60more", 60, 1);
    const double g = (125 - 80) / 40.0;
    const double v[7] = {0.02 * g, 0.012 * g, 1.0 * g, 0.5 * g * g, 0.02, 0.02, 0.9};
    std::ofstream t(more), e(dir / "a60more" / "calibration.csv");
    const std::string header =
        testing::read_text(t60).substr(0, testing::read_text(t60).find('\n'));
    t << header << "\n125";
    e << "frequency";
    for (std::size_t c = 0; c < rows.columns.size(); ++c) e << "," << rows.columns[c] << "_error";
    e << "\n125";
    for (double x : v) t << "," << x, e << "," << 0.05 * x;
    t << "\n", e << "\n";
  }
  const auto wider = calibration_families(
      read_calibrated_scenes({t60.string(), (dir / "a60more" / "closures.csv").string()}), smooth);
  ASSERT_EQ(wider[0].smoothing.size(), 1u);
  const double pooled = wider[0].table.at(105, 60, {}).wall_force_big;
  EXPECT_NE(pooled, smoothed);
  EXPECT_LT(std::abs(pooled - truth), error) << pooled;
  EXPECT_EQ(merged_rows(wider[0], 60).size(), 8u);

  // No errors beside a table: smoothing refuses it, naming the parameter; raw takes it.
  fs::remove(dir / "a75" / "calibration.csv");
  try {
    calibration_families(scenes, smooth);
    ADD_FAILURE() << "a table without errors was smoothed";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("design sweep/smoothing"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(calibration_families(scenes, SmoothingParameters{"none", 2}));
}

DesignResult curve(Design d, std::vector<double> sigma, double best_rpm) {
  DesignResult r{d, {}, sigma, best_rpm, 0};
  for (std::size_t k = 0; k < sigma.size(); ++k) r.rpm.push_back(90 + 5.0 * k);
  r.best_sigma = *std::max_element(sigma.begin(), sigma.end());
  return r;
}

const Finding& finding(const std::vector<Finding>& f, const std::string& name) {
  for (const Finding& x : f)
    if (x.name == name) return x;
  throw std::logic_error(name);
}

TEST(PaperFindings, EachIsJudgedOnTheDesignsThatDifferOnlyInItsAxis) {
  const Design d60{60, 0, 1, 1.4, 2};
  Design d45 = d60, d75 = d60, sr = d60, off = d60;
  d45.taper_angle = 45, d75.taper_angle = 75, sr.size_ratio = 1.8, off.offset = 5;
  EXPECT_EQ(local_maxima({0.1, 0.3, 0.2}), 1);
  EXPECT_EQ(local_maxima({0.3, 0.1, 0.2}), 2); // both ends
  // One peak inside the range: unique; a second peak or a peak at the end: not.
  auto f = paper_findings({curve(d60, {0.1, 0.5, 0.3}, 95)});
  EXPECT_EQ(finding(f, "unique_optimum").verdict, "holds");
  EXPECT_EQ(finding(f, "taper").verdict, "not checkable");
  EXPECT_EQ(finding(f, "size_ratio").verdict, "not checkable");
  f = paper_findings({curve(d60, {0.4, 0.2, 0.5, 0.3}, 100)});
  EXPECT_EQ(finding(f, "unique_optimum").verdict, "does not hold");
  f = paper_findings({curve(d60, {0.1, 0.2, 0.3}, 100)});
  EXPECT_EQ(finding(f, "unique_optimum").verdict, "does not hold");
  // Poorer at smaller angles: the best sigma rising with alpha holds, falling does not.
  f = paper_findings({curve(d45, {0.1, 0.3, 0.2}, 95), curve(d60, {0.2, 0.5, 0.3}, 95),
                      curve(d75, {0.2, 0.6, 0.3}, 95)});
  EXPECT_EQ(finding(f, "taper").verdict, "holds");
  f = paper_findings({curve(d45, {0.1, 0.7, 0.2}, 95), curve(d60, {0.2, 0.5, 0.3}, 95)});
  EXPECT_EQ(finding(f, "taper").verdict, "does not hold");
  // N_opt (the parabola's vertex: right of 95 rpm for the first curve, left for the second)
  // falling with the size ratio; an offset that improves on the regular channel.
  const std::vector<double> right{0.1, 0.5, 0.3}, left{0.2, 0.5, 0.1};
  f = paper_findings({curve(d60, right, 0), curve(sr, left, 0), curve(off, {0.2, 0.6, 0.3}, 0)});
  EXPECT_EQ(finding(f, "size_ratio").verdict, "holds") << finding(f, "size_ratio").evidence;
  EXPECT_EQ(finding(f, "offset").verdict, "holds");
  f = paper_findings({curve(d60, left, 0), curve(sr, right, 0), curve(off, {0.2, 0.4, 0.3}, 0)});
  EXPECT_EQ(finding(f, "size_ratio").verdict, "does not hold");
  EXPECT_EQ(finding(f, "offset").verdict, "does not hold");
  // An optimum at the end of the range may lie beyond it: not checkable.
  f = paper_findings({curve(d60, right, 0), curve(sr, {0.5, 0.3, 0.1}, 0)});
  EXPECT_EQ(finding(f, "size_ratio").verdict, "not checkable");
  // Designs are compared on the frequencies both cover: a wider range does not win by its
  // extra end (best sigma_s 0.5 against 0.4 on 90-100 rpm, although 0.9 at 105).
  f = paper_findings({curve(d45, {0.1, 0.5, 0.3}, 0), curve(d60, {0.2, 0.4, 0.3, 0.9}, 0)});
  EXPECT_EQ(finding(f, "taper").verdict, "does not hold");
  f = paper_findings({curve(d45, {0.1, 0.3, 0.2, 0.9}, 0), curve(d60, {0.2, 0.4, 0.3}, 0)});
  EXPECT_EQ(finding(f, "taper").verdict, "holds");
}

std::vector<std::string> lines(const fs::path& p) {
  std::istringstream in(testing::read_text(p));
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

TEST(SweepJob, GivesPredictsAnswerAtTheCalibratedDesignAndListsWhatItCannotRun) {
  const fs::path dir = fs::path(::testing::TempDir()) / "ratchet_sweep_job";
  fs::remove_all(dir);
  const fs::path t60 = calibration_at(dir / "a60", 60, 1), t75 = calibration_at(dir / "a75", 75, 2);
  const std::vector<std::string> base{"closures/table file=" + t60.string(), "time/end time=20000",
                                      "sweep/frequencies=95, 105, 115"};
  auto sweep = [&](std::vector<std::string> extra, const fs::path& out) {
    std::vector<std::string> o = base;
    o.insert(o.end(), extra.begin(), extra.end());
    SweepJob job;
    return testing::run_job_quietly(job, o, out);
  };
  ASSERT_EQ(sweep({}, dir / "one"), 0);
  {
    PredictJob predict;
    ASSERT_EQ(
        testing::run_job_quietly(predict,
                                 {"closures/source=table", "closures/table file=" + t60.string(),
                                  "time/end time=20000", "sweep/frequencies=95, 105, 115",
                                  "prediction/resamples=0"},
                                 dir / "predict"),
        0);
  }
  // The same model on the same closures: sigma_s at the observation time bit for bit.
  const auto s = lines(dir / "one" / "sweep.csv"), p = lines(dir / "predict" / "prediction.csv");
  ASSERT_EQ(s.size(), 4u);
  ASSERT_EQ(p.size(), 4u);
  for (int k = 1; k < 4; ++k) {
    std::vector<std::string> sc, pc;
    std::stringstream a(s[k]), b(p[k]);
    for (std::string c; std::getline(a, c, ',');) sc.push_back(c);
    for (std::string c; std::getline(b, c, ',');) pc.push_back(c);
    EXPECT_EQ(sc[8], "1");    // covered
    EXPECT_EQ(sc[10], pc[4]); // sigma_observed
    EXPECT_EQ(sc[9], pc[1]);  // sigma_steady
  }

  // Two angles and a size ratio nobody calibrated: an error before anything is written ...
  const std::vector<std::string> wide{"design sweep/closure tables=" + t75.string(),
                                      "design sweep/taper angles=60, 70, 75",
                                      "design sweep/size ratios=1.4, 1.8"};
  EXPECT_EQ(sweep(wide, dir / "refused"), 2);
  EXPECT_FALSE(fs::exists(dir / "refused"));
  // ... or, skipped, the covered ones run and the others are listed with their calibration.
  std::vector<std::string> skip = wide;
  skip.push_back("design sweep/outside calibration=skip");
  ASSERT_EQ(sweep(skip, dir / "skip"), 0);
  const io::Json j = io::read_json((dir / "skip" / "summary.json").string());
  EXPECT_EQ(j["points"]["covered"].get<int>(), 9);
  EXPECT_EQ(j["points"]["outside"].get<int>(), 9);
  EXPECT_EQ(j["designs"].get<int>(), 6);
  // The push doubles from 60 to 75 degrees: the model's answer must differ between them.
  const auto d = lines(dir / "skip" / "designs.csv");
  ASSERT_EQ(d.size(), 7u); // header, then alpha 60, 70, 75 x s_r 1.4, 1.8
  auto best_sigma = [](const std::string& row) {
    std::stringstream cells(row);
    std::string c;
    for (int k = 0; k <= 9; ++k) std::getline(cells, c, ',');
    return c;
  };
  EXPECT_EQ(best_sigma(d[2]), "nan"); // s_r = 1.8: not run
  EXPECT_NE(best_sigma(d[1]), best_sigma(d[5]));
  EXPECT_NE(best_sigma(d[1]), "nan");
  const std::string script = testing::read_text(dir / "skip" / "calibrate_missing.sh");
  EXPECT_NE(script.find("grains/size ratio=1.8"), std::string::npos);
  EXPECT_EQ(script.find("grains/size ratio=1.4"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "skip" / "closures_family_1.csv"));

  // Bad input: no table, a fractional number of sections, a design the geometry rejects.
  {
    SweepJob job;
    EXPECT_EQ(testing::run_job_quietly(job, {"time/end time=20000"}, dir / "bad"), 2);
  }
  EXPECT_EQ(sweep({"design sweep/sections=2.5"}, dir / "bad"), 2);
  EXPECT_EQ(sweep({"design sweep/size ratios=9"}, dir / "bad"), 2);
  EXPECT_FALSE(fs::exists(dir / "bad"));
}

// model/earth pressure = per layer (the default) takes each layer's K from the family tables:
// a table without the two columns gives the common model's sweep to the last digit, one with
// them another sweep.
TEST(SweepJob, PerLayerEarthPressureComesFromTheTables) {
  const fs::path dir = fs::path(::testing::TempDir()) / "ratchet_sweep_per_layer";
  fs::remove_all(dir);
  const fs::path bare = calibration_at(dir / "bare", 60, 1),
                 with_k = calibration_at(dir / "k", 60, 1);
  {
    std::ifstream in(with_k);
    std::stringstream out;
    std::string line;
    for (bool header = true; std::getline(in, line); header = false)
      out << line << (header ? ",earth_pressure_big,earth_pressure_small" : ",1.1,2.5") << "\n";
    in.close();
    std::ofstream(with_k) << out.str();
    // ... and their errors, which the smoothing weighs by.
    std::ifstream errors_in(dir / "k" / "calibration.csv");
    std::stringstream errors;
    for (bool header = true; std::getline(errors_in, line); header = false)
      errors << line
             << (header ? ",earth_pressure_big_error,earth_pressure_small_error" : ",0.05,0.1")
             << "\n";
    errors_in.close();
    std::ofstream(dir / "k" / "calibration.csv") << errors.str();
  }
  auto sweep = [&](const fs::path& table, const std::string& model, const fs::path& out) {
    SweepJob job;
    return testing::run_job_quietly(job,
                                    {"closures/table file=" + table.string(), "time/end time=20000",
                                     "sweep/frequencies=95, 105", "model/earth pressure=" + model},
                                    out);
  };
  ASSERT_EQ(sweep(bare, "per layer", dir / "bare_per_layer"), 0);
  ASSERT_EQ(sweep(bare, "common", dir / "bare_common"), 0);
  ASSERT_EQ(sweep(with_k, "per layer", dir / "k_per_layer"), 0);
  const auto rows = lines(dir / "bare_per_layer" / "sweep.csv");
  EXPECT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows, lines(dir / "bare_common" / "sweep.csv"));
  EXPECT_NE(lines(dir / "k_per_layer" / "sweep.csv"), rows);
}

} // namespace
} // namespace ratchet
