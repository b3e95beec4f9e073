// SPDX-License-Identifier: MIT
#include "coupling/jobs/dem_job.h"

#include "coupling/jobs/dem_report.h"
#include "coupling/version.h"
#include "dem/checkpoint.h"

#include <cstdio>

namespace ratchet {

DemJob::DemJob() = default;
DemJob::~DemJob() = default;

std::string DemJob::prepare(const std::string& /*case_dir*/) {
  const dem::ChannelGeometry geometry = case_.prepare();
  char text[160];
  std::snprintf(text, sizeof text, "%d sections, L_t = %.4g, %d + %d grains", geometry.sections(),
                geometry.length(), case_.experiment.grains.small_count,
                case_.experiment.grains.big_count);
  return text;
}

Status DemJob::run(OutputFolder& out, const JobOptions& opt) {
  reporter_ = std::make_unique<DemReporter>(out, case_, opt.quiet);
  run_ = std::make_unique<DemRun>(case_, *reporter_);
  const Experiment& e = case_.experiment;
  const dem::DemSystem& system = run_->system();
  std::printf("Ratchet %s: %s, %d sections, %d small + %d big grains, N = %g rpm, "
              "dt = %.4g (t_c/%g), %d threads\n",
              kVersion, e.channel.layout.c_str(), e.channel.sections, e.grains.small_count,
              e.grains.big_count, e.shaking.frequency_rpm, system.dt(),
              case_.integration.steps_per_collision, system.threads());
  if (opt.resume) {
    const std::string checkpoint = out.file("checkpoint.bin").string();
    run_->resume([&](dem::DemSystem& s) { return dem::read_checkpoint(checkpoint, s); });
    reporter_->recover_index(run_->shaking().state().snapshots_written);
    std::printf("resumed at cycle %.3f from %s\n", run_->shaking().cycle(), checkpoint.c_str());
  } else {
    run_->prepare();
    if (const auto& s = run_->settled())
      std::printf("settled in t = %.2f: kinetic energy per grain %.3e%s\n", s->time,
                  s->kinetic_energy_per_grain,
                  s->converged ? "" : "  WARNING: threshold not reached");
    std::printf("fill height: highest grain top %.3f, mean column height %.3f\n",
                run_->fill()->highest_top, run_->fill()->mean_column);
  }
  std::fflush(stdout);
  reporter_->write_results(run_->shake());
  return Status::completed;
}

void DemJob::write_failure(OutputFolder& out, io::Json& summary) {
  if (!run_) return;
  dem::DemSystem& system = run_->system();
  io::write_snapshot(out.file("particles/failed_state.h5").string(), system.grains(), system.time,
                     run_->shaking().cycle());
  reporter_->write_series(run_->shaking().state().series);
  summary["time"] = system.time;
}

} // namespace ratchet
