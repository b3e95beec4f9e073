// SPDX-License-Identifier: MIT
#include "dem/initial_state.h"

#include "dem/random.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

namespace ratchet::dem {

void InitialStateParameters::declare(ParameterRegistry& r) {
  RegistrySection s(r, "initial state");
  r.add_choice("source", source, {"random", "csv", "hdf5"},
               "random: mixed grains inserted without overlap from 'seed'; csv: lines x, y, z, "
               "vx, vy, vz, diameter; hdf5: a Ratchet snapshot or checkpoint file.");
  r.add_text("file", file, "State file for source = csv or hdf5.");
  r.add("seed", seed, "-", 0, 2147483647, "Seed of the random insertion.");
  r.add("insertion packing", insertion_packing, "-", 0.01, 0.4,
        "Solid fraction of the loose cloud the grains are inserted into before settling.");
  r.add("settle", settle, "Settle under gravity, without shaking, before the run.");
  r.add("settle kinetic energy", settle_energy, "rho_s g d_s^4", 1e-14, 1.0,
        "Settling ends when the kinetic energy per grain falls below this.");
  r.add("settle max time", settle_max_time, "sqrt(d_s/g)", 0.0, 1e6,
        "Settling stops here even if the energy threshold is not reached (with a warning).");
}

double kinetic_energy(const GrainStore& g) {
  double e = 0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double v2 = g.vx[i] * g.vx[i] + g.vy[i] * g.vy[i] + g.vz[i] * g.vz[i];
    const double w2 = g.wx[i] * g.wx[i] + g.wy[i] * g.wy[i] + g.wz[i] * g.wz[i];
    e += 0.5 * g.mass[i] * v2 + 0.5 * w2 / g.inv_inertia[i];
  }
  return e;
}

FillHeight fill_height(const GrainStore& g, const ChannelGeometry& geometry) {
  FillHeight f;
  constexpr double column = 2.0;
  std::unordered_map<long long, double> top;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double t = g.z[i] + g.radius[i];
    f.highest_top = std::max(f.highest_top, t);
    const long long cx = static_cast<long long>(std::floor(g.x[i] / column));
    const long long cy = static_cast<long long>(std::floor(geometry.wrap(g.y[i]) / column));
    auto& v = top[cx * 1000003LL + cy];
    v = std::max(v, t);
  }
  double sum = 0;
  for (auto& kv : top) sum += kv.second;
  f.mean_column = top.empty() ? 0 : sum / top.size();
  return f;
}

void insert_random(DemSystem& system, const SpeciesParameters& sp,
                   const InitialStateParameters& p) {
  const ChannelGeometry& geo = system.geometry();
  Random rng(static_cast<std::uint64_t>(p.seed));
  std::vector<Species> order;
  order.insert(order.end(), sp.small_count, small);
  order.insert(order.end(), sp.big_count, big);
  for (std::size_t k = order.size(); k > 1; --k) std::swap(order[k - 1], order[rng.below(k)]);

  double solid = 0;
  for (auto s : order) solid += sp.mass(s) / (s == small ? 1.0 : sp.density_ratio);
  const double area = geo.area(0, geo.length());
  double top = solid / (p.insertion_packing * area) + sp.size_ratio;
  const double r_max = 0.5 * sp.size_ratio;
  // Hash grid of inserted grains for the overlap test.
  const double cell = 2 * r_max;
  std::unordered_map<long long, std::vector<std::uint32_t>> grid;
  auto key = [&](long long ix, long long iy, long long iz) {
    return (ix * 73856093LL) ^ (iy * 19349663LL) ^ (iz * 83492791LL);
  };
  GrainStore& g = system.grains();
  for (Species s : order) {
    const double r = 0.5 * sp.diameter(s);
    for (int attempt = 0;; ++attempt) {
      if (attempt > 0 && attempt % 2000 == 0) top *= 1.1; // crowded: make the cloud taller
      const double x = rng.uniform(geo.x_min() + r, geo.x_max() - r);
      const double y =
          rng.uniform(geo.periodic() ? 0.0 : r, geo.length() - (geo.periodic() ? 0 : r));
      const double z = rng.uniform(r, top - r);
      if (!geo.contains(x, y) || geo.wall_distance(x, y) < r * 1.001) continue;
      // Periodic channels: test the images too, via wrapped cell indices below.
      const long long ix = std::floor(x / cell), iy = std::floor(y / cell),
                      iz = std::floor(z / cell);
      bool free = true;
      for (long long a = -1; a <= 1 && free; ++a)
        for (long long b = -1; b <= 1 && free; ++b)
          for (long long c = -1; c <= 1 && free; ++c) {
            auto it = grid.find(key(ix + a, iy + b, iz + c));
            if (it == grid.end()) continue;
            for (auto j : it->second) {
              const double dx = x - g.x[j], dy = y - g.y[j], dz = z - g.z[j];
              const double rr = r + g.radius[j];
              if (dx * dx + dy * dy + dz * dz < rr * rr) {
                free = false;
                break;
              }
            }
          }
      if (free && geo.periodic()) {
        // Near the periodic ends compare with all grains' images (rare, so brute force).
        if (y < cell || y > geo.length() - cell)
          for (std::size_t j = 0; j < g.size() && free; ++j) {
            const double dy = std::abs(y - g.y[j]);
            const double dyi = std::min(dy, geo.length() - dy);
            const double dx = x - g.x[j], dz = z - g.z[j], rr = r + g.radius[j];
            if (dx * dx + dyi * dyi + dz * dz < rr * rr) free = false;
          }
      }
      if (!free) continue;
      grid[key(ix, iy, iz)].push_back(static_cast<std::uint32_t>(g.size()));
      g.add(sp, s, x, y, z);
      break;
    }
  }
}

void read_csv_state(DemSystem& system, const SpeciesParameters& sp, const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("initial state/file = " + path + " cannot be opened");
  std::string line;
  int lineno = 0;
  GrainStore& g = system.grains();
  while (std::getline(in, line)) {
    ++lineno;
    if (auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    for (auto& c : line)
      if (c == ',' || c == ';' || c == '\t') c = ' ';
    std::istringstream ls(line);
    double v[7];
    int k = 0;
    while (k < 7 && ls >> v[k]) ++k;
    if (k == 0) {
      if (line.find_first_not_of(" \r") == std::string::npos || lineno == 1) continue; // header
    }
    if (k != 7)
      throw std::invalid_argument("initial state/file = " + path + ": line " +
                                  std::to_string(lineno) +
                                  " does not hold 7 numbers x, y, z, vx, vy, vz, diameter");
    Species s;
    if (std::abs(v[6] - 1.0) < 1e-6)
      s = small;
    else if (std::abs(v[6] - sp.size_ratio) < 1e-6)
      s = big;
    else
      throw std::invalid_argument(
          "initial state/file = " + path + ": line " + std::to_string(lineno) + " has diameter " +
          std::to_string(v[6]) +
          ", expected 1 or grains/size ratio = " + std::to_string(sp.size_ratio));
    g.add(sp, s, v[0], v[1], v[2], v[3], v[4], v[5]);
  }
}

SettleResult settle(DemSystem& system, const InitialStateParameters& p,
                    const std::function<void(double, double)>& progress) {
  SettleResult r;
  const bool drive_was_on = system.drive.on;
  system.drive.on = false;
  const double t0 = system.time;
  const std::size_t n = std::max<std::size_t>(1, system.grains().size());
  // Check often enough to stop promptly, rarely enough to stay off the hot path.
  const int check = std::max(1, static_cast<int>(0.05 / system.dt()));
  for (;;) {
    system.advance(check);
    r.time = system.time - t0;
    r.kinetic_energy_per_grain = kinetic_energy(system.grains()) / n;
    if (progress) progress(r.time, r.kinetic_energy_per_grain);
    if (r.time > 1.0 && r.kinetic_energy_per_grain < p.settle_energy) {
      r.converged = true;
      break;
    }
    if (r.time >= p.settle_max_time) break;
  }
  system.drive.on = drive_was_on;
  return r;
}

} // namespace ratchet::dem
