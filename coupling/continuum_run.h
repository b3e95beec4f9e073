// SPDX-License-Identifier: MIT
#pragma once
// A continuum run at one frequency as a library call: the model from its initial layers to
// steady state (or the end time), returning the time series, the final diagnostics and
// profile, the integrator's report and the invariant verdict as values. No files.

#include "continuum/layer_diagnostics.h"
#include "continuum/time_integration.h"
#include "coupling/continuum_case.h"

#include <functional>
#include <string>
#include <vector>

namespace ratchet {

struct ContinuumSample {
  double time = 0;
  continuum::LayerDiagnostics diagnostics;
  double energy = 0, min_thickness = 0;
};

/// The final layers on the nodes; lengths in d_s, P in rho_s g d_s.
struct LayerProfile {
  std::vector<double> y, width, h_big, h_small, pressure;
};

struct ContinuumResult {
  double frequency_rpm = 0;
  unsigned int cells = 0;
  continuum::IntegrationReport report;
  std::vector<ContinuumSample> series; ///< at t = 0 and every output interval
  continuum::LayerDiagnostics final;
  LayerProfile profile;
  double final_energy = 0;
  double relaxation[2] = {0, 0};   ///< TwoLayerModel::relaxation_time per Layer, final state
  std::vector<std::string> broken; ///< continuum::invariant_violations (empty: all hold)
  bool energy_checked = true;      ///< the flow is a gradient flow, so E must not rise
  double seconds = 0;

  /// A layer whose relaxation time is over 100 times the time reached is effectively frozen:
  /// the steady stop, which looks at the change per output interval, cannot see it move.
  bool frozen(continuum::Layer l) const;
};

/// Called at every output with the model and its state, for field output and progress.
using ContinuumObserver = std::function<void(const continuum::TwoLayerModel&,
                                             const continuum::Vector& h, const ContinuumSample&)>;

/// The case at `rpm` (prepared: ContinuumCase::prepare). Throws std::runtime_error when the
/// integrator fails.
ContinuumResult run_continuum(const ContinuumCase& c, double rpm,
                              const ContinuumObserver& observer = {});

} // namespace ratchet
