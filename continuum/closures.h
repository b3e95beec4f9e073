// SPDX-License-Identifier: MIT
#pragma once
// Closures of the two-layer model at one shaking frequency: what a DEM calibration supplies.
// b = big grains (top layer), s = small grains (bottom layer). Nondimensional in d_s, rho_s, g.

#include "parameter_registry.h"

#include <string>

namespace ratchet::continuum {

struct ClosureValues {
  double wall_force_big = 0, wall_force_small = 0; ///< f_b, f_s: axial push per unit mass [g]
  double mobility_big = 0, mobility_small = 0; ///< m_b, m_s: velocity per force/mass [sqrt(d_s/g)]
  double diffusion_big = 0, diffusion_small = 0; ///< D_b, D_s: remixing [d_s sqrt(g d_s)]
  double pressure_factor = 1;                    ///< kappa_P: P = kappa_P rho_b g h_b [-]
  double earth_pressure = 1;                     ///< K [-]
  double density_ratio = 1;                      ///< rho_b / rho_s of the layers [-]
  /// r = kappa_P rho_b / rho_s: the weight of the top layer felt by the bottom one.
  double pressure_ratio() const { return pressure_factor * density_ratio; }
};

/// Constant closures and fluidisation thresholds: a layer whose threshold frequency is above
/// the shaking frequency does not move (mobility and remixing off).
struct ClosureParameters {
  ClosureValues values;
  double frequency_rpm = 105;     ///< N
  double threshold_big_rpm = 0;   ///< fluidisation threshold of the top layer
  double threshold_small_rpm = 0; ///< ... and of the bottom layer

  void declare(ParameterRegistry& r);
  /// The closures in effect at frequency_rpm (thresholds applied). Throws
  /// std::invalid_argument naming the parameters when r > 1 (ill-posed).
  ClosureValues at_frequency() const;
};

} // namespace ratchet::continuum
