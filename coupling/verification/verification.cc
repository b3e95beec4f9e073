// SPDX-License-Identifier: MIT
#include "coupling/verification/verification.h"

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
  r.add_text("cache directory", cache_directory,
             "Folder of the full runs, one per frequency and seed, named by a hash of its "
             "parameters: a rerun finds them, a killed verification continues them.");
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
                                            int steps_per_collision) {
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
  set("run/cycles", number(cycles));
  // Checkpoints every 5 cycles: a killed verification loses at most that much of a run.
  set("run/checkpoint interval", "5");
  set("run/snapshot interval", number(1e6));
  set("output/snapshots", "false");
  return o;
}

double final_segregation(const dem::TimeSeries& series, double end_cycle, double averaging) {
  const double v = series.window_mean("sigma_s", end_cycle - averaging, end_cycle + 1e-6);
  if (!std::isfinite(v))
    throw std::runtime_error("the run's time series has no sigma_s in cycles [" +
                             number(end_cycle - averaging) + ", " + number(end_cycle) + "]");
  return v;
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
