// SPDX-License-Identifier: MIT
#pragma once
// The grain state packed per grain, as the time loop works on it. The GrainStore stays
// structure-of-arrays for everything outside the loop (set-up, diagnostics, output) and is
// brought up to date at the end of each DemSystem::advance and before each list build. Inside
// the loop the pair kernel visits grains in neighbour order: from these records it loads a
// grain's values with one or two vector loads instead of one gather per component (gathers
// dominated its cost), and one copy of the state instead of two keeps a thread's working set
// near its L2 cache.

#include "dem/grain_store.h"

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

/// Force and torque on one grain, laid out like PackedMotion so that a kick is one vector
/// multiply-add per grain, and a contact updates each of its grains with one vector
/// read-modify-write.
struct alignas(64) GrainLoad {
  double f[3]; ///< force x, y, z
  double t[3]; ///< torque x, y, z
  double unused[2];
};

struct PackedState {
  std::vector<PackedPosition> position;
  std::vector<PackedMotion> motion;

  /// All grains from the GrainStore, after it was changed, resized or reordered.
  void fill(const GrainStore& g);
  /// Grains [b, e) from the GrainStore: motion, and position if `moved`.
  void update(const GrainStore& g, std::size_t b, std::size_t e, bool moved);
  /// Grains [b, e) back into the GrainStore (positions and velocities).
  void store(GrainStore& g, std::size_t b, std::size_t e) const;
};

/// A run of consecutive grains as structure-of-arrays, small enough for the L1 cache: the
/// integration unpacks the packed records into it, computes in SIMD lanes, and packs back.
struct StateChunk {
  static constexpr std::size_t kSize = 64;
  alignas(64) double x[kSize], y[kSize], z[kSize], r[kSize];
  alignas(64) double vx[kSize], vy[kSize], vz[kSize], wx[kSize], wy[kSize], wz[kSize];
  alignas(64) double fx[kSize], fy[kSize], fz[kSize], tx[kSize], ty[kSize], tz[kSize];

  /// Grains [b, b + n), n <= kSize: state from `packed`, loads from `load` (then zeroed).
  void unpack(const PackedState& packed, GrainLoad* load, std::size_t b, std::size_t n);
  /// Motion, and position if `moved`, back to `packed`.
  void pack(PackedState& packed, std::size_t b, std::size_t n, bool moved) const;
};

} // namespace ratchet::dem
