// SPDX-License-Identifier: MIT
#include "packed_state.h"

#include "simd_transpose.h"

namespace ratchet::dem {

namespace {

void pack_positions(const GrainStore& g, PackedPosition* out, std::size_t b, std::size_t e) {
  std::size_t i = b;
#ifdef __AVX512F__
  for (; i + 8 <= e; i += 8) {
    const __m512d component[4] = {_mm512_loadu_pd(g.x.data() + i), _mm512_loadu_pd(g.y.data() + i),
                                  _mm512_loadu_pd(g.z.data() + i),
                                  _mm512_loadu_pd(g.radius.data() + i)};
    store_records4(component, &out[i].x);
  }
#endif
  for (; i < e; ++i) out[i] = {g.x[i], g.y[i], g.z[i], g.radius[i]};
}

void pack_motion(const GrainStore& g, PackedMotion* out, std::size_t b, std::size_t e) {
  std::size_t i = b;
#ifdef __AVX512F__
  for (; i + 8 <= e; i += 8) {
    const __m512d r = _mm512_loadu_pd(g.radius.data() + i);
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
    for (int k = 0; k < 8; ++k) _mm512_store_pd(&out[i + k].vx, record[k]);
  }
#endif
  for (; i < e; ++i)
    out[i] = {g.vx[i], g.vy[i], g.vz[i], g.wx[i], g.wy[i], g.wz[i], g.radius[i], 0.0};
}

} // namespace

void PackedState::fill(const GrainStore& g) {
  position.resize(g.size());
  motion.resize(g.size());
  update(g, 0, g.size(), true);
}

void PackedState::update(const GrainStore& g, std::size_t b, std::size_t e, bool drifted) {
  if (drifted) pack_positions(g, position.data(), b, e);
  pack_motion(g, motion.data(), b, e);
}

} // namespace ratchet::dem
