// SPDX-License-Identifier: MIT
#include "coupling/jobs/dem_job.h"

#include "coupling/base/units.h"
#include "coupling/jobs/dem_report.h"
#include "coupling/version.h"
#include "dem/checkpoint.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

namespace ratchet {

DemJob::DemJob() = default;
DemJob::~DemJob() = default;

std::string DemJob::prepare(const std::string& /*case_dir*/, bool resuming) {
  case_.state_file_checked = resuming;
  const dem::ChannelGeometry geometry = case_.prepare();
  char text[160];
  std::snprintf(text, sizeof text, "%d sections, L_t = %.4g, %d + %d grains", geometry.sections(),
                geometry.length(), case_.experiment.grains.small_count,
                case_.experiment.grains.big_count);
  return text;
}

std::vector<std::string> DemJob::resume_changeable() const {
  // Changing these continues the same physics: a longer run, other progress lines, another
  // thread count (the continuation is then not bit-identical to an uninterrupted run).
  return {"run/cycles", "run/progress interval", "integration/threads"};
}

namespace {
/// The first parameters where two definitions differ, as "name was A, now B".
std::string differences(const std::string& was, const std::string& now) {
  const auto a = definition_values(was), b = definition_values(now);
  std::string out;
  int shown = 0;
  auto note = [&](const std::string& name, const std::string& x, const std::string& y) {
    if (shown++ < 3) out += (out.empty() ? "" : "; ") + name + " was " + x + ", now " + y;
  };
  for (const auto& [name, value] : a) {
    const auto it = b.find(name);
    if (it == b.end())
      note(name, value, "absent");
    else if (it->second != value)
      note(name, value, it->second);
  }
  for (const auto& [name, value] : b)
    if (!a.count(name)) note(name, "absent", value);
  return out.empty() ? "they differ in order" : out;
}
} // namespace

void DemJob::check_resume(const std::filesystem::path& dir) {
  const std::string path = (dir / "checkpoint.bin").string();
  try {
    checkpoint_ = dem::read_checkpoint(path);
  } catch (const std::runtime_error& e) {
    throw ParameterError(std::string(e.what()) + " (cannot resume; start the run again with " +
                         "--force)");
  }
  if (checkpoint_->definition != definition())
    throw ParameterError("checkpoint " + path + " belongs to a run with other parameters than " +
                         (dir / "parameters.prm").string() + ": " +
                         differences(checkpoint_->definition, definition()));
  // Restore into a scratch run: what only a system of these parameters can check (time step,
  // columns, pressure bins) fails here, before anything is written.
  try {
    DemRunHooks none;
    DemRun probe(case_, none);
    probe.resume(*checkpoint_);
  } catch (const std::runtime_error& e) {
    throw ParameterError("checkpoint " + path + " does not fit this run: " + e.what());
  }
  const double omega = case_.experiment.shaking.omega();
  const double cycle = checkpoint_->run.shaking_step * checkpoint_->dt * omega / (2 * units::pi);
  // Compared in steps, as the run counts them: the checkpoint a finished run leaves lies up to
  // half a step past run/cycles, and resuming from it only writes the results again.
  const auto run_steps = std::llround(case_.run.cycles * 2 * units::pi / omega / checkpoint_->dt);
  if (run_steps < static_cast<long long>(checkpoint_->run.shaking_step))
    throw ParameterError("run/cycles = " + format_number(case_.run.cycles) +
                         " ends before the checkpoint at cycle " + format_number(cycle) +
                         " (allowed: run/cycles >= " + format_number(cycle) + ")");
}

Status DemJob::run(OutputFolder& out, const JobOptions& opt) {
  reporter_ = std::make_unique<DemReporter>(out, case_, definition(), opt.quiet);
  run_ = std::make_unique<DemRun>(case_, *reporter_);
  const Experiment& e = case_.experiment;
  const dem::DemSystem& system = run_->system();
  std::printf("Ratchet %s: %s, %d sections, %d small + %d big grains, N = %g rpm, "
              "dt = %.4g (t_c/%g), %d threads\n",
              kVersion, e.channel.layout.c_str(), e.channel.sections, e.grains.small_count,
              e.grains.big_count, e.shaking.frequency_rpm, system.dt(),
              case_.integration.steps_per_collision, system.threads());
  if (opt.resume) {
    run_->resume(std::move(*checkpoint_));
    checkpoint_.reset();
    for (const auto& w : run_->warnings())
      std::fprintf(stderr, "ratchet: warning: %s\n", w.c_str());
    reporter_->recover_index(run_->shaking().state().snapshots_written);
    std::printf("resumed at cycle %.3f from %s\n", run_->shaking().cycle(),
                out.file("checkpoint.bin").c_str());
  } else {
    run_->prepare();
    for (const auto& w : run_->warnings())
      std::fprintf(stderr, "ratchet: warning: %s\n", w.c_str());
    if (const auto& s = run_->settled())
      std::printf("settled in t = %.2f: kinetic energy per grain %.3e\n", s->time,
                  s->kinetic_energy_per_grain);
    std::printf("fill height: highest grain top %.3f, mean column height %.3f\n",
                run_->fill()->highest_top, run_->fill()->mean_column);
  }
  std::fflush(stdout);
  const DemResult result = run_->shake();
  const Status status = result.stopped_by_loss ? Status::grains_lost : Status::completed;
  // A last checkpoint at the end, so that --resume with more cycles continues from there:
  // like a periodic one after a list rebuild, and without the final snapshot, which a
  // continuation writes again at its own end.
  if (case_.run.checkpoint_interval > 0 && !result.stopped_by_loss) {
    // The rebuild is the checkpoint's, not the run's: left uncounted, so that a resume from here
    // (a kill before the results are written) reports the run's own list builds.
    const std::size_t builds = system.neighbours().builds;
    run_->system().rebuild();
    run_->system().restore_bookkeeping(system.stage_times(), builds);
    dem::RunState state = run_->shaking().state();
    --state.snapshots_written;
    state.wall_seconds = run_->shaking().run_wall_seconds();
    dem::write_checkpoint(out.file("checkpoint.bin").string(), system, state, definition());
  }
  reporter_->write_results(result, status);
  return status;
}

void DemJob::write_failure(OutputFolder& out, io::Json& summary) {
  if (!run_) return;
  dem::DemSystem& system = run_->system();
  summary["time"] = system.time;
  // Before shaking there is no series: keep whatever an earlier part of the run wrote.
  if (!run_->shaking().state().series.rows.empty())
    reporter_->write_series(run_->shaking().state().series);
  io::write_snapshot(out.file("particles/failed_state.h5").string(), system.grains(), system.time,
                     run_->shaking().cycle());
}

} // namespace ratchet
