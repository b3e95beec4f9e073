// SPDX-License-Identifier: MIT
#include "dem/interfacial_pressure.h"

#include "coupling/base/least_squares.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ratchet::dem {

PressureProfile measure_interfacial_pressure(const DemSystem& system,
                                             const std::vector<InterfaceContact>& contacts,
                                             int bins_per_section) {
  const ChannelGeometry& geo = system.geometry();
  const GrainStore& g = system.grains();
  const int sections = geo.sections();
  const int nb = sections * bins_per_section;
  const double bin_len = geo.length() / nb;
  PressureProfile p;
  p.bin_y.resize(nb), p.collisional.assign(nb, 0), p.kinetic.assign(nb, 0);
  std::vector<double> area(nb), z_sum(nb, 0);
  std::vector<int> count(nb, 0);
  for (int b = 0; b < nb; ++b) {
    p.bin_y[b] = (b + 0.5) * bin_len;
    area[b] = geo.area(b * bin_len, (b + 1) * bin_len);
  }
  auto bin_of = [&](double y) {
    return std::clamp(static_cast<int>(std::floor(geo.wrap(y) / bin_len)), 0, nb - 1);
  };
  for (const auto& c : contacts) {
    const int b = bin_of(c.y);
    p.collisional[b] += c.force_down;
    z_sum[b] += c.z, ++count[b];
  }
  // Kinetic part: grains of those contacts within one d_s layer centred on the interface.
  std::vector<std::vector<std::uint32_t>> members(nb);
  for (const auto& c : contacts) {
    const int b = bin_of(c.y);
    members[b].push_back(c.small_grain), members[b].push_back(c.big_grain);
  }
  for (int b = 0; b < nb; ++b) {
    p.collisional[b] /= area[b];
    auto& m = members[b];
    std::sort(m.begin(), m.end());
    m.erase(std::unique(m.begin(), m.end()), m.end());
    if (count[b] == 0) continue;
    const double z_interface = z_sum[b] / count[b];
    double mass = 0, mu[3] = {0, 0, 0};
    std::vector<std::uint32_t> layer;
    for (auto i : m)
      if (std::abs(g.z[i] - z_interface) <= 0.5) {
        layer.push_back(i);
        mass += g.mass[i], mu[0] += g.mass[i] * g.vx[i], mu[1] += g.mass[i] * g.vy[i],
            mu[2] += g.mass[i] * g.vz[i];
      }
    if (layer.empty()) continue;
    const double mean_vz = mu[2] / mass;
    double szz = 0;
    for (auto i : layer) szz += g.mass[i] * (g.vz[i] - mean_vz) * (g.vz[i] - mean_vz);
    p.kinetic[b] = szz / area[b]; // V_b = A_b x 1 d_s
  }
  std::vector<double> centres;
  for (int s = 0; s < sections; ++s) {
    double sum = 0;
    for (int b = s * bins_per_section; b < (s + 1) * bins_per_section; ++b)
      sum += p.collisional[b] + p.kinetic[b];
    p.section_mean.push_back(sum / bins_per_section);
    centres.push_back((s + 0.5) * geo.section_length());
  }
  // Undefined values are NaN, never a number that reads as a measurement: a line through one
  // section mean has no slope, and kappa = A omega^2 / P' has none for a flat profile.
  const double undefined = std::numeric_limits<double>::quiet_NaN();
  p.gradient = sections >= 2 ? fitted_slope(centres, p.section_mean) : undefined;
  const double a_omega2 = system.drive.gamma();
  p.scaled_gradient = a_omega2 > 0 ? p.gradient / a_omega2 : undefined;
  p.kappa = p.scaled_gradient != 0 ? 1.0 / p.scaled_gradient : undefined; // NaN stays NaN
  return p;
}

} // namespace ratchet::dem
