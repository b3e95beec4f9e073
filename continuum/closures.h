// SPDX-License-Identifier: MIT
#pragma once
// Closures of the two-layer model: what a DEM calibration supplies, as constants or as a table
// in the shaking frequency N. b = big grains (top layer), s = small grains (bottom layer).
// Nondimensional in d_s, rho_s, g.

#include "parameter_registry.h"

#include <string>
#include <vector>

namespace ratchet::continuum {

struct ClosureValues {
  double wall_force_big = 0, wall_force_small = 0; ///< f_b, f_s: axial push per unit mass [g]
  double mobility_big = 0, mobility_small = 0; ///< m_b, m_s: velocity per force/mass [sqrt(d_s/g)]
  double diffusion_big = 0, diffusion_small = 0; ///< D_b, D_s: remixing [d_s sqrt(g d_s)]
  double pressure_factor = 1;                    ///< kappa_P: P = kappa_P rho_b g h_b [-]
  double earth_pressure = 1;                     ///< K [-]
  double density_ratio = 1;                      ///< rho_b / rho_s of the layers [-]
  /// r = kappa_P rho_b / rho_s: the weight of the top layer felt by the bottom one.
  double pressure_ratio() const { return pressure_factor * density_ratio; }
};

/// Closures tabulated against N (the contract with the coupling part; format in
/// docs/continuum.md): a CSV file with a header row naming the columns, one row per N, N
/// strictly increasing. Column `frequency` [rpm] is required; any of the columns in
/// `column_names()` may follow. Interpolation is linear in N; outside the table it is an error.
class ClosureTable {
public:
  /// Throws std::invalid_argument naming the file, the line and what is wrong.
  static ClosureTable read_csv(const std::string& path);
  /// `base` with every tabulated closure replaced by its value at `rpm`.
  ClosureValues at(double rpm, ClosureValues base) const;
  double min_rpm() const { return rpm_.front(); }
  double max_rpm() const { return rpm_.back(); }
  static const std::vector<std::string>& column_names();

private:
  std::string path_;
  std::vector<double> rpm_;
  std::vector<int> columns_;              ///< index into column_names() of each data column
  std::vector<std::vector<double>> rows_; ///< rows_[k][c]: column c at rpm_[k]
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

  void declare(ParameterRegistry& r);
  /// Reads the table if source = table (relative paths from `base_dir`). Throws
  /// std::invalid_argument naming the parameter or the file.
  void load(const std::string& base_dir = "");
  /// The closures in effect at `rpm` (table interpolated, thresholds applied). Throws
  /// std::invalid_argument naming the parameters when r > 1 (ill-posed) or rpm lies outside
  /// the table.
  ClosureValues at_frequency(double rpm) const;

private:
  std::vector<ClosureTable> table_; ///< empty, or the loaded table
};

} // namespace ratchet::continuum
