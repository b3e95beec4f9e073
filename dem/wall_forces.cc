// SPDX-License-Identifier: MIT
// Fine search against the base and the vertical walls, and grain-wall contact forces.
// A grain near a joint of two segments or a convex corner sees the same closest point from
// both segments; it gets one force, from the face if it touches one, else from the vertex.
#include "contact_forces.h"

#include <algorithm>
#include <cmath>

namespace ratchet::dem {

namespace {

struct WallTouch {
  double ex, ey, ez; ///< from the closest wall point to the grain centre
  double d2;
  int segment;
  int vertex; ///< -1 for a face contact, else the vertex id of the closest point
  double shift;
};

constexpr int kMaxTouches = 16;

template <bool kEnergy>
inline void apply_wall_contact(GrainStore& g, std::uint32_t i, const ContactCoefficients& c,
                               bool base, double nx, double ny, double nz, double delta,
                               double& fxi, double& fyi, double& fzi, double& txi, double& tyi,
                               double& tzi, ThreadScratch& s) {
  const double r = g.radius[i];
  // Contact point velocity v - r w x n; the wall is at rest in the channel frame.
  const double ux = g.vx[i] - r * (g.wy[i] * nz - g.wz[i] * ny);
  const double uy = g.vy[i] - r * (g.wz[i] * nx - g.wx[i] * nz);
  const double uz = g.vz[i] - r * (g.wx[i] * ny - g.wy[i] * nx);
  double cfx, cfy, cfz;
  contact_force<kEnergy>(c, delta, nx, ny, nz, ux, uy, uz, cfx, cfy, cfz, &s.dissipation);
  fxi += cfx, fyi += cfy, fzi += cfz;
  txi -= r * (ny * cfz - nz * cfy), tyi -= r * (nz * cfx - nx * cfz),
      tzi -= r * (nx * cfy - ny * cfx);
  s.max_overlap = std::max(s.max_overlap, delta / (2.0 * r));
  if (!base) s.wall_push[g.species[i]] += cfy; // the push of side and end walls
  ++s.wall_contacts;
  if constexpr (kEnergy) s.wall_force_x += cfx, s.elastic += 0.5 * c.k_n * delta * delta;
}

template <bool kEnergy>
void wall_kernel(GrainStore& g, const NeighbourList& nl, const ContactTable& table,
                 const ChannelGeometry& geometry, std::uint32_t begin, std::uint32_t end,
                 ThreadScratch& s) {
  const auto& segs = geometry.segments();
  const double H = geometry.wall_height();
  WallTouch touch[kMaxTouches];
  // Only the grains with wall candidates (a fraction of the bed: the bottom layer and the
  // grains along the sidewalls).
  const auto first = std::lower_bound(nl.wall_grains.begin(), nl.wall_grains.end(), begin);
  const auto last = std::lower_bound(first, nl.wall_grains.end(), end);
  for (auto it = first; it != last; ++it) {
    const std::uint32_t i = *it;
    const std::uint32_t c0 = nl.wall_start[i], c1 = nl.wall_start[i + 1];
    const double x = g.x[i], y = g.y[i], z = g.z[i], r = g.radius[i];
    const ContactCoefficients& coeff = table.wall[g.species[i]];
    double fxi = 0, fyi = 0, fzi = 0, txi = 0, tyi = 0, tzi = 0;
    int n_touch = 0;
    for (std::uint32_t k = c0; k < c1; ++k) {
      const int w = nl.wall_index[k];
      if (w == kBaseWall) {
        if (z < r) {
          const double before = fzi;
          apply_wall_contact<kEnergy>(g, i, coeff, true, 0.0, 0.0, 1.0, r - z, fxi, fyi, fzi, txi,
                                      tyi, tzi, s);
          s.base_force_z += fzi - before;
        }
        continue;
      }
      const WallSegment& seg = segs[w];
      const double py = y - nl.wall_shift[k];
      double u = (x - seg.ax) * seg.tx + (py - seg.ay) * seg.ty;
      int vertex = -1;
      if (u <= 0) u = 0, vertex = seg.va;
      if (u >= seg.len) u = seg.len, vertex = seg.vb;
      const double ex = x - seg.ax - u * seg.tx, ey = py - seg.ay - u * seg.ty;
      const double ez = z > H ? z - H : 0.0; // above the wall: the rim is closest
      const double d2 = ex * ex + ey * ey + ez * ez;
      if (d2 >= r * r || d2 == 0.0 || n_touch == kMaxTouches) continue;
      touch[n_touch++] = {ex, ey, ez, d2, w, vertex, nl.wall_shift[k]};
    }
    for (int a = 0; a < n_touch; ++a) {
      const WallTouch& t = touch[a];
      if (t.vertex >= 0) {
        bool shadowed = false; // by a face contact of an adjacent segment, or an earlier copy
        for (int b = 0; b < n_touch && !shadowed; ++b) {
          if (b == a || touch[b].shift != t.shift) continue;
          const WallSegment& o = segs[touch[b].segment];
          const bool adjacent = o.va == t.vertex || o.vb == t.vertex;
          if (touch[b].vertex < 0 && adjacent) shadowed = true;
          if (touch[b].vertex == t.vertex && b < a) shadowed = true;
        }
        if (shadowed) continue;
      }
      const double d = std::sqrt(t.d2), inv = 1.0 / d;
      apply_wall_contact<kEnergy>(g, i, coeff, false, t.ex * inv, t.ey * inv, t.ez * inv, r - d,
                                  fxi, fyi, fzi, txi, tyi, tzi, s);
    }
    g.fx[i] += fxi, g.fy[i] += fyi, g.fz[i] += fzi;
    g.tx[i] += txi, g.ty[i] += tyi, g.tz[i] += tzi;
  }
}

} // namespace

void compute_wall_forces(GrainStore& g, const NeighbourList& nl, const ContactTable& table,
                         const ChannelGeometry& geometry, ForceFlags flags, std::uint32_t begin,
                         std::uint32_t end, ThreadScratch& scratch) {
  if (flags.energy)
    wall_kernel<true>(g, nl, table, geometry, begin, end, scratch);
  else
    wall_kernel<false>(g, nl, table, geometry, begin, end, scratch);
}

} // namespace ratchet::dem
