// SPDX-License-Identifier: MIT
#pragma once
// The paper's segregation measures and the energy and health bookkeeping. Each is computed only
// when the case asks for it, at sample times, off the step loop.

#include "coupling/base/parameter_registry.h"
#include "dem/dem_system.h"

#include <string>
#include <vector>

namespace ratchet::dem {

struct DiagnosticsParameters {
  int samples_per_cycle = 20;                            ///< time-series rows per shaking cycle
  bool segregation = true;                               ///< sigma_s, ybar_s, R_s
  std::vector<double> shift_percentages{2.5, 5, 10, 15}; ///< psi [%]
  bool layerwise = false;                                ///< sigma_s^l(z) in bins one d_s high
  int layers = 8;                                        ///< number of layer bins from z = 0
  bool pressure = false;                                 ///< interfacial pressure and its gradient
  int pressure_bins_per_section = 10;
  bool energy = false;           ///< energy balance
  bool transport = false;        ///< axial displacement and its variance per species
  double average_from_cycle = 0; ///< cycle-average window start
  double average_to_cycle = -1;  ///< window end; < 0 means the end of the run

  void declare(ParameterRegistry& r);
};

/// Axial segregation of a bed (section 4 of the paper).
struct SegregationState {
  double small_centroid = 0, big_centroid = 0; ///< y_s^c, y_b^c
  double sigma = 0;                            ///< 2 (y_b^c - y_s^c) / L_t
  std::vector<double> scaled_shift;            ///< ybar_s(psi) = (L_t - y_s) / L_s
  std::size_t small_in_last_section = 0;       ///< for R_s
  std::vector<double> layer_sigma;             ///< sigma_s^l(z); NaN where a species is absent
};

SegregationState measure_segregation(const GrainStore& g, const ChannelGeometry& geometry,
                                     const std::vector<double>& psi, int layers);

/// Energies in the lab frame, where the walls move with velocity V along x; the potential is
/// sum m g z with g = DemSystem::gravity.
struct EnergyState {
  double kinetic_translational = 0, kinetic_rotational = 0, potential = 0, elastic = 0;
  double total() const { return kinetic_translational + kinetic_rotational + potential + elastic; }
};
EnergyState measure_energy(const DemSystem& system);

/// Health of a state: false if any position, velocity or angular velocity is not finite.
bool all_finite(const GrainStore& g);

} // namespace ratchet::dem
