// SPDX-License-Identifier: MIT
#pragma once
// Adaptive implicit time stepping of the two-layer model with SUNDIALS ARKode (through deal.II
// 9.4's wrapper): an ESDIRK method with Newton; each Newton system (I - gamma J) x = b is solved
// with a sparse LU of the assembled I - gamma J (exact Jacobian, refreshed when ARKode asks).

#include "continuum/two_layer_model.h"
#include "coupling/base/parameter_registry.h"

#include <functional>
#include <string>
#include <vector>

namespace ratchet::continuum {

struct TimeParameters {
  double end_time = 1e5;            ///< [sqrt(d_s/g)]
  double output_interval = 1e3;     ///< observer called every this
  double relative_tolerance = 1e-6; ///< ARKode error control
  double absolute_tolerance = 1e-9; ///< [d_s]
  double initial_step = 1e-2;
  int max_steps = 1000000; ///< over the whole run
  /// Steady-state stop: the largest change of h over one output interval / H0 and the
  /// change of sigma_s over it both below this (0 = run to the end time).
  double steady_tolerance = 0;

  void declare(ParameterRegistry& r);
};

struct IntegrationReport {
  double time = 0;
  long steps = 0, failed_steps = 0, newton_iterations = 0;
  long newton_failures = 0; ///< steps cut because Newton did not converge (or went negative)
  long jacobian_setups = 0; ///< LU factorisations of I - gamma J
  bool steady = false;
  double max_volume_error[2] = {0, 0}; ///< per Layer, relative, over all outputs
  double min_thickness = 0;            ///< over all outputs
  double max_energy_rise = 0;          ///< largest E(t_k) - E(t_{k-1}) > 0 between outputs
  double residual = 0;                 ///< |dh/dt|_inf L / H0 at the last output
  long positivity_rejections = 0;    ///< Newton iterates below -max(atol, log floor): step retried
  long projections = 0;              ///< accepted steps whose negative part was removed
  double max_projected_fraction = 0; ///< largest mass moved by one projection / volume
};

/// The invariants every run is checked against, one message per one broken (empty: all hold):
/// each layer's volume to 1e-12 relative, min h >= -1e-14, and the integrated energy rising
/// between outputs by at most what the time error allows: dE = sum mu M dh with
/// |dh| <= rtol |h|, so rtol |E|. The energy is checked only where it is the flow's Lyapunov
/// function (`energy_dissipates`: TwoLayerModel::is_gradient_flow, false with pushes that
/// depend on h_b, which have no potential, and with coupled remixing of the own layer only).
std::vector<std::string> invariant_violations(const IntegrationReport& report, double final_energy,
                                              double relative_tolerance,
                                              bool energy_dissipates = true);

/// Called at t = 0 and every output interval with the current state.
using Observer = std::function<void(double t, const Vector& h)>;

IntegrationReport integrate(TwoLayerModel& model, Vector& h, const TimeParameters& p,
                            const Observer& observer = {});

} // namespace ratchet::continuum
