// SPDX-License-Identifier: MIT
#include "coupling/continuum_run.h"

#include "coupling/base/wall_clock.h"
#include "coupling/channel_mapping.h"

#include <algorithm>
#include <deal.II/base/multithread_info.h>

namespace ratchet {

using continuum::big_layer;
using continuum::small_layer;

bool ContinuumResult::frozen(continuum::Layer l) const {
  return relaxation[l] > 100 * std::max(report.time, 1e-300);
}

ContinuumResult run_continuum(const ContinuumCase& c, double rpm,
                              const ContinuumObserver& observer) {
  const double t0 = wall_now();
  // A few hundred unknowns in 1D: deal.II's thread pool for vector operations costs more than
  // it gives (measured: about a fifth of the run time spent in TBB and sched_yield), and a
  // fixed serial order makes every run of a case give the same bits.
  dealii::MultithreadInfo::set_thread_limit(1);
  const continuum::ClosureValues closures = c.model.applied_to(c.closures.at_frequency(rpm));
  continuum::TwoLayerModel model(c.profile(), c.cells(), closures);
  model.set_remixing_through_coupling(c.model.remixing == "through the coupling");
  continuum::Vector h = initial_layers(model, c.experiment, c.model.initial_layers);
  dem::ShakingParameters shaking = c.experiment.shaking;
  shaking.frequency_rpm = rpm;
  const double drive = shaking.amplitude * shaking.omega() * shaking.omega();
  const int sections = c.experiment.channel.sections;
  const auto& psi = c.output.shift_percentages;

  ContinuumResult r;
  r.frequency_rpm = rpm;
  r.cells = model.nodes() - 1;
  auto sample = [&](double t, const continuum::Vector& y) {
    ContinuumSample s{t, continuum::diagnose(model, y, sections, psi, drive), model.energy(y),
                      model.min_thickness(y)};
    r.series.push_back(s);
    if (observer) observer(model, y, s);
  };
  r.report = continuum::integrate(model, h, c.time, sample);
  r.final = continuum::diagnose(model, h, sections, psi, drive);
  r.final_energy = model.energy(h);
  for (unsigned int i = 0; i < model.nodes(); ++i) {
    const double hb = h[model.index(big_layer, i)], hs = h[model.index(small_layer, i)];
    r.profile.y.push_back(model.node_positions()[i]);
    r.profile.width.push_back(model.width_at_node(i));
    r.profile.h_big.push_back(hb);
    r.profile.h_small.push_back(hs);
    r.profile.pressure.push_back(closures.pressure_ratio() * hb);
  }
  for (continuum::Layer l : {big_layer, small_layer}) r.relaxation[l] = model.relaxation_time(h, l);
  r.energy_checked = model.is_gradient_flow();
  r.broken = continuum::invariant_violations(r.report, r.final_energy, c.time.relative_tolerance,
                                             r.energy_checked);
  r.seconds = wall_now() - t0;
  return r;
}

} // namespace ratchet
