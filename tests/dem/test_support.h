// SPDX-License-Identifier: MIT
#pragma once
// Small scenes for the DEM tests: a wide, tall single section where grains meet away from walls.

#include "channel_geometry.h"
#include "dem_system.h"

#include <memory>

namespace ratchet::dem::testing {

struct Scene {
  SpeciesParameters species;
  ContactParameters contact;
  IntegrationParameters integration;
  ShakingParameters shaking;
  std::unique_ptr<ChannelGeometry> geometry;
  std::unique_ptr<DemSystem> system;

  /// A box-like channel (taper 89 deg, so walls nearly parallel to y) of the given size.
  void build(double width = 40, double length = 40, double wall_height = 100) {
    ChannelParameters c;
    c.sections = 1;
    c.section_length = length;
    c.lower_width = width;
    c.taper_angle_deg = 89.0;
    c.wall_height = wall_height;
    geometry = std::make_unique<ChannelGeometry>(c);
    system = std::make_unique<DemSystem>(species, contact, *geometry, integration, shaking);
  }
};

} // namespace ratchet::dem::testing
