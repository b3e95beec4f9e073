// SPDX-License-Identifier: MIT
#include "coupling/jobs/calibrate_report.h"

#include "coupling/base/csv_cells.h"
#include "coupling/io/hdf5_output.h"
#include "coupling/io/json.h"
#include "coupling/version.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>

namespace ratchet {

namespace {

std::string number(double v) {
  return csv_number(v, 10);
}

/// The pushes' slopes in h_b: closures.csv's column, the cell and its estimate.
struct PushSlope {
  std::string column;
  ThicknessCell FrequencyClosures::*cell;
  Estimate ThicknessCell::*estimate;
};
const std::vector<PushSlope>& push_slopes() {
  static const std::vector<PushSlope> slopes{
      {"wall_force_big_slope_thin", &FrequencyClosures::thin_cell, &ThicknessCell::slope_big},
      {"wall_force_small_slope_thin", &FrequencyClosures::thin_cell, &ThicknessCell::slope_small},
      {"wall_force_big_slope_thick", &FrequencyClosures::thick_cell, &ThicknessCell::slope_big},
      {"wall_force_small_slope_thick", &FrequencyClosures::thick_cell,
       &ThicknessCell::slope_small}};
  return slopes;
}

/// The columns of calibration.csv / calibration.h5 after `frequency`.
struct Column {
  std::string name;
  std::function<double(const FrequencyClosures&)> value;
};

std::vector<Column> closure_columns() {
  std::vector<Column> c;
  auto estimate = [&](const std::string& name, Estimate FrequencyClosures::*e) {
    c.push_back({name, [e](const FrequencyClosures& f) { return (f.*e).value; }});
    c.push_back({name + "_error", [e](const FrequencyClosures& f) { return (f.*e).error; }});
  };
  estimate("wall_force_big", &FrequencyClosures::wall_force_big);
  estimate("wall_force_small", &FrequencyClosures::wall_force_small);
  estimate("mobility_big", &FrequencyClosures::mobility_big);
  estimate("mobility_small", &FrequencyClosures::mobility_small);
  estimate("diffusion_big", &FrequencyClosures::diffusion_big);
  estimate("diffusion_small", &FrequencyClosures::diffusion_small);
  estimate("pressure_factor", &FrequencyClosures::pressure_factor);
  estimate("mobility_coupling", &FrequencyClosures::mobility_coupling);
  estimate("cross_big_small", &FrequencyClosures::cross_big_small);
  estimate("cross_small_big", &FrequencyClosures::cross_small_big);
  estimate("reciprocity", &FrequencyClosures::reciprocity);
  estimate("matrix_push_big", &FrequencyClosures::matrix_push_big);
  estimate("matrix_push_small", &FrequencyClosures::matrix_push_small);
  estimate("diagonal_push_big", &FrequencyClosures::diagonal_push_big);
  estimate("diagonal_push_small", &FrequencyClosures::diagonal_push_small);
  estimate("earth_pressure", &FrequencyClosures::earth_pressure);
  estimate("earth_pressure_small", &FrequencyClosures::earth_pressure_small);
  estimate("earth_pressure_big", &FrequencyClosures::earth_pressure_big);
  estimate("free_drift_big", &FrequencyClosures::free_drift_big);
  estimate("free_drift_small", &FrequencyClosures::free_drift_small);
  estimate("push_big", &FrequencyClosures::push_big);
  estimate("push_small", &FrequencyClosures::push_small);
  estimate("pressure", &FrequencyClosures::pressure);
  estimate("overburden_mobility_small", &FrequencyClosures::overburden_mobility_small);
  estimate("overburden_diffusion_small", &FrequencyClosures::overburden_diffusion_small);
  estimate("small_overburden_rate", &FrequencyClosures::small_overburden_rate);
  estimate("overburden_remixing_ratio", &FrequencyClosures::overburden_remixing_ratio);
  estimate("overburden_free_drift_small", &FrequencyClosures::overburden_free_drift_small);
  estimate("overburden_diagonal_push_small", &FrequencyClosures::overburden_diagonal_push_small);
  c.push_back({"overburden_big_thickness",
               [](const FrequencyClosures& f) { return f.overburden_big_thickness; }});
  // A ThicknessCell's estimate, as value and _error columns.
  auto nested = [&](const std::string& name, ThicknessCell FrequencyClosures::*t,
                    Estimate ThicknessCell::*e) {
    c.push_back({name, [t, e](const FrequencyClosures& f) { return (f.*t.*e).value; }});
    c.push_back({name + "_error", [t, e](const FrequencyClosures& f) { return (f.*t.*e).error; }});
  };
  for (const auto& [prefix, t] : {std::pair{"thin_cell_", &FrequencyClosures::thin_cell},
                                  std::pair{"thick_cell_", &FrequencyClosures::thick_cell}}) {
    const std::string p = prefix;
    c.push_back({p + "big_thickness",
                 [t = t](const FrequencyClosures& f) { return (f.*t).big_thickness; }});
    nested(p + "mobility_small", t, &ThicknessCell::mobility_small);
    nested(p + "free_drift_big", t, &ThicknessCell::free_drift_big);
    nested(p + "free_drift_small", t, &ThicknessCell::free_drift_small);
    nested(p + "wall_force_big", t, &ThicknessCell::wall_force_big);
    nested(p + "wall_force_small", t, &ThicknessCell::wall_force_small);
  }
  // The slopes under the names of closures.csv's columns (predict reads their errors here).
  for (const auto& slope : push_slopes()) nested(slope.column, slope.cell, slope.estimate);
  c.push_back({"linearity_big", [](const FrequencyClosures& f) { return f.linearity_big; }});
  c.push_back({"linearity_small", [](const FrequencyClosures& f) { return f.linearity_small; }});
  c.push_back({"cell_big_thickness", [](const FrequencyClosures& f) { return f.big_thickness; }});
  c.push_back(
      {"cell_small_thickness", [](const FrequencyClosures& f) { return f.small_thickness; }});
  c.push_back({"runs", [](const FrequencyClosures& f) { return double(f.runs); }});
  c.push_back({"window_cycles", [](const FrequencyClosures& f) { return f.window_cycles; }});
  c.push_back(
      {"worst_relative_error", [](const FrequencyClosures& f) { return f.worst_relative_error; }});
  c.push_back({"converged", [](const FrequencyClosures& f) { return f.converged ? 1.0 : 0.0; }});
  return c;
}

/// The table the continuum reads. Mobility and remixing cannot be negative: a negative value
/// (a layer that does not move, m ~ 0 within the noise) is written as 0, with a warning when it
/// is negative by more than two standard errors. kappa_P is capped at rho_s / rho_b, the
/// two-layer model's limit r = kappa_P rho_b / rho_s <= 1 (beyond it the model is ill-posed),
/// with a warning when the measurement exceeds it by more than two standard errors: the
/// interface is then not sharp (small grains above big ones load it), which the model does not
/// describe. A closure the fit could not determine is an error.
std::string closures_csv(const CalibrationReport& r, std::vector<std::string>& warnings) {
  double density_ratio = 1;
  if (const auto it = r.scene.find("grains/density ratio"); it != r.scene.end())
    density_ratio = std::stod(it->second);
  std::ostringstream s;
  s << "# Closures from 'ratchet calibrate' (Ratchet " << kVersion << ") of "
    << (r.case_file.empty() ? "the default case" : r.case_file)
    << ". Standard errors, cross-coupling and runs: calibration.csv.\n";
  // K (the bed's and each layer's) only where every frequency measured it (runs made before
  // the stress diagnostic: the model's constant K applies).
  const bool with_k = std::all_of(r.closures.begin(), r.closures.end(), [](const auto& f) {
    return std::isfinite(f.earth_pressure.value);
  });
  const bool with_layer_k =
      with_k && std::all_of(r.closures.begin(), r.closures.end(), [](const auto& f) {
        return std::isfinite(f.earth_pressure_big.value) &&
               std::isfinite(f.earth_pressure_small.value);
      });
  // The overburden rate where every frequency has its cell (calibration/overburden fill).
  const bool with_overburden =
      !r.closures.empty() && std::all_of(r.closures.begin(), r.closures.end(), [](const auto& f) {
        return std::isfinite(f.overburden_big_thickness);
      });
  // The push slopes where every frequency has that cell (calibration/thin fill, overburden
  // fill); they refer to h_ref, the scene cell's h_b, as the overburden rate does.
  auto every = [&](ThicknessCell FrequencyClosures::*t) {
    return !r.closures.empty() &&
           std::all_of(r.closures.begin(), r.closures.end(),
                       [t](const auto& f) { return std::isfinite((f.*t).big_thickness); });
  };
  const bool with_thin = every(&FrequencyClosures::thin_cell);
  std::vector<PushSlope> slopes;
  for (const PushSlope& slope : push_slopes())
    if (every(slope.cell)) slopes.push_back(slope);
  s << "frequency,wall_force_big,wall_force_small,mobility_big,mobility_small,diffusion_big,"
       "diffusion_small,pressure_factor,mobility_coupling"
    << (with_k ? ",earth_pressure" : "")
    << (with_layer_k ? ",earth_pressure_big,earth_pressure_small" : "")
    << (with_overburden ? ",small_overburden_rate" : "")
    << (with_overburden || with_thin ? ",overburden_reference_thickness" : "");
  for (const auto& slope : slopes) s << "," << slope.column;
  s << "\n";
  for (const auto& f : r.closures) {
    std::vector<std::pair<const char*, const Estimate*>> closures = {
        {"wall_force_big", &f.wall_force_big},   {"wall_force_small", &f.wall_force_small},
        {"mobility_big", &f.mobility_big},       {"mobility_small", &f.mobility_small},
        {"diffusion_big", &f.diffusion_big},     {"diffusion_small", &f.diffusion_small},
        {"pressure_factor", &f.pressure_factor}, {"mobility_coupling", &f.mobility_coupling}};
    if (with_k) closures.push_back({"earth_pressure", &f.earth_pressure});
    if (with_layer_k) {
      closures.push_back({"earth_pressure_big", &f.earth_pressure_big});
      closures.push_back({"earth_pressure_small", &f.earth_pressure_small});
    }
    s << number(f.rpm);
    for (const auto& [name, e] : closures) {
      if (!std::isfinite(e->value))
        throw std::runtime_error("calibration at " + number(f.rpm) + " rpm: " + name +
                                 " is undefined (see runs.csv)");
      double v = e->value;
      const std::string n = name;
      if (n == "mobility_coupling" && std::abs(v) > 1) {
        if (std::abs(v) - 2 * e->error > 1)
          warnings.push_back("mobility_coupling = " + number(v) + " +- " + number(e->error) +
                             " at " + number(f.rpm) +
                             " rpm lies beyond the gradient-flow limit |chi| <= 1; written as " +
                             "the limit");
        v = std::clamp(v, -1.0, 1.0);
      }
      if (n.rfind("wall_force", 0) != 0 && n != "mobility_coupling" && v < 0) {
        if (v + 2 * e->error < 0)
          warnings.push_back(n + " = " + number(v) + " +- " + number(e->error) + " at " +
                             number(f.rpm) + " rpm is negative beyond its noise; written as 0");
        v = 0;
      }
      if (n == "pressure_factor" && v > 1 / density_ratio) {
        if (v - 2 * e->error > 1 / density_ratio)
          warnings.push_back("pressure_factor = " + number(v) + " +- " + number(e->error) + " at " +
                             number(f.rpm) + " rpm exceeds the model's limit rho_s/rho_b = " +
                             number(1 / density_ratio) +
                             " (the interface is not sharp); written as the limit");
        v = 1 / density_ratio;
      }
      s << "," << number(v);
    }
    if (with_overburden) {
      // Undetermined where the small layer hardly moves in one of the cells (m_s within two
      // errors of 0); there the model keeps m_s independent of the overburden.
      double rate = f.small_overburden_rate.value;
      if (!std::isfinite(rate)) {
        warnings.push_back("small_overburden_rate at " + number(f.rpm) +
                           " rpm is undetermined (m_s = " + number(f.mobility_small.value) +
                           " +- " + number(f.mobility_small.error) + " at the scene's fill, " +
                           number(f.overburden_mobility_small.value) + " +- " +
                           number(f.overburden_mobility_small.error) +
                           " under the overburden: not both above twice their errors); written "
                           "as 0");
        rate = 0;
      }
      if (std::abs(rate) > 100) { // the table's range (continuum/closures.cc)
        warnings.push_back("small_overburden_rate = " + number(rate) + " at " + number(f.rpm) +
                           " rpm lies outside [-100, 100] /d_s; written as " + "the limit");
        rate = std::clamp(rate, -100.0, 100.0);
      }
      s << "," << number(rate);
    }
    if (with_overburden || with_thin) s << "," << number(f.big_thickness);
    for (const auto& [name, cell, member] : slopes) {
      // Undetermined where the small layer hardly moves in the other cell (m_s' within two
      // errors of 0) or the matrix is singular; there the push keeps its scene value.
      double slope = (f.*cell.*member).value;
      if (!std::isfinite(slope)) {
        warnings.push_back(name + " at " + number(f.rpm) +
                           " rpm is undetermined (a layer that does not move in the scene's "
                           "or the other cell); written as 0");
        slope = 0;
      }
      if (std::abs(slope) > 100) { // the table's range (continuum/closures.cc)
        warnings.push_back(name + " = " + number(slope) + " at " + number(f.rpm) +
                           " rpm lies outside [-100, 100] g/d_s; written as the limit");
        slope = std::clamp(slope, -100.0, 100.0);
      }
      s << "," << number(slope);
    }
    s << "\n";
  }
  return s.str();
}

std::string calibration_csv(const CalibrationReport& r) {
  const auto columns = closure_columns();
  std::ostringstream s;
  s << "frequency";
  for (const auto& c : columns) s << "," << c.name;
  s << "\n";
  for (const auto& f : r.closures) {
    s << number(f.rpm);
    for (const auto& c : columns) s << "," << number(c.value(f));
    s << "\n";
  }
  return s.str();
}

std::string runs_csv(const CalibrationReport& r) {
  std::ostringstream s;
  s << "frequency,force_big,force_small,big_fill,drift_big,drift_big_error,drift_small,"
       "drift_small_error,diffusion_big,diffusion_big_error,diffusion_small,"
       "diffusion_small_error,push_big,push_big_error,push_small,push_small_error,pressure,"
       "pressure_error,from_cycle,to_cycle,source,key,seconds,cost,warnings,within_sections\n";
  for (const auto& run : r.runs) {
    const auto& m = run.measured;
    s << number(run.point.rpm) << "," << number(run.point.force_big) << ","
      << number(run.point.force_small) << "," << number(run.point.big_fill);
    for (const Estimate* e : {&m.drift_big, &m.drift_small, &m.diffusion_big, &m.diffusion_small,
                              &m.push_big, &m.push_small, &m.pressure})
      s << "," << number(e->value) << "," << number(e->error);
    s << "," << number(m.from_cycle) << "," << number(m.to_cycle) << "," << run.source << ","
      << run.key << "," << number(run.seconds) << "," << number(run.cost) << ","
      << run.warnings.size() << "," << number(run.within_sections) << "\n";
  }
  return s.str();
}

std::string list_text(const std::vector<double>& v) {
  std::string s;
  for (double x : v) s += (s.empty() ? "" : ", ") + number(x);
  return s;
}

} // namespace

std::size_t CalibrationReport::converged_count() const {
  return static_cast<std::size_t>(
      std::count_if(closures.begin(), closures.end(), [](const auto& f) { return f.converged; }));
}

double fluidised_from_rpm(const std::vector<FrequencyClosures>& closures, bool big) {
  double from = NAN;
  for (auto it = closures.rbegin(); it != closures.rend(); ++it) {
    const Estimate& m = big ? it->mobility_big : it->mobility_small;
    if (!(m.value - 2 * m.error > 0)) break;
    from = it->rpm;
  }
  return from;
}

void write_calibration_report(OutputFolder& out, const CalibrationReport& r,
                              std::vector<std::string>& warnings) {
  out.write("closures.csv", closures_csv(r, warnings));
  out.write("calibration.csv", calibration_csv(r));
  out.write("runs.csv", runs_csv(r));

  dem::TimeSeries table;
  table.columns = {"frequency"};
  const auto columns = closure_columns();
  for (const auto& c : columns) table.columns.push_back(c.name);
  for (const auto& f : r.closures) {
    std::vector<double> row{f.rpm};
    for (const auto& c : columns) row.push_back(c.value(f));
    table.rows.push_back(row);
  }
  std::string scene, keys;
  for (const auto& [name, value] : r.scene) scene += name + " = " + value + "\n";
  for (const auto& run : r.runs) keys += run.key + "\n";
  const auto& c = r.calibration;
  io::write_table_h5(out.file("calibration.h5").string(),
                     {{"ratchet_version", kVersion},
                      {"case_file", r.case_file.empty() ? "(default case)" : r.case_file},
                      {"parameters", scene},
                      {"body_forces", list_text(c.body_forces)},
                      {"overburden_fill", number(c.overburden_fill)},
                      {"thin_fill", number(c.thin_fill)},
                      {"run_keys", keys},
                      {"cache_directory", c.cache_directory},
                      {"wall_seconds", number(r.wall_seconds)}},
                     table);

  io::Json j;
  j["status"] = "completed";
  j["ratchet_version"] = kVersion;
  j["case_file"] = r.case_file;
  j["frequencies"] = c.frequencies;
  j["body_forces"] = c.body_forces;
  j["overburden_fill"] = c.overburden_fill;
  j["thin_fill"] = c.thin_fill;
  j["target_relative_error"] = c.target_relative_error;
  j["converged"] = r.converged_count();
  io::Json per = io::Json::array();
  for (const auto& f : r.closures)
    per.push_back({{"frequency", f.rpm},
                   {"converged", f.converged},
                   {"window_cycles", f.window_cycles},
                   {"worst_closure", f.worst_closure},
                   {"worst_relative_error", f.worst_relative_error}});
  j["per_frequency"] = per;
  auto threshold = [](double v) { return std::isfinite(v) ? io::Json(v) : io::Json(nullptr); };
  j["fluidised_from_rpm"] = {{"big", threshold(fluidised_from_rpm(r.closures, true))},
                             {"small", threshold(fluidised_from_rpm(r.closures, false))}};
  std::map<std::string, int> sources;
  double run_seconds = 0, run_cost = 0;
  for (const auto& run : r.runs)
    ++sources[run.source], run_seconds += run.seconds, run_cost += run.cost;
  j["runs"] = {{"total", r.runs.size()},
               {"ran", sources["ran"]},
               {"extended", sources["extended"]},
               {"cached", sources["cached"]}};
  io::Json run_warnings = io::Json::array();
  for (const auto& run : r.runs)
    for (const auto& w : run.warnings) run_warnings.push_back(run.point.label() + ": " + w);
  for (const auto& w : warnings) run_warnings.push_back(w);
  j["warnings"] = run_warnings;
  j["ranks"] = r.ranks;
  j["wall_seconds"] = {{"total", r.wall_seconds}, {"runs", run_seconds}, {"run_cost", run_cost}};
  j["files"] = {"closures.csv", "calibration.csv", "runs.csv", "calibration.h5"};
  out.write("summary.json", j.dump(2) + "\n");
}

} // namespace ratchet
