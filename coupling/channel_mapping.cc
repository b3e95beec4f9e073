// SPDX-License-Identifier: MIT
#include "coupling/channel_mapping.h"

#include "coupling/base/parameter_error.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <stdexcept>

namespace ratchet {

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
                         format_number(widening / p.length) +
                         "), so the closures' mean wall push has nowhere to act (allowed: a "
                         "channel with slanted sidewalls, or model/geometry = homogenised)");
  const double mean = widening / p.length;
  return [knots, slope, mean](double y) {
    const auto k = std::upper_bound(knots.begin() + 1, knots.end() - 1, y) - knots.begin() - 1;
    return slope[static_cast<std::size_t>(k)] / mean;
  };
}
} // namespace

continuum::ChannelProfile channel_profile(const dem::ChannelParameters& channel,
                                          const std::string& geometry_variant) {
  const auto geometry = [&] {
    try {
      return std::make_shared<const dem::ChannelGeometry>(channel);
    } catch (const std::invalid_argument& e) { // walls that fold back, cross, a bad file ...
      throw ParameterError(e.what());
    }
  }();
  continuum::ChannelProfile p;
  p.length = geometry->length();
  if (geometry_variant == "homogenised") {
    const double mean_width = geometry->area(0, p.length) / p.length;
    p.width = [mean_width](double) { return mean_width; };
    for (int k = 1; k < geometry->sections(); ++k)
      p.breaks.push_back(k * geometry->section_length());
  } else {
    p.width = [geometry](double y) { return geometry->width(y); };
    p.breaks = geometry->width_breaks();
    p.push_weight = slanted_wall_push(p);
  }
  return p;
}

continuum::Vector initial_layers(const continuum::TwoLayerModel& m, const Experiment& e,
                                 const std::string& initial) {
  using continuum::big_layer;
  using continuum::small_layer;
  continuum::Vector h(2 * m.nodes());
  const double L = m.length();
  for (unsigned int i = 0; i < m.nodes(); ++i) {
    const double y = m.node_positions()[i];
    double shape = 1;
    if (initial == "left half") shape = y < 0.5 * L ? 1 : 0;
    if (initial == "jump") shape = y < 0.5 * L ? 1.5 : 0.5;
    h[m.index(big_layer, i)] = h[m.index(small_layer, i)] = shape;
  }
  // Scale each layer to its volume (exact in the model's own quadrature). Layer and species
  // share their index order.
  for (continuum::Layer l : {big_layer, small_layer}) {
    const double volume = e.solid_volume(static_cast<dem::Species>(l));
    const double v = m.volume(h, l);
    for (unsigned int i = 0; i < m.nodes(); ++i) h[m.index(l, i)] *= volume / v;
  }
  return h;
}

} // namespace ratchet
