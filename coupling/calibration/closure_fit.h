// SPDX-License-Identifier: MIT
#pragma once
// The closures of one frequency from its calibration runs. In the periodic cell the layers are
// uniform, so the continuum model's drift is u = M (f + F) for imposed forces F per unit mass.
// The drifts of all runs are fitted, per layer, by weighted least squares as
//   u_b = c_b + m_bb F_b + m_bs F_s,   u_s = c_s + m_sb F_b + m_ss F_s,
// which gives the mobilities m_l = m_ll, the cross-coupling m_bs, m_sb and a linearity
// measure (reduced chi^2). The model's matrix is Onsager-symmetric with one coupling chi
// (continuum::ClosureValues::cross_mobilities); chi is fitted from the product m_bs m_sb,
// which that symmetry leaves free, and the wall forces are the push f = M_model^-1 c that
// gives the measured free drift with the model's matrix. The reciprocity ratio
// r h_b m_bs / (h_s m_sb), 1 for an Onsager-symmetric bed, checks the model's form. Also
// given: the push with the measured matrix M^-1 c and with the diagonal alone c_l / m_ll.
// Remixing D_l, the interfacial pressure and K come from the unforced run;
// kappa_P = P / (rho_b g h_b).

#include "coupling/base/block_average.h"
#include "coupling/calibration/calibration_point.h"

#include <cmath>
#include <string>
#include <vector>

namespace ratchet {

/// A cell of another big-grain fill (calibration/thin fill, overburden fill) whose runs force
/// the small layer only: the free drifts there and the pushes that give them with the model's
/// matrix at the cell's thicknesses, with m_s measured there and m_b, chi and r the scene's
/// (a force on the small layer alone does not measure m_b' or m_sb'), and the pushes' slopes
/// (f_l - f_l') / (h_b - h_b') against the scene's cell.
struct ThicknessCell {
  double big_thickness = NAN;                ///< h_b' [d_s]; NaN: no such cell
  Estimate mobility_small;                   ///< m_s' [sqrt(d_s/g)]
  Estimate free_drift_big, free_drift_small; ///< c_b', c_s' [sqrt(g d_s)]
  Estimate wall_force_big, wall_force_small; ///< f_b', f_s' [g]
  Estimate slope_big, slope_small;           ///< d f_l / d h_b between the cells [g/d_s]
};

struct FrequencyClosures {
  double rpm = 0;
  /// f = M_model^-1 c: the push that gives the free drift with the model's matrix [g].
  Estimate wall_force_big, wall_force_small;
  Estimate mobility_coupling; ///< chi [-]
  /// r h_b m_bs / (h_s m_sb): 1 where the measured matrix has the model's symmetry [-].
  Estimate reciprocity;
  Estimate diagonal_push_big, diagonal_push_small; ///< c_l / m_ll [g]
  Estimate mobility_big, mobility_small;           ///< m_ll [sqrt(d_s/g)]
  /// m_bs: drift of the big layer per force on the small one; m_sb the other way round.
  Estimate cross_big_small, cross_small_big;
  /// The push with the full mobility matrix, M^-1 c (-M^-1 c stops both layers) [g].
  Estimate matrix_push_big, matrix_push_small;
  /// c_l: the free drift (no imposed force), nearly uncorrelated with m_ll for a design
  /// symmetric in the forces: the pair a resampling draws [sqrt(g d_s)].
  Estimate free_drift_big, free_drift_small;
  Estimate diffusion_big, diffusion_small; ///< [d_s sqrt(g d_s)]
  Estimate pressure;                       ///< interfacial pressure [rho_s g d_s]
  Estimate pressure_factor;                ///< kappa_P = P / (rho_b g h_b) [-]
  Estimate push_big, push_small; ///< wall push per unit mass measured in the unforced run [g]
  /// K = sigma_yy / sigma_zz, whole bed and per layer, from the unforced run (NaN if it did
  /// not measure it) [-].
  Estimate earth_pressure, earth_pressure_small, earth_pressure_big;
  double linearity_big = 0, linearity_small = 0; ///< reduced chi^2 of the drift fits
  /// The cell's h_b, h_s, at which chi and the push hold (the model's cross mobilities depend
  /// on the thicknesses) [d_s].
  double big_thickness = 0, small_thickness = 0;
  /// The overburden cell (calibration/overburden fill; NaN without it): its big-layer
  /// thickness, m_s and D_s there, the rate beta = ln(m_s / m_s') / (h_b' - h_b) of the
  /// model's m_s exp(-beta (h_b - h_b^ref)) [1/d_s], and (D_s'/m_s') / (D_s/m_s), 1 where
  /// remixing falls with the mobility as the model's constant D_s/m_s assumes.
  double overburden_big_thickness = NAN;
  Estimate overburden_mobility_small, overburden_diffusion_small;
  Estimate small_overburden_rate, overburden_remixing_ratio;
  /// The small layer's free drift c_s' in the overburden cell and c_s' / m_s', its push
  /// without coupling there (against diagonal_push_small: does the push change under the
  /// heap?).
  Estimate overburden_free_drift_small, overburden_diagonal_push_small;
  /// The thin cell (calibration/thin fill) and the overburden cell as ThicknessCells (NaN
  /// without them).
  ThicknessCell thin_cell, thick_cell;
  /// The scene fit's coefficients (c_b, m_bb, m_bs, c_s, m_sb, m_ss) and their covariance, for
  /// errors of quantities that combine them with another cell's.
  std::vector<double> fit_coefficients;
  std::vector<std::vector<double>> fit_covariance;
  int runs = 0;
  double window_cycles = 0; ///< averaging window of each run
  /// The closure with the largest relative error among those the table holds, and its error.
  std::string worst_closure;
  double worst_relative_error = 0;
  bool converged = false; ///< every tabulated closure within the target relative error
};

/// The layers of the calibration cell: solid-equivalent thicknesses (grain volume over base
/// area) [d_s] and rho_b / rho_s.
struct CellLayers {
  double big_thickness = 1, small_thickness = 1, density_ratio = 1;
  /// rho_b g h_b, the weight of the big grains over the base area [rho_s g d_s].
  double big_weight_per_area() const { return density_ratio * big_thickness; }
};

/// Throws std::invalid_argument when the runs do not determine the fit (fewer than three force
/// settings, errors that are not positive).
FrequencyClosures fit_closures(double rpm, const std::vector<CalibrationPoint>& points,
                               const std::vector<PointMeasurement>& measured,
                               const CellLayers& cell, double target_relative_error);

/// The overburden closures of `c` (fitted at the scene's fill, thickness c.big_thickness) from
/// the overburden cell's runs, whose big layer is `big_thickness` thick: m_s' from u_s = c_s +
/// m_s' F_s by weighted least squares, D_s' from the unforced run. The rate is NaN
/// (undetermined) unless both m_s and m_s' exceed twice their errors. Throws
/// std::invalid_argument without two force settings or an unforced run.
void fit_overburden(FrequencyClosures& c, const std::vector<CalibrationPoint>& points,
                    const std::vector<PointMeasurement>& measured, double big_thickness);

/// The ThicknessCell of a cell whose big layer is `big_thickness` thick, from its runs (small
/// layer forced only) and the scene's closures `c` (fitted in `cell`): u_l = c_l' + a_l F_s by
/// weighted least squares per layer, then f' = M'^-1 c' with M' the model's matrix at (h_b',
/// h_s) with m_s' = a_s, and the slopes (f_l - f_l') / (h_b - h_b'); errors by linear
/// propagation of the scene's and the cell's fits together (f' shares m_b and chi with f). The
/// pushes and slopes are NaN (undetermined) unless m_s' exceeds twice its error. `name` labels
/// messages. Throws std::invalid_argument without two force settings.
ThicknessCell fit_thickness_cell(const FrequencyClosures& c, const CellLayers& cell,
                                 const std::vector<CalibrationPoint>& points,
                                 const std::vector<PointMeasurement>& measured,
                                 double big_thickness, const std::string& name);

} // namespace ratchet
