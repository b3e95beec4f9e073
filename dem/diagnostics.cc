// SPDX-License-Identifier: MIT
#include "dem/diagnostics.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ratchet::dem {

void DiagnosticsParameters::declare(ParameterRegistry& r) {
  RegistrySection s(r, "diagnostics");
  r.add("samples per cycle", samples_per_cycle, "1/cycle", 1, 100000,
        "Time-series rows per shaking cycle (also used while settling, per 25 time units).");
  r.add("segregation", segregation, "Bulk segregation index, scaled axial shift and R_s.");
  r.add_list("axial shift percentages", shift_percentages, "%", 0.01, 100.0,
             "psi values of the scaled axial shift ybar_s(psi) = (L_t - y_s)/L_s.");
  r.add("layerwise", layerwise, "Layerwise segregation index sigma_s^l(z), bins 1 d_s high.");
  r.add("layers", layers, "-", 1, 1000, "Number of layer bins from z = 0 upwards.");
  r.add("pressure", pressure,
        "Interfacial pressure P_c + sigma^k_zz per bin, its gradient P' and kappa (appendix B), "
        "and the earth-pressure coefficient K = sigma_yy / sigma_zz of the bed and of each "
        "layer (from the same sampled contacts).");
  r.add("pressure bins per section", pressure_bins_per_section, "-", 1, 1000,
        "Trapezoidal axial bins per section for the interfacial pressure.");
  r.add("energy", energy, "Energy balance: kinetic, potential, elastic, wall work, dissipation.");
  r.add("transport", transport,
        "Axial transport per species: mean axial displacement since shaking began and its "
        "variance about the mean (drift-corrected mean-square displacement), unwrapped across a "
        "periodic channel's ends; needs samples often enough that no grain moves L_t/2 between "
        "two.");
  r.add("average from cycle", average_from_cycle, "cycles", 0.0, 1e9,
        "Start of the window for cycle averages.");
  r.add("average to cycle", average_to_cycle, "cycles", -1.0, 1e9,
        "End of the window for cycle averages; -1 is the end of the run.");
}

SegregationState measure_segregation(const GrainStore& g, const ChannelGeometry& geo,
                                     const std::vector<double>& psi, int layers) {
  SegregationState s;
  const double L = geo.length(), Ls = geo.section_length();
  double m[2] = {0, 0}, my[2] = {0, 0};
  std::vector<double> small_y;
  small_y.reserve(g.size());
  std::vector<double> lm(2 * layers, 0.0), lmy(2 * layers, 0.0);
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double y = geo.wrap(g.y[i]);
    const int sp = g.species[i];
    m[sp] += g.mass[i], my[sp] += g.mass[i] * y;
    if (sp == small) {
      small_y.push_back(y);
      if (y >= L - Ls) ++s.small_in_last_section;
    }
    const int layer = static_cast<int>(std::floor(g.z[i]));
    if (layer >= 0 && layer < layers)
      lm[2 * layer + sp] += g.mass[i], lmy[2 * layer + sp] += g.mass[i] * y;
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  s.small_centroid = m[small] > 0 ? my[small] / m[small] : nan;
  s.big_centroid = m[big] > 0 ? my[big] / m[big] : nan;
  s.sigma = 2.0 * (s.big_centroid - s.small_centroid) / L;
  for (double p : psi) {
    // y_s: the axial position with psi percent of the small grains to its right.
    if (small_y.empty()) {
      s.scaled_shift.push_back(nan);
      continue;
    }
    // psi >= 0.01 % (its allowed range), so ceil(...) >= 1 and k is a valid index.
    const std::size_t k = std::min(
        small_y.size() - 1, static_cast<std::size_t>(std::ceil(p / 100.0 * small_y.size())) - 1);
    std::nth_element(small_y.begin(), small_y.begin() + k, small_y.end(), std::greater<double>());
    s.scaled_shift.push_back((L - small_y[k]) / Ls);
  }
  for (int l = 0; l < layers; ++l) {
    const double ms = lm[2 * l], mb = lm[2 * l + 1];
    s.layer_sigma.push_back(ms > 0 && mb > 0 ? 2.0 * (lmy[2 * l + 1] / mb - lmy[2 * l] / ms) / L
                                             : nan);
  }
  return s;
}

EnergyState measure_energy(const DemSystem& system) {
  const GrainStore& g = system.grains();
  EnergyState e;
  const double V = system.frame_velocity();
  double mass_height = 0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double ux = g.vx[i] + V; // lab-frame velocity
    e.kinetic_translational += 0.5 * g.mass[i] * (ux * ux + g.vy[i] * g.vy[i] + g.vz[i] * g.vz[i]);
    e.kinetic_rotational +=
        0.5 / g.inv_inertia[i] * (g.wx[i] * g.wx[i] + g.wy[i] * g.wy[i] + g.wz[i] * g.wz[i]);
    mass_height += g.mass[i] * g.z[i];
  }
  // The gravity the integrator applies (0 when a test switches it off), so the balance closes.
  e.potential = system.gravity * mass_height;
  e.elastic = system.elastic_energy(); // from the last force evaluation with energy on
  return e;
}

bool all_finite(const GrainStore& g) {
  // Value by value: a sum of large finite values can overflow to infinity.
  for (const auto* field : {&g.x, &g.y, &g.z, &g.vx, &g.vy, &g.vz, &g.wx, &g.wy, &g.wz})
    for (double v : *field)
      if (!std::isfinite(v)) return false;
  return true;
}

} // namespace ratchet::dem
