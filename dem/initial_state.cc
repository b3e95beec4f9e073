// SPDX-License-Identifier: MIT
#include "dem/initial_state.h"

#include "coupling/base/input_file.h"
#include "coupling/base/parameter_error.h"
#include "dem/random.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

namespace ratchet::dem {

void InitialStateParameters::declare(ParameterRegistry& r) {
  RegistrySection s(r, "initial state");
  r.add_choice("source", source, {"random", "layered", "csv", "hdf5"},
               "random: mixed grains inserted without overlap from 'seed'; layered: the same, "
               "small grains in the lower part of the cloud and big ones above it (the state "
               "the rapid vertical sorting produces, the start of a calibration run); csv: "
               "lines x, y, z, "
               "vx, vy, vz, diameter; hdf5: a Ratchet particle snapshot "
               "(particles/particles_NNNNN.h5, or any HDF5 file with /position, /velocity and "
               "/radius). checkpoint.bin is not HDF5: continue a run from it with --resume. A "
               "state file must hold grains/small count small and grains/big count big grains "
               "and is checked before the run (see overlap tolerance).");
  r.add_text("file", file,
             "State file for source = csv or hdf5, relative to the working directory.");
  r.add("seed", seed, "-", 0, 2147483647, "Seed of the random insertion.");
  r.add("insertion packing", insertion_packing, "-", 0.01, 0.4,
        "Solid fraction of the loose cloud the grains are inserted into before settling.");
  r.add("settle", settle, "Settle under gravity, without shaking, before the run.");
  r.add("settle kinetic energy", settle_energy, "rho_s g d_s^4", 1e-14, 1.0,
        "Settling ends when the kinetic energy per grain falls below this.");
  r.add("settle max time", settle_max_time, "sqrt(d_s/g)", 0.0, 1e6,
        "Settling stops here even if the energy threshold is not reached (with a warning).");
  // The engine's own beds lie far below 0.05: settled at k_n = 1e6 a bed ten grains deep
  // overlaps by about its weight over k_n, 1e-5 d; shaken, contacts peak at 4.6e-4 d_s per unit
  // speed at k_n = 1e6 (k_n^-1/2, docs/benchmarks.md), 0.16 % d at the drive speed A omega =
  // 3.47, 1.6 % at k_n = 1e4. A file in the wrong length unit or with repeated rows overlaps by
  // tens of percent.
  r.add("overlap tolerance", overlap_tolerance, "-", 0.0, 1.0,
        "Largest overlap in a state file (source = csv or hdf5): between two grains, over their "
        "mean diameter, and into a wall or the floor, over the grain's diameter. Settled and "
        "shaken beds of this engine stay below 0.02 for normal stiffness >= 1e4; raise it for "
        "softer contacts.");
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
  const bool layered = p.source == "layered";
  if (!layered)
    for (std::size_t k = order.size(); k > 1; --k) std::swap(order[k - 1], order[rng.below(k)]);

  double solid = 0, solid_small = 0;
  for (auto s : order) solid += sp.mass(s) / (s == small ? 1.0 : sp.density_ratio);
  solid_small = sp.small_count * sp.mass(small);
  const double area = geo.area(0, geo.length());
  double top = solid / (p.insertion_packing * area) + sp.size_ratio;
  // Layered: the small grains fill the cloud up to their share of its height, the big ones
  // start there (both bounds grow together when the cloud is crowded).
  double interface = layered ? solid_small / (p.insertion_packing * area) + 1.0 : 0.0;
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
      if (attempt > 0 && attempt % 2000 == 0) top *= 1.1, interface *= 1.1; // crowded: taller
      const double x = rng.uniform(geo.x_min() + r, geo.x_max() - r);
      const double y =
          rng.uniform(geo.periodic() ? 0.0 : r, geo.length() - (geo.periodic() ? 0 : r));
      const double z_low = layered && s == big ? interface + r : r;
      const double z_high = layered && s == small ? interface - r : top - r;
      const double z = rng.uniform(z_low, std::max(z_low, z_high));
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

namespace {

constexpr const char* kCsvColumns[7] = {"x", "y", "z", "vx", "vy", "vz", "diameter"};

/// The fields of a CSV line: split at commas (semicolons count as commas) if it has any, else at
/// white space; fields are trimmed. An empty line gives none.
std::vector<std::string> csv_fields(std::string line) {
  std::replace(line.begin(), line.end(), ';', ',');
  if (line.find(',') == std::string::npos) return input_text::words(line);
  std::vector<std::string> fields;
  std::stringstream ss(line);
  std::string field;
  while (std::getline(ss, field, ',')) {
    const auto a = field.find_first_not_of(" \t\r\v\f");
    const auto b = field.find_last_not_of(" \t\r\v\f");
    fields.push_back(a == std::string::npos ? "" : field.substr(a, b - a + 1));
  }
  if (!line.empty() && line.back() == ',') fields.emplace_back(); // getline drops the last one
  return fields;
}

/// The species a diameter stands for: 1 or the size ratio, within 1e-6, so that a diameter
/// written with seven significant digits is still recognised.
std::optional<Species> species_of_diameter(double d, const SpeciesParameters& sp) {
  if (std::abs(d - 1.0) < 1e-6) return small;
  if (std::abs(d - sp.size_ratio) < 1e-6) return big;
  return std::nullopt;
}

} // namespace

void check_species_distinguishable(const SpeciesParameters& sp, const std::string& file) {
  // Diameters match a species within 1e-6, so the two windows meet below 2e-6.
  if (sp.big_count > 0 && std::abs(sp.size_ratio - 1.0) < 2e-6)
    throw std::invalid_argument(
        "grains/size ratio = " + format_number(sp.size_ratio) +
        ": small and big grains have the same diameter, and the state file " +
        printable_line(file, 1000) +
        " tells them apart only by diameter (allowed with initial state/source = csv or hdf5: "
        "a size ratio other than 1, or grains/big count = 0)");
}

std::vector<int> read_csv_grains(GrainStore& g, const SpeciesParameters& sp,
                                 const std::string& path) {
  check_species_distinguishable(sp, path);
  const StateOrigin origin{path, {}};
  std::ifstream in = open_input_file(origin.what(), path);
  std::vector<int> lines;
  std::string line;
  int lineno = 0;
  bool header_allowed = true; // until the first line that is neither empty nor a comment
  while (std::getline(in, line)) {
    ++lineno;
    if (auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    const std::vector<std::string> fields = csv_fields(line);
    if (fields.empty()) continue;
    const bool header = header_allowed && !input_text::parse_number(fields[0]);
    header_allowed = false;
    if (header) continue;
    auto at = [&] { return origin.what() + ", line " + std::to_string(lineno) + ": "; };
    if (fields.size() != 7)
      throw std::invalid_argument(at() + "'" + printable_line(line, input_text::value_chars) +
                                  "' holds " + std::to_string(fields.size()) +
                                  " values; expected 7: x, y, z, vx, vy, vz, diameter");
    double v[7];
    for (int k = 0; k < 7; ++k) {
      const auto number = input_text::parse_number(fields[k]);
      if (!number)
        throw std::invalid_argument(at() + "column " + kCsvColumns[k] + " = '" +
                                    printable_line(fields[k], input_text::value_chars) +
                                    "' is not a number");
      if (!std::isfinite(*number))
        throw std::invalid_argument(at() + "column " + kCsvColumns[k] + " = " +
                                    printable_line(fields[k], input_text::value_chars) +
                                    " is not a finite number");
      v[k] = *number;
    }
    const std::optional<Species> s = species_of_diameter(v[6], sp);
    if (!s)
      throw std::invalid_argument(
          at() + "diameter " + printable_line(fields[6], input_text::value_chars) +
          " is neither 1 (small) nor grains/size ratio = " + format_number(sp.size_ratio) +
          " (big)");
    g.add(sp, *s, v[0], v[1], v[2], v[3], v[4], v[5]);
    lines.push_back(lineno);
  }
  if (lines.empty())
    throw std::invalid_argument(origin.what() +
                                " holds no grains (only empty lines, comments or a header)");
  return lines;
}

void read_csv_state(DemSystem& system, const SpeciesParameters& sp, const std::string& path) {
  read_csv_grains(system.grains(), sp, path);
}

std::string StateOrigin::what() const {
  return "initial state/file = " + printable_line(file, 1000);
}

std::string StateOrigin::grain(std::size_t i) const {
  if (i < lines.size()) return "line " + std::to_string(lines[i]);
  return "grain " + std::to_string(i) + " (row " + std::to_string(i) + " of /position)";
}

void check_grain_counts(const GrainStore& g, const SpeciesParameters& sp,
                        const StateOrigin& origin) {
  const std::size_t n_s = g.count(small), n_b = g.count(big);
  if (n_s == static_cast<std::size_t>(sp.small_count) &&
      n_b == static_cast<std::size_t>(sp.big_count))
    return;
  throw std::invalid_argument(
      origin.what() + " holds " + std::to_string(n_s) + " small and " + std::to_string(n_b) +
      " big grains, but grains/small count = " + std::to_string(sp.small_count) +
      " and grains/big count = " + std::to_string(sp.big_count) +
      " (the counts must match the file: --set \"grains/small count=" + std::to_string(n_s) +
      "\" --set \"grains/big count=" + std::to_string(n_b) + "\")");
}

namespace {

std::string point(double x, double y, double z) {
  return "(" + format_number(x) + ", " + format_number(y) + ", " + format_number(z) + ")";
}

/// One grain against the channel: finite, centre over the footprint and below the wall top,
/// into no wall and not into the floor by more than `tolerance` x its diameter.
void check_grain_placement(const GrainStore& g, std::size_t i, const ChannelGeometry& geometry,
                           const StateOrigin& origin, double tolerance) {
  const double x = g.x[i], y = g.y[i], z = g.z[i], r = g.radius[i];
  // Built only for a message: the check runs for every grain.
  auto at = [&] { return origin.what() + ", " + origin.grain(i) + ": "; };
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z) || !std::isfinite(g.vx[i]) ||
      !std::isfinite(g.vy[i]) || !std::isfinite(g.vz[i]))
    throw std::invalid_argument(at() + "the position " + point(x, y, z) + " or the velocity " +
                                point(g.vx[i], g.vy[i], g.vz[i]) + " is not finite");
  if (!geometry.contains(x, y)) {
    const bool beyond_ends = !geometry.periodic() && (y < 0 || y > geometry.length());
    throw std::invalid_argument(
        at() + "the grain centre " + point(x, y, z) + " lies outside the channel footprint (" +
        (beyond_ends ? "allowed y in [0, L_t = " + format_number(geometry.length()) + "]"
                     : "at this y the sidewalls are at x = " + format_number(geometry.left_x(y)) +
                           " and " + format_number(geometry.right_x(y))) +
        ")");
  }
  const double allowed = tolerance * 2 * r;
  const double into_wall = r - geometry.wall_distance(x, y);
  if (into_wall > allowed)
    throw std::invalid_argument(
        at() + "the grain at " + point(x, y, z) + " reaches " + format_number(into_wall) +
        " d_s into a wall (allowed: initial state/overlap tolerance x d = " +
        format_number(allowed) + ")");
  if (r - z > allowed)
    throw std::invalid_argument(at() + "the grain at " + point(x, y, z) + " reaches " +
                                format_number(r - z) +
                                " d_s into the floor z = 0 (allowed: initial state/overlap "
                                "tolerance x d = " +
                                format_number(allowed) + ")");
  if (z > geometry.wall_height())
    throw std::invalid_argument(at() + "the grain centre " + point(x, y, z) +
                                " lies above the walls (channel/wall height = " +
                                format_number(geometry.wall_height()) + "), where none holds it");
}

/// Centres closer than this are one grain written twice [d_s]: far below any real spacing.
constexpr double kCoincident = 1e-6;

/// The message for a pair of grains that coincide or overlap beyond the tolerance.
[[noreturn]] void throw_pair_error(const GrainStore& g, std::size_t i, std::size_t j,
                                   double distance, const StateOrigin& origin, double tolerance) {
  const std::string pair =
      origin.what() + ", " + origin.grain(i) + " and " + origin.grain(j) + ": ";
  if (distance < kCoincident)
    throw std::invalid_argument(pair + "two grains at one place " + point(g.x[i], g.y[i], g.z[i]) +
                                " (a repeated row?)");
  const double mean_diameter = g.radius[i] + g.radius[j];
  throw std::invalid_argument(
      pair + "the grains at " + point(g.x[i], g.y[i], g.z[i]) + " and " +
      point(g.x[j], g.y[j], g.z[j]) + " overlap by " +
      format_number((mean_diameter - distance) / mean_diameter) +
      " of their mean diameter (allowed: initial state/overlap tolerance = " +
      format_number(tolerance) + ")");
}

/// Every pair of grains closer than their radii sum, by a cell grid of cells one largest
/// diameter wide (the channel frame is periodic in y for periodic channels).
void check_pair_overlaps(const GrainStore& g, const ChannelGeometry& geometry,
                         const StateOrigin& origin, double tolerance) {
  const std::size_t n = g.size();
  const double cell = 2 * *std::max_element(g.radius.begin(), g.radius.end());
  const double length = geometry.length();
  const bool periodic = geometry.periodic();
  // Periodic: a whole number of cells along y, each at least `cell` long, so that the images
  // across the seam fall into the neighbouring cells.
  const long long ny = periodic ? std::max(1LL, static_cast<long long>(length / cell)) : 0;
  const double cell_y = periodic ? length / static_cast<double>(ny) : cell;
  // Placement is checked: x, y and z lie within the channel box, so the indices are small.
  auto cell_of = [&](std::size_t i) {
    const long long ix = static_cast<long long>(std::floor((g.x[i] - geometry.x_min()) / cell));
    long long iy = static_cast<long long>(std::floor(geometry.wrap(g.y[i]) / cell_y));
    if (periodic) iy = std::min(iy, ny - 1);
    const long long iz = static_cast<long long>(std::floor(g.z[i] / cell)) + 1; // z > -r
    return std::array<long long, 3>{ix, iy, iz};
  };
  auto key = [](long long ix, long long iy, long long iz) {
    return (static_cast<std::uint64_t>(ix) << 42) ^ (static_cast<std::uint64_t>(iy) << 21) ^
           static_cast<std::uint64_t>(iz);
  };
  std::vector<std::array<long long, 3>> cells(n);
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> grid;
  grid.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    cells[i] = cell_of(i);
    grid[key(cells[i][0], cells[i][1], cells[i][2])].push_back(static_cast<std::uint32_t>(i));
  }
  for (std::size_t i = 0; i < n; ++i) {
    // The neighbouring rows along y, wrapped and each once in a periodic channel.
    std::array<long long, 3> ys{cells[i][1] - 1, cells[i][1], cells[i][1] + 1};
    std::size_t rows = 3;
    if (periodic) {
      for (auto& iy : ys) iy = ((iy % ny) + ny) % ny;
      std::sort(ys.begin(), ys.end());
      rows = static_cast<std::size_t>(std::unique(ys.begin(), ys.end()) - ys.begin());
    }
    for (long long ix = cells[i][0] - 1; ix <= cells[i][0] + 1; ++ix)
      for (std::size_t row = 0; row < rows; ++row)
        for (long long iz = cells[i][2] - 1; iz <= cells[i][2] + 1; ++iz) {
          const auto it = grid.find(key(ix, ys[row], iz));
          if (it == grid.end()) continue;
          for (std::uint32_t j : it->second) {
            if (j <= i) continue;
            double dy = g.y[i] - g.y[j];
            if (periodic) dy -= length * std::round(dy / length);
            const double dx = g.x[i] - g.x[j], dz = g.z[i] - g.z[j];
            const double distance = std::sqrt(dx * dx + dy * dy + dz * dz);
            const double mean_diameter = g.radius[i] + g.radius[j];
            const double overlap = mean_diameter - distance;
            if (distance < kCoincident || overlap > tolerance * mean_diameter)
              throw_pair_error(g, i, j, distance, origin, tolerance);
          }
        }
  }
}

} // namespace

void check_bed(const GrainStore& g, const ChannelGeometry& geometry, const StateOrigin& origin,
               double overlap_tolerance) {
  if (g.size() == 0) throw std::invalid_argument(origin.what() + " holds no grains");
  for (std::size_t i = 0; i < g.size(); ++i)
    check_grain_placement(g, i, geometry, origin, overlap_tolerance);
  check_pair_overlaps(g, geometry, origin, overlap_tolerance);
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
