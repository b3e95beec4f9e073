// SPDX-License-Identifier: MIT
#include "coupling/sweep/calibration_coverage.h"

#include "coupling/base/parameter_error.h"
#include "coupling/calibration/calibration_parameters.h"
#include "coupling/dem_case.h"
#include "coupling/io/parameter_file.h"
#include "coupling/prediction/prediction.h"
#include "coupling/sweep/design_space.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numeric>
#include <sstream>

namespace ratchet {

namespace fs = std::filesystem;

std::vector<CalibratedScene> read_calibrated_scenes(const std::vector<std::string>& tables) {
  std::vector<CalibratedScene> scenes;
  for (const std::string& table : tables) {
    const fs::path prm = fs::path(table).parent_path() / "parameters.prm";
    if (!fs::is_regular_file(prm))
      throw ParameterError("closure table " + table +
                           " has no parameters.prm beside it: the "
                           "sweep cannot tell which scene it was calibrated for (use the "
                           "folder 'ratchet calibrate' wrote)");
    io::ParameterFile file;
    DemCase scene;
    CalibrationParameters calibration;
    scene.declare(file);
    calibration.declare(file);
    try {
      file.parse_file(prm.string());
    } catch (const std::exception& e) {
      throw ParameterError("the calibration's parameters " + prm.string() +
                           " cannot be read: " + e.what());
    }
    scene.experiment.convert_to_internal_units();
    scenes.push_back({table, scene.experiment});
  }
  return scenes;
}

namespace {

bool same(double a, double b) {
  return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(a));
}

std::string differs(const std::string& name, double here, double there) {
  return name + " is " + format_number(here) + " here, " + format_number(there) +
         " in the calibration";
}

} // namespace

std::string scene_difference(const Experiment& a, const Experiment& b) {
  const dem::ChannelParameters &ca = a.channel, &cb = b.channel;
  if (ca.layout != cb.layout)
    return "channel/layout is " + ca.layout + " here, " + cb.layout + " in the calibration";
  const std::pair<const char*, std::pair<double, double>> numbers[] = {
      {"channel/offset",
       {ca.layout == "staggered" ? ca.offset : 0, cb.layout == "staggered" ? cb.offset : 0}},
      {"channel/section length", {ca.section_length, cb.section_length}},
      {"channel/lower width", {ca.lower_width, cb.lower_width}},
      {"channel/wall height", {ca.wall_height, cb.wall_height}},
      {"grains/size ratio", {a.grains.size_ratio, b.grains.size_ratio}},
      {"grains/density ratio", {a.grains.density_ratio, b.grains.density_ratio}},
      {"shaking/amplitude", {a.shaking.amplitude, b.shaking.amplitude}},
      {"shaking/small grain diameter", {a.shaking.small_diameter_mm, b.shaking.small_diameter_mm}},
      {"shaking/small axial body force",
       {a.shaking.small_axial_force, b.shaking.small_axial_force}},
      {"shaking/big axial body force", {a.shaking.big_axial_force, b.shaking.big_axial_force}}};
  for (const auto& [name, v] : numbers)
    if (!same(v.first, v.second)) return differs(name, v.first, v.second);
  if (ca.layout == "polyline file" && ca.sidewall_file != cb.sidewall_file)
    return "channel/sidewall file is " + ca.sidewall_file + " here, " + cb.sidewall_file +
           " in the calibration";
  // Grains per base area: equal within the rounding of both counts to whole grains.
  const double area_a = base_area(ca), area_b = base_area(cb);
  const std::pair<const char*, std::pair<int, int>> counts[] = {
      {"small", {a.grains.small_count, b.grains.small_count}},
      {"big", {a.grains.big_count, b.grains.big_count}}};
  for (const auto& [species, n] : counts) {
    const double da = n.first / area_a, db = n.second / area_b;
    const double rounding = 0.5 / std::max(n.first, 1) + 0.5 / std::max(n.second, 1);
    if (std::abs(da - db) > rounding * std::max(da, db) + 1e-12) {
      char text[200];
      std::snprintf(text, sizeof text,
                    "%s grains per base area are %.4g /d_s^2 here, %.4g in the calibration "
                    "(fill %.3g of it)",
                    species, da, db, db > 0 ? da / db : NAN);
      return text;
    }
  }
  return "";
}

std::vector<CalibrationFamily> calibration_families(const std::vector<CalibratedScene>& scenes) {
  std::vector<CalibrationFamily> families;
  std::vector<std::vector<std::size_t>> members;
  for (std::size_t k = 0; k < scenes.size(); ++k) {
    std::size_t f = 0;
    while (f < families.size() &&
           !scene_difference(scenes[k].experiment, families[f].scene).empty())
      ++f;
    if (f == families.size())
      families.push_back({scenes[k].experiment, {}, {}, {}, {}}), members.emplace_back();
    members[f].push_back(k);
  }
  for (std::size_t f = 0; f < families.size(); ++f) {
    std::vector<std::size_t>& m = members[f];
    auto angle = [&](std::size_t k) { return scenes[k].experiment.channel.taper_angle_deg; };
    std::stable_sort(m.begin(), m.end(), [&](auto i, auto j) { return angle(i) < angle(j); });
    CalibrationFamily& family = families[f];
    std::ostringstream csv;
    std::vector<std::string> columns;
    for (std::size_t i = 0; i < m.size(); ++i) {
      const CalibratedScene& s = scenes[m[i]];
      if (i > 0 && same(angle(m[i]), angle(m[i - 1])))
        throw ParameterError("closure tables " + scenes[m[i - 1]].table_path + " and " +
                             s.table_path +
                             " were calibrated for the same scene and taper "
                             "angle (" +
                             format_number(angle(m[i])) + " degrees): give one");
      ClosureRows rows;
      try {
        rows = read_closure_rows(s.table_path);
      } catch (const std::invalid_argument& e) {
        throw ParameterError(e.what());
      }
      if (i == 0) {
        columns = rows.columns;
        csv << "frequency,taper_angle";
        for (const auto& c : columns) csv << "," << c;
        csv << "\n";
      } else if (rows.columns != columns) {
        throw ParameterError("closure tables " + family.tables.front() + " and " + s.table_path +
                             " have different columns: tables interpolated in the taper angle "
                             "need the same closures (calibrate both with one Ratchet version)");
      }
      char text[64];
      for (std::size_t r = 0; r < rows.rpm.size(); ++r) {
        std::snprintf(text, sizeof text, "%.17g,%.17g", rows.rpm[r], angle(m[i]));
        csv << text;
        for (double v : rows.values[r]) {
          std::snprintf(text, sizeof text, ",%.17g", v);
          csv << text;
        }
        csv << "\n";
      }
      family.tables.push_back(s.table_path);
      family.taper_angles.push_back(angle(m[i]));
    }
    family.merged_csv = csv.str();
    std::string name = family.tables.front();
    if (family.tables.size() > 1)
      name += " and " + std::to_string(family.tables.size() - 1) + " more (by taper angle)";
    try {
      family.table = continuum::ClosureTable::read_text(family.merged_csv, name);
    } catch (const std::invalid_argument& e) {
      throw ParameterError(e.what());
    }
  }
  return families;
}

Coverage coverage(const std::vector<CalibrationFamily>& families, const Experiment& design,
                  double rpm) {
  std::string nearest;
  for (std::size_t f = 0; f < families.size(); ++f) {
    const std::string difference = scene_difference(design, families[f].scene);
    if (!difference.empty()) {
      if (nearest.empty()) nearest = difference;
      continue;
    }
    try {
      families[f].table.at(rpm, design.channel.taper_angle_deg, {});
      return {static_cast<int>(f), ""};
    } catch (const std::invalid_argument& e) {
      return {-1, e.what()};
    }
  }
  return {-1, "no calibration of this scene: " + nearest};
}

} // namespace ratchet
