// SPDX-License-Identifier: MIT
#include "closures.h"

#include <sstream>
#include <stdexcept>

namespace ratchet::continuum {

void ClosureParameters::declare(ParameterRegistry& r) {
  RegistrySection s(r, "closures");
  ClosureValues& v = values;
  r.add("wall force big", v.wall_force_big, "g", -100, 100,
        "f_b: period-averaged axial push of the sidewalls per unit mass of the top layer.");
  r.add("wall force small", v.wall_force_small, "g", -100, 100,
        "f_s: the same for the bottom layer.");
  r.add("mobility big", v.mobility_big, "sqrt(d_s/g)", 0, 1e6,
        "m_b: layer velocity per unit net axial force per unit mass, top layer.");
  r.add("mobility small", v.mobility_small, "sqrt(d_s/g)", 0, 1e6, "m_s: the same, bottom layer.");
  r.add("diffusion big", v.diffusion_big, "d_s sqrt(g d_s)", 0, 1e6,
        "D_b: remixing diffusivity of the top layer.");
  r.add("diffusion small", v.diffusion_small, "d_s sqrt(g d_s)", 0, 1e6,
        "D_s: remixing diffusivity of the bottom layer.");
  r.add("pressure factor", v.pressure_factor, "-", 0, 10,
        "kappa_P: interfacial pressure P = kappa_P rho_b g h_b (1 = lithostatic). Together with "
        "the density ratio it must give r = kappa_P rho_b/rho_s <= 1 (r > 1 is ill-posed).");
  r.add("earth pressure", v.earth_pressure, "-", 1e-6, 100,
        "K: ratio of axial to vertical normal stress in the layers.");
  r.add("density ratio", v.density_ratio, "-", 0.01, 100, "rho_b / rho_s of the two layers.");
  r.add("frequency", frequency_rpm, "rpm", 1, 1000, "Shaking frequency N.");
  r.add("threshold big", threshold_big_rpm, "rpm", 0, 1000,
        "Fluidisation threshold of the top layer: below it the layer does not move.");
  r.add("threshold small", threshold_small_rpm, "rpm", 0, 1000,
        "Fluidisation threshold of the bottom layer.");
}

ClosureValues ClosureParameters::at_frequency() const {
  ClosureValues v = values;
  if (v.pressure_ratio() > 1.0) {
    std::ostringstream m;
    m << "closures/pressure factor x closures/density ratio = " << v.pressure_ratio()
      << " (r = kappa_P rho_b/rho_s): allowed range [0, 1]; the two-layer model is ill-posed "
         "for r > 1";
    throw std::invalid_argument(m.str());
  }
  if (frequency_rpm < threshold_big_rpm) v.mobility_big = v.diffusion_big = 0;
  if (frequency_rpm < threshold_small_rpm) v.mobility_small = v.diffusion_small = 0;
  return v;
}

} // namespace ratchet::continuum
