// SPDX-License-Identifier: MIT
#pragma once
// A DEM run as a library call: prepare the bed (insert or read, settle, fill height), shake,
// and return the results as values. No files: whoever wants them (a job's reporter, a
// calibration loop) receives the run's events through DemRunHooks and its results as a
// DemResult.

#include "coupling/dem_case.h"
#include "dem/checkpoint.h"
#include "dem/dem_system.h"
#include "dem/initial_state.h"
#include "dem/run.h"

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace ratchet {

/// Events of a run, for output and progress: settling progress here, shaking progress, samples,
/// snapshots (0 when shaking starts) and checkpoints from dem::RunObserver. All no-ops by
/// default.
class DemRunHooks : public dem::RunObserver {
public:
  virtual void on_settling(double /*time*/, double /*kinetic_energy_per_grain*/) {}
};

/// Results of a run: everything summary.json reports, as values.
struct DemResult {
  struct Window {
    double from_cycle = 0, to_cycle = 0;
  };
  /// The paper's pressure window: from the peak of R_s until R_s is back to 100 %.
  struct RsWindow {
    double from_cycle = 0, to_cycle = 0, pressure_gradient = 0, kappa = 0;
  };
  struct Health {
    double max_overlap_over_diameter = 0;
    std::uint64_t lost_small = 0, lost_big = 0;
    bool nonfinite = false;
  };
  struct Timings {
    double total = 0, settling = 0, shaking = 0; ///< writing is the reporter's
    dem::StageTimes stages;
    std::size_t list_builds = 0;
  };

  std::size_t small_grains = 0, big_grains = 0;
  std::uint64_t steps = 0, shaking_steps = 0;
  double dt = 0, collision_time = 0, cycles = 0, frequency_rpm = 0, omega = 0, gamma = 0;
  int threads = 1;
  bool resumed = false;
  bool stopped_by_loss = false;             ///< grains left the channel: the run stopped there
  std::vector<std::string> warnings;        ///< for stderr and the summary (settling not converged)
  std::optional<dem::SettleResult> settled; ///< empty when the bed was not settled here
  std::optional<dem::FillHeight> fill;
  dem::TimeSeries series;
  Window window;
  std::vector<std::pair<std::string, double>> final_values, window_means; ///< per column
  std::optional<double> kappa_of_mean_gradient; ///< A omega^2 / window mean of P'
  std::optional<RsWindow> rs_window;
  std::vector<double> pressure_bin_y, pressure_bin_mean; ///< window mean of P_t per bin
  Health health;
  Timings seconds;

  double particle_steps_per_second() const;
  double final_value(const std::string& column) const; ///< NaN if absent
};

/// One run of a case. Construct, then prepare() or resume(), then shake(). The system stays
/// readable after a failure (the job writes the failed state).
class DemRun {
public:
  DemRun(const DemCase& c, DemRunHooks& hooks);
  ~DemRun();

  /// Insert or read the bed, settle it (if asked), measure the fill height, start shaking.
  void prepare();
  /// Continue from a checkpoint instead (read and checked by dem::read_checkpoint).
  void resume(dem::Checkpoint checkpoint);
  /// Shake to the end of the run.
  DemResult shake();

  dem::DemSystem& system() { return *system_; }
  const std::optional<dem::SettleResult>& settled() const { return settled_; }
  const std::optional<dem::FillHeight>& fill() const { return fill_; }
  const dem::ShakingRun& shaking() const { return *run_; }
  /// What the user should know about the bed (settling not converged), also in DemResult.
  const std::vector<std::string>& warnings() const { return warnings_; }

private:
  DemResult summarise() const;
  void warn_if_settling_unconverged();

  DemCase case_;
  DemRunHooks& hooks_;
  dem::ChannelGeometry geometry_;
  std::unique_ptr<dem::DemSystem> system_;
  std::unique_ptr<dem::ShakingRun> run_;
  std::optional<dem::SettleResult> settled_;
  std::optional<dem::FillHeight> fill_;
  bool resumed_ = false;
  double started_ = 0, settle_seconds_ = 0;
  double preparation_seconds_ = 0, resumed_shaking_seconds_ = 0;
  std::vector<std::string> warnings_;
};

/// Prepare and shake one case with no output at all: a loop of runs in one process.
DemResult run_dem(const DemCase& c, DemRunHooks* hooks = nullptr);

} // namespace ratchet
