// SPDX-License-Identifier: MIT
#pragma once
// All parameters of a continuum run. Grains, channel and shaking are the DEM case's own
// sections, so one description of the experiment serves both models.

#include "continuum/closures.h"
#include "continuum/time_integration.h"
#include "continuum/two_layer_model.h"
#include "coupling/base/parameter_registry.h"
#include "dem/channel_geometry.h"
#include "dem/grain_store.h"
#include "dem/shaking.h"

#include <string>
#include <vector>

namespace ratchet::io {

struct ContinuumModelParameters {
  std::string geometry = "homogenised"; ///< homogenised | width resolved
  int cells_per_section = 10;           ///< the benchmark's choice (docs/continuum.md)
  int refinements = 0;                  ///< global refinements: each halves every cell
  std::string initial_layers = "flat";  ///< flat | left half | jump
  void declare(ParameterRegistry& r);
  /// Cells of the whole mesh: cells per section x sections x 2^refinements.
  long cells(int sections) const {
    return static_cast<long>(cells_per_section) * sections << refinements;
  }
};

struct ContinuumOutputParameters {
  std::string directory = "ratchet-continuum";
  bool fields = true;                                    ///< VTU/PVD of the layer fields
  std::vector<double> shift_percentages{2.5, 5, 10, 15}; ///< psi of ybar_s(psi) [%]
  void declare(ParameterRegistry& r);
};

struct SweepParameters {
  std::vector<double> frequencies; ///< [rpm]; empty: one run at shaking/frequency
  void declare(ParameterRegistry& r);
};

struct ContinuumCase {
  dem::SpeciesParameters grains;
  dem::ChannelParameters channel;
  dem::ShakingParameters shaking;
  continuum::ClosureParameters closures;
  ContinuumModelParameters model;
  continuum::TimeParameters time;
  ContinuumOutputParameters output;
  SweepParameters sweep;

  ContinuumCase();
  void declare(ParameterRegistry& r);
  /// Lengths to d_s, the closure table read (relative to `case_dir`), cross-parameter checks.
  /// Throws ParameterError naming parameter, value and allowed range.
  void prepare(const std::string& case_dir);

  /// The channel as the model sees it, for the selected geometry variant.
  continuum::ChannelProfile profile() const;
  /// The initial layers on the model's nodes (both volumes exact).
  continuum::Vector initial_state(const continuum::TwoLayerModel& model) const;
  /// Solid volume of each species (grain counts times grain volume).
  double small_volume() const;
  double big_volume() const;
  /// The frequencies to run: the sweep list, or shaking/frequency alone.
  std::vector<double> frequencies() const;
};

} // namespace ratchet::io
