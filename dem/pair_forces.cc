// SPDX-License-Identifier: MIT
// Fine search over the Verlet list and grain-grain contact forces.
#include "dem/pair_forces.h"

#include "dem/simd_transpose.h"

#include <algorithm>
#include <cmath>

namespace ratchet::dem {

namespace {

inline double squared_norm(double dx, double dy, double dz) {
  return dx * dx + dy * dy + dz * dz;
}

/// Fine search over the candidates [k0, k1) of the flat list: writes the contacts (pair, type,
/// separation x_i - x_j) to the scratch buffers and returns their number.
template <bool kPeriodic>
std::size_t find_contacts(const NeighbourList& nl, const PackedPosition* __restrict at,
                          std::size_t k0, std::size_t k1, ThreadScratch& s) {
  const std::int32_t* __restrict sp = nl.species.data();
  const std::uint32_t* __restrict pi = nl.pair_i.data();
  const std::uint32_t* __restrict pj = nl.pair_j.data();
  const double* __restrict shift = kPeriodic ? nl.pair_shift.data() : nullptr;
  std::uint32_t* __restrict cio = s.contact_i.data();
  std::uint32_t* __restrict cjo = s.contact_j.data();
  std::int32_t* __restrict cto = s.contact_type.data();
  double* __restrict cdx = s.cdx.data();
  double* __restrict cdy = s.cdy.data();
  double* __restrict cdz = s.cdz.data();
  std::size_t nc = 0, k = k0;
#ifdef __AVX512F__
  const double* packed = &at->x;
  // Eight candidates at a time; the contacts among them are packed by compress.
  for (; k < k1; k += 8) {
    const __mmask8 live = k1 - k >= 8 ? 0xFF : static_cast<__mmask8>((1u << (k1 - k)) - 1);
    const __m256i vi = _mm256_maskz_loadu_epi32(live, pi + k);
    const __m256i vj = _mm256_maskz_loadu_epi32(live, pj + k);
    alignas(32) std::uint32_t ii[8], jj[8];
    _mm256_store_si256(reinterpret_cast<__m256i*>(ii), vi);
    _mm256_store_si256(reinterpret_cast<__m256i*>(jj), vj);
    __m512d at_i[4], at_j[4]; // x, y, z, r
    load_records4(packed, ii, at_i);
    load_records4(packed, jj, at_j);
    const __m512d dx = _mm512_sub_pd(at_i[0], at_j[0]);
    __m512d dy = _mm512_sub_pd(at_i[1], at_j[1]);
    if constexpr (kPeriodic) dy = _mm512_sub_pd(dy, _mm512_maskz_loadu_pd(live, shift + k));
    const __m512d dz = _mm512_sub_pd(at_i[2], at_j[2]);
    const __m512d rs = _mm512_add_pd(at_i[3], at_j[3]);
    const __m512d d2 = _mm512_fmadd_pd(dx, dx, _mm512_fmadd_pd(dy, dy, _mm512_mul_pd(dz, dz)));
    const __mmask8 touch = _mm512_mask_cmp_pd_mask(live, d2, _mm512_mul_pd(rs, rs), _CMP_LT_OQ);
    const __m256i type =
        _mm256_add_epi32(_mm256_mmask_i32gather_epi32(_mm256_setzero_si256(), live, vi, sp, 4),
                         _mm256_mmask_i32gather_epi32(_mm256_setzero_si256(), live, vj, sp, 4));
    // Compress in registers, then a full store (the buffers have room for eight more):
    // compress straight to memory is microcoded and slow on AMD Zen 4.
    auto store_i32 = [&](std::uint32_t* out, __m256i v) {
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + nc),
                          _mm256_maskz_compress_epi32(touch, v));
    };
    store_i32(cio, vi), store_i32(cjo, vj);
    store_i32(reinterpret_cast<std::uint32_t*>(cto), type);
    _mm512_storeu_pd(cdx + nc, _mm512_maskz_compress_pd(touch, dx));
    _mm512_storeu_pd(cdy + nc, _mm512_maskz_compress_pd(touch, dy));
    _mm512_storeu_pd(cdz + nc, _mm512_maskz_compress_pd(touch, dz));
    nc += static_cast<std::size_t>(__builtin_popcount(touch));
  }
#else
  // Branch-free compaction: always write, advance only on contact (a branch here would be
  // mispredicted often: a large fraction of the candidates touch).
  for (; k < k1; ++k) {
    const std::uint32_t i = pi[k], j = pj[k];
    const double dx = at[i].x - at[j].x, dz = at[i].z - at[j].z;
    const double dy = kPeriodic ? at[i].y - at[j].y - shift[k] : at[i].y - at[j].y;
    const double rs = at[i].r + at[j].r;
    cio[nc] = i, cjo[nc] = j, cto[nc] = sp[i] + sp[j];
    cdx[nc] = dx, cdy[nc] = dy, cdz[nc] = dz;
    nc += dx * dx + dy * dy + dz * dz < rs * rs;
  }
#endif
  return nc;
}

/// Pair forces of grains [begin, block_end) in three passes, so that the arithmetic vectorises:
/// (1) fine search over the candidates, collecting the contacts; (2) the contact law for all
/// contacts in SIMD lanes, into per-contact buffers; (3) scalar accumulation onto the grains
/// (and, on sampling steps, the big-on-small interface contacts). Grains at or past `end`
/// belong to other threads: their forces go to the scratch buffer.
template <bool kPeriodic, bool kEnergy, bool kPressure>
void pair_block(const GrainStore& g, const NeighbourList& nl, const PackedState& packed,
                const ContactTable& table, std::uint32_t begin, std::uint32_t block_end,
                std::uint32_t end, ThreadScratch& s) {
  const double* __restrict rad = g.radius.data(); // constant within a run: read it in place
  const Species* __restrict sp = g.species.data();
  const std::uint32_t* __restrict start = nl.pair_start.data();

  // (1) Fine search.
  const std::size_t candidates = start[block_end] - start[begin];
  if (s.contact_i.size() < candidates + 8) { // + 8: room for a full SIMD store at the end
    for (auto* v : {&s.contact_i, &s.contact_j}) v->resize(candidates + 8);
    s.contact_type.resize(candidates + 8);
    for (auto* v : {&s.cdx, &s.cdy, &s.cdz}) v->resize(candidates + 8);
  }
  const std::size_t nc =
      find_contacts<kPeriodic>(nl, packed.position.data(), start[begin], start[block_end], s);
  const std::uint32_t* __restrict cio = s.contact_i.data();
  const std::uint32_t* __restrict cjo = s.contact_j.data();
  const std::int32_t* __restrict cto = s.contact_type.data();
  const double* __restrict cdx = s.cdx.data();
  const double* __restrict cdy = s.cdy.data();
  const double* __restrict cdz = s.cdz.data();
  for (auto* v : {&s.cfx, &s.cfy, &s.cfz, &s.ccx, &s.ccy, &s.ccz}) v->resize(nc);
  for (auto* v : {&s.cvx, &s.cvy, &s.cvz, &s.cax, &s.cay, &s.caz, &s.crs}) v->resize(nc);

  // (2a) Kinematics of each contact: relative velocity v_i - v_j, the sum r_i w_i + r_j w_j
  // (the contact point's rotational velocity is minus its cross product with n), r_i + r_j.
  double* __restrict cvx = s.cvx.data();
  double* __restrict cvy = s.cvy.data();
  double* __restrict cvz = s.cvz.data();
  double* __restrict cax = s.cax.data();
  double* __restrict cay = s.cay.data();
  double* __restrict caz = s.caz.data();
  double* __restrict crs = s.crs.data();
  const PackedMotion* __restrict motion = packed.motion.data();
  std::size_t c0 = 0;
#ifdef __AVX512F__
  // Eight contacts at a time: eight records per side, transposed to component vectors.
  for (; c0 + 8 <= nc; c0 += 8) {
    __m512d record_i[8], record_j[8], mi[8], mj[8]; // vx, vy, vz, wx, wy, wz, r, -
    for (int k = 0; k < 8; ++k) {
      record_i[k] = _mm512_load_pd(&motion[cio[c0 + k]].vx);
      record_j[k] = _mm512_load_pd(&motion[cjo[c0 + k]].vx);
    }
    transpose8x8(record_i, mi);
    transpose8x8(record_j, mj);
    _mm512_storeu_pd(cvx + c0, _mm512_sub_pd(mi[0], mj[0]));
    _mm512_storeu_pd(cvy + c0, _mm512_sub_pd(mi[1], mj[1]));
    _mm512_storeu_pd(cvz + c0, _mm512_sub_pd(mi[2], mj[2]));
    _mm512_storeu_pd(cax + c0, _mm512_fmadd_pd(mi[6], mi[3], _mm512_mul_pd(mj[6], mj[3])));
    _mm512_storeu_pd(cay + c0, _mm512_fmadd_pd(mi[6], mi[4], _mm512_mul_pd(mj[6], mj[4])));
    _mm512_storeu_pd(caz + c0, _mm512_fmadd_pd(mi[6], mi[5], _mm512_mul_pd(mj[6], mj[5])));
    _mm512_storeu_pd(crs + c0, _mm512_add_pd(mi[6], mj[6]));
  }
#endif
  for (std::size_t c = c0; c < nc; ++c) {
    const PackedMotion &a = motion[cio[c]], &b = motion[cjo[c]];
    cvx[c] = a.vx - b.vx, cvy[c] = a.vy - b.vy, cvz[c] = a.vz - b.vz;
    cax[c] = a.r * a.wx + b.r * b.wx, cay[c] = a.r * a.wy + b.r * b.wy;
    caz[c] = a.r * a.wz + b.r * b.wz, crs[c] = a.r + b.r;
  }

  // (2b) Contact law, vectorised over contacts.
  double* __restrict ofx = s.cfx.data();
  double* __restrict ofy = s.cfy.data();
  double* __restrict ofz = s.cfz.data();
  double* __restrict ocx = s.ccx.data();
  double* __restrict ocy = s.ccy.data();
  double* __restrict ocz = s.ccz.data();
  // Coefficients by contact type, picked with two selects (vector blends): cheaper than a
  // gather from the three-entry tables.
  double kn[3], cn[3], ct[3], mu[3], inv_d[3];
  for (int t = 0; t < 3; ++t)
    kn[t] = table.pair[t].k_n, cn[t] = table.pair[t].c_n, ct[t] = table.pair[t].c_t,
    mu[t] = table.pair[t].mu, inv_d[t] = table.inv_min_diameter[t];
  double dissipation = 0, elastic = 0, max_overlap = s.max_overlap;
#pragma omp simd reduction(+ : dissipation, elastic) reduction(max : max_overlap)
  for (std::size_t c = 0; c < nc; ++c) {
    const double dx = cdx[c], dy = cdy[c], dz = cdz[c];
    const double d = std::sqrt(dx * dx + dy * dy + dz * dz), inv = 1.0 / d;
    const double nx = dx * inv, ny = dy * inv, nz = dz * inv, delta = crs[c] - d;
    const int type = cto[c];
    auto pick = [type](const double* v) { return type == 0 ? v[0] : type == 1 ? v[1] : v[2]; };
    const double ax = cax[c], ay = cay[c], az = caz[c];
    const double ux = cvx[c] - (ay * nz - az * ny);
    const double uy = cvy[c] - (az * nx - ax * nz);
    const double uz = cvz[c] - (ax * ny - ay * nx);
    double fx, fy, fz;
    const ContactCoefficients coefficients{pick(kn), pick(cn), pick(ct), pick(mu)};
    contact_force<kEnergy>(coefficients, delta, nx, ny, nz, ux, uy, uz, fx, fy, fz, &dissipation);
    ofx[c] = fx, ofy[c] = fy, ofz[c] = fz;
    ocx[c] = fy * nz - fz * ny, ocy[c] = fz * nx - fx * nz, ocz[c] = fx * ny - fy * nx;
    max_overlap = std::max(max_overlap, delta * pick(inv_d));
    if constexpr (kEnergy) elastic += 0.5 * coefficients.k_n * delta * delta;
  }

  // (3) Accumulate: force F on i and -F on j; torque r (F x n) on both (the contact point is
  // at -r_i n from i and +r_j n from j).
  GrainLoad* __restrict load = s.load.data();
  std::uint32_t hi = s.hi;
  std::size_t c = 0;
#ifdef __AVX512F__
  // Eight contacts at a time: transpose their six force components into one record each
  // (F, F x n), then one fused multiply-add per grain with the scale (+-1, r).
  const __m512d plus = _mm512_set1_pd(1.0), minus = _mm512_set1_pd(-1.0);
  for (; c + 8 <= nc; c += 8) {
    const __m512d fz = _mm512_loadu_pd(ofz + c), cz = _mm512_loadu_pd(ocz + c);
    const __m512d component[8] = {_mm512_loadu_pd(ofx + c),
                                  _mm512_loadu_pd(ofy + c),
                                  fz,
                                  _mm512_loadu_pd(ocx + c),
                                  _mm512_loadu_pd(ocy + c),
                                  cz,
                                  cz,
                                  cz};
    __m512d record[8]; // (fx, fy, fz, cx, cy, cz, -, -) as GrainLoad; padding never read
    transpose8x8(component, record);
    for (int k = 0; k < 8; ++k) {
      const std::uint32_t i = cio[c + k], j = cjo[c + k];
      double* li = load[i].f;
      double* lj = load[j].f;
      const __m512d scale_i = _mm512_mask_broadcastsd_pd(plus, 0xF8, _mm_load_sd(rad + i));
      _mm512_store_pd(li, _mm512_fmadd_pd(record[k], scale_i, _mm512_load_pd(li)));
      const __m512d scale_j = _mm512_mask_broadcastsd_pd(minus, 0xF8, _mm_load_sd(rad + j));
      _mm512_store_pd(lj, _mm512_fmadd_pd(record[k], scale_j, _mm512_load_pd(lj)));
      hi = std::max(hi, j + 1);
    }
  }
#endif
  for (; c < nc; ++c) {
    const std::uint32_t i = cio[c], j = cjo[c];
    const double ri = rad[i], rj = rad[j];
    GrainLoad& li = load[i];
    GrainLoad& lj = load[j];
    li.f[0] += ofx[c], li.f[1] += ofy[c], li.f[2] += ofz[c];
    li.t[0] += ri * ocx[c], li.t[1] += ri * ocy[c], li.t[2] += ri * ocz[c];
    lj.f[0] -= ofx[c], lj.f[1] -= ofy[c], lj.f[2] -= ofz[c];
    lj.t[0] += rj * ocx[c], lj.t[1] += rj * ocy[c], lj.t[2] += rj * ocz[c];
    hi = std::max(hi, j + 1);
  }
  if constexpr (kPressure) {
    for (c = 0; c < nc; ++c) {
      const std::uint32_t i = cio[c], j = cjo[c];
      const Species si = sp[i], sj = sp[j];
      const double dy = cdy[c], dz = cdz[c];
      const int pair_class = (si == big) + (sj == big); // 0 small-small, 1 mixed, 2 big-big
      s.virial_yy[pair_class] += ofy[c] * dy;
      s.virial_zz[pair_class] += ofz[c] * dz;
      if (si != sj && (si == big ? dz > 0 : dz < 0)) { // big grain above small grain
        const double d = std::sqrt(squared_norm(cdx[c], dy, dz)), ri = rad[i];
        // Contact point r_i along -n from grain i; downward force on the small grain positive.
        const PackedPosition& at = packed.position[i];
        const double py = at.y - ri * dy / d, pz = at.z - ri * dz / d;
        const double down = si == big ? ofz[c] : -ofz[c]; // ofz: force on grain i
        s.interface.push_back({si == big ? j : i, si == big ? i : j, py, pz, down});
      }
    }
  }
  // Loads on grains past `end` belong to other threads; the owner adds them after the barrier.
  s.lo = std::min(s.lo, end), s.hi = std::max(hi, end);
  s.dissipation += dissipation;
  s.elastic += elastic;
  s.max_overlap = max_overlap;
  s.pair_contacts += nc;
}

/// Grains in blocks, which bounds the per-contact buffers (blocks of 64 to 1,024 grains ran
/// at the same speed; one block per thread range measured about 2 % slower, within noise).
template <bool kPeriodic, bool kEnergy, bool kPressure>
void pair_kernel(const GrainStore& g, const NeighbourList& nl, const PackedState& packed,
                 const ContactTable& table, std::uint32_t begin, std::uint32_t end,
                 ThreadScratch& s) {
  constexpr std::uint32_t kBlock = 256;
  for (std::uint32_t b = begin; b < end; b += kBlock)
    pair_block<kPeriodic, kEnergy, kPressure>(g, nl, packed, table, b, std::min(end, b + kBlock),
                                              end, s);
}

template <bool kPeriodic>
void dispatch_flags(const GrainStore& g, const NeighbourList& nl, const PackedState& p,
                    const ContactTable& t, ForceFlags f, std::uint32_t b, std::uint32_t e,
                    ThreadScratch& s) {
  if (f.energy && f.pressure) return pair_kernel<kPeriodic, true, true>(g, nl, p, t, b, e, s);
  if (f.energy) return pair_kernel<kPeriodic, true, false>(g, nl, p, t, b, e, s);
  if (f.pressure) return pair_kernel<kPeriodic, false, true>(g, nl, p, t, b, e, s);
  pair_kernel<kPeriodic, false, false>(g, nl, p, t, b, e, s);
}

} // namespace

void compute_pair_forces(const GrainStore& g, const NeighbourList& nl, const PackedState& packed,
                         const ContactTable& table, bool periodic, ForceFlags flags,
                         std::uint32_t begin, std::uint32_t end, ThreadScratch& scratch) {
  if (periodic)
    dispatch_flags<true>(g, nl, packed, table, flags, begin, end, scratch);
  else
    dispatch_flags<false>(g, nl, packed, table, flags, begin, end, scratch);
}

} // namespace ratchet::dem
