// SPDX-License-Identifier: MIT
#include "coupling/jobs/calibrate_job.h"

#include "coupling/base/parameter_error.h"
#include "coupling/base/wall_clock.h"
#include "coupling/calibration/ranks.h"
#include "coupling/io/hdf5_output.h"
#include "coupling/io/json.h"
#include "coupling/jobs/cached_dem_run.h"
#include "coupling/jobs/calibrate_report.h"
#include "coupling/verification/verification.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace ratchet {

namespace fs = std::filesystem;

namespace {
/// ", beta = 1.3 +- 0.2 /d_s" where the overburden cell ran, else empty.
std::string overburden_text(const FrequencyClosures& c) {
  if (std::isnan(c.overburden_big_thickness)) return "";
  char text[80];
  std::snprintf(text, sizeof text, ", beta = %.3g +- %.2g /d_s", c.small_overburden_rate.value,
                c.small_overburden_rate.error);
  return text;
}
} // namespace

void CalibrateJob::declare(ParameterRegistry& r) {
  scene_.declare(r);
  calibration_.declare(r);
}

std::string CalibrateJob::default_output_directory() const {
  return calibration_.output_directory;
}

std::string CalibrateJob::prepare(const std::string& /*case_dir*/, bool /*resuming*/) {
  const dem::ChannelGeometry geometry = scene_.prepare();
  calibration_.check();
  scene_values_ = definition_values(definition());
  // The cell's layers: grain volume over base area (rho_b g h_b is the weight kappa_P divides;
  // h_b and h_s set the model's cross mobilities).
  const auto& grains = scene_.experiment.grains;
  const double cell_area =
      geometry.area(0, geometry.length()) * calibration_.sections / geometry.sections();
  auto big_count = [&](double fill) {
    return double(
        std::lround(double(grains.big_count) * fill * calibration_.sections / geometry.sections()));
  };
  const double cell_big = big_count(1);
  const double cell_small =
      std::lround(double(grains.small_count) * calibration_.sections / geometry.sections());
  if (cell_big < 1 || cell_small < 1)
    throw ParameterError("calibration/sections = " + std::to_string(calibration_.sections) +
                         ": the periodic cell would hold no small or no big grains (scaled from "
                         "grains/small count and grains/big count; allowed: a cell with both)");
  const double density[2] = {1, grains.density_ratio}; // species order small, big
  cell_.big_thickness = cell_big * grains.mass(dem::big) / density[dem::big] / cell_area;
  cell_.small_thickness = cell_small * grains.mass(dem::small) / density[dem::small] / cell_area;
  cell_.density_ratio = grains.density_ratio;
  // As point_overrides scales it: the scene's big count times the fill, rounded.
  auto big_thickness = [&](double fill, const char* name) {
    const double count = big_count(fill);
    if (fill > 0 && (std::abs(count - cell_big) < 1 || count < 1))
      throw ParameterError("calibration/" + std::string(name) + " = " + format_number(fill) +
                           ": that cell would hold " + format_number(count) +
                           " big grains against the scene's cell's " + format_number(cell_big) +
                           "; allowed: a fill that changes the cell's big count and leaves at "
                           "least one");
    return count * grains.mass(dem::big) / density[dem::big] / cell_area;
  };
  overburden_big_thickness_ = big_thickness(calibration_.overburden_fill, "overburden fill");
  thin_big_thickness_ = big_thickness(calibration_.thin_fill, "thin fill");
  // The short runs' case checked now at the end frequencies and the largest force (the rest
  // differ only in N and F), so that a bad combination fails before the first run.
  std::vector<CalibrationPoint> checked;
  for (double rpm : {calibration_.frequencies.front(), calibration_.frequencies.back()}) {
    checked.push_back({rpm, calibration_.body_forces.back(), 0});
    for (double fill : calibration_.other_fills())
      if (fill > 0) checked.push_back({rpm, 0, calibration_.body_forces.back(), fill});
  }
  for (const CalibrationPoint& p : checked) {
    try {
      locate_cached_dem(
          point_overrides(scene_values_, calibration_, p,
                          calibration_.transient_cycles + calibration_.max_window_cycles),
          calibration_.cache_directory);
    } catch (const ParameterError& e) {
      throw ParameterError("the calibration run at " + p.label() + ": " + e.what());
    }
  }
  char text[200];
  std::snprintf(text, sizeof text,
                "%zu frequencies %g-%g rpm, %zu runs each in a periodic cell of %d section(s)",
                calibration_.frequencies.size(), calibration_.frequencies.front(),
                calibration_.frequencies.back(),
                design_points(0, calibration_.body_forces, calibration_.other_fills()).size(),
                calibration_.sections);
  return text;
}

CalibrationRun CalibrateJob::run_point(const CalibrationPoint& p, double cycles, bool cached_only) {
  const CachedDemRun run = run_cached_dem(point_overrides(scene_values_, calibration_, p, cycles),
                                          calibration_.cache_directory, cycles, cached_only,
                                          "calibration run at " + p.label());
  CalibrationRun r;
  r.point = p;
  r.key = run.key, r.source = run.source, r.seconds = run.seconds, r.cycles_run = run.cycles_run;
  r.warnings = run.warnings, r.cost = run.recorded_seconds;
  const fs::path& dir = run.dir;
  const std::string series_file = (dir / "time_series.h5").string();
  dem::TimeSeries series =
      io::read_time_series_h5(series_file, measured_columns(calibration_.sections));
  try { // K: absent from runs made before the earth-pressure columns existed
    const dem::TimeSeries k = io::read_time_series_h5(series_file, earth_pressure_columns());
    if (k.rows.size() == series.rows.size()) {
      series.columns.insert(series.columns.end(), k.columns.begin(), k.columns.end());
      for (std::size_t i = 0; i < k.rows.size(); ++i)
        series.rows[i].insert(series.rows[i].end(), k.rows[i].begin(), k.rows[i].end());
    }
  } catch (const std::runtime_error&) {
  }
  r.measured = measure_point(series, calibration_.sections, calibration_.transient_cycles, cycles,
                             calibration_.block_cycles);
  // The cell's sections are the scene's, so the scene's geometry gives their length.
  Experiment e = scene_.experiment;
  e.shaking.frequency_rpm = p.rpm;
  try {
    r.within_sections = final_separation_split((dir / "checkpoint.bin").string(), e, cycles).within;
  } catch (const std::exception&) {
    // a cached run longer than this window ends elsewhere; a diagnostic, never a failure
  }
  return r;
}

int CalibrateJob::agree(int code) {
  return ranks::max(code);
}

Status CalibrateJob::compute(const JobOptions& opt) {
  calibrate(opt);
  return Status::completed;
}

Status CalibrateJob::run(OutputFolder& out, const JobOptions& opt) {
  const double start = wall_now();
  calibrate(opt);
  CalibrationReport report;
  report.case_file = opt.case_file;
  report.scene = scene_values_;
  report.calibration = calibration_;
  for (const auto& f : plan_) {
    report.closures.push_back(f.closures);
    for (CalibrationRun r : f.runs) {
      const RunTotals& t = totals_[r.key]; // all rounds, not only the last one
      r.seconds = t.seconds, r.cycles_run = t.cycles_run;
      r.source = t.ran ? "ran" : t.extended ? "extended" : "cached";
      report.runs.push_back(std::move(r));
    }
  }
  report.ranks = ranks::size();
  report.wall_seconds = wall_now() - start;
  std::vector<std::string> table_warnings;
  write_calibration_report(out, report, table_warnings);
  for (const auto& w : table_warnings) std::fprintf(stderr, "ratchet: warning: %s\n", w.c_str());
  std::size_t warned = 0;
  const std::vector<std::string>* first = nullptr;
  for (const auto& r : report.runs)
    if (!r.warnings.empty()) ++warned, first = first ? first : &r.warnings;
  if (warned > 0)
    std::fprintf(stderr,
                 "ratchet: warning: %zu of %zu calibration runs reported warnings (listed in "
                 "summary.json), the first: %s\n",
                 warned, report.runs.size(), first->front().c_str());
  std::printf("closure table: %s (%zu of %zu frequencies within %.0f %%), %.1f s\n",
              out.file("closures.csv").c_str(), report.converged_count(), plan_.size(),
              100 * calibration_.target_relative_error, report.wall_seconds);
  return Status::completed;
}

void CalibrateJob::calibrate(const JobOptions& opt) {
  if (ranks::size() == 1) return calibrate_rounds(opt);
  // A failure on one rank would leave the others waiting at the next barrier.
  try {
    calibrate_rounds(opt);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ratchet: rank %d: %s\n", ranks::rank(), printable_line(e.what()).c_str());
    ranks::abort(1);
  }
}

double CalibrateJob::cycles_of(const Frequency& f, const CalibrationPoint& p) const {
  const double window =
      p.overburden() ? std::max(f.window, calibration_.cell_window_cycles) : f.window;
  return calibration_.transient_cycles + window;
}

void CalibrateJob::calibrate_rounds(const JobOptions& opt) {
  const double start = wall_now();
  const int rank = ranks::rank(), size = ranks::size();
  const bool talk = !opt.quiet && rank == 0;
  plan_.clear();
  totals_.clear();
  for (double rpm : calibration_.frequencies)
    plan_.push_back({rpm,
                     calibration_.window_cycles,
                     design_points(rpm, calibration_.body_forces, calibration_.other_fills()),
                     {},
                     {},
                     false});
  if (rank == 0) fs::create_directories(calibration_.cache_directory);
  if (talk)
    std::printf("Ratchet calibrate: %zu frequencies x %zu runs on %d rank(s), cache %s\n",
                plan_.size(), plan_.front().points.size(), size,
                calibration_.cache_directory.c_str());

  // Progress of this rank in cycles: its runs still to do in the round, at its cost per cycle.
  double cycles_run = 0, seconds_running = 0;
  for (int round = 1;; ++round) {
    struct Item {
      Frequency* f;
      std::size_t point;
    };
    std::vector<Item> items;
    for (auto& f : plan_)
      if (!f.done)
        for (std::size_t k = 0; k < f.points.size(); ++k) items.push_back({&f, k});
    if (items.empty()) break;
    // Round robin over the ranks; then each rank reads the others' runs from the cache.
    std::vector<CalibrationRun> runs(items.size());
    std::vector<double> shared(3 * items.size(), 0.0); // source code, seconds, cycles run
    const std::size_t mine = (items.size() + size - 1 - rank) / size;
    std::size_t done_here = 0;
    // The ETA counts only the cycles still to run: cached runs cost nothing.
    double cycles_left = 0;
    if (talk)
      for (std::size_t k = rank; k < items.size(); k += size) {
        const CalibrationPoint& p = items[k].f->points[items[k].point];
        const double cycles = cycles_of(*items[k].f, p);
        cycles_left += cycles_to_run(point_overrides(scene_values_, calibration_, p, cycles),
                                     calibration_.cache_directory, cycles);
      }
    for (std::size_t k = rank; k < items.size(); k += size) {
      const Frequency& f = *items[k].f;
      const CalibrationPoint& p = f.points[items[k].point];
      CalibrationRun& r = runs[k] = run_point(p, cycles_of(f, p), false);
      ++done_here;
      cycles_left = std::max(0.0, cycles_left - r.cycles_run);
      seconds_running += r.seconds;
      cycles_run += r.cycles_run;
      shared[3 * k] = r.source == "ran" ? 1 : r.source == "extended" ? 2 : 0;
      shared[3 * k + 1] = r.seconds, shared[3 * k + 2] = r.cycles_run;
      const double per_cycle = cycles_run > 0 ? seconds_running / cycles_run : 0;
      if (talk)
        std::printf("[calibrate] round %d  run %zu/%zu%s  %s  %s  u_b = %+.4f +- %.4f  u_s = "
                    "%+.4f +- %.4f  elapsed %s  ETA %s\n",
                    round, done_here, mine, size > 1 ? " of rank 0" : "", r.point.label().c_str(),
                    r.source.c_str(), r.measured.drift_big.value, r.measured.drift_big.error,
                    r.measured.drift_small.value, r.measured.drift_small.error,
                    clock_text(wall_now() - start).c_str(),
                    per_cycle > 0 || cycles_left == 0 ? clock_text(per_cycle * cycles_left).c_str()
                                                      : "unknown");
    }
    ranks::barrier();
    ranks::sum(shared);
    for (std::size_t k = 0; k < items.size(); ++k) {
      if (static_cast<int>(k % size) == rank) continue;
      const Frequency& f = *items[k].f;
      const CalibrationPoint& p = f.points[items[k].point];
      runs[k] = run_point(p, cycles_of(f, p), true);
      runs[k].source = shared[3 * k] == 1 ? "ran" : shared[3 * k] == 2 ? "extended" : "cached";
      runs[k].seconds = shared[3 * k + 1], runs[k].cycles_run = shared[3 * k + 2];
    }
    for (const auto& r : runs) {
      RunTotals& t = totals_[r.key];
      t.seconds += r.seconds, t.cycles_run += r.cycles_run;
      t.ran = t.ran || r.source == "ran";
      t.extended = t.extended || r.source == "extended";
    }
    for (auto& f : plan_)
      if (!f.done) f.runs.clear();
    for (std::size_t k = 0; k < items.size(); ++k) items[k].f->runs.push_back(runs[k]);

    for (auto& f : plan_) {
      if (f.done) continue;
      // The scene's cell gives the closures; the overburden cell m_s and the pushes under
      // more big grains, the thin cell the pushes under fewer.
      enum { scene, overburden, thin };
      std::vector<CalibrationPoint> points[3];
      std::vector<PointMeasurement> measured[3];
      for (std::size_t k = 0; k < f.points.size(); ++k) {
        const double fill = f.points[k].big_fill;
        const int cell = fill == 1 ? scene : fill == calibration_.thin_fill ? thin : overburden;
        points[cell].push_back(f.points[k]);
        measured[cell].push_back(f.runs[k].measured);
      }
      f.closures = fit_closures(f.rpm, points[scene], measured[scene], cell_,
                                calibration_.target_relative_error);
      if (!points[overburden].empty()) {
        fit_overburden(f.closures, points[overburden], measured[overburden],
                       overburden_big_thickness_);
        f.closures.thick_cell =
            fit_thickness_cell(f.closures, cell_, points[overburden], measured[overburden],
                               overburden_big_thickness_, "overburden cell");
      }
      if (!points[thin].empty())
        f.closures.thin_cell = fit_thickness_cell(f.closures, cell_, points[thin], measured[thin],
                                                  thin_big_thickness_, "thin cell");
      const bool capped = f.window >= calibration_.max_window_cycles - 1e-9;
      if (talk)
        std::printf("[calibrate] N = %g rpm, window %g cycles: m_b = %.4g +- %.2g, m_s = %.4g "
                    "+- %.2g, f_b = %.4g +- %.2g, f_s = %.4g +- %.2g%s; worst %s %.1f %%%s\n",
                    f.rpm, f.window, f.closures.mobility_big.value, f.closures.mobility_big.error,
                    f.closures.mobility_small.value, f.closures.mobility_small.error,
                    f.closures.wall_force_big.value, f.closures.wall_force_big.error,
                    f.closures.wall_force_small.value, f.closures.wall_force_small.error,
                    overburden_text(f.closures).c_str(), f.closures.worst_closure.c_str(),
                    100 * f.closures.worst_relative_error,
                    f.closures.converged ? " (target met)"
                    : capped             ? " (cap reached)"
                                         : " (extending)");
      if (f.closures.converged || capped)
        f.done = true;
      else
        f.window = std::min(calibration_.max_window_cycles, 2 * f.window);
    }
  }
}

} // namespace ratchet
