// SPDX-License-Identifier: MIT
#pragma once
// From the DEM's experiment to the continuum model's inputs: the channel geometry to the width
// W(y) and the wall-push weight g(y), the grain counts to layer volumes.

#include "continuum/closures.h"
#include "continuum/two_layer_model.h"
#include "coupling/experiment.h"

#include <string>

namespace ratchet {

/// homogenised: constant W, the section-averaged width (nodes still on the section ends, so
/// that section means are exact); width resolved: the channel's W(y) with its breaks, and the
/// wall push where the sidewalls slant. Throws ParameterError for a channel the DEM geometry
/// rejects (bad polyline file, walls that fold back or cross) and for a width-resolved channel
/// whose walls do not widen it on balance.
continuum::ChannelProfile channel_profile(const dem::ChannelParameters& channel,
                                          const std::string& geometry);

/// Layers of uniform composition with each layer's volume exact in the model's quadrature:
/// `initial_layers` = flat (uniform thickness), left half (all grains in y < L_t/2) or jump
/// (1.5 H on the left half, 0.5 H on the right).
continuum::Vector initial_layers(const continuum::TwoLayerModel& model, const Experiment& e,
                                 const std::string& initial_layers);

} // namespace ratchet
