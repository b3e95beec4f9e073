// SPDX-License-Identifier: MIT
#pragma once
// The time-series diagnostics of a shaking run, in the style of ASPECT's postprocessors: each
// declares its columns and the forces it needs, and appends its values to the row at every
// sample. A ShakingRun calls the registered ones in order; make_diagnostics registers the
// paper's (chosen by the diagnostics parameters), and further estimators (calibration) can be
// added to a run with ShakingRun::add_diagnostic.

#include "dem/dem_system.h"
#include "dem/diagnostics.h"

#include <memory>
#include <string>
#include <vector>

namespace ratchet::dem {

struct RunState;

class RunDiagnostic {
public:
  virtual ~RunDiagnostic() = default;
  /// The time-series columns this diagnostic fills, in order.
  virtual std::vector<std::string> columns(const DemSystem& system) const = 0;
  /// Forces it needs evaluated at a sample (energy sums, interface contacts).
  virtual ForceFlags needs() const { return {}; }
  /// Shaking starts at phase 0: record what later samples refer to.
  virtual void start(DemSystem& /*system*/, RunState& /*state*/) {}
  /// Append one value per column to `row`. `in_window`: the sample lies in the averaging window.
  virtual void sample(DemSystem& system, RunState& state, bool in_window,
                      std::vector<double>& row) = 0;
};

using RunDiagnostics = std::vector<std::unique_ptr<RunDiagnostic>>;

/// The paper's diagnostics the parameters ask for (segregation, layerwise, pressure, energy),
/// then health (wall push, overlap, contacts, lost grains), which every run records.
RunDiagnostics make_diagnostics(const DiagnosticsParameters& p);

} // namespace ratchet::dem
