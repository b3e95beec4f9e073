// SPDX-License-Identifier: MIT
#pragma once
// The one place where user-facing units (rpm, degrees) become the nondimensional
// units used inside: small-grain diameter d_s, grain density rho_s, gravity g.

#include <cmath>

namespace ratchet::units {

constexpr double pi = 3.14159265358979323846;
constexpr double standard_gravity = 9.81; ///< m/s^2, the paper's value

/// Time unit sqrt(d_s/g) in seconds, for d_s given in millimetres.
inline double time_unit_s(double small_diameter_mm) {
  return std::sqrt(small_diameter_mm * 1e-3 / standard_gravity);
}
/// Shaking frequency in rpm to nondimensional angular frequency omega = 2 pi (N/60) sqrt(d_s/g).
inline double angular_frequency_from_rpm(double rpm, double small_diameter_mm) {
  return 2.0 * pi * rpm / 60.0 * time_unit_s(small_diameter_mm);
}
inline double radians_from_degrees(double deg) {
  return deg * pi / 180.0;
}
/// Length in millimetres to units of d_s.
inline double length_from_mm(double mm, double small_diameter_mm) {
  return mm / small_diameter_mm;
}

} // namespace ratchet::units
