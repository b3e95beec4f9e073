// SPDX-License-Identifier: MIT
#include "coupling/io/continuum_case.h"

#include "coupling/base/units.h"
#include "coupling/io/dem_case.h"
#include "coupling/io/parameter_file.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>

namespace ratchet::io {

void ContinuumModelParameters::declare(ParameterRegistry& r) {
  RegistrySection s(r, "model");
  r.add_choice("geometry", geometry, {"homogenised", "width resolved"},
               "homogenised: constant width, the section-averaged one; width resolved: the "
               "channel's width W(y) (sawtooth, steps at section ends, stagger, polylines).");
  r.add("cells per section", cells_per_section, "-", 1, 100000,
        "Q1 elements per section (the mesh has a node at every step and kink of W).");
  r.add("refinements", refinements, "-", 0, 12,
        "Global refinements of that mesh, each halving every cell (convergence studies): "
        "cells per section x 2^refinements per section.");
  r.add_choice("initial layers", initial_layers, {"flat", "left half", "jump"},
               "Layers at t = 0, both of uniform composition: flat: uniform thickness; left "
               "half: all grains in y < L_t/2, the right half dry; jump: thickness 1.5 H on the "
               "left half and 0.5 H on the right (stress cases).");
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
  // The default case: the paper's 60-degree channel with illustrative closures (see
  // docs/continuum.md); the time limits suit runs to steady state.
  grains.small_count = 5000, grains.big_count = 1825;
  channel.sections = 5, channel.section_length = 25.115, channel.lower_width = 14;
  closures.values.wall_force_big = 0.02, closures.values.wall_force_small = 0.012;
  closures.values.mobility_big = 1.0, closures.values.mobility_small = 0.5;
  closures.values.diffusion_big = closures.values.diffusion_small = 0.02;
  closures.values.pressure_factor = 0.9;
  time.end_time = 1e6, time.output_interval = 500, time.steady_tolerance = 1e-5;
}

void ContinuumCase::declare(ParameterRegistry& r) {
  grains.declare(r);
  channel.declare(r);
  shaking.declare(r);
  closures.declare(r);
  model.declare(r);
  time.declare(r);
  output.declare(r);
  sweep.declare(r);
}

double ContinuumCase::small_volume() const {
  return grains.small_count * grains.mass(dem::small);
}
double ContinuumCase::big_volume() const {
  return grains.big_count * grains.mass(dem::big) / grains.density_ratio;
}

continuum::Vector ContinuumCase::initial_state(const continuum::TwoLayerModel& m) const {
  continuum::Vector h(2 * m.nodes());
  const double L = m.length();
  for (unsigned int i = 0; i < m.nodes(); ++i) {
    const double y = m.node_positions()[i];
    double shape = 1;
    if (model.initial_layers == "left half") shape = y < 0.5 * L ? 1 : 0;
    if (model.initial_layers == "jump") shape = y < 0.5 * L ? 1.5 : 0.5;
    h[m.index(continuum::big_layer, i)] = h[m.index(continuum::small_layer, i)] = shape;
  }
  // Scale each layer to its volume (exact in the model's own quadrature).
  double volume[2];
  volume[continuum::big_layer] = big_volume(), volume[continuum::small_layer] = small_volume();
  for (continuum::Layer l : {continuum::big_layer, continuum::small_layer}) {
    const double v = m.volume(h, l);
    for (unsigned int i = 0; i < m.nodes(); ++i) h[m.index(l, i)] *= volume[l] / v;
  }
  return h;
}

std::vector<double> ContinuumCase::frequencies() const {
  return sweep.frequencies.empty() ? std::vector<double>{shaking.frequency_rpm} : sweep.frequencies;
}

namespace {
/// Where the width-resolved channel is pushed: the push comes from the shaking against the
/// slanted sidewalls, each wall's share along y set by its inward normal's axial part, which
/// for both walls together is W'(y). So g(y) = W'(y) / (mean of W' over the channel), W' taken
/// on the smooth stretches between breaks (a step is no wall the grains are pushed along).
/// On the paper's sawtooth, regular or staggered, every stretch widens alike and g = 1; a
/// polyline channel's straight stretches get no push.
std::function<double(double)> slanted_wall_push(const continuum::ChannelProfile& p) {
  const std::vector<double> knots = p.knots();
  std::vector<double> slope(knots.size() - 1);
  double widening = 0;
  for (std::size_t k = 0; k + 1 < knots.size(); ++k) {
    const double a = knots[k], span = knots[k + 1] - a;
    if (span <= 0) continue;
    slope[k] = (p.width(a + 0.75 * span) - p.width(a + 0.25 * span)) / (0.5 * span); // W linear
    widening += slope[k] * span;
  }
  if (!(std::abs(widening) > 1e-9 * p.length))
    throw ParameterError("model/geometry = width resolved: the sidewalls of this channel do not "
                         "widen it on balance (mean W' = " +
                         io::format_number(widening / p.length) +
                         "), so the closures' mean wall push has nowhere to act (allowed: a "
                         "channel with slanted sidewalls, or model/geometry = homogenised)");
  const double mean = widening / p.length;
  return [knots, slope, mean](double y) {
    const auto k = std::upper_bound(knots.begin() + 1, knots.end() - 1, y) - knots.begin() - 1;
    return slope[static_cast<std::size_t>(k)] / mean;
  };
}
} // namespace

continuum::ChannelProfile ContinuumCase::profile() const {
  auto geometry = std::make_shared<dem::ChannelGeometry>(channel);
  continuum::ChannelProfile p;
  p.length = geometry->length();
  if (model.geometry == "homogenised") {
    const double mean_width = geometry->area(0, p.length) / p.length;
    p.width = [mean_width](double) { return mean_width; };
    // Nodes on the section ends still, so that section means are exact.
    for (int k = 1; k < geometry->sections(); ++k)
      p.breaks.push_back(k * geometry->section_length());
  } else {
    p.width = [geometry](double y) { return geometry->width(y); };
    p.breaks = geometry->width_breaks();
    p.push_weight = slanted_wall_push(p);
  }
  return p;
}

void ContinuumCase::prepare(const std::string& case_dir) {
  convert_lengths_to_internal_units(channel, shaking);
  if (channel.periodic)
    throw ParameterError("channel/periodic = true: the continuum model needs the closed channel "
                         "(allowed: false)");
  try {
    channel.validate();
    dem::ChannelGeometry check(channel);
    closures.taper_angle_deg = channel.taper_angle_deg;
    closures.load(case_dir);
    for (double n : frequencies()) closures.at_frequency(n); // range and r <= 1 at every N
  } catch (const std::invalid_argument& e) {
    throw ParameterError(e.what());
  }
  if (grains.small_count + grains.big_count == 0)
    throw ParameterError("grains/small count + grains/big count = 0: nothing to segregate "
                         "(allowed: at least one grain)");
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

} // namespace ratchet::io
