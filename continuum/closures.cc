// SPDX-License-Identifier: MIT
#include "continuum/closures.h"

#include "coupling/base/input_file.h"
#include "coupling/base/parameter_error.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>

namespace ratchet::continuum {

namespace {
/// The closures a table can hold, in the order of column_names() and kClosureRanges.
constexpr std::size_t kClosureColumns = 17;
/// Indices of K, K_b and K_s in column_names().
constexpr int kEarthPressureColumn = 7, kEarthPressureBigColumn = 15,
              kEarthPressureSmallColumn = 16;
double& closure_field(ClosureValues& v, int column) {
  double* fields[kClosureColumns] = {&v.wall_force_big,
                                     &v.wall_force_small,
                                     &v.mobility_big,
                                     &v.mobility_small,
                                     &v.diffusion_big,
                                     &v.diffusion_small,
                                     &v.pressure_factor,
                                     &v.earth_pressure,
                                     &v.mobility_coupling,
                                     &v.small_overburden_rate,
                                     &v.overburden_reference_thickness,
                                     &v.wall_force_big_slope_thin,
                                     &v.wall_force_big_slope_thick,
                                     &v.wall_force_small_slope_thin,
                                     &v.wall_force_small_slope_thick,
                                     &v.earth_pressure_big,
                                     &v.earth_pressure_small};
  return *fields[column];
}

/// Allowed values of a closure, as constant (parameter) or in a table column.
struct ClosureRange {
  double min, max;
};
/// In the order of column_names(); the parameters in declare() use the same ranges.
constexpr ClosureRange kClosureRanges[] = {
    {-100, 100}, {-100, 100}, {0, 1e6},    {0, 1e6},    {0, 1e6}, {0, 1e6},
    {0, 10},     {1e-6, 100}, {-1, 1},     {-100, 100}, {0, 1e3}, {-100, 100},
    {-100, 100}, {-100, 100}, {-100, 100}, {0, 100},    {0, 100}};
static_assert(sizeof(kClosureRanges) / sizeof(kClosureRanges[0]) == kClosureColumns,
              "one range per closure column");
constexpr ClosureRange kFrequencyRange{0, 1e4}; ///< rpm, as shaking/frequency
constexpr ClosureRange kTaperAngleRange{1, 89}; ///< degrees, as channel/taper angle

/// How much of a value read from the table a message quotes [bytes].
constexpr std::size_t kValueChars = 60;

/// The number a cell holds, finite and within `range`; otherwise `fail` is called with what
/// is wrong, naming the column.
double cell_value(const std::string& cell, const std::string& column, ClosureRange range,
                  const std::function<void(const std::string&)>& fail) {
  const std::string at = "column " + column + ": ";
  if (cell.empty()) fail(at + "the value is empty");
  char* end = nullptr;
  const double v = std::strtod(cell.c_str(), &end);
  if (end != cell.c_str() + cell.size())
    fail(at + "'" + printable_line(cell, kValueChars) + "' is not a number");
  if (!std::isfinite(v)) fail(at + printable_line(cell, kValueChars) + " is not a finite number");
  if (v < range.min || v > range.max)
    fail(at + printable_line(cell, kValueChars) + " is outside the allowed range [" +
         format_number(range.min) + ", " + format_number(range.max) + "]");
  return v;
}
} // namespace

const std::vector<std::string>& ClosureTable::column_names() {
  static const std::vector<std::string> names{"wall_force_big",
                                              "wall_force_small",
                                              "mobility_big",
                                              "mobility_small",
                                              "diffusion_big",
                                              "diffusion_small",
                                              "pressure_factor",
                                              "earth_pressure",
                                              "mobility_coupling",
                                              "small_overburden_rate",
                                              "overburden_reference_thickness",
                                              "wall_force_big_slope_thin",
                                              "wall_force_big_slope_thick",
                                              "wall_force_small_slope_thin",
                                              "wall_force_small_slope_thick",
                                              "earth_pressure_big",
                                              "earth_pressure_small"};
  if (names.size() != kClosureColumns) throw std::logic_error("closure column names");
  return names;
}

double ClosureValues::small_overburden_exponent(double h_big) const {
  return -small_overburden_rate * (std::max(h_big, 0.0) - overburden_reference_thickness);
}

double ClosureValues::small_overburden_factor(double h_big) const {
  if (small_overburden_rate == 0) return 1;
  // Clamped so that phi and 1/sqrt(phi) stay finite however thick the layer.
  return std::exp(std::clamp(small_overburden_exponent(h_big), -kOverburdenExponentLimit,
                             kOverburdenExponentLimit));
}

std::array<double, 2> ClosureValues::push_slopes(double h_big) const {
  if (std::max(h_big, 0.0) < overburden_reference_thickness)
    return {{wall_force_big_slope_thin, wall_force_small_slope_thin}};
  return {{wall_force_big_slope_thick, wall_force_small_slope_thick}};
}

bool ClosureValues::pushes_depend_on_thickness() const {
  return wall_force_big_slope_thin != 0 || wall_force_big_slope_thick != 0 ||
         wall_force_small_slope_thin != 0 || wall_force_small_slope_thick != 0;
}

double* closure_value(ClosureValues& v, const std::string& column) {
  const auto& names = ClosureTable::column_names();
  const auto it = std::find(names.begin(), names.end(), column);
  return it == names.end() ? nullptr : &closure_field(v, static_cast<int>(it - names.begin()));
}

std::array<double, 2> ClosureValues::cross_mobilities(double h_big, double h_small) const {
  const double r = pressure_ratio(), m = mobility_big * mobility_small;
  if (mobility_coupling == 0 || m == 0) return {{0, 0}};
  if (!(r > 0))
    throw std::invalid_argument("mobility coupling = " + format_number(mobility_coupling) +
                                " needs r = kappa_P rho_b/rho_s > 0 (the coupling scales with "
                                "1/sqrt(r))");
  const double total = h_big + h_small;
  if (!(total > 0)) return {{0, 0}};
  return {{2 * mobility_coupling * std::sqrt(m / r) * h_small / total,
           2 * mobility_coupling * std::sqrt(r * m) * h_big / total}};
}

std::array<double, 2> ClosureValues::push_for_free_drift(double c_big, double c_small, double h_big,
                                                         double h_small) const {
  const auto [m_bs, m_sb] = cross_mobilities(h_big, h_small);
  if (m_bs == 0 && m_sb == 0 && mobility_big > 0 && mobility_small > 0)
    return {{c_big / mobility_big, c_small / mobility_small}}; // uncoupled: exactly c_l / m_l
  const double diagonal = mobility_big * mobility_small, det = diagonal - m_bs * m_sb;
  // Relative to the diagonal: |chi| near 1 at nearly equal thicknesses amplifies the push by
  // 1/(1 - chi^2 4 h_b h_s/(h_b + h_s)^2), a million at 1e-6.
  if (!(std::abs(det) > 1e-6 * std::abs(diagonal)))
    throw std::invalid_argument("the mobility matrix is singular or nearly so (a layer is "
                                "immobile, or |mobility coupling| near 1 at nearly equal "
                                "thicknesses): no push gives the free drift");
  return {{(c_big * mobility_small - m_bs * c_small) / det,
           (mobility_big * c_small - m_sb * c_big) / det}};
}

ClosureTable ClosureTable::read_csv(const std::string& path) {
  std::ifstream in = open_input_file("closures/table file = " + printable_line(path, 1000), path);
  return read(in, path);
}

ClosureTable ClosureTable::read_text(const std::string& csv, const std::string& name) {
  std::istringstream in(csv);
  return read(in, name);
}

ClosureTable ClosureTable::read(std::istream& in, const std::string& path) {
  const std::string what = "closures/table file = " + printable_line(path, 1000);
  ClosureTable t;
  t.path_ = path;
  std::string line;
  int number = 0;
  bool header = false;
  auto fail = [&](const std::string& problem) {
    throw std::invalid_argument(what + ", line " + std::to_string(number) + ": " + problem);
  };
  while (std::getline(in, line)) {
    ++number;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
    const auto cells = split_csv(line);
    if (!header) {
      if (cells.empty() || cells[0] != "frequency")
        fail("the first column must be 'frequency', not '" +
             printable_line(cells.empty() ? "" : cells[0], kValueChars) + "'");
      t.has_angles_ = cells.size() > 1 && cells[1] == "taper_angle";
      for (std::size_t c = t.has_angles_ ? 2 : 1; c < cells.size(); ++c) {
        const auto& names = column_names();
        const auto it = std::find(names.begin(), names.end(), cells[c]);
        if (it == names.end())
          fail("unknown column '" + printable_line(cells[c], kValueChars) + "'" +
               (cells[c] == "taper_angle" ? " (taper_angle must be the second column)" : ""));
        const int column = static_cast<int>(it - names.begin());
        if (std::find(t.columns_.begin(), t.columns_.end(), column) != t.columns_.end())
          fail("column '" + cells[c] + "' appears twice");
        t.columns_.push_back(column);
      }
      header = true;
      continue;
    }
    const std::size_t keys = t.has_angles_ ? 2 : 1;
    if (cells.size() != t.columns_.size() + keys)
      fail(std::to_string(cells.size()) + " values, expected " +
           std::to_string(t.columns_.size() + keys));
    std::vector<double> row;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const bool angle = t.has_angles_ && c == 1;
      const std::string name = c == 0  ? "frequency"
                               : angle ? "taper_angle"
                                       : column_names()[t.columns_[c - keys]];
      const ClosureRange range = c == 0  ? kFrequencyRange
                                 : angle ? kTaperAngleRange
                                         : kClosureRanges[t.columns_[c - keys]];
      row.push_back(cell_value(cells[c], name, range, fail));
    }
    const double angle = t.has_angles_ ? row[1] : 0.0;
    if (t.groups_.empty() || angle != t.groups_.back().angle) {
      if (!t.groups_.empty() && angle < t.groups_.back().angle)
        fail("taper_angle must not decrease (rows are grouped by angle)");
      t.groups_.push_back({angle, {}, {}});
    }
    Group& g = t.groups_.back();
    if (!g.rpm.empty() && row[0] <= g.rpm.back())
      fail("frequency must increase strictly" +
           std::string(t.has_angles_ ? " within a taper angle" : ""));
    g.rpm.push_back(row[0]);
    g.rows.emplace_back(row.begin() + static_cast<long>(keys), row.end());
  }
  if (!header) fail("no header row: the file is empty or holds only comments");
  if (t.groups_.empty()) fail("a header but no rows");
  return t;
}

std::vector<double> ClosureTable::at_group(const Group& g, double rpm, double base_k) const {
  if (rpm < g.rpm.front() - 1e-9 || rpm > g.rpm.back() + 1e-9) {
    std::ostringstream m;
    m << "shaking/frequency = " << rpm << " rpm lies outside the closure table " << path_;
    if (has_angles_) m << " at taper angle " << g.angle << " degrees";
    m << " (allowed [" << g.rpm.front() << ", " << g.rpm.back() << "] rpm)";
    throw std::invalid_argument(m.str());
  }
  // A layer's K of 0 means the row's K (its own column, or the constant): as that, not as 0,
  // it is interpolated, so that a row without a layer's K does not drag its neighbours down.
  const auto k_column = std::find(columns_.begin(), columns_.end(), kEarthPressureColumn);
  auto value = [&](std::size_t row, std::size_t c) {
    const double v = g.rows[row][c];
    const bool layer_k =
        columns_[c] == kEarthPressureBigColumn || columns_[c] == kEarthPressureSmallColumn;
    if (!layer_k || v != 0) return v;
    return k_column == columns_.end()
               ? base_k
               : g.rows[row][static_cast<std::size_t>(k_column - columns_.begin())];
  };
  std::vector<double> v(columns_.size());
  if (g.rpm.size() == 1) {
    for (std::size_t c = 0; c < columns_.size(); ++c) v[c] = value(0, c);
    return v;
  }
  std::size_t k = 0;
  while (k + 2 < g.rpm.size() && rpm > g.rpm[k + 1]) ++k;
  const double w = std::clamp((rpm - g.rpm[k]) / (g.rpm[k + 1] - g.rpm[k]), 0.0, 1.0);
  for (std::size_t c = 0; c < columns_.size(); ++c)
    v[c] = value(k, c) + w * (value(k + 1, c) - value(k, c));
  return v;
}

ClosureValues ClosureTable::at(double rpm, double alpha_deg, ClosureValues v) const {
  std::size_t k = 0;
  double w = 0;
  if (has_angles_) {
    const double lo = groups_.front().angle, hi = groups_.back().angle;
    if (alpha_deg < lo - 1e-9 || alpha_deg > hi + 1e-9) {
      std::ostringstream m;
      m << "channel/taper angle = " << alpha_deg << " degrees lies outside the closure table "
        << path_ << " (allowed [" << lo << ", " << hi << "] degrees)";
      throw std::invalid_argument(m.str());
    }
    while (k + 2 < groups_.size() && alpha_deg > groups_[k + 1].angle) ++k;
    if (groups_.size() > 1)
      w = std::clamp((alpha_deg - groups_[k].angle) / (groups_[k + 1].angle - groups_[k].angle),
                     0.0, 1.0);
  }
  // A group of weight 0 is not evaluated: its frequency range does not apply.
  const double base_k = v.earth_pressure;
  const std::vector<double> a =
      w < 1 ? at_group(groups_[k], rpm, base_k) : at_group(groups_[k + 1], rpm, base_k);
  const std::vector<double> b = w > 0 && w < 1 ? at_group(groups_[k + 1], rpm, base_k) : a;
  for (std::size_t c = 0; c < columns_.size(); ++c)
    closure_field(v, columns_[c]) = a[c] + w * (b[c] - a[c]);
  return v;
}

void ClosureParameters::declare(ParameterRegistry& r) {
  RegistrySection s(r, "closures");
  ClosureValues& v = values;
  r.add_choice("source", source, {"constants", "table"},
               "constants: the values below at every frequency; table: the columns of 'table "
               "file' interpolated linearly in N (columns it lacks keep the values below).");
  r.add_text("table file", table_file,
             "CSV closure table for source = table (format: docs/continuum.md); relative to "
             "the case file's folder.");
  r.add("wall force big", v.wall_force_big, "g", kClosureRanges[0].min, kClosureRanges[0].max,
        "f_b: period-averaged axial push of the sidewalls per unit mass of the top layer.");
  r.add("wall force small", v.wall_force_small, "g", kClosureRanges[1].min, kClosureRanges[1].max,
        "f_s: the same for the bottom layer.");
  r.add("mobility big", v.mobility_big, "sqrt(d_s/g)", kClosureRanges[2].min, kClosureRanges[2].max,
        "m_b: layer velocity per unit net axial force per unit mass, top layer.");
  r.add("mobility small", v.mobility_small, "sqrt(d_s/g)", kClosureRanges[3].min,
        kClosureRanges[3].max, "m_s: the same, bottom layer.");
  r.add("diffusion big", v.diffusion_big, "d_s sqrt(g d_s)", kClosureRanges[4].min,
        kClosureRanges[4].max, "D_b: remixing diffusivity of the top layer.");
  r.add("diffusion small", v.diffusion_small, "d_s sqrt(g d_s)", kClosureRanges[5].min,
        kClosureRanges[5].max, "D_s: remixing diffusivity of the bottom layer.");
  r.add("pressure factor", v.pressure_factor, "-", kClosureRanges[6].min, kClosureRanges[6].max,
        "kappa_P: interfacial pressure P = kappa_P rho_b g h_b (1 = lithostatic). With "
        "grains/density ratio it must give r = kappa_P rho_b/rho_s <= 1 (r > 1 is ill-posed).");
  r.add("earth pressure", v.earth_pressure, "-", kClosureRanges[7].min, kClosureRanges[7].max,
        "K: ratio of axial to vertical normal stress in the layers.");
  r.add("earth pressure big", v.earth_pressure_big, "-", kClosureRanges[15].min,
        kClosureRanges[15].max,
        "K_b: the top layer's own K, used with model/earth pressure = per layer; 0: K. The "
        "pile's head pushes layer l by K_l g dH/dy and the bottom layer also by the interface "
        "traction, which needs K_s >= K_b; with K_b != K_s the model is no longer a gradient "
        "flow.");
  r.add("earth pressure small", v.earth_pressure_small, "-", kClosureRanges[16].min,
        kClosureRanges[16].max,
        "K_s: the bottom layer's own K, used with model/earth pressure = per layer; 0: K.");
  r.add("mobility coupling", v.mobility_coupling, "-", kClosureRanges[8].min, kClosureRanges[8].max,
        "chi: cross-coupling of the layers' mobilities. The big layer drifts by m_bs = 2 chi "
        "sqrt(m_b m_s / r) h_s/(h_b + h_s) per unit force per mass on the small one, the small "
        "by m_sb = 2 chi sqrt(r m_b m_s) h_b/(h_b + h_s) per force on the big one (Onsager-"
        "symmetric; with model/remixing = through the coupling a gradient flow for |chi| <= 1). "
        "0: independent layers. Needs r > 0.");
  r.add("small overburden rate", v.small_overburden_rate, "1/d_s", kClosureRanges[9].min,
        kClosureRanges[9].max,
        "beta: the bottom layer's mobility and remixing are m_s exp(-beta (h_b - h_ref)) and "
        "D_s exp(-beta (h_b - h_ref)) under a top layer h_b thick (the cross mobilities scale "
        "with sqrt of it, so a gradient flow stays one for any beta). 0: independent of h_b.");
  r.add("overburden reference thickness", v.overburden_reference_thickness, "d_s",
        kClosureRanges[10].min, kClosureRanges[10].max,
        "h_ref: the top layer's thickness at which mobility small, diffusion small and the "
        "wall forces hold (the calibration cell's h_b): the overburden rate and the push "
        "slopes refer to it.");
  const char* push_slope_help =
      "The push of a layer depends on the top layer's thickness: f_l + slope (h_b - h_ref), "
      "with the slope below h_ref where h_b < h_ref and the one above where h_b > h_ref (wall "
      "force big/small hold at h_ref). A push that depends on h_b has no potential: with a "
      "slope != 0 the model is no longer a gradient flow. 0: independent of h_b.";
  r.add("wall force big slope thin", v.wall_force_big_slope_thin, "g/d_s", kClosureRanges[11].min,
        kClosureRanges[11].max, std::string("d f_b/d h_b below h_ref. ") + push_slope_help);
  r.add("wall force big slope thick", v.wall_force_big_slope_thick, "g/d_s", kClosureRanges[12].min,
        kClosureRanges[12].max, "d f_b/d h_b above h_ref.");
  r.add("wall force small slope thin", v.wall_force_small_slope_thin, "g/d_s",
        kClosureRanges[13].min, kClosureRanges[13].max, "d f_s/d h_b below h_ref.");
  r.add("wall force small slope thick", v.wall_force_small_slope_thick, "g/d_s",
        kClosureRanges[14].min, kClosureRanges[14].max, "d f_s/d h_b above h_ref.");
  r.add("threshold big", threshold_big_rpm, "rpm", 0, 1000,
        "Fluidisation threshold of the top layer: below it the layer does not move.");
  r.add("threshold small", threshold_small_rpm, "rpm", 0, 1000,
        "Fluidisation threshold of the bottom layer.");
}

void ClosureParameters::load(const std::string& base_dir) {
  table_.clear();
  if (source != "table") return;
  if (table_file.empty())
    throw std::invalid_argument("closures/table file is empty but closures/source = table");
  std::filesystem::path p(table_file);
  if (p.is_relative() && !base_dir.empty()) p = std::filesystem::path(base_dir) / p;
  table_.push_back(ClosureTable::read_csv(p.string()));
}

bool ClosureTable::has_column(const std::string& name) const {
  const auto& names = column_names();
  for (int c : columns_)
    if (names[static_cast<std::size_t>(c)] == name) return true;
  return false;
}

void ClosureParameters::use_table(ClosureTable t) {
  source = "table";
  table_.assign(1, std::move(t));
}

ClosureValues ClosureParameters::at_frequency(double rpm) const {
  ClosureValues v = table_.empty() ? values : table_.front().at(rpm, taper_angle_deg, values);
  if (v.pressure_ratio() > 1.0) {
    std::ostringstream m;
    m << "closures/pressure factor x grains/density ratio = " << v.pressure_ratio() << " at " << rpm
      << " rpm (r = kappa_P rho_b/rho_s): allowed range [0, 1]; the two-layer model is "
      << "ill-posed for r > 1";
    throw std::invalid_argument(m.str());
  }
  if (v.pressure_ratio() < 0 || v.mobility_big < 0 || v.mobility_small < 0 || v.diffusion_big < 0 ||
      v.diffusion_small < 0 || v.earth_pressure <= 0)
    throw std::invalid_argument("closures at " + std::to_string(rpm) +
                                " rpm: mobilities, diffusivities and kappa_P must be >= 0 and "
                                "K > 0 (check the closure table)");
  if (v.mobility_coupling != 0 && !(v.pressure_ratio() > 0))
    throw std::invalid_argument("closures/mobility coupling = " +
                                format_number(v.mobility_coupling) + " at " + std::to_string(rpm) +
                                " rpm needs r = kappa_P rho_b/rho_s > 0 (the coupling scales "
                                "with 1/sqrt(r)); allowed with r = 0: only 0");
  if (rpm < threshold_big_rpm) v.mobility_big = v.diffusion_big = 0;
  if (rpm < threshold_small_rpm) v.mobility_small = v.diffusion_small = 0;
  return v;
}

} // namespace ratchet::continuum
