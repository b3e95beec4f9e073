// SPDX-License-Identifier: MIT
#include "coupling/jobs/verify_job.h"

#include "coupling/base/csv_cells.h"
#include "coupling/base/parameter_error.h"
#include "coupling/base/wall_clock.h"
#include "coupling/calibration/ranks.h"
#include "coupling/continuum_run.h"
#include "coupling/io/hdf5_output.h"
#include "coupling/io/json.h"
#include "dem/channel_geometry.h"

#include <algorithm>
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
  scene_ = calibration_parameters(prm.string());
  if (!verification_.dem_reference.empty()) {
    reference_ = read_reference();
    char text[240];
    std::snprintf(text, sizeof text, "; DEM: read back from %s (%d seed(s), %g cycles, k_n = %g)",
                  verification_.dem_reference.c_str(), verification_.seeds,
                  prediction().observation_cycles, normal_stiffness_);
    return predicted + text;
  }
  const double k = verification_.normal_stiffness;
  if (k > 0 && k < 100)
    throw ParameterError("verification/normal stiffness = " + format_number(k) +
                         ": allowed 0 (the calibration's) or [100, 1e9]");
  normal_stiffness_ = k > 0 ? k : std::stod(scene_.at("calibration/normal stiffness"));
  const double length = continuum_case().profile().length;
  if (verification_.profile_kernel_width > 0.5 * length)
    throw ParameterError(
        "verification/profile kernel width = " + format_number(verification_.profile_kernel_width) +
        " d_s: allowed (0, L_t/2 = " + format_number(0.5 * length) + "] d_s");
  if (verification_.pressure &&
      verification_.pressure_averaging_cycles > prediction().observation_cycles)
    throw ParameterError("verification/pressure averaging cycles = " +
                         format_number(verification_.pressure_averaging_cycles) +
                         ": allowed at most prediction/observation cycles = " +
                         format_number(prediction().observation_cycles));
  steps_per_collision_ = verification_.steps_per_collision > 0
                             ? verification_.steps_per_collision
                             : std::stoi(scene_.at("calibration/steps per collision"));
  // Every full run's case checked now (they differ only in N and the seed), so that a bad
  // combination fails before the first run.
  for (double rpm : {frequencies().front(), frequencies().back()}) {
    try {
      locate_cached_dem(full_run_overrides(scene_, rpm, 1, prediction().observation_cycles,
                                           normal_stiffness_, steps_per_collision_,
                                           verification_.pressure),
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
  return csv_number(v);
}
} // namespace

DemSide VerifyJob::read_reference() {
  const std::string dir = verification_.dem_reference; // a copy: verification_ is replaced
  const std::string what = "verification/dem reference = " + dir;
  if (!fs::is_directory(dir)) throw ParameterError(what + ": there is no such folder");
  // Its settings, from its summary.json (older ones lack the kernel width and the pressure
  // window: those from its parameters.prm).
  VerificationParameters settings = verification_;
  double cycles = 0, runs_cycles = 0;
  try {
    const io::Json summary = io::read_json((fs::path(dir) / "summary.json").string());
    if (!summary.is_object() || !summary.contains("verification") ||
        !summary["verification"].is_object() || summary.value("status", "") != "completed")
      throw ParameterError(what +
                           ": not the folder of a completed 'ratchet verify' (its summary.json "
                           "has no verification)");
    const io::Json& v = summary["verification"];
    cycles = v.at("cycles").get<double>();
    // A reference itself read at an earlier cycle of longer runs knows sigma_s alone.
    runs_cycles = cycles;
    if (v.contains("dem_reference_cycles") && v["dem_reference_cycles"].is_number())
      runs_cycles = std::max(cycles, v["dem_reference_cycles"].get<double>());
    settings.seeds = v.at("seeds").get<int>();
    settings.averaging_cycles = v.at("averaging_cycles").get<double>();
    settings.pressure = v.at("pressure").get<bool>();
    normal_stiffness_ = v.at("normal_stiffness").get<double>();
    steps_per_collision_ = v.at("steps_per_collision").get<int>();
    if (v.contains("profile_kernel_width") && v.contains("pressure_averaging_cycles")) {
      settings.profile_kernel_width = v["profile_kernel_width"].get<double>();
      settings.pressure_averaging_cycles = v["pressure_averaging_cycles"].get<double>();
    } else {
      io::ParameterFile file;
      VerifyJob reference;
      reference.declare(file);
      file.parse_file((fs::path(dir) / "parameters.prm").string());
      settings.profile_kernel_width = reference.verification_.profile_kernel_width;
      settings.pressure_averaging_cycles = reference.verification_.pressure_averaging_cycles;
    }
  } catch (const ParameterError&) {
    throw;
  } catch (const std::exception& e) {
    throw ParameterError(what + ": its summary.json or parameters.prm cannot be read: " + e.what());
  }
  // An earlier whole cycle is read from its sigma_s(t): one-cycle means, as its history holds.
  const double observed = prediction().observation_cycles;
  const bool earlier = observed < cycles;
  if (observed > cycles ||
      (earlier && (observed < 1 || std::abs(observed - std::round(observed)) > 1e-9)))
    throw ParameterError("prediction/observation cycles = " + format_number(observed) + ": " +
                         what + " compares at " + format_number(cycles) +
                         " cycles (allowed: that, or a whole number of cycles from 1 up to it, "
                         "compared by sigma_s alone)");
  if (earlier && settings.averaging_cycles != 1)
    throw ParameterError("prediction/observation cycles = " + format_number(observed) + ": " +
                         what + " averages sigma_s over " +
                         format_number(settings.averaging_cycles) +
                         " cycles, its history cycle by cycle, so its sigma_s at an earlier time "
                         "is not known (allowed: its own " +
                         format_number(cycles) + " cycles)");
  settings.dem_reference = dir;
  verification_ = settings;
  DemSide all;
  try {
    all = read_dem_side(dir);
  } catch (const std::runtime_error& e) {
    throw ParameterError(what + ": " + e.what());
  }
  // Only the frequencies compared, each complete: every cycle of sigma_s(t), a profile at
  // each of the model's nodes (uniform, L_t / cells apart), and its runs made of this
  // scene's DEM: each run's cache key (every DEM parameter but its length) is the key this
  // verification's run at that N and seed would have.
  const int whole = static_cast<int>(std::floor(cycles + 1e-9));
  const std::size_t cells = continuum_case().cells();
  const double length = continuum_case().profile().length;
  DemSide side;
  for (double n : frequencies()) {
    const DemFrequency* f = all.find(n);
    if (!f)
      throw ParameterError(what + " has no DEM at " + format_number(n) +
                           " rpm (sweep/frequencies, or the table's, must be among its own)");
    const std::string at = what + ", " + format_number(n) + " rpm: ";
    if (f->history_mean.size() != static_cast<std::size_t>(whole))
      throw ParameterError(at + "history.csv has " + std::to_string(f->history_mean.size()) +
                           " cycles of sigma_s(t), not " + std::to_string(whole));
    if (!earlier && f->y.size() != cells + 1)
      throw ParameterError(at + "its profiles are at " + std::to_string(f->y.size()) +
                           " nodes, the model's at " + std::to_string(cells + 1) +
                           " (model/cells per section, model/refinements)");
    for (std::size_t k = 0; k <= cells && !earlier; ++k) {
      const double y = length * static_cast<double>(k) / static_cast<double>(cells);
      if (std::abs(f->y[k] - y) > 1e-7 * (1 + std::abs(y)))
        throw ParameterError(at + "its profile node " + std::to_string(k) + " is at y = " +
                             format_number(f->y[k]) + " d_s, the model's at " + format_number(y));
    }
    side.frequencies.push_back(*f);
    int runs = 0;
    for (const DemRunRecord& r : all.runs) {
      if (r.rpm != f->rpm) continue;
      const std::string key =
          locate_cached_dem(full_run_overrides(scene_, n, r.seed, cycles, normal_stiffness_,
                                               steps_per_collision_, verification_.pressure),
                            verification_.cache_directory)
              .key;
      if (key != r.key)
        throw ParameterError(at + "its run of seed " + std::to_string(r.seed) + " (key " + r.key +
                             ") is not this calibration's DEM (key " + key +
                             "): another scene, contact law or time step");
      side.runs.push_back(r);
      ++runs;
    }
    if (runs != f->sigma.seeds)
      throw ParameterError(at + "verification_runs.csv has " + std::to_string(runs) +
                           " runs, verification.csv " + std::to_string(f->sigma.seeds) + " seeds");
  }
  if (!earlier && runs_cycles == cycles) return side;
  reference_cycles_ = runs_cycles;
  return shortened(side, cycles, static_cast<int>(std::lround(observed)));
}

void VerifyJob::check_output_directory(const fs::path& dir) const {
  const std::string& reference = verification_.dem_reference;
  std::error_code ec;
  if (!reference.empty() && fs::exists(dir) && fs::equivalent(dir, reference, ec))
    throw ParameterError("output directory " + dir.string() +
                         " is verification/dem reference: "
                         "writing there would replace the DEM side it reads (allowed: another "
                         "folder)");
}

int VerifyJob::agree(int code) {
  return ranks::max(code);
}

Status VerifyJob::compute(const JobOptions& opt) {
  if (verification_.dem_reference.empty()) run_dem(opt);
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
    for (int seed = 1; seed <= seeds; ++seed) runs.push_back({n, seed, {}, {}, 0, 0, 0, {}});
  if (talk)
    std::printf("Ratchet verify: %zu frequencies x %d seed(s) of full DEM on %d rank(s), %g "
                "cycles each, k_n = %g, dt = t_c/%d, cache %s\n",
                frequencies().size(), seeds, size, cycles, normal_stiffness_, steps_per_collision_,
                verification_.cache_directory.c_str());
  auto overrides = [&](const FullRun& r) {
    return full_run_overrides(scene_, r.rpm, r.seed, cycles, normal_stiffness_,
                              steps_per_collision_, verification_.pressure);
  };
  auto measure = [&](FullRun& r, bool cached_only) {
    char label[80];
    std::snprintf(label, sizeof label, "full DEM run at N = %g rpm, seed %d", r.rpm, r.seed);
    r.run = run_cached_dem(overrides(r), verification_.cache_directory, cycles, cached_only, label);
    std::vector<std::string> columns{"cycle", "sigma_s", "small_centroid", "big_centroid"};
    if (verification_.pressure)
      columns.insert(columns.end(), {"pressure_gradient", "scaled_pressure_gradient"});
    r.series = io::read_time_series_h5((r.run.dir / "time_series.h5").string(), columns);
    const double averaging = verification_.averaging_cycles;
    r.sigma = final_value(r.series, "sigma_s", cycles, averaging);
    r.small_centroid = final_value(r.series, "small_centroid", cycles, averaging);
    r.big_centroid = final_value(r.series, "big_centroid", cycles, averaging);
    if (verification_.pressure)
      r.pressure = final_pressure(r.series, cycles, verification_.pressure_averaging_cycles);
  };
  // Round robin; then each rank reads the others' runs from the cache.
  std::vector<double> shared(3 * runs.size(), 0.0); // source code, seconds, cycles run
  const std::size_t mine = (runs.size() + size - 1 - rank) / size;
  // ETA from this call's cycles: those still to run (cached runs have none, shorter ones
  // their difference), at the cost per cycle of those run so far.
  double cycles_left = 0;
  if (talk)
    for (std::size_t k = rank; k < runs.size(); k += size)
      cycles_left += cycles_to_run(overrides(runs[k]), verification_.cache_directory, cycles);
  std::size_t done_here = 0;
  double seconds_running = 0, cycles_running = 0;
  for (std::size_t k = rank; k < runs.size(); k += size) {
    FullRun& r = runs[k];
    measure(r, false);
    ++done_here;
    seconds_running += r.run.seconds, cycles_running += r.run.cycles_run;
    cycles_left = std::max(0.0, cycles_left - r.run.cycles_run);
    shared[3 * k] = r.run.source == "ran" ? 1 : r.run.source == "extended" ? 2 : 0;
    shared[3 * k + 1] = r.run.seconds, shared[3 * k + 2] = r.run.cycles_run;
    const double per_cycle = cycles_running > 0 ? seconds_running / cycles_running : 0;
    if (talk)
      std::printf("[verify] %zu/%zu%s  N = %g rpm, seed %d  %s  sigma_s = %+.4f  elapsed %s  "
                  "ETA %s\n",
                  done_here, mine, size > 1 ? " of rank 0" : "", r.rpm, r.seed,
                  r.run.source.c_str(), r.sigma, clock_text(wall_now() - start).c_str(),
                  per_cycle > 0 || cycles_left == 0 ? clock_text(per_cycle * cycles_left).c_str()
                                                    : "unknown");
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

DemSide VerifyJob::measured_dem_side(const std::vector<FullRun>& runs) const {
  const double cycles = prediction().observation_cycles;
  const int whole = static_cast<int>(std::floor(cycles + 1e-9));
  DemSide side;
  for (std::size_t i = 0; i < frequencies().size(); ++i) {
    DemFrequency f;
    f.rpm = frequencies()[i];
    Experiment e = continuum_case().experiment;
    e.shaking.frequency_rpm = f.rpm;
    const LayerProfile& model = nominal_.points[i].observed_profile;
    std::vector<double> sigma, small_centroid, big_centroid, gradient, kappa, between, within;
    std::vector<dem::LayerProfile> profiles;
    for (const FullRun& r : runs) {
      if (r.rpm != f.rpm) continue;
      sigma.push_back(r.sigma);
      small_centroid.push_back(r.small_centroid);
      big_centroid.push_back(r.big_centroid);
      gradient.push_back(r.pressure.gradient);
      kappa.push_back(r.pressure.kappa);
      // A cached run longer than the observation time (the cache reuses it) has its final
      // checkpoint elsewhere: its sigma_s still counts, its profile and split are left out.
      const std::string checkpoint = (r.run.dir / "checkpoint.bin").string();
      try {
        const SeparationSplit split = final_separation_split(checkpoint, e, cycles);
        if (std::isfinite(split.between)) {
          between.push_back(split.between);
          within.push_back(split.within);
        }
      } catch (const std::exception&) {
        // the profile's note below says why
      }
      if (model.y.empty()) continue;
      try {
        profiles.push_back(final_layer_profile(checkpoint, e, model.y,
                                               verification_.profile_kernel_width, cycles));
      } catch (const std::runtime_error& x) {
        std::fprintf(stderr, "ratchet: note: no layer profile of the run at %g rpm, seed %d: %s\n",
                     r.rpm, r.seed, printable_line(x.what()).c_str());
      }
    }
    f.sigma = seed_statistics(sigma);
    f.small_centroid = seed_statistics(small_centroid);
    f.big_centroid = seed_statistics(big_centroid);
    f.pressure_gradient = seed_statistics(gradient);
    f.kappa = seed_statistics(kappa);
    f.between = seed_statistics(between);
    f.within = seed_statistics(within);
    for (int k = 1; k <= whole; ++k) {
      std::vector<double> cycle;
      for (const FullRun& r : runs)
        if (r.rpm == f.rpm) cycle.push_back(r.series.window_mean("sigma_s", k - 1 + 1e-6, k));
      const SeedStatistics st = seed_statistics(cycle);
      f.history_mean.push_back(st.mean);
      f.history_error.push_back(st.error);
    }
    f.y = model.y;
    f.width = model.width;
    for (std::size_t k = 0; k < model.y.size(); ++k) {
      std::vector<double> big, small, local_big, local_small;
      for (const auto& d : profiles) {
        big.push_back(d.line_big[k] / model.width[k]);
        small.push_back(d.line_small[k] / model.width[k]);
        local_big.push_back(d.h_big[k]);
        local_small.push_back(d.h_small[k]);
      }
      const SeedStatistics b = seed_statistics(big), m = seed_statistics(small);
      f.h_big.push_back(b.mean);
      f.h_big_error.push_back(b.error);
      f.h_small.push_back(m.mean);
      f.h_small_error.push_back(m.error);
      f.local_h_big.push_back(seed_statistics(local_big).mean);
      f.local_h_small.push_back(seed_statistics(local_small).mean);
    }
    side.frequencies.push_back(std::move(f));
  }
  for (const FullRun& r : runs)
    side.runs.push_back({r.rpm, r.seed, r.sigma, r.run.source, r.run.recorded_seconds,
                         r.run.cycles_run, r.run.key, r.pressure.gradient, r.pressure.kappa});
  return side;
}

std::string VerifyJob::history_csv(const DemSide& dem) const {
  // sigma_s(t), cycle by cycle: the seeds' mean of each cycle's mean (DEM) and the model's
  // value at the cycle's end, from a model run with one output per cycle.
  const double cycles = prediction().observation_cycles;
  const int whole = static_cast<int>(std::floor(cycles + 1e-9));
  std::ostringstream s;
  s << "frequency,cycle,model_sigma,dem_sigma_mean,dem_sigma_error\n";
  for (double n : frequencies()) {
    ContinuumCase c = continuum_case();
    dem::ShakingParameters shaking = c.experiment.shaking;
    shaking.frequency_rpm = n;
    c.time.end_time = whole * shaking.period();
    c.time.output_interval = shaking.period();
    c.time.steady_tolerance = 0;
    std::vector<double> model(whole + 1, NAN);
    if (whole > 0) {
      const ContinuumResult r = run_continuum(c, n);
      for (const auto& sample : r.series) {
        const long k = std::lround(sample.time / shaking.period());
        if (k >= 0 && k <= whole) model[k] = sample.diagnostics.segregation_index;
      }
    }
    const DemFrequency& f = *dem.find(n);
    for (int k = 1; k <= whole; ++k) {
      const bool known = static_cast<std::size_t>(k) <= f.history_mean.size();
      s << number(n) << "," << k << "," << number(model[k]) << ","
        << number(known ? f.history_mean[k - 1] : NAN) << ","
        << number(known ? f.history_error[k - 1] : NAN) << "\n";
    }
  }
  return s.str();
}

std::string VerifyJob::profiles_csv(const DemSide& dem, std::vector<double>& rms_big,
                                    std::vector<double>& rms_small) const {
  std::ostringstream s;
  s << "frequency,y,width,model_h_big,model_h_small,dem_h_big,dem_h_big_error,dem_h_small,"
       "dem_h_small_error,dem_local_h_big,dem_local_h_small\n";
  for (const PredictedPoint& p : nominal_.points) {
    const LayerProfile& model = p.observed_profile;
    const DemFrequency& f = *dem.find(p.rpm);
    const bool known = !f.y.empty();
    // A reference's nodes are the model's to the 8 digits its CSV holds.
    if (known && f.y.size() != model.y.size())
      throw std::runtime_error("the DEM profiles at " + format_number(p.rpm) + " rpm have " +
                               std::to_string(f.y.size()) + " nodes, the model's " +
                               std::to_string(model.y.size()));
    double sum_big = 0, sum_small = 0;
    for (std::size_t k = 0; k < model.y.size(); ++k) {
      if (known && std::abs(f.y[k] - model.y[k]) > 1e-7 * (1 + std::abs(model.y[k])))
        throw std::runtime_error("the DEM profile at " + format_number(p.rpm) + " rpm has node " +
                                 std::to_string(k) + " at y = " + format_number(f.y[k]) +
                                 ", the model's at " + format_number(model.y[k]));
      auto at = [&](const std::vector<double>& v) { return known ? v[k] : NAN; };
      // h = volume per length over the model's width: a reference's over its own model's
      // (the same width to the 8 digits a CSV holds is this one: no rescaling round-off).
      const double ratio = known && k < f.width.size() ? f.width[k] / model.width[k] : 1.0;
      const double rescale = std::abs(ratio - 1) <= 1e-7 ? 1.0 : ratio;
      auto per_width = [&](const std::vector<double>& v) { return at(v) * rescale; };
      sum_big += std::pow(model.h_big[k] - per_width(f.h_big), 2);
      sum_small += std::pow(model.h_small[k] - per_width(f.h_small), 2);
      s << number(p.rpm) << "," << number(model.y[k]) << "," << number(model.width[k]) << ","
        << number(model.h_big[k]) << "," << number(model.h_small[k]) << ","
        << number(per_width(f.h_big)) << "," << number(per_width(f.h_big_error)) << ","
        << number(per_width(f.h_small)) << "," << number(per_width(f.h_small_error)) << ","
        << number(at(f.local_h_big)) << "," << number(at(f.local_h_small)) << "\n";
    }
    const double n = static_cast<double>(model.y.size());
    rms_big.push_back(n > 0 ? std::sqrt(sum_big / n) : NAN);
    rms_small.push_back(n > 0 ? std::sqrt(sum_small / n) : NAN);
  }
  return s.str();
}

Status VerifyJob::run(OutputFolder& out, const JobOptions& opt) {
  const double start = wall_now();
  Status predicted = Status::failed;
  write_summary_ = false; // written at the end, with the verification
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
  const bool referenced = !verification_.dem_reference.empty();
  DemSide dem;
  if (referenced) {
    dem = reference_;
  } else {
    std::vector<FullRun> runs = run_dem(opt);
    dem = measured_dem_side(runs);
  }
  int ran = 0;
  for (const auto& r : dem.runs) ran += r.source == "ran" || r.source == "extended";

  std::vector<double> rms_big, rms_small;
  const std::string profiles = profiles_csv(dem, rms_big, rms_small);
  const double section_length =
      dem::ChannelGeometry(continuum_case().experiment.channel).section_length();

  // Per frequency: the seeds' statistics beside the model's value and its resampled band,
  // then the centroids and the profiles' differences.
  std::ostringstream csv, runs_csv;
  csv << "frequency,dem_sigma_mean,dem_sigma_error,dem_sigma_sd,seeds,model_sigma,"
         "model_sigma_p16,model_sigma_p84,difference,z,dem_small_centroid,"
         "dem_small_centroid_error,model_small_centroid,dem_big_centroid,dem_big_centroid_error,"
         "model_big_centroid,profile_rms_big,profile_rms_small,dem_pressure_gradient,"
         "dem_pressure_gradient_error,model_pressure_gradient,dem_kappa,dem_kappa_error,"
         "model_kappa,dem_between_sections,dem_between_sections_error,dem_within_sections,"
         "dem_within_sections_error,model_between_sections,model_within_sections\n";
  std::vector<double> dem_mean, differences;
  double max_z = 0;
  int compared = 0; ///< frequencies with a z (a scatter to compare within)
  int direction_agrees = 0;
  for (std::size_t i = 0; i < rpm.size(); ++i) {
    const DemFrequency& f = *dem.find(rpm[i]);
    const SeedStatistics &s = f.sigma, &pg = f.pressure_gradient, &pk = f.kappa;
    const SeedStatistics &ys = f.small_centroid, &yb = f.big_centroid;
    const SeedStatistics &sb = f.between, &sw = f.within;
    const LayerProfile& profile = nominal_.points[i].observed_profile;
    const SeparationSplit model_split = profile_separation_split(profile, section_length);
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
    if (std::isfinite(z)) max_z = std::max(max_z, std::abs(z)), ++compared;
    direction_agrees +=
        std::isfinite(model) && std::isfinite(s.mean) && (model > 0) == (s.mean > 0);
    dem_mean.push_back(s.mean);
    differences.push_back(difference);
    csv << number(rpm[i]) << "," << number(s.mean) << "," << number(s.error) << "," << number(s.sd)
        << "," << s.seeds << "," << number(model) << "," << number(p16) << "," << number(p84) << ","
        << number(difference) << "," << number(z) << "," << number(ys.mean) << ","
        << number(ys.error) << ","
        << number(profile_centroid(profile.y, profile.h_small, profile.width)) << ","
        << number(yb.mean) << "," << number(yb.error) << ","
        << number(profile_centroid(profile.y, profile.h_big, profile.width)) << ","
        << number(rms_big[i]) << "," << number(rms_small[i]) << "," << number(pg.mean) << ","
        << number(pg.error) << "," << number(nominal_.points[i].pressure_gradient_observed) << ","
        << number(pk.mean) << "," << number(pk.error) << ","
        << number(nominal_.points[i].kappa_observed) << "," << number(sb.mean) << ","
        << number(sb.error) << "," << number(sw.mean) << "," << number(sw.error) << ","
        << number(model_split.between) << "," << number(model_split.within) << "\n";
  }
  runs_csv << "frequency,seed,sigma_s,source,seconds,cycles_run,key,pressure_gradient,kappa\n";
  double dem_seconds = 0;
  for (const auto& r : dem.runs) {
    dem_seconds += r.seconds; // also a cached run's cost
    runs_csv << number(r.rpm) << "," << r.seed << "," << number(r.sigma) << "," << r.source << ","
             << number(r.seconds) << "," << number(r.cycles_run) << "," << r.key << ","
             << number(r.pressure_gradient) << "," << number(r.kappa) << "\n";
  }
  out.write("verification.csv", csv.str());
  out.write("verification_runs.csv", runs_csv.str());
  out.write("history.csv", history_csv(dem));
  out.write("profiles.csv", profiles);

  double rms = 0;
  for (double d : differences) rms += d * d / differences.size();
  rms = std::sqrt(rms);
  const double dem_best = best_frequency(rpm, dem_mean);
  // The model's whole cost: its calibration's runs (as that summary records them) and the sweep.
  double calibration_seconds = NAN;
  try {
    const io::Json c =
        io::read_json((fs::path(table_path()).parent_path() / "summary.json").string());
    if (c.contains("wall_seconds") && c["wall_seconds"].contains("run_cost") &&
        c["wall_seconds"]["run_cost"].is_number())
      calibration_seconds = c["wall_seconds"]["run_cost"].get<double>();
  } catch (const std::exception&) {
  }
  const double model_cost_fraction =
      dem_seconds > 0 ? (calibration_seconds + nominal_seconds_) / dem_seconds : NAN;
  io::Json j = summary_;
  j["verification"] = {{"seeds", seeds},
                       {"cycles", cycles},
                       {"normal_stiffness", normal_stiffness_},
                       {"steps_per_collision", steps_per_collision_},
                       {"averaging_cycles", verification_.averaging_cycles},
                       {"profile_kernel_width", verification_.profile_kernel_width},
                       {"pressure_averaging_cycles", verification_.pressure_averaging_cycles},
                       {"pressure", verification_.pressure},
                       {"cache_directory", verification_.cache_directory},
                       {"dem_reference", verification_.dem_reference},
                       {"optimal_frequency_dem", dem_best},
                       {"optimal_frequency_model", nominal_.best_observed},
                       {"rms_difference", rms},
                       {"max_abs_z", compared > 0 ? max_z : NAN},
                       {"direction_agrees", direction_agrees},
                       {"frequencies", rpm.size()},
                       {"dem_seconds", dem_seconds},
                       {"model_seconds", nominal_seconds_},
                       {"speedup", nominal_seconds_ > 0 ? dem_seconds / nominal_seconds_ : NAN},
                       {"calibration_seconds", calibration_seconds},
                       {"model_cost_fraction", model_cost_fraction},
                       {"runs", {{"total", dem.runs.size()}, {"ran", ran}}},
                       {"ranks", ranks::size()}};
  if (referenced)
    j["verification"]["dem_reference_cycles"] = reference_cycles_ > 0 ? reference_cycles_ : cycles;
  j["files"] = {"prediction.csv", "resamples/",   "verification.csv", "verification_runs.csv",
                "history.csv",    "profiles.csv", "report.md"};
  if (prediction().smoothing.on()) j["files"].push_back("closures_smoothed.csv");
  j["wall_seconds"]["total"] = wall_now() - start;
  j["wall_seconds"]["prediction"] = model_seconds;
  out.write("summary.json", j.dump(2) + "\n");
  // report.md: the goals, met or not, the table and the costs.
  {
    auto mark = [](bool ok) { return ok ? "met" : "**missed**"; };
    const double dn = std::abs(dem_best - nominal_.best_observed);
    std::ostringstream md;
    md << "# Calibrated model against full DEM\n\n"
       << "Closure table `" << table_path() << "`"
       << (prediction().smoothing.on() ? " smoothed in N (`closures_smoothed.csv`)" : "")
       << "; model/geometry = " << continuum_case().model.geometry
       << ", model/earth pressure = " << continuum_case().model.earth_pressure
       << ", model/remixing = " << continuum_case().model.remixing
       << "; full DEM of its calibrated scene"
       << (referenced
               ? " (read back from the verification in `" + verification_.dem_reference + "`)"
               : std::string())
       << ", " << seeds << " seed(s) per frequency, k_n = " << number(normal_stiffness_)
       << ", dt = t_c/" << steps_per_collision_ << ", compared at " << number(cycles)
       << " cycles (sigma_s averaged over the last " << number(verification_.averaging_cycles)
       << " cycle(s)"
       << (reference_cycles_ > 0 ? "; the DEM's sigma_s at this cycle of its " +
                                       number(reference_cycles_) + "-cycle runs, from their history"
                                 : std::string())
       << "). Figures: `cases/plot_verification.py` draws verification.png and "
          "history.png here.\n\n"
       << "| goal | measured | |\n|---|---|---|\n"
       << "| N_opt within 5 rpm | DEM " << number(dem_best) << ", model "
       << number(nominal_.best_observed) << " rpm | " << mark(dn <= 5) << " |\n"
       << "| rms(model - DEM) <= 0.05 | " << number(rms) << " | " << mark(rms <= 0.05) << " |\n"
       << "| within the error bars (max abs z <= 2) | "
       << (compared > 0 ? number(max_z) : std::string("no scatter to compare within")) << " | "
       << (compared > 0 ? mark(max_z <= 2) : "unknown (one seed, no resamples)") << " |\n"
       << "| model cost <= 0.1 of full DEM | " << number(model_cost_fraction) << " | "
       << (std::isfinite(model_cost_fraction) ? mark(model_cost_fraction <= 0.1)
                                              : "unknown (no calibration cost recorded)")
       << " |\n\n"
       << "| N [rpm] | DEM sigma_s | seeds | model sigma_s | model 16-84 % | z |\n"
       << "|---|---|---|---|---|---|\n";
    // The rows of verification.csv, as cells.
    std::vector<std::vector<std::string>> table;
    {
      std::istringstream rows(csv.str());
      std::string line;
      std::getline(rows, line);
      while (std::getline(rows, line)) {
        std::stringstream cells(line);
        table.emplace_back();
        for (std::string cell; std::getline(cells, cell, ',');) table.back().push_back(cell);
      }
    }
    for (const auto& c : table)
      md << "| " << c[0] << " | " << c[1] << " +- " << c[2] << " | " << c[4] << " | " << c[5]
         << " | " << c[6] << " - " << c[7] << " | " << c[9] << " |\n";
    if (reference_cycles_ > 0)
      md << "\nThe reference's runs were observed for " << number(reference_cycles_)
         << " cycles: the centroids, layer profiles, separation split and P' are known at their "
            "final checkpoints alone, so they are not compared at "
         << number(cycles)
         << " cycles (nan in verification.csv and profiles.csv), and the DEM's cost is its runs' "
            "scaled to the cycles compared.\n";
    else {
      md << "\nCentroids [d_s] (DEM: the seeds' mean over the last averaging window; model: of "
            "its h profiles) and the rms difference of the layer profiles h_l(y) [d_s] (DEM: the "
            "final checkpoints coarse-grained with a Gaussian of "
         << number(verification_.profile_kernel_width)
         << " d_s; profiles.csv):\n\n"
            "| N [rpm] | y_s^c DEM | y_s^c model | y_b^c DEM | y_b^c model | rms h_s | rms h_b |\n"
            "|---|---|---|---|---|---|---|\n";
      for (const auto& c : table)
        md << "| " << c[0] << " | " << c[10] << " +- " << c[11] << " | " << c[12] << " | " << c[13]
           << " +- " << c[14] << " | " << c[15] << " | " << c[17] << " | " << c[16] << " |\n";
      md << "\nThe separation y_b^c - y_s^c [d_s] between the sections (each section's volume of "
            "a species at its centre) and within them (the offsets from the centres; sections of "
            "L_s = "
         << number(section_length)
         << " d_s from y = 0; DEM: the final checkpoints, the seeds' mean; model: its profile). A "
            "model's within part comes from its smooth profile alone (its slope across "
            "each section); the DEM's also from the structure a section holds (grains heaped at "
            "its steps). The DEM's split is of the final snapshot, its centroids above are window "
            "means:\n\n"
            "| N [rpm] | between, DEM | between, model | within, DEM | within, model |\n"
            "|---|---|---|---|---|\n";
      for (const auto& c : table)
        md << "| " << c[0] << " | " << c[24] << " +- " << c[25] << " | " << c[28] << " | " << c[26]
           << " +- " << c[27] << " | " << c[29] << " |\n";
      if (verification_.pressure) {
        md << "\nInterfacial pressure gradient P' [rho_s g] and kappa = rho_s A omega^2 / P' (DEM: "
              "the seeds' mean of each run's over the last "
           << number(verification_.pressure_averaging_cycles)
           << " cycle(s); model: at the observation time):\n\n"
              "| N [rpm] | P' DEM | P' model | kappa DEM | kappa model |\n|---|---|---|---|---|\n";
        for (const auto& c : table)
          md << "| " << c[0] << " | " << c[18] << " +- " << c[19] << " | " << c[20] << " | "
             << c[21] << " +- " << c[22] << " | " << c[23] << " |\n";
      }
    }
    md << "\nCosts: full DEM " << number(dem_seconds)
       << " s (all runs, wall time on their threads), model " << number(nominal_seconds_)
       << " s for the nominal sweep, "
       << (std::isfinite(calibration_seconds)
               ? "calibration " + number(calibration_seconds) + " s of runs"
               : std::string("calibration cost unknown (no summary.json beside the table)"))
       << ". Same sign of sigma_s at " << direction_agrees << " of " << rpm.size()
       << " frequencies.\n";
    out.write("report.md", md.str());
  }
  // A table without its calibration's summary.json has no recorded cost to add; runs with no
  // recorded cost give no fraction.
  char cost[160];
  if (!std::isfinite(calibration_seconds))
    std::snprintf(cost, sizeof cost,
                  " (calibration cost unknown: no summary.json beside the table)");
  else if (std::isfinite(model_cost_fraction))
    std::snprintf(cost, sizeof cost, " + calibration %.0f s of runs (model cost %.2f of the DEM's)",
                  calibration_seconds, model_cost_fraction);
  else
    std::snprintf(cost, sizeof cost,
                  " + calibration %.0f s of runs (the DEM's cost is not recorded)",
                  calibration_seconds);
  std::printf("verification: N_opt = %.1f rpm (DEM, %d seed(s)) vs %.1f rpm (model) at %g cycles; "
              "rms(model - DEM) = %.3f, max |z| = %.1f, same direction at %d of %zu "
              "frequencies; DEM %.0f s vs model %.2f s%s\n",
              dem_best, seeds, nominal_.best_observed, cycles, rms, max_z, direction_agrees,
              rpm.size(), dem_seconds, nominal_seconds_, cost);
  std::printf("done in %s; output in %s (plot: cases/plot_verification.py %s)\n",
              clock_text(wall_now() - start).c_str(), out.path().c_str(), out.path().c_str());
  return Status::completed;
}

} // namespace ratchet
