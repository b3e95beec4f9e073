// SPDX-License-Identifier: MIT
#include "coupling/calibration/calibration_point.h"

#include "coupling/base/parameter_error.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace ratchet {

namespace {
std::string number(double v, int digits = 17) {
  char text[40];
  std::snprintf(text, sizeof text, "%.*g", digits, v);
  return text;
}
} // namespace

std::string CalibrationPoint::label() const {
  char text[128];
  std::snprintf(text, sizeof text, "N = %g rpm, F_b = %+g, F_s = %+g%s", rpm, force_big,
                force_small, overburden() ? (", big fill x" + number(big_fill, 3)).c_str() : "");
  return text;
}

std::vector<CalibrationPoint> design_points(double rpm, const std::vector<double>& magnitudes,
                                            const std::vector<double>& other_fills) {
  std::vector<CalibrationPoint> points{{rpm, 0, 0}};
  for (int layer = 0; layer < 2; ++layer)
    for (double a : magnitudes)
      for (double sign : {1.0, -1.0})
        points.push_back(layer == 0 ? CalibrationPoint{rpm, sign * a, 0}
                                    : CalibrationPoint{rpm, 0, sign * a});
  for (double fill : other_fills)
    if (fill > 0 && !magnitudes.empty()) {
      const double a = *std::max_element(magnitudes.begin(), magnitudes.end());
      for (double force : {0.0, a, -a}) points.push_back({rpm, 0, force, fill});
    }
  return points;
}

namespace {

const std::string& value_of(const ParameterValues& v, const std::string& name) {
  const auto it = v.find(name);
  if (it == v.end()) throw std::logic_error("calibration: the scene has no parameter " + name);
  return it->second;
}

/// The grain count of a cell of `cell` sections cut from `sections`, times `fill`, rounded.
std::string scaled_count(const std::string& count, int cell, int sections, double fill = 1) {
  return std::to_string(std::lround(std::stod(count) * fill * cell / sections));
}

} // namespace

std::vector<std::string> point_overrides(const ParameterValues& scene,
                                         const CalibrationParameters& c, const CalibrationPoint& p,
                                         double cycles) {
  if (!value_of(scene, "channel/sidewall file").empty())
    throw ParameterError("channel/sidewall file = " + value_of(scene, "channel/sidewall file") +
                         ": a calibration cuts its periodic cell from whole sections of a "
                         "regular or staggered channel (allowed: empty)");
  const int sections = std::stoi(value_of(scene, "channel/sections"));
  std::vector<std::string> o;
  for (const auto& [name, value] : scene)
    if (name.rfind("calibration/", 0) != 0) o.push_back(name + "=" + value);
  auto set = [&](const std::string& name, const std::string& value) {
    o.push_back(name + "=" + value);
  };
  set("channel/periodic", "true");
  set("channel/sections", std::to_string(c.sections));
  set("grains/small count",
      scaled_count(value_of(scene, "grains/small count"), c.sections, sections));
  set("grains/big count",
      scaled_count(value_of(scene, "grains/big count"), c.sections, sections, p.big_fill));
  set("initial state/source", "layered");
  set("initial state/settle", "true");
  set("shaking/frequency", number(p.rpm));
  set("shaking/big axial body force", number(p.force_big));
  set("shaking/small axial body force", number(p.force_small));
  set("contact/normal stiffness", number(c.normal_stiffness));
  set("integration/steps per collision", std::to_string(c.steps_per_collision));
  set("diagnostics/segregation", "false");
  set("diagnostics/layerwise", "false");
  set("diagnostics/energy", "false");
  set("diagnostics/pressure", "true");
  set("diagnostics/transport", "true");
  set("diagnostics/average from cycle", number(c.transient_cycles));
  set("diagnostics/average to cycle", "-1");
  set("run/cycles", number(cycles));
  // Checkpoints every 2 cycles: an extension or a killed run loses at most that much.
  set("run/checkpoint interval", "2");
  set("run/snapshot interval", number(1e6));
  set("output/snapshots", "false");
  return o;
}

const std::vector<std::string>& earth_pressure_columns() {
  static const std::vector<std::string> c{"earth_pressure", "earth_pressure_small",
                                          "earth_pressure_big"};
  return c;
}

std::vector<std::string> measured_columns(int sections) {
  std::vector<std::string> c{
      "time",          "cycle",           "axial_shift_big", "axial_shift_small",
      "axial_msd_big", "axial_msd_small", "wall_push_big",   "wall_push_small"};
  for (int s = 0; s < sections; ++s) c.push_back("pressure_section_" + std::to_string(s));
  return c;
}

PointMeasurement measure_point(const dem::TimeSeries& series, int sections, double from_cycle,
                               double to_cycle, double block_cycles) {
  auto column = [&](const std::string& name) {
    const int c = series.column(name);
    if (c < 0) throw std::invalid_argument("calibration run: the series has no column " + name);
    std::vector<double> v;
    for (const auto& row : series.rows) v.push_back(row[static_cast<std::size_t>(c)]);
    return v;
  };
  const auto cycle = column("cycle"), time = column("time");
  if (cycle.size() < 2 || !(cycle.back() > cycle.front()))
    throw std::invalid_argument("calibration run: the series holds no shaking");
  // Rates per cycle to rates per unit time: the period in sqrt(d_s / g).
  const double period = (time.back() - time.front()) / (cycle.back() - cycle.front());
  // The last sample may fall a round-off short of the run's last cycle.
  const double last = std::min(to_cycle, cycle.back());
  const int blocks =
      std::max(2, static_cast<int>(std::floor((last - from_cycle) / block_cycles + 1e-3)));
  const double to =
      std::min(last, from_cycle + blocks * std::min(block_cycles, (last - from_cycle) / 2));
  PointMeasurement m;
  m.from_cycle = from_cycle;
  m.to_cycle = to;
  auto rate = [&](const std::string& name, double scale) {
    Estimate e = block_rate(cycle, column(name), from_cycle, to, blocks);
    e.value *= scale / period, e.error *= scale / period;
    return e;
  };
  auto mean = [&](const std::string& name) {
    return block_mean(cycle, column(name), from_cycle, to, blocks);
  };
  m.drift_big = rate("axial_shift_big", 1);
  m.drift_small = rate("axial_shift_small", 1);
  m.diffusion_big = rate("axial_msd_big", 0.5);
  m.diffusion_small = rate("axial_msd_small", 0.5);
  m.push_big = mean("wall_push_big");
  m.push_small = mean("wall_push_small");
  // The sections of a periodic cell are alike: the pressure is their mean, block by block.
  std::vector<double> p(cycle.size(), 0.0);
  for (int s = 0; s < sections; ++s) {
    const auto ps = column("pressure_section_" + std::to_string(s));
    for (std::size_t k = 0; k < p.size(); ++k) p[k] += ps[k] / sections;
  }
  m.pressure = block_mean(cycle, p, from_cycle, to, blocks);
  if (series.column("earth_pressure") >= 0) {
    m.earth_pressure = mean("earth_pressure");
    m.earth_pressure_small = mean("earth_pressure_small");
    m.earth_pressure_big = mean("earth_pressure_big");
  }
  return m;
}

} // namespace ratchet
