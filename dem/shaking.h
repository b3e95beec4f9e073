// SPDX-License-Identifier: MIT
#pragma once
// Lateral shaking x(t) = A sin(omega t) of the channel. The simulation runs in the channel frame,
// where the drive is the exact inertial body force m A omega^2 sin(omega t) along x.

#include "coupling/base/parameter_registry.h"

#include <cmath>

namespace ratchet::dem {

struct ShakingParameters {
  double amplitude = 14.0;        ///< A [d_s] (7 cm with d_s = 5 mm)
  double frequency_rpm = 105.0;   ///< N [rpm]
  double small_diameter_mm = 5.0; ///< d_s [mm], converts rpm to nondimensional omega
  double small_axial_force = 0.0; ///< extra axial body force on small grains [g]
  double big_axial_force = 0.0;   ///< extra axial body force on big grains [g]

  void declare(ParameterRegistry& r);
  double omega() const; ///< nondimensional angular frequency
  double period() const { return 2.0 * 3.14159265358979323846 / omega(); }
};

/// Channel motion, evaluated in one place for forces, energies and output.
struct Drive {
  double amplitude = 0, omega = 0;
  bool on = true;
  double velocity(double t) const { return on ? amplitude * omega * std::cos(omega * t) : 0.0; }
  /// Inertial acceleration along x in the channel frame, -x''(t).
  double frame_acceleration(double t) const {
    return on ? amplitude * omega * omega * std::sin(omega * t) : 0.0;
  }
  /// Gamma = A omega^2 / g.
  double gamma() const { return amplitude * omega * omega; }
};

} // namespace ratchet::dem
