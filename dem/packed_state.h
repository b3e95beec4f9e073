// SPDX-License-Identifier: MIT
#pragma once
// Copies of the grain state packed per grain for the pair kernel. The GrainStore stays
// structure-of-arrays (the integration streams it); the pair kernel visits grains in neighbour
// order, and from these records it loads a grain's values with one or two vector loads instead
// of one gather per component (gathers dominated its cost).

#include "grain_store.h"

#include <cstddef>
#include <vector>

namespace ratchet::dem {

/// Position and radius: what the fine search needs.
struct alignas(32) PackedPosition {
  double x, y, z, r;
};

/// Velocity, angular velocity and radius: what the contact law needs.
struct alignas(64) PackedMotion {
  double vx, vy, vz, wx, wy, wz, r, unused;
};

struct PackedState {
  std::vector<PackedPosition> position;
  std::vector<PackedMotion> motion;

  /// All grains, after the GrainStore was resized or reordered.
  void fill(const GrainStore& g);
  /// Grains [b, e) after a kick (motion) and, if `drifted`, a drift (position).
  void update(const GrainStore& g, std::size_t b, std::size_t e, bool drifted);
};

} // namespace ratchet::dem
