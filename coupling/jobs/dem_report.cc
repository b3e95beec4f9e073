// SPDX-License-Identifier: MIT
#include "coupling/jobs/dem_report.h"

#include "coupling/base/units.h"
#include "coupling/base/wall_clock.h"
#include "coupling/jobs/job.h"
#include "coupling/version.h"
#include "dem/checkpoint.h"

#include <algorithm>
#include <cstdio>
#include <sstream>

namespace ratchet {

namespace {
std::string snapshot_name(int index) {
  char name[64];
  std::snprintf(name, sizeof name, "particles/particles_%05d.h5", index);
  return name;
}
} // namespace

DemReporter::DemReporter(OutputFolder& out, const DemCase& c, std::string definition, bool quiet)
    : out_(out), case_(c), definition_(std::move(definition)), quiet_(quiet) {}

void DemReporter::on_settling(double t, double ke) {
  if (quiet_ || wall_now() - last_settle_line_ < case_.run.progress_interval) return;
  last_settle_line_ = wall_now();
  std::printf("[settling] t=%.2f  kinetic energy per grain %.3e (target %.1e)\n", t, ke,
              case_.initial.settle_energy);
  std::fflush(stdout);
}

void DemReporter::on_progress(const dem::ProgressInfo& p) {
  if (quiet_) return;
  std::printf("[%s] %5.1f%%  cycle %.2f  t=%.2f  sigma_s=%+.4f  %.3g particle-steps/s  "
              "elapsed %s  ETA %s\n",
              p.phase.c_str(), 100 * p.fraction, p.cycle, p.sim_time, p.sigma,
              p.particle_steps_per_s, clock_text(p.elapsed_s).c_str(), clock_text(p.eta_s).c_str());
  std::fflush(stdout);
}

void DemReporter::on_snapshot(const dem::DemSystem& s, int index) {
  if (!case_.output.snapshots) return;
  const double t0 = wall_now();
  const std::string name = snapshot_name(index);
  const double cycle = s.drive_time() * s.drive.omega / (2 * units::pi);
  io::write_snapshot(out_.file(name).string(), s.grains(), s.time, cycle);
  xdmf_.add({name, s.time, s.grains().size()});
  xdmf_.write(out_.file("particles.xdmf").string());
  seconds_ += wall_now() - t0;
}

void DemReporter::on_checkpoint(const dem::DemSystem& s, const dem::ShakingRun& run) {
  const double t0 = wall_now();
  write_series(run.state().series);
  dem::write_checkpoint(out_.file("checkpoint.bin").string(), s, run.state(), definition_);
  seconds_ += wall_now() - t0;
}

void DemReporter::on_grains_lost(const dem::DemSystem& s, double cycle) {
  std::fprintf(stderr,
               "ratchet: %llu small and %llu big grains left the channel by cycle %.3f "
               "(t = %.3f); the run stops here with status \"grains lost\" (results so far "
               "are written; a smaller integration/steps per collision or a leaking wall is the "
               "usual cause)\n",
               static_cast<unsigned long long>(s.lost[dem::small]),
               static_cast<unsigned long long>(s.lost[dem::big]), cycle, s.time);
}

void DemReporter::write_series(const dem::TimeSeries& series) {
  io::write_time_series_csv(out_.file("time_series.csv").string(), series);
  io::write_time_series_h5(out_.file("time_series.h5").string(), series);
}

void DemReporter::recover_index(int written) {
  for (int k = 0; k <= written; ++k) {
    const std::string name = snapshot_name(k);
    const auto path = out_.path() / name;
    if (!std::filesystem::exists(path)) continue;
    try {
      xdmf_.add(
          {name, io::read_snapshot_time(path.string()), io::read_snapshot_size(path.string())});
    } catch (const std::runtime_error& e) { // a damaged snapshot costs its frame, not the run
      std::fprintf(stderr, "ratchet: warning: %s is left out of particles.xdmf: %s\n", name.c_str(),
                   printable_line(e.what()).c_str());
    }
  }
}

io::Json dem_summary(const DemResult& r, double output_seconds, Status status) {
  io::Json j;
  j["status"] = status_name(status);
  j["ratchet_version"] = kVersion;
  j["grains"] = {
      {"small", r.small_grains}, {"big", r.big_grains}, {"total", r.small_grains + r.big_grains}};
  j["steps"] = r.steps;
  j["shaking_steps"] = r.shaking_steps;
  j["dt"] = r.dt;
  j["collision_time"] = r.collision_time;
  j["cycles"] = r.cycles;
  j["frequency_rpm"] = r.frequency_rpm;
  j["omega"] = r.omega;
  j["gamma"] = r.gamma;
  j["threads"] = r.threads;
  const auto& s = r.seconds;
  j["wall_seconds"] = {{"total", s.total},
                       {"settling", s.settling},
                       {"shaking", s.shaking},
                       {"per_cycle", r.cycles > 0 ? s.shaking / r.cycles : 0.0}};
  j["particle_steps_per_second"] = r.particle_steps_per_second();
  if (r.fill) {
    io::Json bed = io::Json::object();
    if (r.settled) {
      bed["time"] = r.settled->time;
      bed["converged"] = r.settled->converged;
      bed["kinetic_energy_per_grain"] = r.settled->kinetic_energy_per_grain;
    }
    bed["fill_height_highest_top"] = r.fill->highest_top;
    bed["fill_height_mean_column"] = r.fill->mean_column;
    j["settling"] = bed;
  }
  io::Json fin = io::Json::object(), avg = io::Json::object();
  for (const auto& [name, v] : r.final_values) fin[name] = v;
  for (const auto& [name, v] : r.window_means) avg[name] = v;
  j["final"] = fin;
  j["window"] = {{"from_cycle", r.window.from_cycle}, {"to_cycle", r.window.to_cycle}};
  j["window_mean"] = avg;
  if (r.kappa_of_mean_gradient) j["kappa_of_mean_gradient"] = *r.kappa_of_mean_gradient;
  if (r.rs_window)
    j["rs_window"] = {{"from_cycle", r.rs_window->from_cycle},
                      {"to_cycle", r.rs_window->to_cycle},
                      {"pressure_gradient", r.rs_window->pressure_gradient},
                      {"kappa", r.rs_window->kappa}};
  j["health"] = {{"max_overlap_over_diameter", r.health.max_overlap_over_diameter},
                 {"lost_small", r.health.lost_small},
                 {"lost_big", r.health.lost_big},
                 {"nonfinite", r.health.nonfinite}};
  j["stage_seconds"] = {{"broad_search", s.stages.broad_search},
                        {"pair_forces", s.stages.pair_forces},
                        {"wall_forces", s.stages.wall_forces},
                        {"integration", s.stages.integration},
                        {"output", output_seconds}};
  j["neighbour_list_builds"] = s.list_builds;
  j["resumed"] = r.resumed;
  j["warnings"] = r.warnings;
  return j;
}

void DemReporter::write_results(const DemResult& r, Status status) {
  write_series(r.series);
  if (case_.diagnostics.pressure) {
    std::ostringstream prof;
    prof << "y,pressure\n";
    for (std::size_t b = 0; b < r.pressure_bin_mean.size(); ++b)
      prof << r.pressure_bin_y[b] << "," << r.pressure_bin_mean[b] << "\n";
    out_.write("pressure_profile.csv", prof.str());
  }
  out_.write("summary.json", dem_summary(r, seconds_, status).dump(2) + "\n");

  const auto& t = r.seconds;
  const double known = t.stages.broad_search + t.stages.pair_forces + t.stages.wall_forces +
                       t.stages.integration + seconds_;
  std::printf("\n%-28s %10s %7s\n", "stage", "seconds", "share");
  auto row = [&](const char* name, double s) {
    std::printf("%-28s %10.2f %6.1f%%\n", name, s, 100.0 * s / std::max(1e-9, t.total));
  };
  row("broad search (lists, sort)", t.stages.broad_search);
  row("pair forces", t.stages.pair_forces);
  row("wall forces", t.stages.wall_forces);
  row("integration", t.stages.integration);
  row("output", seconds_);
  row("diagnostics and other", std::max(0.0, t.total - known));
  row("total", t.total);
  std::printf("%zu grains x %llu shaking steps in %.2f s: %.3g particle-steps/s, %.2f s per "
              "cycle\n",
              r.small_grains + r.big_grains, static_cast<unsigned long long>(r.shaking_steps),
              t.shaking, r.particle_steps_per_second(), r.cycles > 0 ? t.shaking / r.cycles : 0.0);
  std::printf("final sigma_s = %.4f, lost grains = %llu, max overlap / d = %.2e\n",
              r.final_value("sigma_s"),
              static_cast<unsigned long long>(r.health.lost_small + r.health.lost_big),
              r.health.max_overlap_over_diameter);
  std::printf("output in %s (summary.json, time_series.csv/.h5, particles.xdmf)\n",
              out_.path().c_str());
}

} // namespace ratchet
