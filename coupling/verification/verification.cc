// SPDX-License-Identifier: MIT
#include "coupling/verification/verification.h"

#include "coupling/base/units.h"
#include "dem/checkpoint.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace ratchet {

void VerificationParameters::declare(ParameterRegistry& r) {
  RegistrySection s(r, "verification");
  r.add("seeds", seeds, "-", 1, 100,
        "Full DEM runs per frequency, from initial state/seed = 1, 2, ...: their spread is the "
        "run-to-run scatter the model is compared within.");
  r.add("normal stiffness", normal_stiffness, "rho_s g d_s^2", 0, 1e9,
        "k_n of the full runs; 0: that of the calibration's short runs (calibration/normal "
        "stiffness of its parameters.prm), so that the model is checked against the DEM it was "
        "calibrated with. Otherwise at least 100.");
  r.add("steps per collision", steps_per_collision, "-", 0, 10000,
        "dt = t_c / this for the full runs; 0: the calibration's.");
  r.add("averaging cycles", averaging_cycles, "cycles", 0.05, 100,
        "sigma_s of a run is its mean over this many cycles before prediction/observation "
        "cycles (it oscillates within a cycle as the bed sloshes).");
  r.add("profile kernel width", profile_kernel_width, "d_s", 0.1, 100,
        "Standard deviation of the Gaussian that coarse-grains the DEM's layer thicknesses "
        "h_b(y), h_s(y) along the axis (profiles.csv): wider than a big grain, so that one "
        "snapshot's graininess averages out, narrower than a section, so that the profile's "
        "shape stays. At most half the channel length.");
  r.add("pressure", pressure,
        "The full runs also measure the interfacial pressure (diagnostics/pressure), and "
        "verification.csv compares their P' and kappa with the model's at the observation "
        "time. Part of each run's cache key: runs made without it are not reused.");
  r.add("pressure averaging cycles", pressure_averaging_cycles, "cycles", 0.05, 1e4,
        "P' and kappa of a run: the mean over this many cycles before prediction/observation "
        "cycles (P' fluctuates from cycle to cycle). At most the observation time.");
  r.add_text("cache directory", cache_directory,
             "Folder of the full runs, one per frequency and seed, named by a hash of its "
             "parameters: a rerun finds them, a killed verification continues them.");
  r.add_text("dem reference", dem_reference,
             "Folder of an earlier 'ratchet verify' of the same scene (its verification.csv, "
             "verification_runs.csv, history.csv, profiles.csv, summary.json and "
             "parameters.prm): its DEM side is read back instead of running or reading the full "
             "runs, so that a changed model (closures, model/ options) is checked against the "
             "same DEM in seconds. It must hold every frequency compared, at the same "
             "prediction/observation cycles and model nodes; the other settings of this section "
             "are then the reference's. A reference observed longer also serves an earlier whole "
             "cycle (its averaging cycles 1), compared by sigma_s alone, from its history; the "
             "centroids, profiles and P' are then not compared. Empty: the full runs.");
}

namespace {
std::string number(double v) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}
} // namespace

std::vector<std::string> full_run_overrides(const ParameterValues& scene, double rpm, int seed,
                                            double cycles, double normal_stiffness,
                                            int steps_per_collision, bool pressure) {
  std::vector<std::string> o;
  for (const auto& [name, value] : scene)
    if (name.rfind("calibration/", 0) != 0 && name != "output/directory")
      o.push_back(name + "=" + value);
  auto set = [&](const std::string& name, const std::string& value) {
    o.push_back(name + "=" + value);
  };
  set("shaking/frequency", number(rpm));
  set("initial state/seed", std::to_string(seed));
  set("contact/normal stiffness", number(normal_stiffness));
  set("integration/steps per collision", std::to_string(steps_per_collision));
  set("diagnostics/segregation", "true");
  if (pressure) set("diagnostics/pressure", "true");
  set("run/cycles", number(cycles));
  // Checkpoints every 5 cycles: a killed verification loses at most that much of a run.
  set("run/checkpoint interval", "5");
  set("run/snapshot interval", number(1e6));
  set("output/snapshots", "false");
  return o;
}

double final_value(const dem::TimeSeries& series, const std::string& column, double end_cycle,
                   double averaging) {
  const double v = series.window_mean(column, end_cycle - averaging, end_cycle + 1e-6);
  if (!std::isfinite(v))
    throw std::runtime_error("the run's time series has no " + column + " in cycles [" +
                             number(end_cycle - averaging) + ", " + number(end_cycle) + "]");
  return v;
}

PressureMeasure final_pressure(const dem::TimeSeries& series, double end_cycle, double averaging) {
  PressureMeasure p;
  if (series.column("pressure_gradient") < 0 || series.column("scaled_pressure_gradient") < 0)
    return p;
  p.gradient = series.window_mean("pressure_gradient", end_cycle - averaging, end_cycle + 1e-6);
  const double scaled =
      series.window_mean("scaled_pressure_gradient", end_cycle - averaging, end_cycle + 1e-6);
  p.kappa = std::isfinite(scaled) && scaled != 0 ? 1 / scaled : NAN;
  return p;
}

namespace {
// The checkpoint a finished run leaves, checked to lie at its end.
dem::Checkpoint final_checkpoint(const std::string& checkpoint_path, const Experiment& e,
                                 double end_cycle) {
  dem::Checkpoint c = dem::read_checkpoint(checkpoint_path);
  // Compared in steps, as the run counts them (the final checkpoint lies within half a step
  // of the run's end).
  const double omega = e.shaking.omega();
  const auto end_step = std::llround(end_cycle * 2 * units::pi / omega / c.dt);
  if (end_step != static_cast<long long>(c.run.shaking_step))
    throw std::runtime_error("checkpoint " + checkpoint_path + " lies at cycle " +
                             number(c.run.shaking_step * c.dt * omega / (2 * units::pi)) +
                             ", not at the run's end, cycle " + number(end_cycle));
  return c;
}
} // namespace

dem::LayerProfile final_layer_profile(const std::string& checkpoint_path, const Experiment& e,
                                      const std::vector<double>& y, double kernel_width,
                                      double end_cycle) {
  const dem::Checkpoint c = final_checkpoint(checkpoint_path, e, end_cycle);
  const dem::ChannelGeometry geometry(e.channel);
  try {
    return dem::measure_layer_profile(c.grains, e.grains, geometry, y, kernel_width);
  } catch (const std::invalid_argument& x) {
    throw std::runtime_error("the layer profile of " + checkpoint_path +
                             " (verification/profile "
                             "kernel width = " +
                             number(kernel_width) + "): " + x.what());
  }
}

double profile_centroid(const std::vector<double>& y, const std::vector<double>& h,
                        const std::vector<double>& width) {
  double moment = 0, volume = 0;
  for (std::size_t k = 1; k < y.size(); ++k) {
    const double dy = y[k] - y[k - 1];
    const double a = h[k - 1] * width[k - 1], b = h[k] * width[k];
    volume += 0.5 * (a + b) * dy;
    moment += 0.5 * (a * y[k - 1] + b * y[k]) * dy;
  }
  return volume > 0 ? moment / volume : std::numeric_limits<double>::quiet_NaN();
}

SeparationSplit separation_split(const std::vector<double>& y_big,
                                 const std::vector<double>& volume_big,
                                 const std::vector<double>& y_small,
                                 const std::vector<double>& volume_small, double section_length) {
  // Per species: the volume-weighted mean of the section centres and of the offsets from them.
  auto parts = [&](const std::vector<double>& y, const std::vector<double>& v, double& centre,
                   double& offset) {
    double volume = 0;
    centre = offset = 0;
    for (std::size_t k = 0; k < y.size(); ++k) {
      const double c = (std::floor(y[k] / section_length) + 0.5) * section_length;
      volume += v[k], centre += v[k] * c, offset += v[k] * (y[k] - c);
    }
    if (!(volume > 0)) return false;
    centre /= volume, offset /= volume;
    return true;
  };
  SeparationSplit s;
  double cb, ob, cs, os;
  if (section_length > 0 && parts(y_big, volume_big, cb, ob) &&
      parts(y_small, volume_small, cs, os))
    s.between = cb - cs, s.within = ob - os;
  return s;
}

SeparationSplit profile_separation_split(const LayerProfile& profile, double section_length) {
  std::vector<double> at, big, small;
  const auto& y = profile.y;
  for (std::size_t k = 1; k < y.size(); ++k) {
    const double dy = y[k] - y[k - 1];
    if (!(dy > 0)) continue;
    // The nodes nudged towards the cell's midpoint, so that both fall in its section.
    const double inset = 1e-9 * dy;
    for (const auto& [node, position] :
         {std::pair<std::size_t, double>{k - 1, y[k - 1] + inset}, {k, y[k] - inset}}) {
      at.push_back(position);
      big.push_back(0.5 * dy * profile.h_big[node] * profile.width[node]);
      small.push_back(0.5 * dy * profile.h_small[node] * profile.width[node]);
    }
  }
  return separation_split(at, big, at, small, section_length);
}

SeparationSplit final_separation_split(const std::string& checkpoint_path, const Experiment& e,
                                       double end_cycle) {
  const dem::Checkpoint c = final_checkpoint(checkpoint_path, e, end_cycle);
  std::vector<double> y[2], volume[2];
  for (std::size_t i = 0; i < c.grains.size(); ++i) {
    const dem::Species s = c.grains.species[i];
    y[s].push_back(c.grains.y[i]);
    volume[s].push_back(std::pow(e.grains.diameter(s), 3));
  }
  return separation_split(y[dem::big], volume[dem::big], y[dem::small], volume[dem::small],
                          dem::ChannelGeometry(e.channel).section_length());
}

SeedStatistics seed_statistics(const std::vector<double>& values) {
  SeedStatistics s;
  s.seeds = static_cast<int>(values.size());
  if (values.empty()) {
    s.mean = s.sd = s.error = std::numeric_limits<double>::quiet_NaN();
    return s;
  }
  for (double v : values) s.mean += v / values.size();
  if (values.size() < 2) {
    s.sd = s.error = std::numeric_limits<double>::quiet_NaN();
    return s;
  }
  double ss = 0;
  for (double v : values) ss += (v - s.mean) * (v - s.mean);
  s.sd = std::sqrt(ss / (values.size() - 1));
  s.error = s.sd / std::sqrt(static_cast<double>(values.size()));
  return s;
}

} // namespace ratchet
