// SPDX-License-Identifier: MIT
#include "dem/run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace ratchet::dem {

namespace {
double wall_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
} // namespace

void RunParameters::declare(ParameterRegistry& r) {
  RegistrySection s(r, "run");
  r.add("cycles", cycles, "cycles", 0.0, 1e7, "Shaking cycles to simulate after settling.");
  r.add("snapshot interval", snapshot_interval, "cycles", 0.0, 1e7,
        "Cycles between particle snapshots (HDF5 + XDMF); 0 writes the final state only.");
  r.add("checkpoint interval", checkpoint_interval, "cycles", 0.0, 1e7,
        "Cycles between checkpoints for --resume; 0 disables them.");
  r.add("progress interval", progress_interval, "s", 0.0, 1e6,
        "Wall seconds between progress lines.");
}

int TimeSeries::column(const std::string& name) const {
  for (std::size_t k = 0; k < columns.size(); ++k)
    if (columns[k] == name) return static_cast<int>(k);
  return -1;
}

double TimeSeries::window_mean(const std::string& name, double from, double to) const {
  const int c = column(name), cc = column("cycle");
  double sum = 0;
  int n = 0;
  for (const auto& r : rows)
    if (c >= 0 && r[cc] >= from - 1e-9 && r[cc] <= to + 1e-9 && std::isfinite(r[c]))
      sum += r[c], ++n;
  return n ? sum / n : std::numeric_limits<double>::quiet_NaN();
}

ShakingRun::ShakingRun(DemSystem& system, const RunParameters& run,
                       const DiagnosticsParameters& diag, RunObserver& observer)
    : system_(system), run_(run), diag_(diag), diagnostics_(make_diagnostics(diag)),
      observer_(observer) {
  total_steps_ = steps_for(run.cycles);
  sample_steps_ = std::max<std::uint64_t>(1, steps_for(1.0 / diag.samples_per_cycle));
  snapshot_steps_ = steps_for(run.snapshot_interval);
  checkpoint_steps_ = steps_for(run.checkpoint_interval);
  setup_columns();
}

std::uint64_t ShakingRun::steps_for(double cycles) const {
  return static_cast<std::uint64_t>(
      std::llround(cycles * 2.0 * 3.14159265358979323846 / system_.drive.omega / system_.dt()));
}

double ShakingRun::cycle() const {
  return static_cast<double>(state_.shaking_step) * system_.dt() * system_.drive.omega /
         (2.0 * 3.14159265358979323846);
}

void ShakingRun::setup_columns() {
  auto& c = state_.series.columns;
  c = {"time", "cycle"};
  needs_ = {};
  for (const auto& d : diagnostics_) {
    const auto more = d->columns(system_);
    c.insert(c.end(), more.begin(), more.end());
    needs_.energy = needs_.energy || d->needs().energy;
    needs_.pressure = needs_.pressure || d->needs().pressure;
  }
}

void ShakingRun::add_diagnostic(std::unique_ptr<RunDiagnostic> d) {
  diagnostics_.push_back(std::move(d));
  setup_columns();
}

bool ShakingRun::in_window(double cycle) const {
  // < 0: to the end of the run, which lies within half a step of run/cycles (a whole number of
  // steps), possibly after it: the last sample belongs to the window.
  const double to =
      diag_.average_to_cycle < 0 ? std::numeric_limits<double>::infinity() : diag_.average_to_cycle;
  return cycle >= diag_.average_from_cycle - 1e-9 && cycle <= to + 1e-9;
}

void ShakingRun::start() {
  system_.drive_start = system_.time;
  system_.drive.on = true;
  state_ = RunState{};
  setup_columns();
  // Forces of the start state with what the first row needs (elastic energy, interface).
  if (needs_.energy || needs_.pressure) system_.evaluate_forces(needs_);
  for (const auto& d : diagnostics_) d->start(system_, state_);
  sample();
}

void ShakingRun::resume(RunState state) {
  state_ = std::move(state);
  system_.drive.on = true;
}

double ShakingRun::run_wall_seconds() const {
  return state_.wall_seconds + (started_wall_ > 0 ? wall_now() - started_wall_ : 0);
}

void ShakingRun::sample() {
  std::vector<double> row{system_.time, cycle()};
  const bool window = in_window(cycle());
  for (const auto& d : diagnostics_) d->sample(system_, state_, window, row);
  state_.series.rows.push_back(std::move(row));
  observer_.on_sample(state_.series);
  if (!all_finite(system_.grains()))
    throw std::runtime_error("non-finite grain position or velocity at t = " +
                             std::to_string(system_.time) + "; the time step may be too large");
  // A lost grain invalidates every diagnostic that follows (fewer grains, a leaking wall or a
  // time step too large): stop here, with the results so far.
  if (system_.lost[small] + system_.lost[big] > 0 && !stopped_by_loss_) {
    stopped_by_loss_ = true;
    observer_.on_grains_lost(system_, cycle());
  }
}

std::vector<double> ShakingRun::mean_pressure_bins() const {
  std::vector<double> m = state_.pressure_bins_sum;
  for (auto& v : m) v /= std::max<std::uint64_t>(1, state_.pressure_bins_count);
  return m;
}

std::vector<double> ShakingRun::pressure_bin_centres() const {
  const int nb = system_.geometry().sections() * diag_.pressure_bins_per_section;
  std::vector<double> y(nb);
  for (int b = 0; b < nb; ++b) y[b] = (b + 0.5) * system_.geometry().length() / nb;
  return y;
}

void ShakingRun::run() {
  started_wall_ = wall_now();
  const double rate_wall0 = started_wall_;
  double last_progress = started_wall_;
  const std::uint64_t first = state_.shaking_step;
  const std::size_t n = system_.grains().size();
  auto next_multiple = [](std::uint64_t k, std::uint64_t every) {
    return every == 0 ? std::numeric_limits<std::uint64_t>::max() : (k / every + 1) * every;
  };
  while (state_.shaking_step < total_steps_ && !stopped_by_loss_) {
    // Advance to the next event in one parallel region. Chunk ends depend only on the step
    // count, so a resumed run advances in exactly the same chunks as the uninterrupted one.
    const std::uint64_t k0 = state_.shaking_step;
    std::uint64_t k1 = std::min({total_steps_, next_multiple(k0, sample_steps_),
                                 next_multiple(k0, snapshot_steps_),
                                 next_multiple(k0, checkpoint_steps_), next_multiple(k0, 4096)});
    const bool sample_now = k1 % sample_steps_ == 0 || k1 == total_steps_;
    system_.advance(k1 - k0, {needs_.energy, false}, needs_.pressure && sample_now);
    state_.shaking_step = k1;
    const std::uint64_t k = k1;
    if (sample_now) sample();
    if (stopped_by_loss_) break;
    if (snapshot_steps_ > 0 && k % snapshot_steps_ == 0 && k != total_steps_)
      observer_.on_snapshot(system_, ++state_.snapshots_written);
    if (checkpoint_steps_ > 0 && k % checkpoint_steps_ == 0 && k != total_steps_) {
      // Rebuild first: the resumed run starts from this exact list and grain order.
      system_.rebuild();
      const double now = wall_now();
      state_.wall_seconds += now - started_wall_;
      started_wall_ = now;
      observer_.on_checkpoint(system_, *this);
    }
    const double now = wall_now();
    if (now - last_progress >= run_.progress_interval) {
      last_progress = now;
      ProgressInfo p;
      p.phase = "shaking";
      p.fraction = static_cast<double>(k) / total_steps_;
      p.sim_time = system_.time, p.cycle = cycle();
      p.elapsed_s = run_wall_seconds();
      const double rate = (k - first) / std::max(1e-9, now - rate_wall0);
      p.eta_s = (total_steps_ - k) / std::max(1e-9, rate);
      p.particle_steps_per_s = rate * n;
      const int c = state_.series.column("sigma_s");
      p.sigma = c >= 0 ? state_.series.rows.back()[c] : 0;
      observer_.on_progress(p);
    }
  }
  observer_.on_snapshot(system_, ++state_.snapshots_written);
}

} // namespace ratchet::dem
