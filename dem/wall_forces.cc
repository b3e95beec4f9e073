// SPDX-License-Identifier: MIT
// Fine search against the base and the vertical walls, and grain-wall contact forces.
// A grain near a joint of two segments or a convex corner sees the same closest point from
// both segments; it gets one force, from the face if it touches one, else from the vertex.
// The base plane needs no candidate list: one vector loop over the grains tests z < r.
#include "dem/wall_forces.h"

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
inline void apply_wall_contact(const GrainStore& g, const PackedMotion& m, std::uint32_t i,
                               const ContactCoefficients& c, double nx, double ny, double nz,
                               double delta, double& fxi, double& fyi, double& fzi, double& txi,
                               double& tyi, double& tzi, ThreadScratch& s) {
  const double r = g.radius[i];
  // Contact point velocity v - r w x n; the wall is at rest in the channel frame.
  const double ux = m.vx - r * (m.wy * nz - m.wz * ny);
  const double uy = m.vy - r * (m.wz * nx - m.wx * nz);
  const double uz = m.vz - r * (m.wx * ny - m.wy * nx);
  double cfx, cfy, cfz;
  contact_force<kEnergy>(c, delta, nx, ny, nz, ux, uy, uz, cfx, cfy, cfz, &s.dissipation);
  fxi += cfx, fyi += cfy, fzi += cfz;
  txi -= r * (ny * cfz - nz * cfy), tyi -= r * (nz * cfx - nx * cfz),
      tzi -= r * (nx * cfy - ny * cfx);
  s.max_overlap = std::max(s.max_overlap, delta / (2.0 * r));
  s.wall_push[g.species[i]] += cfy; // the axial push of side and end walls
  ++s.wall_contacts;
  if constexpr (kEnergy) s.wall_force_x += cfx, s.elastic += 0.5 * c.k_n * delta * delta;
}

template <bool kEnergy>
void wall_kernel(const GrainStore& g, const NeighbourList& nl, const PackedState& packed,
                 const ContactTable& table, const ChannelGeometry& geometry, std::uint32_t begin,
                 std::uint32_t end, ThreadScratch& s) {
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
    const PackedPosition& at = packed.position[i];
    const double x = at.x, y = at.y, z = at.z, r = at.r;
    const ContactCoefficients& coeff = table.wall[g.species[i]];
    double fxi = 0, fyi = 0, fzi = 0, txi = 0, tyi = 0, tzi = 0;
    int n_touch = 0;
    for (std::uint32_t k = c0; k < c1; ++k) {
      const int w = nl.wall_index[k];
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
      apply_wall_contact<kEnergy>(g, packed.motion[i], i, coeff, t.ex * inv, t.ey * inv, t.ez * inv,
                                  r - d, fxi, fyi, fzi, txi, tyi, tzi, s);
    }
    GrainLoad& l = s.load[i];
    l.f[0] += fxi, l.f[1] += fyi, l.f[2] += fzi;
    l.t[0] += txi, l.t[1] += tyi, l.t[2] += tzi;
  }
}

/// Base-plane contacts of the grains of a chunk, added to its forces. Branch-free over all
/// grains, in SIMD lanes: about a fifth of the bed touches the base, and a scalar pass over a
/// candidate list cost more than testing every grain on the chunk's contiguous arrays.
template <bool kEnergy, std::size_t kFixed>
void base_kernel(StateChunk& chunk, std::size_t n_any, const Species* __restrict sp,
                 const ContactTable& table, ThreadScratch& s) {
  const std::size_t n = kFixed > 0 ? kFixed : n_any; // a fixed trip count needs no epilogue
  const double* __restrict z = chunk.z;
  const double* __restrict rad = chunk.r;
  const double* __restrict vx = chunk.vx;
  const double* __restrict vy = chunk.vy;
  const double* __restrict vz = chunk.vz;
  const double* __restrict wx = chunk.wx;
  const double* __restrict wy = chunk.wy;
  double* __restrict fx = chunk.fx;
  double* __restrict fy = chunk.fy;
  double* __restrict fz = chunk.fz;
  double* __restrict tx = chunk.tx;
  double* __restrict ty = chunk.ty;
  const ContactCoefficients c0 = table.wall[small], c1 = table.wall[big];
  double dissipation = 0, elastic = 0, base_fx = 0, base_fz = 0, contacts = 0;
  double max_overlap = s.max_overlap;
#pragma omp simd reduction(+ : dissipation, elastic, base_fx, base_fz, contacts) \
    reduction(max : max_overlap)
  for (std::size_t i = 0; i < n; ++i) {
    const double r = rad[i], delta = r - z[i];
    const bool touch = delta > 0;
    const bool is_big = sp[i] == big;
    const ContactCoefficients c{is_big ? c1.k_n : c0.k_n, is_big ? c1.c_n : c0.c_n,
                                is_big ? c1.c_t : c0.c_t, is_big ? c1.mu : c0.mu};
    // n = (0, 0, 1); contact point velocity v - r w x n.
    double cfx, cfy, cfz, lost = 0;
    contact_force<kEnergy>(c, touch ? delta : 0.0, 0.0, 0.0, 1.0, vx[i] - r * wy[i],
                           vy[i] + r * wx[i], vz[i], cfx, cfy, cfz, &lost);
    cfx = touch ? cfx : 0.0, cfy = touch ? cfy : 0.0, cfz = touch ? cfz : 0.0;
    fx[i] += cfx, fy[i] += cfy, fz[i] += cfz;
    tx[i] += r * cfy, ty[i] -= r * cfx; // -r n x F
    base_fx += cfx, base_fz += cfz;
    contacts += touch ? 1.0 : 0.0;
    max_overlap = std::max(max_overlap, touch ? delta / (2.0 * r) : 0.0);
    if constexpr (kEnergy) {
      dissipation += touch ? lost : 0.0;
      elastic += touch ? 0.5 * c.k_n * delta * delta : 0.0;
    }
  }
  s.dissipation += dissipation, s.elastic += elastic, s.base_force_z += base_fz;
  if constexpr (kEnergy) s.wall_force_x += base_fx; // the base moves with the channel
  s.max_overlap = max_overlap;
  s.wall_contacts += static_cast<std::uint64_t>(contacts);
}

} // namespace

void compute_base_forces(StateChunk& chunk, std::size_t n, const Species* species,
                         const ContactTable& table, ForceFlags flags, ThreadScratch& scratch) {
  constexpr std::size_t full = StateChunk::kSize;
  if (flags.energy)
    n == full ? base_kernel<true, full>(chunk, n, species, table, scratch)
              : base_kernel<true, 0>(chunk, n, species, table, scratch);
  else
    n == full ? base_kernel<false, full>(chunk, n, species, table, scratch)
              : base_kernel<false, 0>(chunk, n, species, table, scratch);
}

void compute_wall_forces(const GrainStore& g, const NeighbourList& nl, const PackedState& packed,
                         const ContactTable& table, const ChannelGeometry& geometry,
                         ForceFlags flags, std::uint32_t begin, std::uint32_t end,
                         ThreadScratch& scratch) {
  if (flags.energy)
    wall_kernel<true>(g, nl, packed, table, geometry, begin, end, scratch);
  else
    wall_kernel<false>(g, nl, packed, table, geometry, begin, end, scratch);
}

} // namespace ratchet::dem
