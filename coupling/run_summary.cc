// SPDX-License-Identifier: MIT
#include "coupling/run_summary.h"

#include "coupling/base/atomic_file.h"
#include "coupling/io/json_writer.h"
#include "coupling/version.h"
#include "dem/checkpoint.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

namespace ratchet {

void write_run_summary(const std::string& output_dir, const io::DemCase& c,
                       const dem::DemSystem& system, const dem::ShakingRun& run,
                       const RunFacts& f) {
  const std::filesystem::path dir(output_dir);
  // Summary: throughput, segregation, pressure, health.
  const double total_s = f.total_seconds;
  const double shake_s = run.run_wall_seconds();
  const auto& series = run.state().series;
  const auto& times = system.stage_times();
  const double n_grains = static_cast<double>(system.grains().size());
  const double steps = static_cast<double>(run.state().shaking_step);
  const double pss = shake_s > 0 ? n_grains * steps / shake_s : 0;
  const double window_to =
      c.diagnostics.average_to_cycle < 0 ? c.run.cycles : c.diagnostics.average_to_cycle;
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
                            .set("settling", f.settle_seconds)
                            .set("shaking", shake_s)
                            .set("per_cycle", run.cycle() > 0 ? shake_s / run.cycle() : 0.0));
  j.set("particle_steps_per_second", pss);
  if (!f.resumed)
    j.set("settling", io::Json()
                          .set("time", f.settled.time)
                          .set("converged", f.settled.converged)
                          .set("kinetic_energy_per_grain", f.settled.kinetic_energy_per_grain)
                          .set("fill_height_highest_top", f.fill.highest_top)
                          .set("fill_height_mean_column", f.fill.mean_column));
  io::Json fin, avg;
  for (std::size_t k = 2; k < series.columns.size(); ++k) {
    const auto& name = series.columns[k];
    fin.set(name, final_value(name));
    avg.set(name, series.window_mean(name, c.diagnostics.average_from_cycle, window_to));
  }
  j.set("final", fin);
  j.set("window",
        io::Json().set("from_cycle", c.diagnostics.average_from_cycle).set("to_cycle", window_to));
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
        const double g =
            series.window_mean("pressure_gradient", series.rows[peak][cyc], series.rows[back][cyc]);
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
    write_file_atomically((dir / "pressure_profile.csv").string(), prof.str());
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
                             .set("output", f.output_seconds));
  j.set("neighbour_list_builds", system.neighbours().builds);
  write_file_atomically((dir / "summary.json").string(), j.str() + "\n");

  // End-of-run table.
  const double known = times.broad_search + times.pair_forces + times.wall_forces +
                       times.integration + f.output_seconds;
  std::printf("\n%-28s %10s %7s\n", "stage", "seconds", "share");
  auto row = [&](const char* name, double s) {
    std::printf("%-28s %10.2f %6.1f%%\n", name, s, 100.0 * s / std::max(1e-9, total_s));
  };
  row("broad search (lists, sort)", times.broad_search);
  row("pair forces", times.pair_forces);
  row("wall forces", times.wall_forces);
  row("integration", times.integration);
  row("output", f.output_seconds);
  row("diagnostics and other", std::max(0.0, total_s - known));
  row("total", total_s);
  std::printf("%.0f grains x %.0f shaking steps in %.2f s: %.3g particle-steps/s, %.2f s per "
              "cycle\n",
              n_grains, steps, shake_s, pss, run.cycle() > 0 ? shake_s / run.cycle() : 0.0);
  std::printf("final sigma_s = %.4f, lost grains = %llu, max overlap / d = %.2e\n",
              final_value("sigma_s"),
              static_cast<unsigned long long>(system.lost[0] + system.lost[1]), max_overlap);
  std::printf("output in %s (summary.json, time_series.csv/.h5, particles.xdmf)\n", dir.c_str());
}

} // namespace ratchet
