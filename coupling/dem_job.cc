// SPDX-License-Identifier: MIT
#include "coupling/dem_job.h"

#include "coupling/base/atomic_file.h"
#include "coupling/io/dem_case.h"
#include "coupling/io/hdf5_output.h"
#include "coupling/io/json_writer.h"
#include "coupling/io/parameter_file.h"
#include "coupling/run_summary.h"
#include "coupling/version.h"
#include "dem/checkpoint.h"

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

std::string dem_parameters(const JobOptions& opt) {
  Declared d;
  if (!opt.case_file.empty()) d.file.parse_file(opt.case_file);
  for (const auto& o : opt.overrides) d.file.apply_override(o);
  return d.file.print();
}

int run_dem_job(const JobOptions& opt) {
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
    c.convert_to_internal_units();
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

  // From here on input is valid: create the output folder and record the parameters. A forced
  // rerun first removes what an earlier run wrote, so no stale snapshot is mistaken for new.
  if (!opt.resume && opt.force) {
    fs::remove_all(dir / "particles");
    for (const char* f : {"checkpoint.bin", "summary.json", "time_series.csv", "time_series.h5",
                          "particles.xdmf", "pressure_profile.csv", "parameters.prm"})
      fs::remove(dir / f);
  }
  fs::create_directories(dir / "particles");
  if (!opt.resume) write_file_atomically((dir / "parameters.prm").string(), d->file.print());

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
        std::printf("settled in t = %.2f (%.1f s): kinetic energy per grain %.3e%s\n", settled.time,
                    settle_seconds, settled.kinetic_energy_per_grain,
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
    write_file_atomically((dir / "summary.json").string(), j.str() + "\n");
    out.write_series(run.state().series);
    return 1;
  }
  out.write_series(run.state().series);

  RunFacts facts;
  facts.total_seconds = wall_now() - t_start;
  facts.settle_seconds = settle_seconds;
  facts.output_seconds = out.seconds();
  facts.resumed = opt.resume;
  facts.settled = settled;
  facts.fill = fill;
  write_run_summary(dir.string(), c, system, run, facts);
  return 0;
}

} // namespace ratchet
