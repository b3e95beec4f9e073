// SPDX-License-Identifier: MIT
#include "continuum/time_integration.h"

#include <algorithm>
#include <arkode/arkode_arkstep.h>
#include <cmath>
#include <cstdio>
#include <deal.II/lac/precondition.h>
#include <deal.II/lac/sparse_direct.h>
#include <deal.II/sundials/arkode.h>
#include <deal.II/sundials/n_vector.h>
#include <stdexcept>

namespace ratchet::continuum {

namespace {
/// The running integration's positivity projection, for the C callback ARKode calls after
/// each accepted step (ARKode's user data belongs to deal.II's wrapper).
thread_local std::function<void(Vector&)>* accepted_step_projection = nullptr;

int project_accepted_step(realtype, N_Vector y, void*) {
  (*accepted_step_projection)(*dealii::SUNDIALS::internal::unwrap_nvector<Vector>(y));
  return 0;
}

/// Installs the projection for the lifetime of one integration, exceptions included.
struct ProjectionScope {
  explicit ProjectionScope(std::function<void(Vector&)>* f) { accepted_step_projection = f; }
  ~ProjectionScope() { accepted_step_projection = nullptr; }
  ProjectionScope(const ProjectionScope&) = delete;
  ProjectionScope& operator=(const ProjectionScope&) = delete;
};
} // namespace

void TimeParameters::declare(ParameterRegistry& r) {
  RegistrySection s(r, "time");
  r.add("end time", end_time, "sqrt(d_s/g)", 0, 1e12, "Integrate to this time at most.");
  r.add("output interval", output_interval, "sqrt(d_s/g)", 1e-9, 1e12,
        "Invariants are checked and fields written every this.");
  r.add("relative tolerance", relative_tolerance, "-", 1e-14, 1e-1, "ARKode relative error.");
  r.add("absolute tolerance", absolute_tolerance, "d_s", 1e-16, 1e-1, "ARKode absolute error.");
  r.add("initial step", initial_step, "sqrt(d_s/g)", 1e-12, 1e6, "First time step tried.");
  r.add("max steps", max_steps, "-", 1, 2000000000, "Step limit over the whole run.");
  r.add("steady tolerance", steady_tolerance, "-", 0, 1,
        "Stop once the largest change of h over one output interval (relative to the mean "
        "total thickness H0) and the change of sigma_s over it are both below this; 0 runs "
        "to the end time. (Not the residual |dh/dt|: it amplifies the solver's O(tolerance) "
        "error by the stiffness, about 1/dy^2, and then never settles.)");
}

std::vector<std::string> invariant_violations(const IntegrationReport& report, double final_energy,
                                              double relative_tolerance, bool energy_dissipates) {
  std::vector<std::string> broken;
  auto say = [&](const char* what, double value, const char* bound) {
    char line[160];
    std::snprintf(line, sizeof line, "%s %.3g (bound %s)", what, value, bound);
    broken.emplace_back(line);
  };
  for (Layer l : {big_layer, small_layer})
    if (!(report.max_volume_error[l] <= 1e-12))
      say(l == big_layer ? "big-layer volume error" : "small-layer volume error",
          report.max_volume_error[l], "1e-12 relative");
  if (!(report.min_thickness >= -1e-14)) say("min thickness", report.min_thickness, "-1e-14 d_s");
  if (energy_dissipates && !(report.max_energy_rise <= relative_tolerance * std::abs(final_energy)))
    say("energy rise between outputs", report.max_energy_rise, "rtol |E|");
  return broken;
}

namespace {

using ARKode = dealii::SUNDIALS::ARKode<Vector>;

ARKode::AdditionalData arkode_settings(const TwoLayerModel& model, const TimeParameters& p) {
  // final_time is the stop time of the first interval only (deal.II sets each later one):
  // with the end time there, ARKode stepped past the first output and interpolated back, and
  // that interpolated state (not positivity-projected) broke the energy check (B = 100,
  // D = 1e4: a rise of 1.4e-4 |E| at t = 500).
  return ARKode::AdditionalData(
      0.0, std::min(p.end_time, p.output_interval), p.initial_step, p.output_interval,
      /*minimum_step_size*/ 0.0, /*maximum_order*/ 3,
      /*maximum_non_linear_iterations*/ 10,
      /*implicit_function_is_linear*/ false,
      /*implicit_function_is_time_independent*/ !model.has_source(),
      /*mass_is_time_independent*/ true, 3, p.absolute_tolerance, p.relative_tolerance);
}

/// f(y), with part (1) of the positivity guard (see integrate): an iterate below -slack is a
/// recoverable failure.
void connect_rhs(ARKode& ode, const TwoLayerModel& model, double slack, IntegrationReport& report) {
  ode.implicit_function = [&model, &report, slack](double t, const Vector& y, Vector& f) -> int {
    for (double v : y)
      if (!std::isfinite(v)) return -1; // fatal: reported by the stall check (OutputMonitor)
    for (double v : y)
      if (v < -slack) {
        ++report.positivity_rejections;
        return 1;
      }
    model.rhs(y, f);
    model.add_source(t, f);
    return 0;
  };
}

/// The LU of I - gamma J, refreshed at each preconditioner setup.
struct DirectSolver {
  dealii::SparseMatrix<double> system;
  dealii::SparseDirectUMFPACK lu;
};

/// Newton with a direct solve. ARKode takes the Newton path only when a Jacobian product is
/// given, so it is, but the linear systems are solved with the LU of I - gamma J from the last
/// preconditioner setup: a modified Newton, and ARKode calls the setup again (fresh J) when
/// it converges too slowly. GMRES around the same LU cost 50 % more time for nothing
/// (0.73 s against 0.49 s on the 60-degree sweep case at 120 rpm).
void connect_newton(ARKode& ode, TwoLayerModel& model, DirectSolver& solver) {
  solver.system.reinit(model.sparsity());
  ode.jacobian_times_setup = [](double, const Vector&, const Vector&) -> int { return 0; };
  ode.jacobian_times_vector = [&model](const Vector& v, Vector& Jv, double, const Vector&,
                                       const Vector&) -> int {
    model.jacobian().vmult(Jv, v); // the Jacobian of the last setup
    return 0;
  };
  ode.jacobian_preconditioner_setup = [&model, &solver](double, const Vector& y, const Vector&,
                                                        int jok, int& jcur, double gamma) -> int {
    if (!jok) model.assemble_jacobian(y);
    jcur = jok ? 0 : 1;
    solver.system.copy_from(model.jacobian());
    solver.system *= -gamma;
    for (unsigned int i = 0; i < solver.system.m(); ++i) solver.system.diag_element(i) += 1.0;
    solver.lu.initialize(solver.system);
    return 0;
  };
  ode.jacobian_preconditioner_solve = [&solver](double, const Vector&, const Vector&,
                                                const Vector& r, Vector& z, double, double,
                                                int) -> int {
    solver.lu.vmult(z, r);
    return 0;
  };
  ode.solve_linearized_system = [](dealii::SUNDIALS::SundialsOperator<Vector>&,
                                   dealii::SUNDIALS::SundialsPreconditioner<Vector>& lu_solve,
                                   Vector& x, const Vector& b, double) -> int {
    lu_solve.vmult(x, b);
    return 0;
  };
}

void configure_arkstep(ARKode& ode, const TimeParameters& p) {
  ode.custom_setup = [&p](void* mem) {
    ARKStepSetTableNum(mem, ARKODE_ESDIRK324L2SA_4_2_3, ARKODE_ERK_NONE);
    ARKStepSetMaxNumSteps(mem, p.max_steps);
    ARKStepSetMaxStep(mem, p.output_interval);
    ARKStepSetPostprocessStepFn(mem, project_accepted_step);
    // Each stage's f from the stage equation, (z_i - a_i) / (h A_ii), not f(z_i): f(z_i)
    // multiplies Newton's leftover error (within its tolerance) by h J, which grows as
    // 1/dy^2, and that error entered the step and its error estimate. On 1,600 cells at
    // rtol 1e-3 it cost 9,984 steps (982 Newton failures, a zigzag at the end nodes and a
    // blow-up with atol 1e-3); deduced: 93 steps, the same as on 400 cells.
    ARKStepSetDeduceImplicitRhs(mem, SUNTRUE);
  };
}

/// At every output: the invariants into the report, the observer, the residual and the
/// steady-state stop.
class OutputMonitor {
public:
  OutputMonitor(const TwoLayerModel& model, const Vector& h, const TimeParameters& p,
                const double (&volume0)[2], double scale, const Observer& observer,
                IntegrationReport& report)
      : model_(model), p_(p), volume0_(volume0), scale_(scale), observer_(observer),
        report_(report), previous_energy_(model.energy(h)),
        previous_sigma_(model.segregation_index(h)), previous_state_(h) {
    report.min_thickness = model.min_thickness(h);
  }
  bool steady() const { return stop_; }

  void operator()(double t, const Vector& y) {
    // deal.II 9.4 ignores ARKode's return flags in release builds and retries forever: a
    // call that does not advance the time is the only sign of a failure.
    if (t <= last_output_) {
      throw std::runtime_error("continuum: ARKode could not advance past t = " + std::to_string(t) +
                               " (step size collapsed or non-finite state)");
    }
    last_output_ = t;
    for (Layer l : {big_layer, small_layer}) {
      const double err =
          std::abs(model_.volume(y, l) - volume0_[l]) / std::max(volume0_[l], 1e-300);
      report_.max_volume_error[l] = std::max(report_.max_volume_error[l], err);
    }
    report_.min_thickness = std::min(report_.min_thickness, model_.min_thickness(y));
    const double E = model_.energy(y);
    report_.max_energy_rise = std::max(report_.max_energy_rise, E - previous_energy_);
    previous_energy_ = E;
    if (observer_) observer_(t, y);
    model_.rhs(y, dhdt_);
    model_.add_source(t, dhdt_);
    report_.residual = dhdt_.linfty_norm() * model_.length() / scale_;
    if (p_.steady_tolerance > 0 && t > 0) {
      previous_state_ -= y;
      const double change = previous_state_.linfty_norm() / scale_;
      const double sigma = model_.segregation_index(y);
      stop_ =
          change < p_.steady_tolerance && std::abs(sigma - previous_sigma_) < p_.steady_tolerance;
      previous_sigma_ = sigma;
      previous_state_ = y;
    }
  }

private:
  const TwoLayerModel& model_;
  const TimeParameters& p_;
  const double (&volume0_)[2];
  double scale_;
  const Observer& observer_;
  IntegrationReport& report_;
  double previous_energy_, previous_sigma_;
  Vector dhdt_, previous_state_;
  bool stop_ = false;
  double last_output_ = -1;
};

} // namespace

IntegrationReport integrate(TwoLayerModel& model, Vector& h, const TimeParameters& p,
                            const Observer& observer) {
  ARKode ode(arkode_settings(model, p));
  IntegrationReport report;
  double volume0[2];
  for (Layer l : {big_layer, small_layer}) volume0[l] = model.volume(h, l);
  const double scale =
      std::max(1e-300, (volume0[big_layer] + volume0[small_layer]) / model.length());
  // Positivity, in two parts. (1) A Newton iterate with a thickness below -max(atol, e), e the
  // log floor (beyond what the error test allows at h = 0, and more than a millionth of a
  // grain), is a recoverable failure: ARKode cuts the step and retries. (-atol alone rejected
  // the tolerance-level dips of dry nodes: 110,895 retries on 1,600 cells at rtol 1e-9.) Only the
  // implicit stages see it: each step starts from a projected state, and the stage derivatives are
  // deduced, not re-evaluated (an unrecoverable failure there made deal.II 9.4 call ARKode again
  // and again at the same time, seen with D = 1e-2 before). (2) The accepted step may still dip
  // below zero by about the tolerance near a contact line (Newton's last correction is not
  // evaluated): each layer's negative part is removed and taken, in proportion, from its positive
  // nodes, so mass stays exact, h >= 0, and the change is of the size of the error.
  std::function<void(Vector&)> projection = [&](Vector& y) {
    for (Layer l : {big_layer, small_layer}) {
      const double moved = model.project_to_nonnegative(y, l);
      if (moved > 0) {
        ++report.projections;
        report.max_projected_fraction =
            std::max(report.max_projected_fraction, moved / std::max(volume0[l], 1e-300));
      }
    }
  };
  const ProjectionScope scope(&projection);
  connect_rhs(ode, model, std::max(p.absolute_tolerance, TwoLayerModel::kLogFloor), report);
  DirectSolver solver;
  connect_newton(ode, model, solver);
  configure_arkstep(ode, p);
  OutputMonitor monitor(model, h, p, volume0, scale, observer, report);
  ode.output_step = [&monitor](double t, const Vector& y, unsigned int) { monitor(t, y); };

  // March one output interval at a time so the steady-state stop can end the run early.
  double t = 0;
  while (t < p.end_time * (1 - 1e-14) && !monitor.steady()) {
    const double next = std::min(p.end_time, t + p.output_interval);
    ode.solve_ode_incrementally(h, next);
    t = next;
  }
  void* mem = ode.get_arkode_memory();
  ARKStepGetNumSteps(mem, &report.steps);
  ARKStepGetNumErrTestFails(mem, &report.failed_steps);
  ARKStepGetNumNonlinSolvConvFails(mem, &report.newton_failures);
  ARKStepGetNumNonlinSolvIters(mem, &report.newton_iterations);
  ARKStepGetNumLinSolvSetups(mem, &report.jacobian_setups);
  report.time = t;
  report.steady = monitor.steady();
  return report;
}

} // namespace ratchet::continuum
