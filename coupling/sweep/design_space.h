// SPDX-License-Identifier: MIT
#pragma once
// The design space of `ratchet sweep`: channel designs (taper angle x offset x sections x fill
// x size ratio) around a base experiment, each swept over N by the calibrated model. A design
// keeps the base's section length and lower width and, as the paper varies alpha (appendix A),
// its grains per unit base area times the design's fill: the grain counts scale with the base
// area of the design's channel.

#include "coupling/base/parameter_registry.h"
#include "coupling/experiment.h"
#include "coupling/prediction/closure_smoothing.h"

#include <string>
#include <vector>

namespace ratchet {

struct DesignSpaceParameters {
  std::vector<double> taper_angles;   ///< alpha [degrees]; empty: channel/taper angle
  std::vector<double> offsets;        ///< l_o [d_s]; 0 regular, > 0 staggered; empty: the case's
  std::vector<double> sections;       ///< whole numbers; empty: channel/sections
  std::vector<double> fills;          ///< factor on the case's grains per base area; empty: 1
  std::vector<double> size_ratios;    ///< d_b/d_s; empty: grains/size ratio
  std::string outside = "error";      ///< error | skip: points the calibration does not cover
  std::string objective = "observed"; ///< observed | steady: which sigma_s ranks designs
  std::string closure_tables;         ///< more closure tables (comma-separated)
  double observation_cycles = 60;     ///< as prediction/observation cycles
  SmoothingParameters smoothing;      ///< each table smoothed in N, as prediction/smoothing
  void declare(ParameterRegistry& r);
};

/// One channel design; the sweep runs it over N.
struct Design {
  double taper_angle = 60, offset = 0, fill = 1, size_ratio = 1.4;
  int sections = 2;
  /// "alpha = 60 deg, l_o = 0, 2 sections, fill 1, s_r = 1.4"
  std::string label() const;
};

/// Every combination of the lists (the base's value for an empty list), in the order taper
/// angle, offset, sections, fill, size ratio (the last varying fastest). Throws ParameterError
/// for a sections value that is not a whole number, or axes a polyline channel cannot vary.
std::vector<Design> design_grid(const DesignSpaceParameters& p, const Experiment& base);

/// The base experiment (internal units) with the design's channel and grains: layout regular
/// for l_o = 0, staggered otherwise; counts n = round(n_base x A / A_base x fill), A the
/// channel's base area. Throws ParameterError naming the design for a channel the geometry
/// rejects.
Experiment design_experiment(const Experiment& base, const Design& d);

/// Base area of the experiment's channel [d_s^2].
double base_area(const dem::ChannelParameters& channel);

} // namespace ratchet
