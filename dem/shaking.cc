// SPDX-License-Identifier: MIT
#include "dem/shaking.h"

#include "coupling/base/units.h"

namespace ratchet::dem {

void ShakingParameters::declare(ParameterRegistry& r) {
  RegistrySection s(r, "shaking");
  r.add("amplitude", amplitude, "d_s or mm", 0.0, 1e3,
        "Shaking amplitude A (14 d_s = 70 mm for d_s = 5 mm); unit: channel/length unit.");
  r.add("frequency", frequency_rpm, "rpm", 0.0, 1e4,
        "Shaking frequency N; omega = 2 pi (N/60) sqrt(d_s/g).");
  r.add("small grain diameter", small_diameter_mm, "mm", 1e-3, 1e3,
        "Physical d_s, used only to convert rpm to the nondimensional omega (g = 9.81 m/s^2).");
  r.add("small axial body force", small_axial_force, "g", -10.0, 10.0,
        "Extra uniform body force per unit mass along +y on small grains (closure runs).");
  r.add("big axial body force", big_axial_force, "g", -10.0, 10.0,
        "Extra uniform body force per unit mass along +y on big grains (closure runs).");
}

double ShakingParameters::omega() const {
  return units::angular_frequency_from_rpm(frequency_rpm, small_diameter_mm);
}

} // namespace ratchet::dem
