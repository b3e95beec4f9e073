// SPDX-License-Identifier: MIT
#pragma once
// Scenes for the DEM tests and benchmarks: the parameter set of a system, its channel and the
// system itself, built in one call.

#include "dem/channel_geometry.h"
#include "dem/dem_system.h"

#include <memory>

namespace ratchet::dem::testing {

struct Scene {
  ChannelParameters channel;
  SpeciesParameters species;
  ContactParameters contact;
  IntegrationParameters integration;
  ShakingParameters shaking;
  std::unique_ptr<ChannelGeometry> geometry;
  std::unique_ptr<DemSystem> system;

  /// Build the channel and the system from the parameters as they are now.
  void build() {
    geometry = std::make_unique<ChannelGeometry>(channel);
    system = std::make_unique<DemSystem>(species, contact, *geometry, integration, shaking);
  }
  /// A wide, tall box-like channel (taper 89 deg: walls nearly parallel to y) where grains
  /// meet away from the walls.
  void build_box(double width = 40, double length = 40, double wall_height = 100) {
    channel.sections = 1;
    channel.section_length = length;
    channel.lower_width = width;
    channel.taper_angle_deg = 89.0;
    channel.wall_height = wall_height;
    build();
  }
};

} // namespace ratchet::dem::testing
