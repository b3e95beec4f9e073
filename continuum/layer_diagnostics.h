// SPDX-License-Identifier: MIT
#pragma once
// The paper's diagnostics computed from the two layers, with the DEM's definitions: bulk
// segregation index, scaled axial shift, interfacial pressure per section and its gradient.

#include "continuum/two_layer_model.h"

#include <vector>

namespace ratchet::continuum {

struct LayerDiagnostics {
  double segregation_index = 0;         ///< sigma_s = 2 (y_b^c - y_s^c) / L_t
  std::vector<double> scaled_shift;     ///< ybar_s(psi) = (L_t - y_s) / L_s
  std::vector<double> section_pressure; ///< W-weighted mean P over each section (NaN: no cell)
  /// P' = dP/dy, least-squares line over sections; NaN for one section (no fit).
  double pressure_gradient = 0;
  /// P' / (rho_s A omega^2); NaN where P' is or A omega^2 = 0.
  double scaled_gradient = 0;
  /// 1 / scaled gradient; NaN where that is NaN or 0 (a flat profile has no kappa).
  double kappa = 0;
};

/// psi in percent; `drive` = A omega^2 (nondimensional). The interfacial pressure is
/// P = kappa_P rho_b g h_b = r h_b in units of rho_s g d_s.
LayerDiagnostics diagnose(const TwoLayerModel& model, const Vector& h, int sections,
                          const std::vector<double>& psi, double drive);

/// y_s: the axial position with `percent` of the small-grain volume to its right.
double small_shift_position(const TwoLayerModel& model, const Vector& h, double percent);

} // namespace ratchet::continuum
