// SPDX-License-Identifier: MIT
#include "coupling/dem_run.h"

#include "coupling/base/wall_clock.h"
#include "coupling/io/hdf5_output.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace ratchet {

double DemResult::particle_steps_per_second() const {
  const double n = static_cast<double>(small_grains + big_grains);
  return seconds.shaking > 0 ? n * static_cast<double>(shaking_steps) / seconds.shaking : 0;
}

double DemResult::final_value(const std::string& column) const {
  for (const auto& [name, value] : final_values)
    if (name == column) return value;
  return std::numeric_limits<double>::quiet_NaN();
}

DemRun::DemRun(const DemCase& c, DemRunHooks& hooks)
    : case_(c), hooks_(hooks), geometry_(case_.prepare()), started_(wall_now()) {
  const Experiment& e = case_.experiment;
  system_ = std::make_unique<dem::DemSystem>(e.grains, case_.contact, geometry_, case_.integration,
                                             e.shaking);
  run_ = std::make_unique<dem::ShakingRun>(*system_, case_.run, case_.diagnostics, hooks_);
}

DemRun::~DemRun() = default;

void DemRun::prepare() {
  dem::DemSystem& system = *system_;
  const auto& initial = case_.initial;
  const auto& grains = case_.experiment.grains;
  if (initial.source == "random" || initial.source == "layered")
    dem::insert_random(system, grains, initial);
  else if (initial.source == "csv")
    dem::read_csv_state(system, grains, initial.file);
  else
    io::read_snapshot(initial.file, grains, system.grains());
  system.prepare();
  if (initial.settle) {
    const double t0 = wall_now();
    settled_ =
        dem::settle(system, initial, [this](double t, double ke) { hooks_.on_settling(t, ke); });
    settle_seconds_ = wall_now() - t0;
    warn_if_settling_unconverged();
  }
  fill_ = dem::fill_height(system.grains(), geometry_);
  run_->start();
  preparation_seconds_ = wall_now() - started_;
  dem::Preparation p;
  p.settled = settled_.has_value();
  if (settled_) p.settle = *settled_;
  p.fill = *fill_;
  p.seconds = preparation_seconds_, p.settle_seconds = settle_seconds_;
  run_->set_preparation(p);
  hooks_.on_snapshot(system, 0);
  // A bed that lost grains while settling stops at the first sample: nothing to resume.
  if (case_.run.checkpoint_interval > 0 && !run_->stopped_by_loss()) {
    system.rebuild(); // as at every checkpoint: a resumed run starts from this list and order
    hooks_.on_checkpoint(system, *run_);
  }
}

void DemRun::resume(dem::Checkpoint checkpoint) {
  const std::size_t written_threads = (checkpoint.wall_push.size() - 1) / 2;
  const std::vector<std::string> columns = run_->state().series.columns;
  dem::RunState state = dem::restore_checkpoint(std::move(checkpoint), *system_);
  if (state.series.columns != columns)
    throw std::runtime_error("the checkpoint's time series has other columns than this run's "
                             "diagnostics (written by another version?)");
  const std::size_t bins = run_->pressure_bin_centres().size();
  if (!state.pressure_bins_sum.empty() && state.pressure_bins_sum.size() != bins)
    throw std::runtime_error("the checkpoint has " +
                             std::to_string(state.pressure_bins_sum.size()) +
                             " pressure bins, this run " + std::to_string(bins));
  if (written_threads != static_cast<std::size_t>(system_->threads()))
    warnings_.push_back("resumed on " + std::to_string(system_->threads()) +
                        " threads from a checkpoint written on " + std::to_string(written_threads) +
                        ": a valid continuation, but not bit-identical to an uninterrupted run");
  const dem::Preparation& p = state.preparation;
  if (p.settled) settled_ = p.settle;
  warn_if_settling_unconverged();
  fill_ = p.fill;
  settle_seconds_ = p.settle_seconds, preparation_seconds_ = p.seconds;
  resumed_shaking_seconds_ = state.wall_seconds;
  run_->resume(std::move(state));
  // The uninterrupted run made this list before its checkpoint: not one more build.
  const std::size_t builds = system_->neighbours().builds;
  system_->rebuild();
  system_->restore_bookkeeping(system_->stage_times(), builds);
  resumed_ = true;
}

void DemRun::warn_if_settling_unconverged() {
  if (!settled_ || settled_->converged) return;
  char text[320];
  std::snprintf(text, sizeof text,
                "settling stopped at initial state/settle max time = %g with kinetic energy per "
                "grain %.3g, above initial state/settle kinetic energy = %.3g: the bed may still "
                "move when shaking starts",
                case_.initial.settle_max_time, settled_->kinetic_energy_per_grain,
                case_.initial.settle_energy);
  warnings_.push_back(text);
}

DemResult DemRun::shake() {
  run_->run();
  return summarise();
}

DemResult DemRun::summarise() const {
  const dem::DemSystem& system = *system_;
  const dem::ShakingRun& run = *run_;
  const auto& diag = case_.diagnostics;
  DemResult r;
  r.small_grains = system.grains().count(dem::small);
  r.big_grains = system.grains().count(dem::big);
  r.steps = system.steps;
  r.shaking_steps = run.state().shaking_step;
  r.dt = system.dt(), r.collision_time = system.collision_time(), r.cycles = run.cycle();
  r.frequency_rpm = case_.experiment.shaking.frequency_rpm;
  r.omega = system.drive.omega, r.gamma = system.drive.gamma();
  r.threads = system.threads();
  r.resumed = resumed_;
  r.settled = settled_;
  r.fill = fill_;
  r.series = run.state().series;

  const auto& series = r.series;
  r.window = {diag.average_from_cycle,
              diag.average_to_cycle < 0 ? r.cycles : diag.average_to_cycle}; // cycles run
  for (std::size_t k = 2; k < series.columns.size(); ++k) {
    const auto& name = series.columns[k];
    r.final_values.emplace_back(name, series.rows.empty() ? std::numeric_limits<double>::quiet_NaN()
                                                          : series.rows.back()[k]);
    // kappa = A omega^2 / P' per sample: its mean is dominated by the samples where P' is
    // near 0; the meaningful window value is kappa_of_mean_gradient.
    if (name != "kappa")
      r.window_means.emplace_back(name,
                                  series.window_mean(name, r.window.from_cycle, r.window.to_cycle));
  }
  if (diag.pressure) {
    const double mean_gradient =
        series.window_mean("pressure_gradient", r.window.from_cycle, r.window.to_cycle);
    r.kappa_of_mean_gradient =
        mean_gradient != 0 ? r.gamma / mean_gradient : std::numeric_limits<double>::quiet_NaN();
    const int rs = series.column("R_s"), cyc = series.column("cycle");
    if (rs >= 0) {
      std::size_t peak = 0;
      for (std::size_t k = 0; k < series.rows.size(); ++k)
        if (series.rows[k][rs] > series.rows[peak][rs]) peak = k;
      std::size_t back = peak;
      while (back < series.rows.size() && series.rows[back][rs] > 100.0) ++back;
      if (back < series.rows.size() && back > peak) {
        DemResult::RsWindow w;
        w.from_cycle = series.rows[peak][cyc], w.to_cycle = series.rows[back][cyc];
        w.pressure_gradient = series.window_mean("pressure_gradient", w.from_cycle, w.to_cycle);
        w.kappa = w.pressure_gradient != 0 ? r.gamma / w.pressure_gradient
                                           : std::numeric_limits<double>::quiet_NaN();
        r.rs_window = w;
      }
    }
    r.pressure_bin_y = run.pressure_bin_centres();
    r.pressure_bin_mean = run.mean_pressure_bins();
  }
  const int mo = series.column("max_overlap");
  for (const auto& row : series.rows)
    r.health.max_overlap_over_diameter = std::max(r.health.max_overlap_over_diameter, row[mo]);
  r.health.lost_small = system.lost[dem::small], r.health.lost_big = system.lost[dem::big];
  r.stopped_by_loss = run.stopped_by_loss();
  r.warnings = warnings_;
  // A resumed run adds the earlier parts: preparation and shaking before the checkpoint.
  const double here = wall_now() - started_;
  r.seconds.total = resumed_ ? preparation_seconds_ + resumed_shaking_seconds_ + here : here;
  r.seconds.settling = settle_seconds_;
  r.seconds.shaking = run.run_wall_seconds();
  r.seconds.stages = system.stage_times();
  r.seconds.list_builds = system.neighbours().builds;
  return r;
}

DemResult run_dem(const DemCase& c, DemRunHooks* hooks) {
  DemRunHooks none;
  DemRun run(c, hooks ? *hooks : none);
  run.prepare();
  return run.shake();
}

} // namespace ratchet
