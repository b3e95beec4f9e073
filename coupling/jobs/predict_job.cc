// SPDX-License-Identifier: MIT
#include "coupling/jobs/predict_job.h"

#include "coupling/base/csv_cells.h"
#include "coupling/base/input_file.h"
#include "coupling/base/parameter_error.h"
#include "coupling/base/wall_clock.h"
#include "coupling/io/json.h"
#include "coupling/io/parameter_file.h"
#include "coupling/jobs/calibrate_job.h"
#include "coupling/prediction/closure_smoothing.h"
#include "coupling/version.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>
#include <vector>

namespace ratchet {

namespace fs = std::filesystem;

void PredictJob::declare(ParameterRegistry& r) {
  case_.declare(r);
  prediction_.declare(r);
}

std::map<std::string, std::string> PredictJob::calibration_parameters(const std::string& path) {
  io::ParameterFile calibration;
  CalibrateJob scene;
  scene.declare(calibration);
  try {
    calibration.parse_file(path);
  } catch (const std::exception& e) {
    throw ParameterError("the calibration's parameters " + path + " cannot be read: " + e.what());
  }
  std::map<std::string, std::string> values;
  for (const auto& [name, value] : calibration.values()) values[name] = value;
  return values;
}

namespace {

// Whether two parameter values say the same: entry by entry of a comma list, as numbers where
// both parse as numbers ("14" and "14.0" are one width), else as trimmed text.
bool same_value(const std::string& a, const std::string& b) {
  const auto x = split_csv(a), y = split_csv(b);
  if (x.size() != y.size()) return false;
  for (std::size_t k = 0; k < x.size(); ++k) {
    double u = 0, v = 0;
    const bool numeric = io::parse_double(x[k], u) && io::parse_double(y[k], v);
    if (numeric ? std::abs(u - v) > 1e-12 * std::max(std::abs(u), std::abs(v)) : x[k] != y[k])
      return false;
  }
  return true;
}

} // namespace

std::string PredictJob::scene_differences(const std::map<std::string, std::string>& values,
                                          const std::string& there) const {
  const auto mine = definition_values(definition());
  std::string differences;
  int shown = 0;
  for (const auto& [name, value] : values) {
    const bool scene_parameter = name.rfind("channel/", 0) == 0 || name.rfind("grains/", 0) == 0 ||
                                 name == "shaking/amplitude" ||
                                 name == "shaking/small grain diameter";
    const auto it = mine.find(name);
    if (scene_parameter && it != mine.end() && !same_value(it->second, value) && shown++ < 3)
      differences += (differences.empty() ? "" : "; ") + name + " is " + it->second + " here, " +
                     value + " " + there;
  }
  return differences;
}

void PredictJob::check_scene(const std::string& path) const {
  const std::string differences =
      scene_differences(calibration_parameters(path), "in the calibration");
  if (!differences.empty())
    throw ParameterError("closures/table file = " + table_path_ +
                         " was calibrated for another scene (" + path + "): " + differences +
                         " (calibrate this scene with 'ratchet calibrate')");
}

std::string PredictJob::prepare(const std::string& case_dir, bool /*resuming*/) {
  if (case_.closures.source != "table")
    throw ParameterError("closures/source = " + case_.closures.source +
                         ": 'ratchet predict' needs a calibrated closure table (--closures "
                         "TABLE, or closures/source = table with closures/table file)");
  case_.prepare(case_dir); // reads the table; a sweep frequency outside it is an error
  fs::path table = case_.closures.table_file;
  if (table.is_relative() && !case_dir.empty()) table = fs::path(case_dir) / table;
  table_path_ = table.string();
  try {
    table_ = read_closure_rows(table_path_);
    frequencies_ = case_.sweep.frequencies.empty() ? table_.rpm : case_.sweep.frequencies;
    errors_path_ = prediction_.errors_file;
    if (!errors_path_.empty() && fs::path(errors_path_).is_relative() && !case_dir.empty())
      errors_path_ = (fs::path(case_dir) / errors_path_).string();
    if (errors_path_.empty() && fs::is_regular_file(table.parent_path() / "calibration.csv"))
      errors_path_ = (table.parent_path() / "calibration.csv").string();
    if (!errors_path_.empty()) errors_ = read_closure_errors(errors_path_, table_);
  } catch (const std::invalid_argument& e) {
    throw ParameterError(e.what());
  }
  // Every frequency the job runs, not only the case's: the model's K there (K_s >= K_b).
  try {
    for (double n : frequencies_) case_.model.applied_to(case_.closures.at_frequency(n));
  } catch (const std::invalid_argument& e) {
    throw ParameterError(e.what());
  }
  if (prediction_.smoothing.on() && errors_path_.empty())
    throw ParameterError("prediction/smoothing = " + prediction_.smoothing.mode +
                         " weighs each closure by its errors, but there are none (no "
                         "calibration.csv beside " +
                         table_path_ + " and prediction/errors file is empty; allowed: none)");
  if (prediction_.resamples > 0 && errors_path_.empty())
    throw ParameterError("prediction/resamples = " + std::to_string(prediction_.resamples) +
                         " but there are no closure errors (no calibration.csv beside " +
                         table_path_ + " and prediction/errors file is empty; allowed: 0)");
  if (fs::is_regular_file(table.parent_path() / "parameters.prm"))
    check_scene((table.parent_path() / "parameters.prm").string());
  // The smoothed table replaces the measured one for the nominal curve (and for whatever a
  // derived job reruns of case_), with a row at each frequency run; the resamples are drawn
  // around it, then smoothed again (resample_smoothed). Here, so that --validate sees a
  // smoothed closure the model cannot take.
  centre_ = table_;
  smoothed_.clear();
  if (prediction_.smoothing.on()) {
    const double density_ratio = case_.closures.values.density_ratio;
    try {
      centre_ = smooth_in_frequency(table_, errors_, prediction_.smoothing.degree, density_ratio);
      smoothed_rows_ = smooth_in_frequency(table_, errors_, prediction_.smoothing.degree,
                                           density_ratio, &smoothed_, frequencies_);
      case_.closures.use_table(continuum::ClosureTable::read_text(closure_rows_csv(smoothed_rows_),
                                                                  table_path_ + ", smoothed in N"));
      for (double n : frequencies_) case_.model.applied_to(case_.closures.at_frequency(n));
    } catch (const std::invalid_argument& e) {
      throw ParameterError(std::string(e.what()) + " (prediction/smoothing = " +
                           prediction_.smoothing.mode + "; allowed: none, polynomial)");
    }
  }
  char text[200];
  std::snprintf(text, sizeof text, "%zu frequencies %g-%g rpm, %d resamples, table %s",
                frequencies_.size(), frequencies_.front(), frequencies_.back(),
                prediction_.resamples, table_path_.c_str());
  return text + ("; earth pressure: " + case_.earth_pressure_in_use(frequencies_));
}

namespace {

std::string number(double v) {
  return csv_number(v);
}

io::Json estimate(double nominal, const std::vector<double>& samples) {
  io::Json j;
  j["nominal"] = nominal;
  if (samples.size() >= 2) {
    double m = 0, ss = 0;
    for (double x : samples) m += x / samples.size();
    for (double x : samples) ss += (x - m) * (x - m);
    j["resampled_mean"] = m;
    j["resampled_sd"] = std::sqrt(ss / (samples.size() - 1));
    j["resampled_p16"] = percentile(samples, 0.16);
    j["resampled_p84"] = percentile(samples, 0.84);
  }
  return j;
}

} // namespace

Status PredictJob::run(OutputFolder& out, const JobOptions& opt) {
  const double start = wall_now();
  std::printf("Ratchet %s predict: %zu frequencies, observation at %g cycles, %d resamples\n",
              kVersion, frequencies_.size(), prediction_.observation_cycles, prediction_.resamples);
  const bool smoothing = prediction_.smoothing.on();
  if (smoothing) out.write("closures_smoothed.csv", closure_rows_csv(smoothed_rows_));
  nominal_ = predict_curve(
      case_, frequencies_, prediction_.observation_cycles, [&](const PredictedPoint& p) {
        if (!opt.quiet)
          std::printf("  N = %6.1f rpm: sigma_s = %.4f steady%s, %.4f at %g "
                      "cycles, P' = %.4g, kappa = %.4g\n",
                      p.rpm, p.sigma_steady, p.steady ? "" : " (NOT steady)", p.sigma_observed,
                      prediction_.observation_cycles, p.pressure_gradient, p.kappa);
      });
  nominal_seconds_ = wall_now() - start;
  const PredictedCurve& nominal = nominal_;
  const double nominal_seconds = nominal_seconds_;
  std::vector<PredictedCurve>& resampled = resampled_;
  resampled.clear();
  std::vector<std::string> failures;
  for (int k = 0; k < prediction_.resamples; ++k) {
    char name[48];
    std::snprintf(name, sizeof name, "resamples/closures_%04d.csv", k);
    ClosureRows rows;
    try {
      const auto seed = static_cast<unsigned long long>(prediction_.seed) * 100003ULL + k;
      rows = smoothing ? resample_smoothed(centre_, errors_, case_.closures.values, seed,
                                           prediction_.smoothing.degree, frequencies_)
                       : resample(table_, errors_, case_.closures.values, seed);
    } catch (const std::invalid_argument& e) { // closures the model cannot take
      failures.push_back(std::string(name) + ": " + e.what());
      continue;
    }
    out.write(name, closure_rows_csv(rows)); // a write failure fails the job
    ContinuumCase c = case_;
    c.closures.table_file = fs::absolute(out.file(name)).string();
    try {
      c.closures.load("");
      resampled.push_back(predict_curve(c, frequencies_, prediction_.observation_cycles));
    } catch (const std::exception& e) {
      failures.push_back(std::string(name) + ": " + e.what());
    }
    if (!opt.quiet && (k + 1) % 4 == 0)
      std::printf("  resample %d/%d  elapsed %s  ETA %s\n", k + 1, prediction_.resamples,
                  clock_text(wall_now() - start).c_str(),
                  clock_text((wall_now() - start - nominal_seconds) / (k + 1) *
                             (prediction_.resamples - k - 1))
                      .c_str());
  }

  // prediction.csv: the nominal curve with the resamples' 16-84 % band.
  std::ostringstream csv;
  csv << "frequency,sigma_steady,sigma_steady_p16,sigma_steady_p84,sigma_observed,"
         "sigma_observed_p16,sigma_observed_p84";
  for (double psi : case_.output.shift_percentages) csv << ",ybar_s_" << number(psi);
  csv << ",pressure_gradient,kappa,steady,pressure_gradient_observed,kappa_observed\n";
  for (std::size_t i = 0; i < nominal.points.size(); ++i) {
    const PredictedPoint& p = nominal.points[i];
    std::vector<double> st, ob;
    for (const auto& r : resampled) {
      st.push_back(r.points[i].sigma_steady);
      ob.push_back(r.points[i].sigma_observed);
    }
    csv << number(p.rpm) << "," << number(p.sigma_steady) << "," << number(percentile(st, 0.16))
        << "," << number(percentile(st, 0.84)) << "," << number(p.sigma_observed) << ","
        << number(percentile(ob, 0.16)) << "," << number(percentile(ob, 0.84));
    for (double y : p.shift_steady) csv << "," << number(y);
    csv << "," << number(p.pressure_gradient) << "," << number(p.kappa) << "," << (p.steady ? 1 : 0)
        << "," << number(p.pressure_gradient_observed) << "," << number(p.kappa_observed) << "\n";
  }
  out.write("prediction.csv", csv.str());

  std::vector<double> best_steady, best_observed;
  for (const auto& r : resampled)
    best_steady.push_back(r.best_steady), best_observed.push_back(r.best_observed);
  io::Json& j = summary_;
  j = io::Json::object();
  j["status"] = status_name(Status::completed);
  j["ratchet_version"] = kVersion;
  j["closure_table"] = table_path_;
  j["closure_errors"] = errors_path_;
  j["frequencies"] = frequencies_;
  j["observation_cycles"] = prediction_.observation_cycles;
  j["earth_pressure"] = case_.earth_pressure_in_use(frequencies_);
  j["smoothing"] = {{"mode", prediction_.smoothing.mode}, {"degree", prediction_.smoothing.degree}};
  if (smoothing) {
    io::Json list = io::Json::array();
    for (const SmoothedClosure& s : smoothed_) list.push_back(s.json());
    j["smoothing"]["closures"] = list;
  }
  j["optimal_frequency_steady"] = estimate(nominal.best_steady, best_steady);
  j["optimal_frequency_observed"] = estimate(nominal.best_observed, best_observed);
  j["resamples"] = {
      {"asked", prediction_.resamples}, {"completed", resampled.size()}, {"failed", failures}};
  j["wall_seconds"] = {{"total", wall_now() - start}, {"nominal", nominal_seconds}};
  j["files"] = {"prediction.csv", "resamples/"};
  if (smoothing) j["files"].push_back("closures_smoothed.csv");
  if (write_summary_) out.write("summary.json", j.dump(2) + "\n");

  auto spread = [](const std::vector<double>& v) {
    if (v.size() < 2) return std::string();
    double m = 0, ss = 0;
    for (double x : v) m += x / v.size();
    for (double x : v) ss += (x - m) * (x - m);
    char text[64];
    std::snprintf(text, sizeof text, " +- %.1f", std::sqrt(ss / (v.size() - 1)));
    return std::string(text);
  };
  std::printf("optimal frequency: N_opt = %.1f rpm%s at steady state, %.1f rpm%s at %g cycles "
              "(spread over %zu resampled tables)\n",
              nominal.best_steady, spread(best_steady).c_str(), nominal.best_observed,
              spread(best_observed).c_str(), prediction_.observation_cycles, resampled.size());
  for (const auto& f : failures) std::fprintf(stderr, "ratchet: warning: %s\n", f.c_str());
  std::printf("done in %.2f s; output in %s (plot: cases/plot_prediction.py %s)\n",
              wall_now() - start, out.path().c_str(), out.path().c_str());
  return Status::completed;
}

} // namespace ratchet
