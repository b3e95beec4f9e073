// SPDX-License-Identifier: MIT
#include "coupling/jobs/verify_job.h"

#include "coupling/base/parameter_error.h"
#include "coupling/base/wall_clock.h"
#include "coupling/calibration/ranks.h"
#include "coupling/io/hdf5_output.h"
#include "coupling/io/json.h"
#include "coupling/io/parameter_file.h"
#include "coupling/jobs/calibrate_job.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

namespace ratchet {

namespace fs = std::filesystem;

void VerifyJob::declare(ParameterRegistry& r) {
  PredictJob::declare(r);
  verification_.declare(r);
}

std::string VerifyJob::prepare(const std::string& case_dir, bool resuming) {
  const std::string predicted = PredictJob::prepare(case_dir, resuming);
  // The scene is the calibration's: its parameters.prm beside the table.
  const fs::path prm = fs::path(table_path()).parent_path() / "parameters.prm";
  if (!fs::is_regular_file(prm))
    throw ParameterError("closures/table file = " + table_path() +
                         ": 'ratchet verify' runs the calibrated scene, but there is no "
                         "parameters.prm of its calibration beside it (" +
                         prm.string() + ")");
  io::ParameterFile calibration;
  CalibrateJob scene;
  scene.declare(calibration);
  try {
    calibration.parse_file(prm.string());
  } catch (const std::exception& e) {
    throw ParameterError("the calibration's parameters " + prm.string() +
                         " cannot be read: " + e.what());
  }
  scene_.clear();
  for (const auto& [name, value] : calibration.values()) scene_[name] = value;
  const double k = verification_.normal_stiffness;
  if (k > 0 && k < 100)
    throw ParameterError("verification/normal stiffness = " + format_number(k) +
                         ": allowed 0 (the calibration's) or [100, 1e9]");
  normal_stiffness_ = k > 0 ? k : std::stod(scene_.at("calibration/normal stiffness"));
  steps_per_collision_ = verification_.steps_per_collision > 0
                             ? verification_.steps_per_collision
                             : std::stoi(scene_.at("calibration/steps per collision"));
  // Every full run's case checked now (they differ only in N and the seed), so that a bad
  // combination fails before the first run.
  for (double rpm : {frequencies().front(), frequencies().back()}) {
    try {
      locate_cached_dem(full_run_overrides(scene_, rpm, 1, prediction().observation_cycles,
                                           normal_stiffness_, steps_per_collision_),
                        verification_.cache_directory);
    } catch (const ParameterError& e) {
      throw ParameterError("the full DEM run at " + format_number(rpm) + " rpm: " + e.what());
    }
  }
  char text[160];
  std::snprintf(text, sizeof text, "; DEM: %d seed(s) x %zu frequencies, %g cycles, k_n = %g",
                verification_.seeds, frequencies().size(), prediction().observation_cycles,
                normal_stiffness_);
  return predicted + text;
}

namespace {
std::string number(double v) {
  if (!std::isfinite(v)) return "nan";
  char text[40];
  std::snprintf(text, sizeof text, "%.8g", v);
  return text;
}
} // namespace

int VerifyJob::agree(int code) {
  return ranks::max(code);
}

Status VerifyJob::compute(const JobOptions& opt) {
  run_dem(opt);
  return Status::completed;
}

std::vector<VerifyJob::FullRun> VerifyJob::run_dem(const JobOptions& opt) {
  if (ranks::size() == 1) return run_dem_on_ranks(opt);
  // A failure on one rank would leave the others waiting at the barrier.
  try {
    return run_dem_on_ranks(opt);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ratchet: rank %d: %s\n", ranks::rank(), printable_line(e.what()).c_str());
    ranks::abort(1);
  }
}

std::vector<VerifyJob::FullRun> VerifyJob::run_dem_on_ranks(const JobOptions& opt) {
  const double start = wall_now();
  const double cycles = prediction().observation_cycles;
  const int seeds = verification_.seeds, rank = ranks::rank(), size = ranks::size();
  const bool talk = !opt.quiet && rank == 0;
  if (rank == 0) fs::create_directories(verification_.cache_directory);
  ranks::barrier();
  std::vector<FullRun> runs;
  for (double n : frequencies())
    for (int seed = 1; seed <= seeds; ++seed) runs.push_back({n, seed, {}, 0});
  if (talk)
    std::printf("Ratchet verify: %zu frequencies x %d seed(s) of full DEM on %d rank(s), %g "
                "cycles each, k_n = %g, dt = t_c/%d, cache %s\n",
                frequencies().size(), seeds, size, cycles, normal_stiffness_, steps_per_collision_,
                verification_.cache_directory.c_str());
  auto measure = [&](FullRun& r, bool cached_only) {
    char label[80];
    std::snprintf(label, sizeof label, "full DEM run at N = %g rpm, seed %d", r.rpm, r.seed);
    r.run = run_cached_dem(
        full_run_overrides(scene_, r.rpm, r.seed, cycles, normal_stiffness_, steps_per_collision_),
        verification_.cache_directory, cycles, cached_only, label);
    const dem::TimeSeries series =
        io::read_time_series_h5((r.run.dir / "time_series.h5").string(), {"cycle", "sigma_s"});
    r.sigma = final_segregation(series, cycles, verification_.averaging_cycles);
  };
  // Round robin; then each rank reads the others' runs from the cache.
  std::vector<double> shared(3 * runs.size(), 0.0); // source code, seconds, cycles run
  const std::size_t mine = (runs.size() + size - 1 - rank) / size;
  std::size_t done_here = 0, ran = 0;
  double seconds_running = 0;
  for (std::size_t k = rank; k < runs.size(); k += size) {
    FullRun& r = runs[k];
    measure(r, false);
    ++done_here;
    if (r.run.source != "cached") seconds_running += r.run.seconds, ++ran;
    shared[3 * k] = r.run.source == "ran" ? 1 : r.run.source == "extended" ? 2 : 0;
    shared[3 * k + 1] = r.run.seconds, shared[3 * k + 2] = r.run.cycles_run;
    // ETA from this call's runs: those still to do, at the mean cost of those run so far.
    const double per_run = ran > 0 ? seconds_running / ran : 0;
    if (talk)
      std::printf("[verify] %zu/%zu%s  N = %g rpm, seed %d  %s  sigma_s = %+.4f  elapsed %s  "
                  "ETA %s\n",
                  done_here, mine, size > 1 ? " of rank 0" : "", r.rpm, r.seed,
                  r.run.source.c_str(), r.sigma, clock_text(wall_now() - start).c_str(),
                  clock_text(per_run * (mine - done_here)).c_str());
    std::fflush(stdout);
  }
  ranks::barrier();
  ranks::sum(shared);
  for (std::size_t k = 0; k < runs.size(); ++k) {
    if (static_cast<int>(k % size) == rank) continue;
    measure(runs[k], true);
    runs[k].run.source = shared[3 * k] == 1 ? "ran" : shared[3 * k] == 2 ? "extended" : "cached";
    runs[k].run.seconds = shared[3 * k + 1], runs[k].run.cycles_run = shared[3 * k + 2];
  }
  return runs;
}

Status VerifyJob::run(OutputFolder& out, const JobOptions& opt) {
  const double start = wall_now();
  Status predicted = Status::failed;
  try {
    predicted = PredictJob::run(out, opt);
  } catch (const std::exception& e) {
    if (ranks::size() == 1) throw;
    // The other ranks wait for this one at the full runs' first barrier.
    std::fprintf(stderr, "ratchet: rank 0: %s\n", printable_line(e.what()).c_str());
    ranks::abort(1);
  }
  if (predicted != Status::completed) {
    if (ranks::size() > 1) ranks::abort(exit_code(predicted));
    return predicted;
  }
  const double model_seconds = wall_now() - start;
  const double cycles = prediction().observation_cycles;
  const std::vector<double>& rpm = frequencies();
  const int seeds = verification_.seeds;
  const std::vector<FullRun> runs = run_dem(opt);
  int ran = 0;
  for (const auto& r : runs) ran += r.run.source != "cached";

  // Per frequency: the seeds' statistics beside the model's value and its resampled band.
  std::ostringstream csv, runs_csv;
  csv << "frequency,dem_sigma_mean,dem_sigma_error,dem_sigma_sd,seeds,model_sigma,"
         "model_sigma_p16,model_sigma_p84,difference,z\n";
  std::vector<double> dem_mean, differences;
  double max_z = 0;
  int direction_agrees = 0;
  for (std::size_t i = 0; i < rpm.size(); ++i) {
    std::vector<double> sigma;
    for (const auto& r : runs)
      if (r.rpm == rpm[i]) sigma.push_back(r.sigma);
    const SeedStatistics s = seed_statistics(sigma);
    const double model = nominal_.points[i].sigma_observed;
    std::vector<double> band;
    for (const auto& c : resampled_) band.push_back(c.points[i].sigma_observed);
    const double p16 = percentile(band, 0.16), p84 = percentile(band, 0.84);
    // z: the difference over the combined scatter, the DEM mean's error and the model's
    // half band (either alone where the other is not known).
    const double half_band = std::isfinite(p16) ? 0.5 * (p84 - p16) : 0;
    const double dem_error = std::isfinite(s.error) ? s.error : 0;
    const double scatter = std::hypot(dem_error, half_band);
    const double difference = model - s.mean;
    const double z = scatter > 0 ? difference / scatter : NAN;
    if (std::isfinite(z)) max_z = std::max(max_z, std::abs(z));
    direction_agrees += (model > 0) == (s.mean > 0);
    dem_mean.push_back(s.mean);
    differences.push_back(difference);
    csv << number(rpm[i]) << "," << number(s.mean) << "," << number(s.error) << "," << number(s.sd)
        << "," << s.seeds << "," << number(model) << "," << number(p16) << "," << number(p84) << ","
        << number(difference) << "," << number(z) << "\n";
  }
  runs_csv << "frequency,seed,sigma_s,source,seconds,cycles_run,key\n";
  double dem_seconds = 0;
  for (const auto& r : runs) {
    // The run's own cost, from its summary (a cached run's cost was paid before).
    double seconds = r.run.seconds;
    try {
      const io::Json j = io::read_json((r.run.dir / "summary.json").string());
      if (j.contains("wall_seconds") && j["wall_seconds"].contains("total"))
        seconds = j["wall_seconds"]["total"].get<double>();
    } catch (const std::exception&) {
    }
    dem_seconds += seconds;
    runs_csv << number(r.rpm) << "," << r.seed << "," << number(r.sigma) << "," << r.run.source
             << "," << number(seconds) << "," << number(r.run.cycles_run) << "," << r.run.key
             << "\n";
  }
  out.write("verification.csv", csv.str());
  out.write("verification_runs.csv", runs_csv.str());

  double rms = 0;
  for (double d : differences) rms += d * d / differences.size();
  rms = std::sqrt(rms);
  const double dem_best = best_frequency(rpm, dem_mean);
  io::Json j = io::read_json(out.file("summary.json").string());
  j["verification"] = {{"seeds", seeds},
                       {"cycles", cycles},
                       {"normal_stiffness", normal_stiffness_},
                       {"steps_per_collision", steps_per_collision_},
                       {"averaging_cycles", verification_.averaging_cycles},
                       {"cache_directory", verification_.cache_directory},
                       {"optimal_frequency_dem", dem_best},
                       {"optimal_frequency_model", nominal_.best_observed},
                       {"rms_difference", rms},
                       {"max_abs_z", max_z},
                       {"direction_agrees", direction_agrees},
                       {"frequencies", rpm.size()},
                       {"dem_seconds", dem_seconds},
                       {"model_seconds", nominal_seconds_},
                       {"speedup", nominal_seconds_ > 0 ? dem_seconds / nominal_seconds_ : NAN},
                       {"runs", {{"total", runs.size()}, {"ran", ran}}}};
  j["files"] = {"prediction.csv", "resamples/", "verification.csv", "verification_runs.csv"};
  j["wall_seconds"]["total"] = wall_now() - start;
  j["wall_seconds"]["prediction"] = model_seconds;
  out.write("summary.json", j.dump(2) + "\n");
  std::printf("verification: N_opt = %.1f rpm (DEM, %d seed(s)) vs %.1f rpm (model) at %g cycles; "
              "rms(model - DEM) = %.3f, max |z| = %.1f, same direction at %d of %zu "
              "frequencies; DEM %.0f s vs model %.2f s (x %.0f)\n",
              dem_best, seeds, nominal_.best_observed, cycles, rms, max_z, direction_agrees,
              rpm.size(), dem_seconds, nominal_seconds_,
              nominal_seconds_ > 0 ? dem_seconds / nominal_seconds_ : NAN);
  std::printf("done in %s; output in %s (plot: cases/plot_verification.py %s)\n",
              clock_text(wall_now() - start).c_str(), out.path().c_str(), out.path().c_str());
  return Status::completed;
}

} // namespace ratchet
