// SPDX-License-Identifier: MIT
#pragma once
// Interfacial pressure between the big (top) and small (bottom) layers, appendix B of the paper.

#include "dem/contact_forces.h"
#include "dem/dem_system.h"

#include <vector>

namespace ratchet::dem {

struct PressureProfile {
  std::vector<double> bin_y;        ///< bin centres
  std::vector<double> collisional;  ///< P_c per bin
  std::vector<double> kinetic;      ///< sigma^k_zz per bin
  std::vector<double> section_mean; ///< mean P_t per section
  /// P' = dP/dy from a linear fit over the sections; NaN for one section (no fit).
  double gradient = 0;
  /// P' / (rho A omega^2), rho = rho_s = 1; NaN where P' is or A omega^2 = 0.
  double scaled_gradient = 0;
  /// 1 / scaled gradient; NaN where that is NaN or 0 (a flat profile has no kappa).
  double kappa = 0;
};

/// Bins of equal axial length, bins_per_section in each section; A_b is the bin's base area.
PressureProfile measure_interfacial_pressure(const DemSystem& system,
                                             const std::vector<InterfaceContact>& contacts,
                                             int bins_per_section);

} // namespace ratchet::dem
