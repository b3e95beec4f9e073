// SPDX-License-Identifier: MIT
#pragma once
// A shaking run: steps, samples the diagnostics into a time series, and hands snapshots,
// checkpoints and progress to an observer (the I/O layer), all at fixed step counts so that a
// resumed run repeats the uninterrupted one.

#include "coupling/base/parameter_registry.h"
#include "dem/dem_system.h"
#include "dem/diagnostics.h"
#include "dem/initial_state.h"
#include "dem/interfacial_pressure.h"
#include "dem/run_diagnostics.h"

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace ratchet::dem {

struct RunParameters {
  double cycles = 3;              ///< shaking cycles to run
  double snapshot_interval = 1;   ///< cycles between particle snapshots, 0 = final only
  double checkpoint_interval = 1; ///< cycles between checkpoints, 0 = none
  double progress_interval = 10;  ///< wall seconds between progress lines

  void declare(ParameterRegistry& r);
};

struct TimeSeries {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  int column(const std::string& name) const; ///< -1 if absent
  /// Mean of a column over rows whose 'cycle' lies in [from, to]; NaN if none.
  double window_mean(const std::string& name, double from, double to) const;
};

struct ProgressInfo {
  std::string phase;
  double fraction = 0, sim_time = 0, cycle = 0, elapsed_s = 0, eta_s = 0;
  double particle_steps_per_s = 0, sigma = 0;
};

class RunObserver {
public:
  virtual ~RunObserver() = default;
  virtual void on_progress(const ProgressInfo&) {}
  virtual void on_sample(const TimeSeries&) {}
  virtual void on_snapshot(const DemSystem&, int /*index*/) {}
  virtual void on_checkpoint(const DemSystem&, const class ShakingRun&) {}
  /// Grains left the channel (seen at a sample): the run stops after this sample.
  virtual void on_grains_lost(const DemSystem&, double /*cycle*/) {}
};

/// How the bed was made before shaking, kept for the summary of a resumed run.
struct Preparation {
  bool settled = false; ///< whether `settle` holds a settling result
  SettleResult settle;
  FillHeight fill;
  double seconds = 0;        ///< wall seconds from the start of the run to shaking
  double settle_seconds = 0; ///< of which settling
};

/// Everything of a run besides the DEM system that a checkpoint must carry.
struct RunState {
  std::uint64_t shaking_step = 0;                  ///< steps since shaking began
  std::uint64_t initial_small_in_last_section = 0; ///< s_0 of R_s
  double initial_energy = 0; ///< lab-frame energy when shaking began (balance)
  int snapshots_written = 0;
  TimeSeries series;
  std::vector<double> pressure_bins_sum; ///< P_t per bin summed over window samples
  std::uint64_t pressure_bins_count = 0;
  double wall_seconds = 0; ///< spent in earlier (killed) parts of the run
  Preparation preparation;
  /// What a diagnostic keeps between samples (per-grain sums), by the diagnostic's name.
  std::map<std::string, std::vector<double>> memory;
};

class ShakingRun {
public:
  ShakingRun(DemSystem& system, const RunParameters& run, const DiagnosticsParameters& diag,
             RunObserver& observer);
  /// Begin shaking at phase 0 from the current (settled) state.
  void start();
  /// Continue from a checkpointed state (system and state already restored).
  void resume(RunState state);
  /// Record how the bed was made (after start, before the first checkpoint).
  void set_preparation(const Preparation& p) { state_.preparation = p; }
  /// Step to the end of the run.
  void run();
  /// Register a further diagnostic (before start or resume): its columns follow the others.
  void add_diagnostic(std::unique_ptr<RunDiagnostic> d);

  const RunState& state() const { return state_; }
  std::uint64_t total_steps() const { return total_steps_; }
  double cycle() const;
  /// Window-averaged P_t per bin, and its bin centres.
  std::vector<double> mean_pressure_bins() const;
  std::vector<double> pressure_bin_centres() const;
  double run_wall_seconds() const; ///< including earlier parts of a resumed run
  /// Whether the run stopped before run/cycles because grains were lost.
  bool stopped_by_loss() const { return stopped_by_loss_; }

private:
  void sample();
  void setup_columns();
  bool in_window(double cycle) const;
  std::uint64_t steps_for(double cycles) const;

  DemSystem& system_;
  RunParameters run_;
  DiagnosticsParameters diag_;
  RunDiagnostics diagnostics_;
  ForceFlags needs_; ///< what the registered diagnostics need at a sample
  RunObserver& observer_;
  RunState state_;
  std::uint64_t total_steps_ = 0, sample_steps_ = 1, snapshot_steps_ = 0, checkpoint_steps_ = 0;
  double started_wall_ = 0;
  bool stopped_by_loss_ = false;
};

} // namespace ratchet::dem
