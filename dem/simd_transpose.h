// SPDX-License-Identifier: MIT
#pragma once
// 8 x 8 transpose of doubles in AVX-512 registers: between one vector per component of eight
// grains (or contacts) and one 64-byte record per grain, such as GrainLoad.

#ifdef __AVX512F__
#include <immintrin.h>

namespace ratchet::dem {

/// out[k] lane l = in[l] lane k, in three rounds of shuffles (24 in all).
inline void transpose8x8(const __m512d in[8], __m512d out[8]) {
  // Round 1: pairs within 128-bit lanes: (a0 b0 | a2 b2 | a4 b4 | a6 b6) and the odd ones.
  __m512d pair[8];
  for (int r = 0; r < 8; r += 2) {
    pair[r] = _mm512_unpacklo_pd(in[r], in[r + 1]);
    pair[r + 1] = _mm512_unpackhi_pd(in[r], in[r + 1]);
  }
  // Round 2: quadruples (a0 b0 c0 d0 | a4 b4 c4 d4) from 128-bit lanes 0 and 2 of two pairs.
  const __m512i even = _mm512_setr_epi64(0, 1, 8, 9, 4, 5, 12, 13);
  const __m512i odd = _mm512_setr_epi64(2, 3, 10, 11, 6, 7, 14, 15);
  __m512d quad[8]; // quad[h * 4 + k]: rows 4h..4h+3 of columns k and k + 4
  for (int h = 0; h < 2; ++h) {
    const __m512d* p = pair + 4 * h;
    quad[4 * h + 0] = _mm512_permutex2var_pd(p[0], even, p[2]);
    quad[4 * h + 1] = _mm512_permutex2var_pd(p[1], even, p[3]);
    quad[4 * h + 2] = _mm512_permutex2var_pd(p[0], odd, p[2]);
    quad[4 * h + 3] = _mm512_permutex2var_pd(p[1], odd, p[3]);
  }
  // Round 3: the low and high 256-bit halves of the two quadruples.
  for (int k = 0; k < 4; ++k) {
    out[k] = _mm512_shuffle_f64x2(quad[k], quad[4 + k], 0x44);
    out[k + 4] = _mm512_shuffle_f64x2(quad[k], quad[4 + k], 0xEE);
  }
}

} // namespace ratchet::dem
#endif
