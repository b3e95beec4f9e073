// SPDX-License-Identifier: MIT
#include "coupling/calibration/calibration_parameters.h"

#include "coupling/base/parameter_error.h"

#include <cmath>

namespace ratchet {

void CalibrationParameters::declare(ParameterRegistry& r) {
  RegistrySection s(r, "calibration");
  r.add_list("frequencies", frequencies, "rpm", 1, 1000,
             "Shaking frequencies N of the closure table, increasing; each is calibrated by "
             "its own short runs.");
  r.add_list("body forces", body_forces, "g", 1e-4, 1,
             "Magnitudes of the axial body force imposed on one layer at a time, both signs: "
             "with the unforced run, 1 + 4 x (number of magnitudes) runs per frequency. The "
             "drifts they give fit drift = m (f + F). Two magnitudes or more test linearity.");
  r.add("sections", sections, "-", 1, 100,
        "Whole sections of the case's channel in the axially periodic cell; the grain counts "
        "are scaled from the case's so that the fill per unit area is the case's.");
  // The accuracy study (docs/benchmarks.md) gives k_n >= 1e5 and dt <= t_c/50 as the cheapest
  // setting within its tolerances; the short runs default to exactly that.
  r.add("normal stiffness", normal_stiffness, "rho_s g d_s^2", 1e2, 1e9,
        "contact/normal stiffness of the short runs (the case's own is used for nothing "
        "else here).");
  r.add("steps per collision", steps_per_collision, "-", 5, 10000,
        "integration/steps per collision of the short runs.");
  r.add("transient cycles", transient_cycles, "cycles", 0, 1e4,
        "Shaking from the layered bed before the averaging window opens.");
  r.add("window cycles", window_cycles, "cycles", 1, 1e5,
        "First averaging window of each run; a frequency whose closures miss the target "
        "error is extended (window doubled) up to max window cycles.");
  r.add("max window cycles", max_window_cycles, "cycles", 1, 1e5,
        "Cap on the averaging window: a closure still above the target error there is "
        "reported as not converged.");
  r.add("block cycles", block_cycles, "cycles", 0.25, 1e4,
        "Length of one block of the block averages that give the standard errors (at least "
        "two blocks per window); blocks should be longer than the drift's correlation time. "
        "Changing it reuses the cached runs (it only changes their analysis).");
  r.add("target relative error", target_relative_error, "-", 1e-4, 1,
        "Runs extend until each closure's standard error is below this fraction of its "
        "value (or the cap).");
  // The fill study (docs/coupling.md, "The closures depend on the layers' thicknesses"): m_s
  // falls about exponentially with h_b, and D_s with it; m_b and chi barely change.
  r.add("overburden fill", overburden_fill, "-", 0, 4,
        "Big-grain count of a second, thicker cell relative to the scene's (its small grains "
        "unchanged); 0: none. Per frequency it adds the unforced run and the largest small-"
        "layer force of both signs, and the table gets small_overburden_rate = -d ln m_s / d "
        "h_b from the two cells' m_s. That rate's error is reported, not targeted (it does not "
        "extend the runs). The pushes there against the scene's give wall_force_big_slope_"
        "thick and wall_force_small_slope_thick (d f_l / d h_b above the scene's h_b). "
        "Allowed: 0, or [1.1, 4].");
  // The same fill study: f_b - f_s at 120 rpm is 0.001 g at half the big fill, 0.034 at the
  // scene's: the differential push vanishes where the big layer thins.
  r.add("thin fill", thin_fill, "-", 0, 0.9,
        "Big-grain count of a third, thinner cell relative to the scene's (its small grains "
        "unchanged); 0: none. Per frequency it adds the unforced run and the largest small-"
        "layer force of both signs; the pushes there against the scene's give "
        "wall_force_big_slope_thin and wall_force_small_slope_thin (d f_l / d h_b below the "
        "scene's h_b), with the scene's m_b and chi (a force on the small layer does not "
        "measure them). Errors reported, not targeted. Allowed: 0, or (0, 0.9].");
  r.add("cell window cycles", cell_window_cycles, "cycles", 0, 1000,
        "Averaging window of the overburden and thin cells' runs, at least (each round's "
        "window when that is longer); 0: the scene's window. Their closures (beta, the push "
        "slopes) are reported, not targeted, so only this lengthens their runs. Allowed: 0, or "
        "at least two blocks of block cycles.");
  r.add_text("cache directory", cache_directory,
             "Folder of the short runs, one subfolder per run named by a hash of its "
             "parameters: a rerun or a longer frequency list reuses (or extends) what is "
             "there. Relative to the working directory.");
  r.add_text("output directory", output_directory,
             "Folder of the closure table and the calibration report (without --output-dir).");
}

void CalibrationParameters::check() const {
  if (frequencies.empty())
    throw ParameterError("calibration/frequencies is empty (allowed: at least one frequency "
                         "in [1, 1000] rpm)");
  for (std::size_t k = 1; k < frequencies.size(); ++k)
    if (frequencies[k] <= frequencies[k - 1])
      throw ParameterError("calibration/frequencies = " + format_number(frequencies[k - 1]) + ", " +
                           format_number(frequencies[k]) +
                           ": the frequencies must increase strictly");
  if (body_forces.empty())
    throw ParameterError("calibration/body forces is empty (allowed: at least one magnitude "
                         "in [0.0001, 1] g)");
  if (window_cycles < 2 * block_cycles)
    throw ParameterError("calibration/window cycles = " + format_number(window_cycles) +
                         " holds fewer than two blocks of calibration/block cycles = " +
                         format_number(block_cycles) + " (allowed: window >= 2 x block)");
  if (max_window_cycles < window_cycles)
    throw ParameterError("calibration/max window cycles = " + format_number(max_window_cycles) +
                         " is below calibration/window cycles = " + format_number(window_cycles) +
                         " (allowed: >= the window)");
  if (cell_window_cycles != 0 && cell_window_cycles < 2 * block_cycles)
    throw ParameterError("calibration/cell window cycles = " + format_number(cell_window_cycles) +
                         " holds fewer than two blocks of calibration/block cycles = " +
                         format_number(block_cycles) + " (allowed: 0, or >= 2 x block)");
  if (overburden_fill != 0 && overburden_fill < 1.1)
    throw ParameterError("calibration/overburden fill = " + format_number(overburden_fill) +
                         ": the overburden cell must hold more big grains than the scene's, "
                         "enough to give the rate (allowed: 0, or [1.1, 4]; a thinner cell is "
                         "calibration/thin fill)");
  if (cache_directory.empty())
    throw ParameterError("calibration/cache directory is empty (allowed: a folder name)");
}

} // namespace ratchet
