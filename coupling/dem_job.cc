// SPDX-License-Identifier: MIT
#include "dem_job.h"

#include "checkpoint.h"
#include "dem_case.h"
#include "hdf5_output.h"
#include "json_writer.h"
#include "parameter_file.h"
#include "version.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

namespace ratchet {

namespace fs = std::filesystem;
using io::ParameterError;

namespace {

double wall_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string clock_text(double s) {
  if (!std::isfinite(s) || s < 0) s = 0;
  char b[32];
  const long t = static_cast<long>(s + 0.5);
  std::snprintf(b, sizeof b, "%02ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  return b;
}

/// Writes what the run produces: snapshots, time series, checkpoints, progress.
class OutputObserver : public dem::RunObserver {
public:
  OutputObserver(const fs::path& dir, bool snapshots, bool quiet)
      : dir_(dir), snapshots_(snapshots), quiet_(quiet) {}

  void on_progress(const dem::ProgressInfo& p) override {
    if (quiet_) return;
    std::printf("[%s] %5.1f%%  cycle %.2f  t=%.2f  sigma_s=%+.4f  %.3g particle-steps/s  "
                "elapsed %s  ETA %s\n",
                p.phase.c_str(), 100 * p.fraction, p.cycle, p.sim_time, p.sigma,
                p.particle_steps_per_s, clock_text(p.elapsed_s).c_str(),
                clock_text(p.eta_s).c_str());
    std::fflush(stdout);
  }
  void on_snapshot(const dem::DemSystem& s, int index) override {
    if (!snapshots_) return;
    const double t0 = wall_now();
    char name[64];
    std::snprintf(name, sizeof name, "particles/particles_%05d.h5", index);
    const double cycle = s.drive_time() * s.drive.omega / (2 * 3.14159265358979323846);
    io::write_snapshot((dir_ / name).string(), s.grains(), s.time, cycle);
    xdmf_.add({name, s.time, s.grains().size()});
    xdmf_.write((dir_ / "particles.xdmf").string());
    seconds_ += wall_now() - t0;
  }
  void on_checkpoint(const dem::DemSystem& s, const dem::ShakingRun& run) override {
    const double t0 = wall_now();
    write_series(run.state().series);
    dem::write_checkpoint((dir_ / "checkpoint.bin").string(), s, run.state());
    seconds_ += wall_now() - t0;
  }
  void write_series(const dem::TimeSeries& series) {
    io::write_time_series_csv((dir_ / "time_series.csv").string(), series);
    io::write_time_series_h5((dir_ / "time_series.h5").string(), series);
  }
  /// Rebuild the XDMF index of snapshots written before a resume.
  void recover_index(int written) {
    for (int k = 0; k <= written; ++k) {
      char name[64];
      std::snprintf(name, sizeof name, "particles/particles_%05d.h5", k);
      if (!fs::exists(dir_ / name)) continue;
      const std::string path = (dir_ / name).string();
      xdmf_.add({name, io::read_snapshot_time(path), io::read_snapshot_size(path)});
    }
  }
  double seconds() const { return seconds_; }

private:
  fs::path dir_;
  bool snapshots_, quiet_;
  io::XdmfIndex xdmf_;
  double seconds_ = 0;
};

struct Declared {
  io::ParameterFile file;
  io::DemCase c;
  Declared() { c.declare(file); }
};

} // namespace

std::string dem_parameters(const DemJobOptions& opt) {
  Declared d;
  if (!opt.case_file.empty()) d.file.parse_file(opt.case_file);
  for (const auto& o : opt.overrides) d.file.apply_override(o);
  return d.file.print();
}

int run_dem_job(const DemJobOptions& opt) {
  const double t_start = wall_now();
  auto d = std::make_unique<Declared>();
  io::DemCase& c = d->c;
  std::unique_ptr<dem::ChannelGeometry> geometry;
  fs::path dir;
  try {
    if (opt.resume) {
      if (opt.output_dir.empty())
        throw ParameterError("--resume needs --output-dir DIR of the run to continue");
      dir = opt.output_dir;
      if (!fs::exists(dir / "checkpoint.bin"))
        throw ParameterError("--resume: " + (dir / "checkpoint.bin").string() + " does not exist");
      d->file.parse_file((dir / "parameters.prm").string()); // the run's own parameters
      if (!opt.case_file.empty() || !opt.overrides.empty())
        std::printf("note: --resume uses %s; the case file and --set are ignored\n",
                    (dir / "parameters.prm").c_str());
    } else {
      if (!opt.case_file.empty()) d->file.parse_file(opt.case_file);
      for (const auto& o : opt.overrides) d->file.apply_override(o);
      dir = opt.output_dir.empty() ? fs::path(c.output.directory) : fs::path(opt.output_dir);
    }
    try {
      geometry = std::make_unique<dem::ChannelGeometry>(c.channel);
    } catch (const std::invalid_argument& e) {
      throw ParameterError(e.what());
    }
    c.validate(*geometry);
    if (opt.validate_only) {
      std::printf("%s: valid (%d sections, L_t = %.4g, %d + %d grains)\n",
                  opt.case_file.empty() ? "default case" : opt.case_file.c_str(),
                  geometry->sections(), geometry->length(), c.species.small_count,
                  c.species.big_count);
      return 0;
    }
    if (!opt.resume && fs::exists(dir) && !fs::is_empty(dir) && !opt.force)
      throw ParameterError("output directory " + dir.string() +
                           " exists and is not empty (use --force to overwrite, --resume to "
                           "continue)");
  } catch (const ParameterError& e) {
    std::fprintf(stderr, "ratchet: parameter error: %s\n", e.what());
    return 2;
  }

  // From here on input is valid: create the output folder and record the parameters.
  fs::create_directories(dir / "particles");
  if (!opt.resume) dem::write_file_atomically((dir / "parameters.prm").string(), d->file.print());

  dem::DemSystem system(c.species, c.contact, *geometry, c.integration, c.shaking);
  OutputObserver out(dir, c.output.snapshots, opt.quiet);
  dem::ShakingRun run(system, c.run, c.diagnostics, out);
  dem::FillHeight fill;
  dem::SettleResult settled;
  double settle_seconds = 0;
  std::printf("Ratchet %s: %s, %d sections, %d small + %d big grains, N = %g rpm, "
              "dt = %.4g (t_c/%g), %d threads\n",
              kVersion, c.channel.layout.c_str(), c.channel.sections, c.species.small_count,
              c.species.big_count, c.shaking.frequency_rpm, system.dt(),
              c.integration.steps_per_collision, system.threads());
  try {
    if (opt.resume) {
      run.resume(dem::read_checkpoint((dir / "checkpoint.bin").string(), system));
      system.rebuild();
      out.recover_index(run.state().snapshots_written);
      std::printf("resumed at cycle %.3f from %s\n", run.cycle(), (dir / "checkpoint.bin").c_str());
    } else {
      if (c.initial.source == "random")
        dem::insert_random(system, c.species, c.initial);
      else if (c.initial.source == "csv")
        dem::read_csv_state(system, c.species, c.initial.file);
      else
        io::read_snapshot(c.initial.file, c.species, system.grains());
      system.prepare();
      if (c.initial.settle) {
        const double t0 = wall_now();
        double last = t0;
        settled = dem::settle(system, c.initial, [&](double t, double ke) {
          if (opt.quiet || wall_now() - last < c.run.progress_interval) return;
          last = wall_now();
          std::printf("[settling] t=%.2f  kinetic energy per grain %.3e (target %.1e)\n", t, ke,
                      c.initial.settle_energy);
          std::fflush(stdout);
        });
        settle_seconds = wall_now() - t0;
        std::printf("settled in t = %.2f (%.1f s): kinetic energy per grain %.3e%s\n",
                    settled.time, settle_seconds, settled.kinetic_energy_per_grain,
                    settled.converged ? "" : "  WARNING: threshold not reached");
      }
      fill = dem::fill_height(system.grains(), *geometry);
      std::printf("fill height: highest grain top %.3f, mean column height %.3f\n",
                  fill.highest_top, fill.mean_column);
      run.start();
      out.on_snapshot(system, 0);
      if (c.run.checkpoint_interval > 0) {
        system.rebuild();
        out.on_checkpoint(system, run);
      }
    }
    run.run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ratchet: run failed: %s\n", e.what());
    io::write_snapshot((dir / "particles" / "failed_state.h5").string(), system.grains(),
                       system.time, run.cycle());
    io::Json j;
    j.set("status", "failed").set("error", e.what()).set("time", system.time);
    dem::write_file_atomically((dir / "summary.json").string(), j.str() + "\n");
    out.write_series(run.state().series);
    return 1;
  }
  out.write_series(run.state().series);

  // Summary: throughput, segregation, pressure, health.
  const double total_s = wall_now() - t_start;
  const double shake_s = run.run_wall_seconds();
  const auto& series = run.state().series;
  const auto& times = system.stage_times();
  const double n_grains = static_cast<double>(system.grains().size());
  const double steps = static_cast<double>(run.state().shaking_step);
  const double pss = shake_s > 0 ? n_grains * steps / shake_s : 0;
  const double window_to = c.diagnostics.average_to_cycle < 0 ? c.run.cycles
                                                              : c.diagnostics.average_to_cycle;
  auto final_value = [&](const std::string& col) {
    const int k = series.column(col);
    return k >= 0 && !series.rows.empty() ? series.rows.back()[k] : std::nan("");
  };
  io::Json j;
  j.set("status", "completed").set("ratchet_version", kVersion);
  j.set("grains", io::Json()
                      .set("small", system.grains().count(dem::small))
                      .set("big", system.grains().count(dem::big))
                      .set("total", system.grains().size()));
  j.set("steps", static_cast<long long>(system.steps))
      .set("shaking_steps", static_cast<long long>(run.state().shaking_step))
      .set("dt", system.dt())
      .set("collision_time", system.collision_time())
      .set("cycles", run.cycle())
      .set("frequency_rpm", c.shaking.frequency_rpm)
      .set("omega", system.drive.omega)
      .set("gamma", system.drive.gamma())
      .set("threads", system.threads());
  j.set("wall_seconds", io::Json()
                            .set("total", total_s)
                            .set("settling", settle_seconds)
                            .set("shaking", shake_s)
                            .set("per_cycle", run.cycle() > 0 ? shake_s / run.cycle() : 0.0));
  j.set("particle_steps_per_second", pss);
  if (!opt.resume)
    j.set("settling", io::Json()
                          .set("time", settled.time)
                          .set("converged", settled.converged)
                          .set("kinetic_energy_per_grain", settled.kinetic_energy_per_grain)
                          .set("fill_height_highest_top", fill.highest_top)
                          .set("fill_height_mean_column", fill.mean_column));
  io::Json fin, avg;
  for (std::size_t k = 2; k < series.columns.size(); ++k) {
    const auto& name = series.columns[k];
    fin.set(name, final_value(name));
    avg.set(name, series.window_mean(name, c.diagnostics.average_from_cycle, window_to));
  }
  j.set("final", fin);
  j.set("window", io::Json().set("from_cycle", c.diagnostics.average_from_cycle).set("to_cycle", window_to));
  j.set("window_mean", avg);
  if (c.diagnostics.pressure) {
    const double mean_grad =
        series.window_mean("pressure_gradient", c.diagnostics.average_from_cycle, window_to);
    const double a_w2 = system.drive.gamma();
    j.set("kappa_of_mean_gradient", mean_grad != 0 ? a_w2 / mean_grad : std::nan(""));
    // The paper's window: from the peak of R_s until it is back to 100 %.
    const int rs = series.column("R_s"), cyc = series.column("cycle");
    if (rs >= 0) {
      std::size_t peak = 0;
      for (std::size_t r = 0; r < series.rows.size(); ++r)
        if (series.rows[r][rs] > series.rows[peak][rs]) peak = r;
      std::size_t back = peak;
      while (back < series.rows.size() && series.rows[back][rs] > 100.0) ++back;
      if (back < series.rows.size() && back > peak) {
        const double g = series.window_mean("pressure_gradient", series.rows[peak][cyc],
                                            series.rows[back][cyc]);
        j.set("rs_window", io::Json()
                               .set("from_cycle", series.rows[peak][cyc])
                               .set("to_cycle", series.rows[back][cyc])
                               .set("pressure_gradient", g)
                               .set("kappa", g != 0 ? a_w2 / g : std::nan("")));
      }
    }
    std::ostringstream prof;
    prof << "y,pressure\n";
    const auto y = run.pressure_bin_centres(), p = run.mean_pressure_bins();
    for (std::size_t b = 0; b < p.size(); ++b) prof << y[b] << "," << p[b] << "\n";
    dem::write_file_atomically((dir / "pressure_profile.csv").string(), prof.str());
  }
  double max_overlap = 0;
  const int mo = series.column("max_overlap");
  for (const auto& r : series.rows) max_overlap = std::max(max_overlap, r[mo]);
  j.set("health", io::Json()
                      .set("max_overlap_over_diameter", max_overlap)
                      .set("lost_small", static_cast<long long>(system.lost[0]))
                      .set("lost_big", static_cast<long long>(system.lost[1]))
                      .set("nonfinite", false));
  j.set("stage_seconds", io::Json()
                             .set("broad_search", times.broad_search)
                             .set("pair_forces", times.pair_forces)
                             .set("wall_forces", times.wall_forces)
                             .set("integration", times.integration)
                             .set("output", out.seconds()));
  dem::write_file_atomically((dir / "summary.json").string(), j.str() + "\n");

  // End-of-run table.
  const double known = times.broad_search + times.pair_forces + times.wall_forces +
                       times.integration + out.seconds();
  std::printf("\n%-28s %10s %7s\n", "stage", "seconds", "share");
  auto row = [&](const char* name, double s) {
    std::printf("%-28s %10.2f %6.1f%%\n", name, s, 100.0 * s / std::max(1e-9, total_s));
  };
  row("broad search (lists, sort)", times.broad_search);
  row("pair forces", times.pair_forces);
  row("wall forces", times.wall_forces);
  row("integration", times.integration);
  row("output", out.seconds());
  row("diagnostics and other", std::max(0.0, total_s - known));
  row("total", total_s);
  std::printf("%.0f grains x %.0f shaking steps in %.2f s: %.3g particle-steps/s, %.2f s per "
              "cycle\n",
              n_grains, steps, shake_s, pss, run.cycle() > 0 ? shake_s / run.cycle() : 0.0);
  std::printf("final sigma_s = %.4f, lost grains = %llu, max overlap / d = %.2e\n",
              final_value("sigma_s"),
              static_cast<unsigned long long>(system.lost[0] + system.lost[1]), max_overlap);
  std::printf("output in %s (summary.json, time_series.csv/.h5, particles.xdmf)\n",
              dir.c_str());
  return 0;
}

} // namespace ratchet
