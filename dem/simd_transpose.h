// SPDX-License-Identifier: MIT
#pragma once
// Transposes of doubles in AVX-512 registers, between one vector per component of eight grains
// (or contacts) and one record per grain: 64-byte records such as GrainLoad, and 32-byte
// (x, y, z, r) records such as PackedPosition. Loads and shuffles instead of gathers, which
// cost about one cycle per element on AMD Zen 5.

#ifdef __AVX512F__
#include <cstdint>
#include <immintrin.h>

// GCC 12 warns inside its own AVX-512 intrinsics (the _mm512_undefined_pd they start from);
// the warning says nothing about this code, so it is silenced in the kernels that include this.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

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

/// The four components of eight 32-byte records as four vectors; two[k] holds records k and
/// k + 4.
inline void transpose_records4(const __m512d two[4], __m512d out[4]) {
  const __m512d ac01 = _mm512_unpacklo_pd(two[0], two[1]); // a0 a1 c0 c1 | a4 a5 c4 c5
  const __m512d bd01 = _mm512_unpackhi_pd(two[0], two[1]);
  const __m512d ac23 = _mm512_unpacklo_pd(two[2], two[3]);
  const __m512d bd23 = _mm512_unpackhi_pd(two[2], two[3]);
  const __m512i first = _mm512_setr_epi64(0, 1, 8, 9, 4, 5, 12, 13);
  const __m512i second = _mm512_setr_epi64(2, 3, 10, 11, 6, 7, 14, 15);
  out[0] = _mm512_permutex2var_pd(ac01, first, ac23);
  out[1] = _mm512_permutex2var_pd(bd01, first, bd23);
  out[2] = _mm512_permutex2var_pd(ac01, second, ac23);
  out[3] = _mm512_permutex2var_pd(bd01, second, bd23);
}

/// The four components of the 32-byte records base + 4 idx[k], k < 8, as four vectors.
inline void load_records4(const double* base, const std::uint32_t idx[8], __m512d out[4]) {
  __m512d two[4];
  for (int k = 0; k < 4; ++k)
    two[k] = _mm512_insertf64x4(_mm512_castpd256_pd512(_mm256_load_pd(base + 4 * idx[k])),
                                _mm256_load_pd(base + 4 * idx[k + 4]), 1);
  transpose_records4(two, out);
}

/// The same for the eight consecutive records at base.
inline void load_records4(const double* base, __m512d out[4]) {
  __m512d two[4];
  for (int k = 0; k < 4; ++k)
    two[k] = _mm512_insertf64x4(_mm512_castpd256_pd512(_mm256_load_pd(base + 4 * k)),
                                _mm256_load_pd(base + 4 * (k + 4)), 1);
  transpose_records4(two, out);
}

/// The inverse: four component vectors of eight grains to the records base + 4 k, k < 8.
inline void store_records4(const __m512d in[4], double* base) {
  const __m512d ab02 = _mm512_unpacklo_pd(in[0], in[1]); // a0 b0 | a2 b2 | a4 b4 | a6 b6
  const __m512d ab13 = _mm512_unpackhi_pd(in[0], in[1]);
  const __m512d cd02 = _mm512_unpacklo_pd(in[2], in[3]);
  const __m512d cd13 = _mm512_unpackhi_pd(in[2], in[3]);
  const __m512i first = _mm512_setr_epi64(0, 1, 8, 9, 4, 5, 12, 13);
  const __m512i second = _mm512_setr_epi64(2, 3, 10, 11, 6, 7, 14, 15);
  const __m512d two[4] = {
      _mm512_permutex2var_pd(ab02, first, cd02), _mm512_permutex2var_pd(ab13, first, cd13),
      _mm512_permutex2var_pd(ab02, second, cd02), _mm512_permutex2var_pd(ab13, second, cd13)};
  for (int k = 0; k < 4; ++k) {
    _mm256_store_pd(base + 4 * k, _mm512_castpd512_pd256(two[k]));
    _mm256_store_pd(base + 4 * (k + 4), _mm512_extractf64x4_pd(two[k], 1));
  }
}

} // namespace ratchet::dem
#endif
