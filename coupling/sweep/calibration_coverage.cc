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
    if (!fs::is_regular_file(table))
      throw ParameterError("closure table " + table + " does not exist or is not a file");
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
  // A staggered channel without offset is the regular one.
  auto layout = [](const dem::ChannelParameters& c) {
    return c.layout == "staggered" && c.offset == 0 ? std::string("regular") : c.layout;
  };
  if (layout(ca) != layout(cb))
    return "channel/layout is " + layout(ca) + " here, " + layout(cb) + " in the calibration";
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

std::vector<std::string> scene_settings(const Experiment& e) {
  auto n = [](double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.12g", v);
    return std::string(text);
  };
  const dem::ChannelParameters& c = e.channel;
  std::vector<std::string> s{"channel/length unit=d_s",
                             "channel/layout=" + c.layout,
                             "channel/taper angle=" + n(c.taper_angle_deg),
                             "channel/offset=" + n(c.offset),
                             "channel/sections=" + std::to_string(c.sections),
                             "channel/section length=" + n(c.section_length),
                             "channel/lower width=" + n(c.lower_width),
                             "channel/wall height=" + n(c.wall_height),
                             "grains/size ratio=" + n(e.grains.size_ratio),
                             "grains/density ratio=" + n(e.grains.density_ratio),
                             "grains/small count=" + std::to_string(e.grains.small_count),
                             "grains/big count=" + std::to_string(e.grains.big_count),
                             "shaking/amplitude=" + n(e.shaking.amplitude),
                             "shaking/small grain diameter=" + n(e.shaking.small_diameter_mm),
                             "shaking/small axial body force=" + n(e.shaking.small_axial_force),
                             "shaking/big axial body force=" + n(e.shaking.big_axial_force)};
  if (c.layout == "polyline file") s.push_back("channel/sidewall file=" + c.sidewall_file);
  return s;
}

std::vector<CalibrationFamily> calibration_families(const std::vector<CalibratedScene>& scenes,
                                                    const SmoothingParameters& smoothing,
                                                    const std::vector<double>& frequencies) {
  std::vector<CalibrationFamily> families;
  std::vector<std::vector<std::size_t>> members;
  for (std::size_t k = 0; k < scenes.size(); ++k) {
    std::size_t f = 0;
    while (f < families.size() &&
           !scene_difference(scenes[k].experiment, families[f].scene).empty())
      ++f;
    if (f == families.size())
      families.push_back({scenes[k].experiment, {}, {}, {}, {}, {}, {}}), members.emplace_back();
    members[f].push_back(k);
  }
  for (std::size_t f = 0; f < families.size(); ++f) {
    CalibrationFamily& family = families[f];
    // Every row of every table, keyed (angle, N): tables at one angle add frequencies.
    struct Row {
      double angle, rpm;
      std::vector<double> values, errors; // errors: only when smoothing
      std::size_t table;
    };
    std::vector<ClosureRows> read, read_errors;
    for (std::size_t k : members[f]) {
      const std::string& path = scenes[k].table_path;
      try {
        read.push_back(read_closure_rows(path));
      } catch (const std::invalid_argument& e) {
        throw ParameterError(std::string(e.what()) +
                             " ('ratchet sweep' reads the per-angle tables of 'ratchet "
                             "calibrate', not a merged one)");
      }
      if (!smoothing.on()) continue;
      const fs::path errors = fs::path(path).parent_path() / "calibration.csv";
      if (!fs::is_regular_file(errors))
        throw ParameterError("design sweep/smoothing = " + smoothing.mode +
                             " weighs each closure by its errors, but closure table " + path +
                             " has no calibration.csv beside it (allowed: none)");
      try {
        read_errors.push_back(read_closure_errors(errors.string(), read.back()));
      } catch (const std::invalid_argument& e) {
        throw ParameterError(std::string(e.what()) + " (design sweep/smoothing = " +
                             smoothing.mode + " needs each table's errors; allowed: none)");
      }
    }
    // The closures every table of the family has; one that some lack is dropped (the model
    // then uses its closures/ constant), so that all angles use the same closures.
    std::vector<std::string> columns;
    for (const std::string& c : read.front().columns) {
      const bool everywhere = std::all_of(read.begin(), read.end(), [&](const ClosureRows& t) {
        return std::find(t.columns.begin(), t.columns.end(), c) != t.columns.end();
      });
      (everywhere ? columns : family.dropped_columns).push_back(c);
    }
    for (const ClosureRows& t : read)
      for (const std::string& c : t.columns)
        if (std::find(columns.begin(), columns.end(), c) == columns.end() &&
            std::find(family.dropped_columns.begin(), family.dropped_columns.end(), c) ==
                family.dropped_columns.end())
          family.dropped_columns.push_back(c);
    std::vector<Row> rows;
    for (std::size_t i = 0; i < read.size(); ++i) {
      const CalibratedScene& s = scenes[members[f][i]];
      const ClosureRows& t = read[i];
      std::vector<std::size_t> index;
      for (const std::string& c : columns)
        index.push_back(static_cast<std::size_t>(std::find(t.columns.begin(), t.columns.end(), c) -
                                                 t.columns.begin()));
      const double angle = s.experiment.channel.taper_angle_deg;
      for (std::size_t r = 0; r < t.rpm.size(); ++r) {
        std::vector<double> values, errors;
        for (std::size_t c : index) values.push_back(t.values[r][c]);
        if (smoothing.on())
          for (std::size_t c : index) errors.push_back(read_errors[i].values[r][c]);
        rows.push_back({angle, t.rpm[r], values, errors, family.tables.size()});
      }
      family.tables.push_back(s.table_path);
      if (std::none_of(family.taper_angles.begin(), family.taper_angles.end(),
                       [&](double a) { return same(a, angle); }))
        family.taper_angles.push_back(angle);
    }
    std::sort(family.taper_angles.begin(), family.taper_angles.end());
    std::stable_sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) {
      return a.angle != b.angle ? a.angle < b.angle : a.rpm < b.rpm;
    });
    for (std::size_t r = 1; r < rows.size(); ++r)
      if (same(rows[r].angle, rows[r - 1].angle) && same(rows[r].rpm, rows[r - 1].rpm))
        throw ParameterError("closure tables " + family.tables[rows[r - 1].table] + " and " +
                             family.tables[rows[r].table] +
                             " both hold the same scene at taper angle " +
                             format_number(rows[r].angle) + " degrees and " +
                             format_number(rows[r].rpm) + " rpm: give one of them");
    // Smoothed in N at each angle, over the frequencies of all its tables, as predict smooths
    // one table: a design at a calibrated angle gets predict's closures.
    if (smoothing.on()) {
      std::vector<Row> smoothed_rows;
      for (std::size_t begin = 0; begin < rows.size();) {
        std::size_t end = begin;
        while (end < rows.size() && same(rows[end].angle, rows[begin].angle)) ++end;
        ClosureRows values{columns, {}, {}}, errors{columns, {}, {}};
        for (std::size_t r = begin; r < end; ++r) {
          values.rpm.push_back(rows[r].rpm), values.values.push_back(rows[r].values);
          errors.rpm.push_back(rows[r].rpm), errors.values.push_back(rows[r].errors);
        }
        family.smoothing.push_back({rows[begin].angle, {}});
        try {
          values = smooth_in_frequency(values, errors, smoothing.degree,
                                       family.scene.grains.density_ratio,
                                       &family.smoothing.back().closures, frequencies);
        } catch (const std::invalid_argument& e) { // angles equal within 1e-9, unsorted N
          throw ParameterError("the tables of " + family.tables.front() +
                               "'s scene at taper angle " + format_number(rows[begin].angle) +
                               " degrees: " + e.what() +
                               " (design sweep/smoothing = " + smoothing.mode + ")");
        }
        for (std::size_t r = 0; r < values.rpm.size(); ++r)
          smoothed_rows.push_back({rows[begin].angle, values.rpm[r], values.values[r], {}, 0});
        begin = end;
      }
      rows = smoothed_rows;
    }
    std::ostringstream csv;
    csv << "frequency,taper_angle";
    for (const auto& c : columns) csv << "," << c;
    csv << "\n";
    char text[64];
    for (std::size_t r = 0; r < rows.size(); ++r) {
      std::snprintf(text, sizeof text, "%.17g,%.17g", rows[r].rpm, rows[r].angle);
      csv << text;
      for (double v : rows[r].values) {
        std::snprintf(text, sizeof text, ",%.17g", v);
        csv << text;
      }
      csv << "\n";
    }
    family.merged_csv = csv.str();
    std::string name = family.tables.front();
    if (family.tables.size() > 1)
      name += " and " + std::to_string(family.tables.size() - 1) + " more of its scene";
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
