// SPDX-License-Identifier: MIT
// DEM benchmarks (not tests): throughput on the paper's 60-degree scene at 1 and 2 threads,
// cost per particle-step at 1x / 4x / 16x the grains, and run time against error over dt and
// k_n. Every table prints its baseline and the ratio measured in the same run, because this
// machine is shared and absolute times drift.
//
//   dem_benchmark throughput [steps]      baseline: 1 thread, ratio 2 threads / 1 thread
//   dem_benchmark forces [repeats]        force kernels alone on a frozen state (A/B builds)
//   dem_benchmark scaling [steps]         baseline: 1x grains, ratio of cost per particle-step
//   dem_benchmark accuracy [cycles]       baseline: k_n = 1e6, dt = t_c/100
//
// The settled 60-degree bed is cached as CSV in the working directory (bench_settled_60.csv).
// RATCHET_BENCH_SKIN=<d_s> overrides the Verlet skin of the 60-degree scene (skin studies).
#include "dem/channel_geometry.h"
#include "dem/diagnostics.h"
#include "dem/initial_state.h"
#include "dem/run.h"
#include "tests/dem/test_support.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

using namespace ratchet::dem;

namespace {

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

using testing::Scene;

Scene paper60(int threads) {
  Scene s;
  s.channel.sections = 5, s.channel.section_length = 25.115, s.channel.lower_width = 14;
  s.channel.taper_angle_deg = 60;
  s.species.small_count = 5000, s.species.big_count = 1825;
  s.integration.threads = threads;
  if (const char* skin = std::getenv("RATCHET_BENCH_SKIN")) s.integration.skin = std::atof(skin);
  s.build();
  return s;
}

void write_csv(const GrainStore& g, const std::string& path) {
  std::ofstream f(path);
  f.precision(17);
  f << "x,y,z,vx,vy,vz,diameter\n";
  for (std::size_t i = 0; i < g.size(); ++i)
    f << g.x[i] << "," << g.y[i] << "," << g.z[i] << "," << g.vx[i] << "," << g.vy[i] << ","
      << g.vz[i] << "," << 2 * g.radius[i] << "\n";
}

/// The settled 60-degree bed (cached).
void settled_paper60(Scene& s) {
  const std::string cache = "bench_settled_60.csv";
  if (std::ifstream(cache)) {
    read_csv_state(*s.system, s.species, cache);
    s.system->prepare();
    return;
  }
  std::printf("settling the 60-degree bed (6825 grains) once; cached in %s\n", cache.c_str());
  InitialStateParameters init;
  insert_random(*s.system, s.species, init);
  s.system->prepare();
  const double t0 = now();
  const auto r = settle(*s.system, init);
  const auto fill = fill_height(s.system->grains(), *s.geometry);
  std::printf("settled: t = %.1f (%.0f s wall), KE/grain %.2e, fill height: highest top %.3f, "
              "mean column %.3f\n",
              r.time, now() - t0, r.kinetic_energy_per_grain, fill.highest_top, fill.mean_column);
  write_csv(s.system->grains(), cache);
}

/// Shake for `steps` from phase 0; returns wall seconds.
double shake(DemSystem& sys, std::uint64_t steps) {
  sys.drive_start = sys.time;
  sys.drive.on = true;
  const double t0 = now();
  sys.advance(steps);
  return now() - t0;
}

void throughput(std::uint64_t steps) {
  std::printf("\n== throughput: 60-degree paper scene, settled, k_n = 1e6, dt = t_c/50, 105 rpm\n");
  double pss[3] = {0, 0, 0};
  for (int threads : {1, 2}) {
    Scene s = paper60(threads);
    settled_paper60(s);
    const double n = static_cast<double>(s.system->grains().size());
    shake(*s.system, 2000); // warm up caches and lists
    // Ten segments, median rate: a neighbour's burst on this shared machine hits one segment.
    // The best segment is printed too, for comparing builds (least disturbed by neighbours).
    const StageTimes before = s.system->stage_times();
    std::vector<double> segment;
    double w = 0;
    const std::uint64_t per_segment = std::max<std::uint64_t>(1, steps / 10);
    for (int k = 0; k < 10; ++k) {
      segment.push_back(shake(*s.system, per_segment));
      w += segment.back();
    }
    std::sort(segment.begin(), segment.end());
    pss[threads] = n * per_segment / (0.5 * (segment[4] + segment[5]));
    const double best = n * per_segment / segment[0];
    const StageTimes& after = s.system->stage_times();
    const double ns = 1e9 / (n * per_segment * 10);
    const auto& nl = s.system->neighbours();
    std::printf("  per grain: %.2f pair candidates, %.2f wall candidates, %.2f contacts; %zu list "
                "builds\n",
                nl.pair_start.back() / n, nl.wall_start.back() / n, s.system->contacts() / n,
                nl.builds);
    std::printf("  ns per particle-step (thread 0): pairs %.1f, walls %.1f, integration %.1f, "
                "lists %.1f, total %.1f\n",
                ns * (after.pair_forces - before.pair_forces),
                ns * (after.wall_forces - before.wall_forces),
                ns * (after.integration - before.integration),
                ns * (after.broad_search - before.broad_search), ns * w);
    const double per_cycle = s.shaking.period() / s.system->dt() * n / pss[threads];
    std::printf("threads %d: %.0f grains x %llu steps in %.2f s: %.3g particle-steps/s (median of "
                "10 segments; best %.3g), %.1f s per cycle (%.0f steps/cycle)\n",
                threads, n, static_cast<unsigned long long>(10 * per_segment), w, pss[threads],
                best, per_cycle, s.shaking.period() / s.system->dt());
  }
  std::printf("baseline 1 thread %.3g; ratio 2 threads / 1 thread = %.2f\n", pss[1],
              pss[2] / pss[1]);
  std::printf("targets (issue 2): >= 2.8e7 at 1 thread, >= 5e7 at 2 threads; quoted LIGGGHTS 3.8 "
              "on this kind of machine: 1.35-1.44e7 (1 rank), 2.2-2.8e7 (2 ranks)\n");
}

/// Force evaluation alone on a frozen state (the bed after 2000 steps of shaking), repeated:
/// the least noisy way to compare two builds of the kernels on this shared machine.
void forces(int repeats) {
  std::printf("\n== forces: pair + wall kernels on the frozen 60-degree scene, 1 thread\n");
  Scene s = paper60(1);
  settled_paper60(s);
  shake(*s.system, 2000);
  const double n = static_cast<double>(s.system->grains().size());
  std::vector<double> t;
  for (int k = 0; k < repeats; ++k) {
    const double t0 = now();
    s.system->evaluate_forces({});
    t.push_back(now() - t0);
  }
  std::sort(t.begin(), t.end());
  std::printf("ns per grain and evaluation: best %.1f, median %.1f (%d repeats)\n", 1e9 * t[0] / n,
              1e9 * t[t.size() / 2] / n, repeats);
}

void scaling(std::uint64_t steps) {
  std::printf("\n== scaling: the settled bed tiled along y (5, 20, 80 sections), 2 threads\n");
  Scene base = paper60(2);
  settled_paper60(base);
  const GrainStore& g0 = base.system->grains();
  double cost1 = 0;
  for (int copies : {1, 4, 16}) {
    Scene s;
    s.channel = base.channel;
    s.channel.sections = 5 * copies;
    s.species = base.species;
    s.species.small_count *= copies, s.species.big_count *= copies;
    s.integration.threads = 2;
    s.build();
    for (int c = 0; c < copies; ++c)
      for (std::size_t i = 0; i < g0.size(); ++i)
        s.system->grains().add(s.species, g0.species[i], g0.x[i],
                               g0.y[i] + c * base.geometry->length(), g0.z[i], g0.vx[i], g0.vy[i],
                               g0.vz[i]);
    s.system->prepare();
    const double n = static_cast<double>(s.system->grains().size());
    shake(*s.system, 1000);
    const std::uint64_t k = std::max<std::uint64_t>(200, steps / copies);
    const double w = shake(*s.system, k);
    const double cost = w / (n * k);
    if (copies == 1) cost1 = cost;
    std::printf(
        "%2dx: %7.0f grains, %6llu steps, %.3g s per particle-step (%.3g particle-steps/s), "
        "ratio to 1x %.3f\n",
        copies, n, static_cast<unsigned long long>(k), cost, 1 / cost, cost / cost1);
  }
}

struct Measure {
  double restitution_error, peak_overlap, wall_push_small, wall_push_big, drift_small, drift_big,
      wall_seconds;
};

Measure accuracy_point(double k_n, double spc, double cycles, int seed = 1) {
  Measure m{};
  // Binary small-small impact at unit speed, gravity off.
  {
    Scene s;
    s.contact.normal_stiffness = k_n;
    s.integration.steps_per_collision = spc;
    s.integration.threads = 1;
    s.build_box();
    DemSystem& sys = *s.system;
    sys.gravity = 0;
    sys.grains().add(s.species, small, 0, 19.5, 50, 0, 0.5, 0);
    sys.grains().add(s.species, small, 0, 20.5, 50, 0, -0.5, 0);
    sys.prepare();
    for (int k = 0; k < 1000000; ++k) {
      sys.step();
      const auto& g = sys.grains();
      m.peak_overlap = std::max(m.peak_overlap, 1.0 - std::abs(g.y[1] - g.y[0]));
      if (std::abs(g.y[1] - g.y[0]) > 1.0 && g.vy[0] * g.vy[1] < 0 && k > 10) break;
    }
    const auto& g = sys.grains();
    const double e = std::abs(g.vy[1] - g.vy[0]);
    const double me = 0.5 * s.species.mass(small);
    const auto c = make_coefficients(s.contact, me);
    m.restitution_error = e - NormalImpactTheory(c.k_n, c.c_n, me).clamped_restitution();
  }
  // The default (half-scale) case, settled at this k_n and shaken for `cycles` at 105 rpm:
  // axially periodic for the wall push (no end walls to balance it), closed for the drift.
  for (bool periodic : {true, false}) {
    Scene s;
    s.contact.normal_stiffness = k_n;
    s.integration.steps_per_collision = spc;
    s.integration.threads = 1; // 682 grains: one thread beats two (barrier cost)
    s.channel.periodic = periodic;
    s.build();
    InitialStateParameters init;
    init.seed = seed;
    insert_random(*s.system, s.species, init);
    s.system->prepare();
    {
      // Settle with the paper's step so every point starts from a comparable bed.
      const double dt = s.system->dt();
      s.system->set_dt(s.system->collision_time() / 50);
      settle(*s.system, init);
      s.system->set_dt(dt);
    }
    RunParameters run;
    run.cycles = cycles, run.snapshot_interval = 0, run.checkpoint_interval = 0;
    run.progress_interval = 1e9;
    DiagnosticsParameters diag;
    diag.samples_per_cycle = 20;
    RunObserver quiet;
    ShakingRun r(*s.system, run, diag, quiet);
    const double t0 = now(); // the shaking only: settling is the same for every dt
    r.start();
    r.run();
    m.wall_seconds += now() - t0;
    const auto& ts = r.state().series;
    if (periodic) {
      m.wall_push_small = ts.window_mean("wall_push_small", 0.05, cycles);
      m.wall_push_big = ts.window_mean("wall_push_big", 0.05, cycles);
    } else {
      const int cs = ts.column("small_centroid"), cb = ts.column("big_centroid");
      m.drift_small = ts.rows.back()[cs] - ts.rows.front()[cs];
      m.drift_big = ts.rows.back()[cb] - ts.rows.front()[cb];
    }
  }
  return m;
}

void accuracy(double cycles) {
  std::printf("\n== run time against error: default case (682 grains), %.1f cycles at 105 rpm\n",
              cycles);
  std::printf("baseline: k_n = 1e6, dt = t_c/100. e_err: effective restitution minus the clamped "
              "closed form; overlap: peak small-small overlap at impact speed 1 (d_s units);\n"
              "push: cycle-averaged axial wall force per unit mass [g] per species in the axially "
              "periodic channel; drift: centroid displacement over the run in the closed channel "
              "[d_s]; wall_s: both shaken runs, settling excluded\n\n");
  const Measure ref = accuracy_point(1e6, 100, cycles);
  std::printf("%-6s %-6s %10s %9s %9s %9s %9s %9s %9s %9s %8s %7s\n", "k_n", "dt", "e_err",
              "overlap", "push_s", "push_b", "dpush_s", "dpush_b", "ddrift_s", "ddrift_b", "wall_s",
              "ratio");
  auto print = [&](double k, double spc, const Measure& m) {
    std::printf(
        "%-6.0e t_c/%-4.0f %+10.2e %9.2e %+9.4f %+9.4f %+9.4f %+9.4f %+9.3f %+9.3f %8.1f %7.3f\n",
        k, spc, m.restitution_error, m.peak_overlap, m.wall_push_small, m.wall_push_big,
        m.wall_push_small - ref.wall_push_small, m.wall_push_big - ref.wall_push_big,
        m.drift_small - ref.drift_small, m.drift_big - ref.drift_big, m.wall_seconds,
        m.wall_seconds / ref.wall_seconds);
    std::fflush(stdout);
  };
  print(1e6, 100, ref);
  std::printf("noise floor: the reference with another seed (differences below this are not "
              "resolved by %.1f cycles)\n",
              cycles);
  print(1e6, 100, accuracy_point(1e6, 100, cycles, 2));
  for (double k : {1e4, 1e5, 1e6})
    for (double spc : {10.0, 20.0, 50.0, 100.0}) {
      if (k == 1e6 && spc == 100.0) continue;
      print(k, spc, accuracy_point(k, spc, cycles));
    }
}

} // namespace

int main(int argc, char** argv) {
  const std::string what = argc > 1 ? argv[1] : "throughput";
  const double arg = argc > 2 ? std::atof(argv[2]) : 0;
  if (what == "throughput")
    throughput(arg > 0 ? static_cast<std::uint64_t>(arg) : 20000);
  else if (what == "forces")
    forces(arg > 0 ? static_cast<int>(arg) : 2000);
  else if (what == "scaling")
    scaling(arg > 0 ? static_cast<std::uint64_t>(arg) : 8000);
  else if (what == "accuracy")
    accuracy(arg > 0 ? arg : 2.0);
  else {
    std::fprintf(stderr, "usage: dem_benchmark throughput|forces|scaling|accuracy [n]\n");
    return 2;
  }
  return 0;
}
