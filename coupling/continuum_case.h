// SPDX-License-Identifier: MIT
#pragma once
// All parameters of a continuum run: the experiment (shared with the DEM case), the closures,
// the discretisation, the time stepping, the output and the frequency sweep.

#include "continuum/closures.h"
#include "continuum/time_integration.h"
#include "continuum/two_layer_model.h"
#include "coupling/base/parameter_registry.h"
#include "coupling/experiment.h"

#include <string>
#include <vector>

namespace ratchet {

struct ContinuumModelParameters {
  std::string geometry = "width resolved"; ///< width resolved | homogenised
  int cells_per_section = 10;              ///< the benchmark's choice (docs/continuum.md)
  int refinements = 0;                     ///< global refinements: each halves every cell
  std::string initial_layers = "flat";     ///< flat | left half | jump
  /// own layer only | through the coupling (TwoLayerModel::set_remixing_through_coupling; the
  /// library's default is the gradient flow, the case's the remixing as it is measured)
  std::string remixing = "own layer only";
  /// per layer | common: whether the pile's head pushes each layer by its own K_l (closures
  /// earth_pressure_big, earth_pressure_small; K where one is not given) or both by K
  std::string earth_pressure = "per layer";
  /// The closures as this model uses them: with `common` the per-layer K are dropped. Throws
  /// std::invalid_argument naming model/earth pressure when `per layer` finds K_s < K_b.
  continuum::ClosureValues applied_to(continuum::ClosureValues c) const;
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
  Experiment experiment;
  continuum::ClosureParameters closures;
  ContinuumModelParameters model;
  continuum::TimeParameters time;
  ContinuumOutputParameters output;
  SweepParameters sweep;

  ContinuumCase();
  void declare(ParameterRegistry& r);
  /// Lengths to d_s, the closure table read (relative to `case_dir`), the mixture's density
  /// ratio given to the closures, cross-parameter checks. Throws ParameterError naming
  /// parameter, value and allowed range.
  void prepare(const std::string& case_dir);

  /// The channel as the model sees it, for the selected geometry variant.
  continuum::ChannelProfile profile() const;
  /// Cells of the whole mesh.
  unsigned int cells() const {
    return static_cast<unsigned int>(model.cells(experiment.channel.sections));
  }
  /// How the pile's head pushes the layers at the frequencies `rpm`, in words (for the run's
  /// summary): each layer's own K and where they come from, or one K (by choice, or because
  /// no layer's K differs from it).
  std::string earth_pressure_in_use(const std::vector<double>& rpm) const;
  /// The frequencies to run: the sweep list, or shaking/frequency alone.
  std::vector<double> frequencies() const;
};

} // namespace ratchet
