// SPDX-License-Identifier: MIT
#pragma once
// What `ratchet calibrate` measures and how long: the frequencies, the imposed body forces, the
// DEM setting of the short runs, the error target and the cache. The scene itself is the DEM
// case in the same file.

#include "coupling/base/parameter_registry.h"

#include <string>
#include <vector>

namespace ratchet {

struct CalibrationParameters {
  std::vector<double> frequencies{80, 85, 90, 95, 100, 105, 110, 115, 120, 125, 130}; ///< rpm
  std::vector<double> body_forces{0.05, 0.1}; ///< magnitudes imposed on one layer [g]
  int sections = 1;                           ///< sections in the periodic cell
  double normal_stiffness = 1e5;              ///< k_n of the short runs [rho_s g d_s^2]
  int steps_per_collision = 50;               ///< dt = t_c / this
  double transient_cycles = 2;                ///< shaking before the averaging window
  double window_cycles = 8;                   ///< first averaging window of each run
  double max_window_cycles = 16;              ///< cap on the window when extending
  double block_cycles = 1;                    ///< length of one block of the block average
  double target_relative_error = 0.05;        ///< extend until each closure is this good
  /// Big-grain fill of the overburden cell relative to the scene's (0: no overburden runs):
  /// m_s there against m_s at the scene's fill gives the rate at which the small layer's
  /// mobility falls with the weight of big grains over it.
  double overburden_fill = 1.6;
  /// Big-grain fill of a thinner cell (0: none): the pushes there against the scene's give
  /// how they change where the big layer thins.
  double thin_fill = 0.5;
  /// Averaging window of the overburden and thin cells' runs, at least [cycles]; 0: the
  /// scene's window (their closures are reported, not targeted, so nothing extends them).
  double cell_window_cycles = 0;
  /// The cells of other fills that run: {overburden fill, thin fill}, 0 for one that does not.
  std::vector<double> other_fills() const { return {overburden_fill, thin_fill}; }
  std::string cache_directory = "ratchet-calibration-cache";
  std::string output_directory = "ratchet-calibration";

  void declare(ParameterRegistry& r);
  /// Cross-parameter checks (window against blocks, cap against window). Throws ParameterError.
  void check() const;
};

} // namespace ratchet
