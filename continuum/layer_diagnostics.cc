// SPDX-License-Identifier: MIT
#include "continuum/layer_diagnostics.h"

#include "coupling/base/least_squares.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ratchet::continuum {

double small_shift_position(const TwoLayerModel& model, const Vector& h, double percent) {
  // Volume per cell by the trapezoidal rule on W h_s (exact for the lumped volume), summed
  // from the right; y_s is interpolated linearly inside the cell where the sum reaches target.
  const auto& y = model.node_positions();
  const unsigned int n = model.nodes();
  auto load = [&](unsigned int i) {
    return model.width_at_node(i) * h[model.index(small_layer, i)];
  };
  double total = 0;
  for (unsigned int i = 0; i + 1 < n; ++i)
    total += 0.5 * (y[i + 1] - y[i]) * (load(i) + load(i + 1));
  const double target = 0.01 * percent * total;
  double sum = 0;
  for (unsigned int i = n - 1; i > 0; --i) {
    const double cell = 0.5 * (y[i] - y[i - 1]) * (load(i) + load(i - 1));
    if (sum + cell >= target && cell > 0) return y[i] - (y[i] - y[i - 1]) * (target - sum) / cell;
    sum += cell;
  }
  return y.front();
}

LayerDiagnostics diagnose(const TwoLayerModel& model, const Vector& h, int sections,
                          const std::vector<double>& psi, double drive) {
  LayerDiagnostics d;
  const double L = model.length(), Ls = L / sections;
  d.segregation_index = model.segregation_index(h);
  for (double p : psi) d.scaled_shift.push_back((L - small_shift_position(model, h, p)) / Ls);

  // Section means of P = r h_b, weighted by each node's base area (a node on a section end
  // is split between the two sections by its half cells).
  const double r = model.closures().pressure_ratio();
  const auto& y = model.node_positions();
  std::vector<double> force(sections, 0.0), area(sections, 0.0);
  for (unsigned int i = 0; i + 1 < model.nodes(); ++i) {
    const int s = std::min(sections - 1, static_cast<int>(0.5 * (y[i] + y[i + 1]) / Ls));
    for (unsigned int k : {i, i + 1}) {
      const double a = 0.5 * (y[i + 1] - y[i]) * model.width_at_node(k);
      force[s] += a * r * h[model.index(big_layer, k)];
      area[s] += a;
    }
  }
  // Undefined values are NaN, as in the DEM: a section without cells has no mean, a line
  // through one section mean has no slope, and a flat profile (P' = 0) has no kappa.
  const double undefined = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> centres;
  for (int s = 0; s < sections; ++s) {
    d.section_pressure.push_back(area[s] > 0 ? force[s] / area[s] : undefined);
    centres.push_back((s + 0.5) * Ls);
  }
  d.pressure_gradient = sections >= 2 ? fitted_slope(centres, d.section_pressure) : undefined;
  d.scaled_gradient = drive > 0 ? d.pressure_gradient / drive : undefined;
  d.kappa = d.scaled_gradient != 0 ? 1.0 / d.scaled_gradient : undefined; // NaN stays NaN
  return d;
}

} // namespace ratchet::continuum
