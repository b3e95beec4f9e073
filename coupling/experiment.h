// SPDX-License-Identifier: MIT
#pragma once
// The experiment both models describe: the binary mixture, the channel and the shaking. It is
// declared once (sections grains, channel, shaking), with one set of defaults, so that a DEM
// case and a continuum case of the same experiment cannot disagree.

#include "coupling/base/parameter_registry.h"
#include "dem/channel_geometry.h"
#include "dem/grain_store.h"
#include "dem/shaking.h"

namespace ratchet {

struct Experiment {
  dem::SpeciesParameters grains;
  dem::ChannelParameters channel;
  dem::ShakingParameters shaking;

  void declare(ParameterRegistry& r);
  /// Lengths written in mm (channel/length unit) to d_s: the one place where this happens.
  void convert_to_internal_units();
  /// Solid volume of each species (grain count times grain volume) [d_s^3].
  double solid_volume(dem::Species s) const;
};

} // namespace ratchet
