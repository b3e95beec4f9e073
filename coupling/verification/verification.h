// SPDX-License-Identifier: MIT
#pragma once
// Verification of the calibrated model against full DEM: the full runs of the calibrated
// scene (several seeds per frequency), sigma_s measured at the observation time, and the
// seeds' statistics the model's sigma_s(N) is compared with.

#include "coupling/base/parameter_registry.h"
#include "coupling/calibration/calibration_point.h"
#include "coupling/continuum_run.h"
#include "coupling/experiment.h"
#include "dem/layer_profile.h"
#include "dem/run.h"

#include <cmath>
#include <string>
#include <vector>

namespace ratchet {

struct VerificationParameters {
  int seeds = 2;                   ///< full runs per frequency (initial state/seed = 1 ... seeds)
  double normal_stiffness = 0;     ///< k_n of the runs; 0: the calibration's
  int steps_per_collision = 0;     ///< dt = t_c / this; 0: the calibration's
  double averaging_cycles = 1;     ///< sigma_s averaged over the last this many cycles
  double profile_kernel_width = 2; ///< [d_s], of the DEM's layer profiles
  bool pressure = false;           ///< the full runs measure P' and kappa (diagnostics/pressure)
  double pressure_averaging_cycles = 20; ///< P', kappa averaged over the last this many cycles
  std::string cache_directory = "ratchet-verification-cache";
  std::string dem_reference; ///< an earlier verification's folder; empty: the full runs
  void declare(ParameterRegistry& r);
};

/// The overrides of one full run: every parameter of the calibrated scene (the calibration's
/// parameters.prm less its calibration section), at `rpm`, initial state/seed = `seed`,
/// `cycles` long, with the given k_n and steps per collision, checkpoints every 5 cycles and no
/// particle snapshots; with `pressure`, the interfacial-pressure diagnostic on (without, the
/// scene's setting: the overrides, and so the cache keys, are those of runs made before).
std::vector<std::string> full_run_overrides(const ParameterValues& scene, double rpm, int seed,
                                            double cycles, double normal_stiffness,
                                            int steps_per_collision, bool pressure = false);

/// P' and kappa of a run with the pressure diagnostic at `end_cycle`: P' the mean of its
/// samples over the last `averaging` cycles, kappa = 1 / the mean scaled gradient there (the
/// kappa of the mean P', as the DEM's summary.json gives it; the mean of kappa would be
/// dominated by nearly flat samples). NaN where the series has no such values.
struct PressureMeasure {
  double gradient = NAN, kappa = NAN;
};
PressureMeasure final_pressure(const dem::TimeSeries& series, double end_cycle, double averaging);

/// A column of a run's time series at `end_cycle` (sigma_s, a centroid): the mean over its
/// samples in the last `averaging` cycles (the bed sloshes, so they oscillate within a cycle).
/// Throws std::runtime_error when the series has no such value there.
double final_value(const dem::TimeSeries& series, const std::string& column, double end_cycle,
                   double averaging);

/// The layer profiles of a run's bed at `end_cycle` (h_l(y) and the volume per length
/// lambda_l(y), which over a model's width W(y) gives the model's h), from the checkpoint a
/// finished run leaves where it ends (`e`: the run's grains, channel and frequency;
/// dem/layer_profile.h, kernel of standard deviation
/// `kernel_width`), at the positions y. A snapshot: the axial positions change little within a
/// cycle. Throws std::runtime_error when the checkpoint cannot be read or lies elsewhere.
dem::LayerProfile final_layer_profile(const std::string& checkpoint_path, const Experiment& e,
                                      const std::vector<double>& y, double kernel_width,
                                      double end_cycle);

/// The centroid int y h W dy / int h W dy of a sampled profile (trapezoid rule), W the width.
double profile_centroid(const std::vector<double>& y, const std::vector<double>& h,
                        const std::vector<double>& width);

/// The species' centroid separation y_b^c - y_s^c [d_s] as a part between the sections (each
/// species' volume in a section placed at the section's centre) and a part within them (its
/// volume-weighted offset from that centre); between + within is the whole. Sections are
/// [k L_s, (k + 1) L_s). Why: the DEM's sections hold structure of their own (grains heaped
/// at the steps) that a homogenised model cannot have; its within part comes from its smooth
/// slope across each section alone.
struct SeparationSplit {
  double between = NAN, within = NAN;
};
/// From volumes at axial positions, per species (grains, or the cells of a profile). NaN where
/// a species has no volume.
SeparationSplit separation_split(const std::vector<double>& y_big,
                                 const std::vector<double>& volume_big,
                                 const std::vector<double>& y_small,
                                 const std::vector<double>& volume_small, double section_length);
/// Of a model profile, by the trapezoid rule of profile_centroid (so that between + within is
/// the difference of its centroids): each cell's two nodal halves belong to the cell's
/// section (that of its midpoint).
SeparationSplit profile_separation_split(const LayerProfile& profile, double section_length);
/// Of a run's bed at `end_cycle`, from the checkpoint a finished run leaves where it ends (its
/// grains' volumes). Throws std::runtime_error as final_layer_profile does.
SeparationSplit final_separation_split(const std::string& checkpoint_path, const Experiment& e,
                                       double end_cycle);

/// Mean, sample standard deviation and standard error of the mean of the seeds' values (sd and
/// error NaN for one seed).
struct SeedStatistics {
  double mean = 0, sd = 0, error = 0;
  int seeds = 0;
};
SeedStatistics seed_statistics(const std::vector<double>& values);

} // namespace ratchet
