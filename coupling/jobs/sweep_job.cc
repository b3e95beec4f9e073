// SPDX-License-Identifier: MIT
#include "coupling/jobs/sweep_job.h"

#include "coupling/base/csv_cells.h"
#include "coupling/base/input_file.h"
#include "coupling/base/parameter_error.h"
#include "coupling/base/wall_clock.h"
#include "coupling/calibration/ranks.h"
#include "coupling/channel_mapping.h"
#include "coupling/io/json.h"
#include "coupling/sweep/paper_findings.h"
#include "coupling/version.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

namespace ratchet {

namespace fs = std::filesystem;

void SweepJob::declare(ParameterRegistry& r) {
  case_.declare(r);
  design_.declare(r);
}

std::vector<double> SweepJob::covered_frequencies(const DesignPoints& p) const {
  std::vector<double> n;
  for (std::size_t k = 0; k < frequencies_.size(); ++k)
    if (p.coverage[k].family >= 0) n.push_back(frequencies_[k]);
  return n;
}

double SweepJob::objective_sigma(const PredictedPoint& q) const {
  return design_.objective == "steady" ? q.sigma_steady : q.sigma_observed;
}

double SweepJob::objective_best(const PredictedCurve& c) const {
  return design_.objective == "steady" ? c.best_steady : c.best_observed;
}

int SweepJob::DesignPoints::family() const {
  for (const Coverage& c : coverage)
    if (c.family >= 0) return c.family;
  return -1;
}

namespace {

std::string number(double v) {
  return csv_number(v);
}

} // namespace

std::string SweepJob::prepare(const std::string& case_dir, bool /*resuming*/) {
  // The tables: closures/table file (--closures) and design sweep/closure tables.
  tables_.clear();
  for (const std::string* list : {&case_.closures.table_file, &design_.closure_tables})
    for (const std::string& t : split_csv(*list)) {
      if (t.empty()) continue;
      fs::path p(t);
      if (p.is_relative() && !case_dir.empty()) p = fs::path(case_dir) / p;
      tables_.push_back(p.string());
    }
  if (tables_.empty())
    throw ParameterError("closures/table file and design sweep/closure tables are empty: "
                         "'ratchet sweep' needs calibrated closure tables (--closures "
                         "TABLE, from 'ratchet calibrate')");
  // The case itself is checked without a table: each design gets its family's.
  const std::string source = case_.closures.source;
  case_.closures.source = "constants";
  case_.prepare(case_dir);
  case_.closures.source = source;
  if (design_.objective == "observed" && !(design_.observation_cycles > 0))
    throw ParameterError("design sweep/observation cycles = 0 with design sweep/objective = "
                         "observed: nothing has happened at t = 0 (allowed: (0, 1e7] cycles, "
                         "or objective = steady)");
  const std::vector<CalibratedScene> scenes = read_calibrated_scenes(tables_);
  frequencies_ = case_.sweep.frequencies;
  if (frequencies_.empty()) { // every frequency of every table
    std::set<double> all;
    try {
      for (const CalibratedScene& s : scenes)
        for (double n : read_closure_rows(s.table_path).rpm) all.insert(n);
    } catch (const std::invalid_argument& e) {
      throw ParameterError(std::string(e.what()) +
                           " ('ratchet sweep' reads the per-angle tables of 'ratchet "
                           "calibrate', not a merged one)");
    }
    frequencies_.assign(all.begin(), all.end());
  }
  // Smoothed, each angle's table also holds the polynomial at every frequency the sweep runs.
  families_ = calibration_families(scenes, design_.smoothing, frequencies_);

  designs_.clear();
  covered_points_ = outside_points_ = 0;
  std::vector<std::string> outside;
  for (const Design& d : design_grid(design_, case_.experiment)) {
    DesignPoints p{d, design_experiment(case_.experiment, d), {}, {}};
    try {
      channel_profile(p.experiment.channel, case_.model.geometry);
    } catch (const ParameterError& e) {
      throw ParameterError("design " + d.label() + ": " + e.what());
    }
    if (case_.model.cells(d.sections) > 2000000)
      throw ParameterError("design " + d.label() +
                           ": model/cells per section x design sweep/"
                           "sections x 2^model/refinements = " +
                           std::to_string(case_.model.cells(d.sections)) +
                           " cells (allowed: at most 2000000)");
    if (p.experiment.grains.small_count + p.experiment.grains.big_count == 0)
      throw ParameterError("design " + d.label() + " holds no grains (design sweep/fills)");
    for (double rpm : frequencies_) {
      Coverage c = coverage(families_, p.experiment, rpm);
      if (c.family >= 0) {
        // The closures there must be ones the model can take (r <= 1, mobilities >= 0).
        continuum::ClosureParameters closures = case_.closures;
        closures.use_table(families_[c.family].table);
        closures.taper_angle_deg = d.taper_angle;
        try {
          case_.model.applied_to(closures.at_frequency(rpm));
        } catch (const std::invalid_argument& e) {
          throw ParameterError("design " + d.label() + ", " + number(rpm) + " rpm: " + e.what());
        }
        ++covered_points_;
      } else {
        ++outside_points_;
        // The first few distinct reasons (a missing angle repeats at every N).
        if (outside.size() < 3 &&
            std::none_of(outside.begin(), outside.end(), [&](const std::string& o) {
              return o.find(c.reason) != std::string::npos;
            }))
          outside.push_back(d.label() + ", " + number(rpm) + " rpm: " + c.reason);
      }
      p.coverage.push_back(c);
    }
    designs_.push_back(std::move(p));
  }
  if (outside_points_ > 0 && (design_.outside == "error" || covered_points_ == 0)) {
    std::string list;
    for (const auto& o : outside) list += (list.empty() ? "" : "; ") + o;
    throw ParameterError(std::to_string(outside_points_) + " of " +
                         std::to_string(covered_points_ + outside_points_) +
                         " design points lie outside the calibrations (" + list +
                         (outside_points_ > 3 ? "; ..." : "") + ")" +
                         (covered_points_ == 0
                              ? ": nothing to run"
                              : ": design sweep/outside calibration = skip runs the others "
                                "and writes calibrate_missing.sh"));
  }
  char text[200];
  std::snprintf(text, sizeof text,
                "%zu designs x %zu frequencies: %d points covered, %d outside; "
                "%zu calibration famil%s",
                designs_.size(), frequencies_.size(), covered_points_, outside_points_,
                families_.size(), families_.size() == 1 ? "y" : "ies");
  return text;
}

std::string SweepJob::missing_calibrations_script(const fs::path& folder) const {
  // One calibration per missing scene at its taper angle, at the frequencies it lacks.
  std::map<std::string, std::pair<const DesignPoints*, std::set<double>>> missing;
  for (const DesignPoints& p : designs_)
    for (std::size_t k = 0; k < frequencies_.size(); ++k) {
      if (p.coverage[k].family >= 0) continue;
      const Experiment& e = p.experiment;
      // The closures are local: designs that differ only in the sections share a calibration.
      char key[300];
      std::snprintf(key, sizeof key, "%.12g|%s|%.12g|%.12g|%.12g", e.channel.taper_angle_deg,
                    e.channel.layout.c_str(), e.channel.offset, e.grains.size_ratio, p.design.fill);
      auto& m = missing[key];
      if (!m.first) m.first = &p;
      m.second.insert(frequencies_[k]);
    }
  // The DEM settings (contact, integration, calibration protocol) of the first table's
  // calibration; the scene is the design's, every parameter of it set.
  const std::string base =
      fs::absolute(fs::path(families_.front().tables.front()).parent_path() / "parameters.prm")
          .string();
  std::ostringstream s;
  s << "#!/bin/sh\n# Calibrations that would cover the design points this sweep could not run "
       "(sweep.csv, covered = 0):\n# the first table's calibration settings with each missing "
       "design's scene, at the\n# frequencies it lacks. Each is an hour or more of DEM on two "
       "cores. Run from anywhere:\n# the calibrations land beside this script.\nset -e\n"
       "ratchet=${RATCHET:-ratchet}\ncd \"$(dirname \"$0\")\"\n";
  int k = 0;
  std::string tables;
  for (const auto& [key, m] : missing) {
    std::string rpm;
    for (double n : m.second) rpm += (rpm.empty() ? "" : ",") + number(n);
    const std::string dir = "calibration-" + std::to_string(++k);
    s << "\n# " << m.first->design.label() << "\n\"$ratchet\" calibrate \"" << base
      << "\" --output-dir " << dir << " \\\n  --set \"calibration/frequencies=" << rpm << "\"";
    for (const std::string& setting : scene_settings(m.first->experiment))
      s << " \\\n  --set \"" << setting << "\"";
    s << "\n";
    tables += (tables.empty() ? "" : ",") + (folder / dir / "closures.csv").string();
  }
  s << "\n# Then the same sweep with --set \"design sweep/closure tables=" << tables << "\"\n";
  return s.str();
}

int SweepJob::agree(int code) {
  return ranks::max(code);
}

Status SweepJob::compute(const JobOptions& opt) {
  run_designs(opt);
  return Status::completed;
}

void SweepJob::run_designs(const JobOptions& opt) {
  if (ranks::size() == 1) return run_designs_on_ranks(opt);
  // A failure on one rank would leave the others waiting in the sum.
  try {
    run_designs_on_ranks(opt);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ratchet: rank %d: %s\n", ranks::rank(), printable_line(e.what()).c_str());
    ranks::abort(1);
  }
}

void SweepJob::run_designs_on_ranks(const JobOptions& opt) {
  const double start = wall_now();
  const int rank = ranks::rank(), size = ranks::size();
  int done = 0, mine = 0;
  for (DesignPoints& p : designs_) {
    const std::vector<double> n = covered_frequencies(p);
    if (n.empty() || mine++ % size != rank) continue;
    ContinuumCase c = case_;
    c.experiment = p.experiment;
    c.closures.use_table(families_[p.family()].table);
    c.closures.taper_angle_deg = p.design.taper_angle;
    p.curve = predict_curve(c, n, design_.observation_cycles);
    done += static_cast<int>(n.size());
    if (!opt.quiet && rank == 0) { // rank 0's share stands for all (round-robin)
      const double elapsed = wall_now() - start;
      const double share = static_cast<double>(covered_points_) / size;
      double top = -1;
      for (const PredictedPoint& q : p.curve.points) top = std::max(top, objective_sigma(q));
      std::printf("  %s: N_opt = %.1f rpm, best sigma_s = %.4f (%s)  [%d/%d points, elapsed "
                  "%s, ETA %s]\n",
                  p.design.label().c_str(), objective_best(p.curve), top, design_.objective.c_str(),
                  done, covered_points_, clock_text(elapsed).c_str(),
                  clock_text(elapsed / done * std::max(0.0, share - done)).c_str());
    }
  }
  if (size == 1) return;
  // Every rank's curves to every rank: each value is set by its design's rank, 0 elsewhere.
  const std::size_t psi = case_.output.shift_percentages.size(), per_point = 8 + psi;
  std::vector<double> packed;
  mine = 0;
  for (DesignPoints& p : designs_) {
    const std::size_t points = covered_frequencies(p).size();
    if (points == 0) continue;
    const bool own = mine++ % size == rank;
    packed.push_back(own ? p.curve.best_steady : 0);
    packed.push_back(own ? p.curve.best_observed : 0);
    for (std::size_t k = 0; k < points; ++k) {
      if (!own) {
        packed.insert(packed.end(), per_point, 0.0);
        continue;
      }
      const PredictedPoint& q = p.curve.points[k];
      for (double v : {q.rpm, q.sigma_steady, q.sigma_observed, q.pressure_gradient, q.kappa,
                       q.pressure_gradient_observed, q.kappa_observed, q.steady ? 1.0 : 0.0})
        packed.push_back(v);
      packed.insert(packed.end(), q.shift_steady.begin(), q.shift_steady.end());
    }
  }
  ranks::sum(packed);
  std::size_t at = 0;
  for (DesignPoints& p : designs_) {
    const std::size_t points = covered_frequencies(p).size();
    if (points == 0) continue;
    p.curve.best_steady = packed[at++], p.curve.best_observed = packed[at++];
    p.curve.points.resize(points);
    for (PredictedPoint& q : p.curve.points) {
      const double* v = &packed[at];
      q.rpm = v[0], q.sigma_steady = v[1], q.sigma_observed = v[2], q.pressure_gradient = v[3];
      q.kappa = v[4], q.pressure_gradient_observed = v[5], q.kappa_observed = v[6];
      q.steady = v[7] != 0;
      q.shift_steady.assign(v + 8, v + 8 + psi);
      at += per_point;
    }
  }
}

Status SweepJob::run(OutputFolder& out, const JobOptions& opt) {
  const double start = wall_now();
  std::printf("Ratchet %s sweep: %zu designs x %zu frequencies, %d points covered, %d outside, "
              "%d rank(s)\n",
              kVersion, designs_.size(), frequencies_.size(), covered_points_, outside_points_,
              ranks::size());
  for (const CalibrationFamily& f : families_)
    for (const std::string& c : f.dropped_columns)
      std::printf("note: closure %s is not in every table of %s's scene: left out, the "
                  "case's constant (closures/) stands in at every angle\n",
                  c.c_str(), f.tables.front().c_str());
  run_designs(opt);
  const double model_seconds = wall_now() - start;

  // sweep.csv: every design point, covered or not.
  std::ostringstream csv;
  csv << "taper_angle,offset,sections,fill,size_ratio,small_count,big_count,frequency,covered,"
         "sigma_steady,sigma_observed";
  for (double psi : case_.output.shift_percentages) csv << ",ybar_s_" << number(psi);
  csv << ",pressure_gradient,kappa,pressure_gradient_observed,kappa_observed,steady,note\n";
  std::vector<DesignResult> results;
  for (const DesignPoints& p : designs_) {
    const Design& d = p.design;
    DesignResult r{d, {}, {}, 0, 0};
    std::size_t j = 0; // index into the curve's (covered) points
    for (std::size_t k = 0; k < frequencies_.size(); ++k) {
      csv << number(d.taper_angle) << "," << number(d.offset) << "," << d.sections << ","
          << number(d.fill) << "," << number(d.size_ratio) << "," << p.experiment.grains.small_count
          << "," << p.experiment.grains.big_count << "," << number(frequencies_[k]) << ",";
      if (p.coverage[k].family < 0) {
        csv << "0,nan,nan";
        for (std::size_t i = 0; i < case_.output.shift_percentages.size(); ++i) csv << ",nan";
        csv << ",nan,nan,nan,nan,0," << csv_text(p.coverage[k].reason) << "\n";
        continue;
      }
      const PredictedPoint& q = p.curve.points[j++];
      csv << "1," << number(q.sigma_steady) << "," << number(q.sigma_observed);
      for (double y : q.shift_steady) csv << "," << number(y);
      csv << "," << number(q.pressure_gradient) << "," << number(q.kappa) << ","
          << number(q.pressure_gradient_observed) << "," << number(q.kappa_observed) << ","
          << (q.steady ? 1 : 0) << ",\n";
      r.rpm.push_back(q.rpm);
      r.sigma.push_back(objective_sigma(q));
    }
    if (!r.rpm.empty()) {
      r.best_frequency = objective_best(p.curve);
      r.best_sigma = -1; // below any sigma_s; a NaN (a failed point) never ranks
      for (double v : r.sigma)
        if (std::isfinite(v)) r.best_sigma = std::max(r.best_sigma, v);
    }
    results.push_back(r);
  }
  out.write("sweep.csv", csv.str());

  // designs.csv: one line per design; the best design.
  std::ostringstream dcsv;
  dcsv << "taper_angle,offset,sections,fill,size_ratio,covered_frequencies,frequency_min,"
          "frequency_max,optimal_frequency,best_sigma,local_maxima\n";
  const DesignResult* best = nullptr;
  for (const DesignResult& r : results) {
    const Design& d = r.design;
    dcsv << number(d.taper_angle) << "," << number(d.offset) << "," << d.sections << ","
         << number(d.fill) << "," << number(d.size_ratio) << "," << r.rpm.size() << ",";
    if (r.rpm.empty()) {
      dcsv << "nan,nan,nan,nan,0\n";
      continue;
    }
    dcsv << number(r.rpm.front()) << "," << number(r.rpm.back()) << "," << number(r.best_frequency)
         << "," << number(r.best_sigma) << "," << local_maxima(r.sigma) << "\n";
    if (r.best_sigma >= 0 && (!best || r.best_sigma > best->best_sigma)) best = &r;
  }
  out.write("designs.csv", dcsv.str());
  for (std::size_t f = 0; f < families_.size(); ++f)
    out.write(
        "closures_family_" + std::to_string(f + 1) + ".csv",
        "# The closure tables of one calibrated scene by taper angle, as 'ratchet sweep' "
        "interpolates them" +
            std::string(design_.smoothing.on() ? " (smoothed in N at each angle)" : "") + ": " +
            [&] {
              std::string t;
              for (const auto& s : families_[f].tables) t += (t.empty() ? "" : ", ") + s;
              return t;
            }() +
            "\n" + families_[f].merged_csv);
  if (outside_points_ > 0)
    out.write("calibrate_missing.sh", missing_calibrations_script(fs::absolute(out.path())));

  const std::vector<Finding> findings = paper_findings(results);
  // An optimum at an end of its design's covered N range may lie beyond it.
  const bool best_at_edge = best && (best->best_frequency <= best->rpm.front() ||
                                     best->best_frequency >= best->rpm.back());
  io::Json j = io::Json::object();
  j["status"] = status_name(Status::completed);
  j["ratchet_version"] = kVersion;
  j["closure_tables"] = tables_;
  std::vector<std::string> dropped;
  for (const CalibrationFamily& f : families_)
    dropped.insert(dropped.end(), f.dropped_columns.begin(), f.dropped_columns.end());
  j["dropped_closures"] = dropped;
  j["objective"] = design_.objective;
  j["observation_cycles"] = design_.observation_cycles;
  j["smoothing"] = {{"mode", design_.smoothing.mode}, {"degree", design_.smoothing.degree}};
  if (design_.smoothing.on()) {
    io::Json list = io::Json::array();
    for (std::size_t f = 0; f < families_.size(); ++f)
      for (const CalibrationFamily::AngleSmoothing& a : families_[f].smoothing)
        for (const SmoothedClosure& s : a.closures) {
          io::Json entry = s.json();
          entry["family"] = f + 1;
          entry["taper_angle"] = a.taper_angle;
          list.push_back(entry);
        }
    j["smoothing"]["closures"] = list;
  }
  j["designs"] = designs_.size();
  j["frequencies"] = frequencies_;
  j["points"] = {{"covered", covered_points_}, {"outside", outside_points_}};
  j["ranks"] = ranks::size();
  if (best) {
    const Design& d = best->design;
    j["best_design"] = {{"taper_angle", d.taper_angle}, {"offset", d.offset},
                        {"sections", d.sections},       {"fill", d.fill},
                        {"size_ratio", d.size_ratio},   {"optimal_frequency", best->best_frequency},
                        {"sigma", best->best_sigma}};
    j["best_design"]["at_range_edge"] = best_at_edge;
  }
  io::Json jf = io::Json::array();
  for (const Finding& f : findings)
    jf.push_back({{"name", f.name},
                  {"statement", f.statement},
                  {"verdict", f.verdict},
                  {"evidence", f.evidence}});
  j["paper_findings"] = jf;
  j["wall_seconds"] = {{"total", wall_now() - start},
                       {"model", model_seconds},
                       {"per_point", covered_points_ ? model_seconds / covered_points_ : 0.0}};
  std::vector<std::string> files{"sweep.csv", "designs.csv"};
  if (outside_points_ > 0) files.push_back("calibrate_missing.sh");
  j["files"] = files;
  out.write("summary.json", j.dump(2) + "\n");

  if (best)
    std::printf("best design: %s at N = %.1f rpm, sigma_s = %.4f (%s)\n",
                best->design.label().c_str(), best->best_frequency, best->best_sigma,
                design_.objective.c_str());
  if (best_at_edge)
    std::printf("  (at an end of the design's calibrated range %g-%g rpm: the optimum may lie "
                "beyond it)\n",
                best->rpm.front(), best->rpm.back());
  std::printf("the paper's findings, by the calibrated model:\n");
  for (const Finding& f : findings)
    std::printf("  %-14s %-14s %s\n", f.name.c_str(), f.verdict.c_str(),
                printable_line(f.evidence, 300).c_str());
  if (outside_points_ > 0)
    std::printf("%d points outside the calibrations: see sweep.csv (covered = 0) and "
                "calibrate_missing.sh\n",
                outside_points_);
  std::printf("done in %.2f s (%.3f s per point); output in %s (plot: cases/plot_sweep.py %s)\n",
              wall_now() - start, covered_points_ ? model_seconds / covered_points_ : 0.0,
              out.path().c_str(), out.path().c_str());
  return Status::completed;
}

} // namespace ratchet
