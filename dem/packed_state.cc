// SPDX-License-Identifier: MIT
#include "dem/packed_state.h"

#include "dem/simd_transpose.h"

namespace ratchet::dem {

namespace {

/// Eight-grain groups go through the AVX-512 transposes; the rest, and builds without
/// AVX-512, through the scalar loops.
constexpr std::size_t kGroup = 8;

std::size_t vector_end(std::size_t b, std::size_t e) {
#ifdef __AVX512F__
  return b + (e - b) / kGroup * kGroup;
#else
  (void)e;
  return b;
#endif
}

} // namespace

void PackedState::fill(const GrainStore& g) {
  position.resize(g.size());
  motion.resize(g.size());
  update(g, 0, g.size(), true);
}

void PackedState::update(const GrainStore& g, std::size_t b, std::size_t e, bool moved) {
  const std::size_t v = vector_end(b, e);
#ifdef __AVX512F__
  for (std::size_t i = b; i < v; i += kGroup) {
    const __m512d r = _mm512_loadu_pd(g.radius.data() + i);
    if (moved) {
      const __m512d p[4] = {_mm512_loadu_pd(g.x.data() + i), _mm512_loadu_pd(g.y.data() + i),
                            _mm512_loadu_pd(g.z.data() + i), r};
      store_records4(p, &position[i].x);
    }
    const __m512d component[8] = {_mm512_loadu_pd(g.vx.data() + i),
                                  _mm512_loadu_pd(g.vy.data() + i),
                                  _mm512_loadu_pd(g.vz.data() + i),
                                  _mm512_loadu_pd(g.wx.data() + i),
                                  _mm512_loadu_pd(g.wy.data() + i),
                                  _mm512_loadu_pd(g.wz.data() + i),
                                  r,
                                  r};
    __m512d record[8];
    transpose8x8(component, record);
    for (std::size_t k = 0; k < kGroup; ++k) _mm512_store_pd(&motion[i + k].vx, record[k]);
  }
#endif
  for (std::size_t i = v; i < e; ++i) {
    if (moved) position[i] = {g.x[i], g.y[i], g.z[i], g.radius[i]};
    motion[i] = {g.vx[i], g.vy[i], g.vz[i], g.wx[i], g.wy[i], g.wz[i], g.radius[i], 0.0};
  }
}

void PackedState::store(GrainStore& g, std::size_t b, std::size_t e) const {
  for (std::size_t i = b; i < e; ++i) {
    const PackedPosition& p = position[i];
    const PackedMotion& m = motion[i];
    g.x[i] = p.x, g.y[i] = p.y, g.z[i] = p.z;
    g.vx[i] = m.vx, g.vy[i] = m.vy, g.vz[i] = m.vz;
    g.wx[i] = m.wx, g.wy[i] = m.wy, g.wz[i] = m.wz;
  }
}

void StateChunk::unpack(const PackedState& packed, GrainLoad* load, std::size_t b, std::size_t n) {
  const std::size_t v = vector_end(0, n);
#ifdef __AVX512F__
  for (std::size_t k = 0; k < v; k += kGroup) {
    __m512d p[4];
    load_records4(&packed.position[b + k].x, p);
    _mm512_store_pd(x + k, p[0]), _mm512_store_pd(y + k, p[1]);
    _mm512_store_pd(z + k, p[2]), _mm512_store_pd(r + k, p[3]);
    __m512d record[8], component[8];
    for (std::size_t l = 0; l < kGroup; ++l)
      record[l] = _mm512_load_pd(&packed.motion[b + k + l].vx);
    transpose8x8(record, component);
    double* velocity[6] = {vx + k, vy + k, vz + k, wx + k, wy + k, wz + k};
    for (int c = 0; c < 6; ++c) _mm512_store_pd(velocity[c], component[c]);
    for (std::size_t l = 0; l < kGroup; ++l) {
      record[l] = _mm512_load_pd(load[b + k + l].f);
      _mm512_store_pd(load[b + k + l].f, _mm512_setzero_pd());
    }
    transpose8x8(record, component);
    double* force[6] = {fx + k, fy + k, fz + k, tx + k, ty + k, tz + k};
    for (int c = 0; c < 6; ++c) _mm512_store_pd(force[c], component[c]);
  }
#endif
  for (std::size_t k = v; k < n; ++k) {
    const PackedPosition& p = packed.position[b + k];
    const PackedMotion& m = packed.motion[b + k];
    GrainLoad& l = load[b + k];
    x[k] = p.x, y[k] = p.y, z[k] = p.z, r[k] = p.r;
    vx[k] = m.vx, vy[k] = m.vy, vz[k] = m.vz, wx[k] = m.wx, wy[k] = m.wy, wz[k] = m.wz;
    fx[k] = l.f[0], fy[k] = l.f[1], fz[k] = l.f[2], tx[k] = l.t[0], ty[k] = l.t[1], tz[k] = l.t[2];
    l = GrainLoad{};
  }
}

void StateChunk::pack(PackedState& packed, std::size_t b, std::size_t n, bool moved) const {
  const std::size_t v = vector_end(0, n);
#ifdef __AVX512F__
  for (std::size_t k = 0; k < v; k += kGroup) {
    const __m512d radius = _mm512_load_pd(r + k);
    if (moved) {
      const __m512d p[4] = {_mm512_load_pd(x + k), _mm512_load_pd(y + k), _mm512_load_pd(z + k),
                            radius};
      store_records4(p, &packed.position[b + k].x);
    }
    const __m512d component[8] = {_mm512_load_pd(vx + k),
                                  _mm512_load_pd(vy + k),
                                  _mm512_load_pd(vz + k),
                                  _mm512_load_pd(wx + k),
                                  _mm512_load_pd(wy + k),
                                  _mm512_load_pd(wz + k),
                                  radius,
                                  radius};
    __m512d record[8];
    transpose8x8(component, record);
    for (std::size_t l = 0; l < kGroup; ++l)
      _mm512_store_pd(&packed.motion[b + k + l].vx, record[l]);
  }
#endif
  for (std::size_t k = v; k < n; ++k) {
    if (moved) packed.position[b + k] = {x[k], y[k], z[k], r[k]};
    packed.motion[b + k] = {vx[k], vy[k], vz[k], wx[k], wy[k], wz[k], r[k], 0.0};
  }
}

} // namespace ratchet::dem
