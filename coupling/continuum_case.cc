// SPDX-License-Identifier: MIT
#include "coupling/continuum_case.h"

#include "coupling/base/parameter_error.h"
#include "coupling/channel_mapping.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>

namespace ratchet {

void ContinuumModelParameters::declare(ParameterRegistry& r) {
  RegistrySection s(r, "model");
  r.add_choice("geometry", geometry, {"width resolved", "homogenised"},
               "width resolved: the channel's width W(y) (sawtooth, steps at section ends, "
               "stagger, polylines), which agrees better with full DEM on every verified scene "
               "(docs/coupling.md); homogenised: constant width, the section-averaged one.");
  r.add("cells per section", cells_per_section, "-", 1, 100000,
        "Q1 elements per section (the mesh has a node at every step and kink of W).");
  r.add("refinements", refinements, "-", 0, 12,
        "Global refinements of that mesh, each halving every cell (convergence studies): "
        "cells per section x 2^refinements per section.");
  r.add_choice("initial layers", initial_layers, {"flat", "left half", "jump"},
               "Layers at t = 0, both of uniform composition: flat: uniform thickness; left "
               "half: all grains in y < L_t/2, the right half dry; jump: thickness 1.5 H on the "
               "left half and 0.5 H on the right (stress cases).");
  r.add_choice("remixing", remixing, {"own layer only", "through the coupling"},
               "How the layers' remixing enters the coupled fluxes. own layer only: the coupling "
               "carries the other layer's pressure head and push alone, so that a layer's "
               "remixing flux is its own -D_l dh_l/dy, as D_l is measured (each species' own "
               "mean-square displacement); through the coupling: the other's whole potential, "
               "remixing term included (the gradient flow of the model's energy). The same "
               "without coupling (chi = 0).");
  r.add_choice("earth pressure", earth_pressure, {"common", "per layer"},
               "How the pile's head pushes the layers. per layer: layer l by its own K_l g "
               "dH/dy (closures/earth pressure big and small, from the table's "
               "earth_pressure_big and earth_pressure_small: each layer's sigma_yy/sigma_zz in "
               "the calibration cell; where one is 0 or not in the table, closures/earth "
               "pressure K), and the bottom layer also by the jump of sigma_yy at the "
               "interface, (K_s - K_b) r h_b d ln h_s/dy (needs K_s >= K_b). With K_b != K_s the "
               "model is no longer a gradient flow. common: both layers by K g dH/dy, the "
               "per-layer K ignored.");
}

continuum::ClosureValues ContinuumModelParameters::applied_to(continuum::ClosureValues c) const {
  if (earth_pressure == "common") {
    c.earth_pressure_big = c.earth_pressure_small = 0;
    return c;
  }
  // Each layer's K as given, and what it stands for where 0 means K.
  auto layer_k = [&](const char* name, double given, double used) {
    return std::string("closures/") + name + " = " + format_number(given) +
           (given == 0 ? " (that is, K = " + format_number(used) + ")" : std::string());
  };
  if (c.small_earth_pressure() < c.big_earth_pressure())
    throw std::invalid_argument(
        "model/earth pressure = per layer: " +
        layer_k("earth pressure big", c.earth_pressure_big, c.big_earth_pressure()) + " and " +
        layer_k("earth pressure small", c.earth_pressure_small, c.small_earth_pressure()) +
        " (allowed: K_s >= K_b; below, the interface traction makes the bottom layer "
        "anti-diffusive, an ill-posed model; model/earth pressure = common uses one K)");
  return c;
}

void ContinuumOutputParameters::declare(ParameterRegistry& r) {
  RegistrySection s(r, "output");
  r.add_text("directory", directory,
             "Output folder; --output-dir overrides it. It must not exist unless --force.");
  r.add("fields", fields, "Write h_b, h_s, surface, interface and P at every output (VTU + PVD).");
  r.add_list("shift percentages", shift_percentages, "%", 0.01, 100,
             "psi values of the scaled axial shift ybar_s(psi) = (L_t - y_s)/L_s.");
}

void SweepParameters::declare(ParameterRegistry& r) {
  RegistrySection s(r, "sweep");
  r.add_list("frequencies", frequencies, "rpm", 1, 1000,
             "Run the model at each of these N and report sigma_s(N) and the best N; empty: "
             "one run at shaking/frequency.");
}

ContinuumCase::ContinuumCase() {
  // Illustrative closures (docs/continuum.md) and time limits that suit runs to steady state.
  closures.values.wall_force_big = 0.02, closures.values.wall_force_small = 0.012;
  closures.values.mobility_big = 1.0, closures.values.mobility_small = 0.5;
  closures.values.diffusion_big = closures.values.diffusion_small = 0.02;
  closures.values.pressure_factor = 0.9;
  time.end_time = 1e6, time.output_interval = 500, time.steady_tolerance = 1e-5;
}

void ContinuumCase::declare(ParameterRegistry& r) {
  experiment.declare(r);
  closures.declare(r);
  model.declare(r);
  time.declare(r);
  output.declare(r);
  sweep.declare(r);
}

std::string ContinuumCase::earth_pressure_in_use(const std::vector<double>& rpm) const {
  if (model.earth_pressure == "common")
    return "one K for both layers (model/earth pressure = common)";
  bool differ = false;
  for (double n : rpm) differ = differ || closures.at_frequency(n).earth_pressures_differ();
  if (!differ) return "one K for both layers (no layer's own K differs from it)";
  const bool table =
      closures.table_has("earth_pressure_big") && closures.table_has("earth_pressure_small");
  return table ? "each layer's own K (the table's earth_pressure_big, earth_pressure_small)"
               : "each layer's own K (closures/earth pressure big, small)";
}

std::vector<double> ContinuumCase::frequencies() const {
  return sweep.frequencies.empty() ? std::vector<double>{experiment.shaking.frequency_rpm}
                                   : sweep.frequencies;
}

continuum::ChannelProfile ContinuumCase::profile() const {
  return channel_profile(experiment.channel, model.geometry);
}

void ContinuumCase::prepare(const std::string& case_dir) {
  experiment.convert_to_internal_units();
  const dem::ChannelParameters& channel = experiment.channel;
  const dem::SpeciesParameters& grains = experiment.grains;
  closures.values.density_ratio = grains.density_ratio; // the layers are made of these grains
  if (channel.periodic)
    throw ParameterError("channel/periodic = true: the continuum model needs the closed channel "
                         "(allowed: false)");
  try {
    channel.validate();
    dem::ChannelGeometry check(channel);
    closures.taper_angle_deg = channel.taper_angle_deg;
    closures.load(case_dir);
    for (double n : frequencies()) // range, r <= 1 and the model's K at every N
      model.applied_to(closures.at_frequency(n));
  } catch (const std::invalid_argument& e) {
    throw ParameterError(e.what());
  }
  if (grains.small_count + grains.big_count == 0)
    throw ParameterError("grains/small count + grains/big count = 0: nothing to segregate "
                         "(allowed: at least one grain)");
  // The optimum's parabola and the plots read the sweep in order of N.
  for (std::size_t k = 1; k < sweep.frequencies.size(); ++k)
    if (sweep.frequencies[k] <= sweep.frequencies[k - 1])
      throw ParameterError("sweep/frequencies = " + format_number(sweep.frequencies[k - 1]) + ", " +
                           format_number(sweep.frequencies[k]) +
                           ": the frequencies must increase strictly");
  for (double n : frequencies())
    if (n <= 0)
      throw ParameterError("shaking/frequency = " + format_number(n) +
                           " must be > 0 (allowed (0, 10000] rpm)");
  if (model.cells(channel.sections) > 2000000)
    throw ParameterError("model/cells per section x channel/sections x 2^model/refinements = " +
                         std::to_string(model.cells(channel.sections)) +
                         " cells (allowed: at most 2000000)");
  profile(); // a width-resolved channel without slanted walls is rejected here, before any run
}

} // namespace ratchet
