// SPDX-License-Identifier: MIT
#pragma once
// Closures of the two-layer model: what a DEM calibration supplies, as constants or as a table
// in the shaking frequency N. b = big grains (top layer), s = small grains (bottom layer).
// Nondimensional in d_s, rho_s, g.

#include "coupling/base/parameter_registry.h"

#include <array>
#include <istream>
#include <string>
#include <vector>

namespace ratchet::continuum {

struct ClosureValues {
  double wall_force_big = 0, wall_force_small = 0; ///< f_b, f_s: axial push per unit mass [g]
  double mobility_big = 0, mobility_small = 0; ///< m_b, m_s: velocity per force/mass [sqrt(d_s/g)]
  double diffusion_big = 0, diffusion_small = 0; ///< D_b, D_s: remixing [d_s sqrt(g d_s)]
  double pressure_factor = 1;                    ///< kappa_P: P = kappa_P rho_b g h_b [-]
  double earth_pressure = 1;                     ///< K [-]
  /// K_b, K_s: a layer's own ratio of axial to vertical stress, where the layers' differ
  /// (the calibration measures both); 0: K. With K_b != K_s the pile's head pushes the layers
  /// unequally, sigma_yy jumps at the interface (TwoLayerModel's interface traction, which
  /// needs K_s >= K_b) and the flow is no longer a gradient flow.
  double earth_pressure_big = 0, earth_pressure_small = 0;
  double big_earth_pressure() const {
    return earth_pressure_big > 0 ? earth_pressure_big : earth_pressure;
  }
  double small_earth_pressure() const {
    return earth_pressure_small > 0 ? earth_pressure_small : earth_pressure;
  }
  bool earth_pressures_differ() const { return big_earth_pressure() != small_earth_pressure(); }
  /// chi in [-1, 1]: how strongly a force on one layer moves the other (the mobility matrix's
  /// off-diagonal, relative to the largest a gradient flow allows) [-].
  double mobility_coupling = 0;
  /// beta: the bottom layer's mobility and remixing fall with the big layer over it as
  /// exp(-beta (h_b - h_ref)) [1/d_s]; 0: independent of it.
  double small_overburden_rate = 0;
  double overburden_reference_thickness = 0; ///< h_ref: the h_b at which m_s, D_s hold [d_s]
  /// d f_l / d h_b below and above h_ref [g/d_s]: layer l's push under (or in) a big layer
  /// h_b thick is f_l + slope (h_b - h_ref), the slope below h_ref for h_b < h_ref, the one
  /// above for h_b > h_ref; 0: independent of h_b. A push that depends on the thickness has no
  /// potential: with a slope != 0 the flow is no longer a gradient flow (docs/continuum.md).
  double wall_force_big_slope_thin = 0, wall_force_big_slope_thick = 0;
  double wall_force_small_slope_thin = 0, wall_force_small_slope_thick = 0;
  double density_ratio = 1; ///< rho_b / rho_s of the layers [-]: the mixture's, set by the case
  /// r = kappa_P rho_b / rho_s: the weight of the top layer felt by the bottom one.
  double pressure_ratio() const { return pressure_factor * density_ratio; }
  /// exp(-beta (max(h_b, 0) - h_ref)): the factor on m_s and D_s under a big layer h_b thick
  /// (1 for beta = 0). D_s/m_s, the remixing potential's weight, does not change with it.
  double small_overburden_factor(double h_big) const;
  /// -beta (max(h_b, 0) - h_ref): ln of that factor before its clamp.
  double small_overburden_exponent(double h_big) const;
  /// {d f_b / d h_b, d f_s / d h_b} where the big layer is h_b thick: the slopes of h_b's side
  /// of h_ref (h_b < 0 taken as 0), so that f_l(h_b) = f_l + slope_l (max(h_b, 0) - h_ref).
  std::array<double, 2> push_slopes(double h_big) const;
  bool pushes_depend_on_thickness() const;
  /// |ln factor| at most this, so that the factor and 1/sqrt of it stay finite.
  static constexpr double kOverburdenExponentLimit = 600;

  /// The model's cross mobilities per unit mass at thicknesses h_b, h_s (what the periodic
  /// calibration cell measures): {m_bs, m_sb}, the drift of the big layer per force per mass
  /// on the small one and the other way round,
  ///   m_bs = 2 chi sqrt(m_b m_s / r) h_s / (h_b + h_s),  m_sb = 2 chi sqrt(r m_b m_s) h_b / (h_b +
  ///   h_s).
  /// Onsager-symmetric (r h_b m_bs = h_s m_sb), and the matrix [[r h_b m_b, r h_b m_bs],
  /// [h_s m_sb, h_s m_s]] stays positive semi-definite for every h when |chi| <= 1 (the
  /// harmonic mean 2 h_b h_s / (h_b + h_s) never exceeds sqrt(h_b h_s)). Zero when a layer is
  /// immobile. With m_s as tabulated: the matrix at h_b = h_ref, the calibration cell's (the
  /// model multiplies m_s by small_overburden_factor(h_b), the cross terms by its square root).
  std::array<double, 2> cross_mobilities(double h_big, double h_small) const;
  /// The wall forces {f_b, f_s} that give the free drifts {c_b, c_s} with the model's mobility
  /// matrix at thicknesses h_b, h_s: [[m_b, m_bs], [m_sb, m_s]] f = c. Throws
  /// std::invalid_argument when the matrix is singular.
  std::array<double, 2> push_for_free_drift(double c_big, double c_small, double h_big,
                                            double h_small) const;
};

/// The field of `v` a closure-table column names (ClosureTable::column_names()); nullptr for
/// another name.
double* closure_value(ClosureValues& v, const std::string& column);

/// Closures tabulated against N, and optionally the taper angle alpha (the contract with the
/// coupling part; format in docs/continuum.md): a CSV file with a header row naming the
/// columns. Column `frequency` [rpm] is required and comes first; an optional `taper_angle`
/// [degrees] may come second; any of the columns in `column_names()` follow. Rows are grouped
/// by taper angle (increasing), and within a group N increases strictly. Interpolation is
/// linear in N within a group, then linear in alpha between the two groups around it; outside
/// the table it is an error. Without `taper_angle` the table holds for every channel.
class ClosureTable {
public:
  /// Throws std::invalid_argument naming the file, the line and what is wrong.
  static ClosureTable read_csv(const std::string& path);
  /// The same from text: `name` stands for the file in messages.
  static ClosureTable read_text(const std::string& csv, const std::string& name);
  /// `base` with every tabulated closure replaced by its value at `rpm` and taper angle
  /// `alpha_deg` (ignored by a table without angles).
  ClosureValues at(double rpm, double alpha_deg, ClosureValues base) const;
  bool has_angles() const { return has_angles_; }
  /// Whether the table has the column `name` (one of column_names()).
  bool has_column(const std::string& name) const;
  static const std::vector<std::string>& column_names();

private:
  struct Group {
    double angle = 0;                      ///< taper angle [degrees] (0 without angles)
    std::vector<double> rpm;               ///< strictly increasing
    std::vector<std::vector<double>> rows; ///< rows[k][c]: column c at rpm[k]
  };
  /// The group's columns at `rpm`; `base_k`: the constant K, for a layer's K of 0 where the
  /// table has no K.
  std::vector<double> at_group(const Group& g, double rpm, double base_k) const;
  static ClosureTable read(std::istream& in, const std::string& name);
  std::string path_;
  bool has_angles_ = false;
  std::vector<int> columns_; ///< index into column_names() of each data column
  std::vector<Group> groups_;
};

/// Closures as constants or from a table, plus the fluidisation thresholds: a layer whose
/// threshold frequency is above the shaking frequency does not move (mobility and remixing
/// off).
struct ClosureParameters {
  ClosureValues values;
  std::string source = "constants"; ///< constants | table
  std::string table_file;
  double threshold_big_rpm = 0;   ///< fluidisation threshold of the top layer
  double threshold_small_rpm = 0; ///< ... and of the bottom layer
  /// The channel's taper angle [degrees], for a table with a taper_angle column; set by the
  /// case from channel/taper angle.
  double taper_angle_deg = 60;

  void declare(ParameterRegistry& r);
  /// Reads the table if source = table (relative paths from `base_dir`). Throws
  /// std::invalid_argument naming the parameter or the file.
  void load(const std::string& base_dir = "");
  /// Use a table built in memory (source = table; table file names it in messages only).
  void use_table(ClosureTable t);
  /// The closures in effect at `rpm` (table interpolated, thresholds applied). Throws
  /// std::invalid_argument naming the parameters when r > 1 (ill-posed) or rpm lies outside
  /// the table.
  ClosureValues at_frequency(double rpm) const;
  /// Whether a table is in use and has the column `name`.
  bool table_has(const std::string& name) const {
    return !table_.empty() && table_.front().has_column(name);
  }

private:
  std::vector<ClosureTable> table_; ///< empty, or the loaded table
};

} // namespace ratchet::continuum
