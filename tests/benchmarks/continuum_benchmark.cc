// SPDX-License-Identifier: MIT
// Run time against error of the continuum model (a benchmark, not a test): the reference
// case (cases/continuum/alpha60.prm, 105 rpm, to steady state) over mesh sizes and solver
// tolerances, against a very fine reference solution. Prints the table, writes it as CSV for
// plot_continuum_benchmark.py, names the cheapest setting whose sigma_s error is below 1e-3,
// and fits the cost exponent in the number of cells at fixed tolerance.
//
// Usage: continuum_benchmark [CASE.prm] [out.csv]
#include "continuum/time_integration.h"
#include "continuum/two_layer_model.h"
#include "coupling/base/least_squares.h"
#include "coupling/continuum_case.h"
#include "coupling/io/parameter_file.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <deal.II/base/multithread_info.h>
#include <filesystem>
#include <fstream>
#include <vector>

using namespace ratchet;
using continuum::big_layer;
using continuum::small_layer;

namespace {

struct Result {
  unsigned int cells = 0;
  double rtol = 0, seconds = 0, sigma = 0, sigma_error = 0, profile_error = 0, t_steady = 0;
  long steps = 0;
  bool steady = false;
  continuum::Vector h;
  std::vector<double> y;
};

Result solve(const ContinuumCase& c, unsigned int cells, double rtol) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto profile = c.profile();
  continuum::TwoLayerModel model(profile, cells, c.closures.at_frequency(c.experiment.shaking.frequency_rpm));
  const double area = profile.area();
  Result r;
  r.h = model.make_state(c.experiment.solid_volume(dem::big) / area,
                         c.experiment.solid_volume(dem::small) / area);
  continuum::TimeParameters time = c.time;
  time.relative_tolerance = rtol, time.absolute_tolerance = 1e-3 * rtol;
  time.steady_tolerance = 10 * rtol; // stop when the state changes by less than the error
  const auto report = continuum::integrate(model, r.h, time);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.cells = cells, r.rtol = rtol, r.steps = report.steps, r.steady = report.steady;
  r.t_steady = report.time;
  r.sigma = model.segregation_index(r.h);
  r.y = model.node_positions();
  return r;
}

/// Relative L1 distance of both layers to the reference, sampled at the coarse nodes (the
/// reference mesh contains every coarse node: cells are powers of two times 25).
double profile_error(const Result& a, const Result& ref) {
  const unsigned int n = a.y.size(), nr = ref.y.size(), stride = (nr - 1) / (n - 1);
  double e = 0, v = 0;
  for (unsigned int i = 0; i < n; ++i) {
    const double w = (i == 0 || i + 1 == n) ? 0.5 : 1.0;
    for (int l = 0; l < 2; ++l) {
      const double x = a.h[l * n + i], xr = ref.h[l * nr + i * stride];
      e += w * std::abs(x - xr), v += w * std::abs(xr);
    }
  }
  return e / v;
}

} // namespace

int main(int argc, char** argv) {
  dealii::MultithreadInfo::set_thread_limit(1);
  const std::string case_file =
      argc > 1 ? argv[1] : RATCHET_SOURCE_DIR "/cases/continuum/alpha60.prm";
  const std::string csv_path = argc > 2 ? argv[2] : "continuum_benchmark.csv";
  io::ParameterFile file;
  ContinuumCase c;
  c.declare(file);
  file.parse_file(case_file);
  c.prepare(std::filesystem::path(case_file).parent_path().string());
  // The reference case has 5 sections; cells per section follow from the totals below.
  // The step count grows with the mesh (contact lines crossing nodes, docs/continuum.md), so
  // finer meshes and tighter tolerances than these cost minutes to hours per run.
  const std::vector<unsigned int> meshes{25, 50, 100, 200, 400, 800, 1600};
  const std::vector<double> tolerances{1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9};
  std::printf("== reference: 3200 cells, rtol 1e-9 ... ");
  std::fflush(stdout);
  const Result ref = solve(c, 3200, 1e-9);
  std::printf("sigma_s = %.8f, %.1f s, %ld steps, steady %d at t = %.4g\n", ref.sigma, ref.seconds,
              ref.steps, ref.steady, ref.t_steady);
  std::vector<Result> results;
  std::printf("%6s %7s %10s %10s %10s %8s %7s %10s\n", "cells", "rtol", "sigma_s", "sigma err",
              "h L1 err", "steps", "steady", "wall s");
  for (unsigned int cells : meshes)
    for (double rtol : tolerances) {
      if (cells >= 1600 && rtol < 1e-8) continue; // no better than the reference
      Result r = solve(c, cells, rtol);
      r.sigma_error = std::abs(r.sigma - ref.sigma);
      r.profile_error = profile_error(r, ref);
      std::printf("%6u %7.0e %10.6f %10.2e %10.2e %8ld %7d %10.4f\n", cells, rtol, r.sigma,
                  r.sigma_error, r.profile_error, r.steps, r.steady, r.seconds);
      std::fflush(stdout);
      results.push_back(std::move(r));
    }
  // Cheapest setting below 1e-3, and the cheapest that stays below it at every tighter
  // tolerance on the same mesh (a coarse mesh can pass at one tolerance by cancellation of
  // its space and time errors, and fail at a tighter one).
  const Result* best = nullptr;
  const Result* robust = nullptr;
  for (const auto& r : results) {
    if (!r.steady || r.sigma_error >= 1e-3) continue;
    if (!best || r.seconds < best->seconds) best = &r;
    bool holds = true;
    for (const auto& q : results)
      if (q.cells == r.cells && q.rtol < r.rtol && q.sigma_error >= 1e-3) holds = false;
    if (holds && (!robust || r.seconds < robust->seconds)) robust = &r;
  }
  std::ofstream csv(csv_path);
  csv << "cells,rtol,sigma_s,sigma_error,profile_error,steps,steady,wall_seconds,ratio_to_chosen\n";
  for (const auto& r : results)
    csv << r.cells << "," << r.rtol << "," << r.sigma << "," << r.sigma_error << ","
        << r.profile_error << "," << r.steps << "," << r.steady << "," << r.seconds << ","
        << (robust ? r.seconds / robust->seconds : 0) << "\n";
  auto report = [&](const char* what, const Result* r) {
    if (r)
      std::printf("%s: %u cells (%u per section), rtol %.0e: sigma_s error %.2e, h error %.2e, "
                  "%.4f s\n",
                  what, r->cells, r->cells / c.experiment.channel.sections, r->rtol, r->sigma_error,
                  r->profile_error, r->seconds);
  };
  report("cheapest setting with sigma_s error < 1e-3", best);
  report("cheapest that also holds at every tighter tolerance", robust);
  // Cost exponent in the number of cells at fixed tolerance: least squares of log t (and of
  // log steps: the work per step is linear, so steps are what can make it superlinear) on
  // log n, over all meshes and over the meshes up to 400 cells.
  auto slope = [&](double rtol, unsigned int max_cells, bool steps) {
    std::vector<double> x, y;
    for (const auto& r : results)
      if (r.rtol == rtol && r.cells <= max_cells) {
        x.push_back(std::log(r.cells));
        y.push_back(std::log(steps ? static_cast<double>(r.steps) : r.seconds));
      }
    return x.size() > 1 ? fitted_slope(x, y) : NAN;
  };
  std::printf("cost exponents in the number of cells (wall time; steps), all | up to 400 cells:\n");
  for (double rtol : tolerances)
    std::printf("  rtol %.0e: %5.2f; %5.2f | %5.2f; %5.2f\n", rtol, slope(rtol, 1600, false),
                slope(rtol, 1600, true), slope(rtol, 400, false), slope(rtol, 400, true));
  std::printf("table written to %s\n", csv_path.c_str());
  return 0;
}
