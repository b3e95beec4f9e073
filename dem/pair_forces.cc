// SPDX-License-Identifier: MIT
// Fine search over the Verlet list and grain-grain contact forces.
#include "contact_forces.h"

#include <algorithm>
#include <cmath>

namespace ratchet::dem {

ContactTable::ContactTable(const ContactParameters& p, const SpeciesParameters& sp) {
  const double ms = sp.mass(small), mb = sp.mass(big);
  pair[0] = make_coefficients(p, effective_mass(ms, ms));
  pair[1] = make_coefficients(p, effective_mass(ms, mb));
  pair[2] = make_coefficients(p, effective_mass(mb, mb));
  wall[0] = make_coefficients(p, ms);
  wall[1] = make_coefficients(p, mb);
}

void ThreadScratch::resize(std::size_t n) {
  for (auto* v : {&fx, &fy, &fz, &tx, &ty, &tz}) v->assign(n, 0.0);
  lo = static_cast<std::uint32_t>(n), hi = 0;
}

void ThreadScratch::clear_scratch() {
  for (auto* v : {&fx, &fy, &fz, &tx, &ty, &tz})
    if (hi > lo) std::fill(v->begin() + lo, v->begin() + hi, 0.0);
  lo = static_cast<std::uint32_t>(fx.size()), hi = 0;
}

void ThreadScratch::reset_counters() {
  dissipation = elastic = wall_force_x = base_force_z = max_overlap = 0;
  pair_contacts = wall_contacts = 0;
  interface.clear();
}

namespace {

template <bool kPeriodic, bool kEnergy, bool kPressure>
void pair_kernel(GrainStore& g, const NeighbourList& nl, const ContactTable& table,
                 std::uint32_t begin, std::uint32_t end, ThreadScratch& s) {
  const double* __restrict x = g.x.data();
  const double* __restrict y = g.y.data();
  const double* __restrict z = g.z.data();
  const double* __restrict vx = g.vx.data();
  const double* __restrict vy = g.vy.data();
  const double* __restrict vz = g.vz.data();
  const double* __restrict wx = g.wx.data();
  const double* __restrict wy = g.wy.data();
  const double* __restrict wz = g.wz.data();
  const double* __restrict rad = g.radius.data();
  const Species* __restrict sp = g.species.data();
  double* __restrict fx = g.fx.data();
  double* __restrict fy = g.fy.data();
  double* __restrict fz = g.fz.data();
  double* __restrict tx = g.tx.data();
  double* __restrict ty = g.ty.data();
  double* __restrict tz = g.tz.data();
  const std::uint32_t* __restrict start = nl.pair_start.data();
  const std::uint32_t* __restrict pj = nl.pair_j.data();
  const double* __restrict shift = kPeriodic ? nl.pair_shift.data() : nullptr;
  double dissipation = 0, elastic = 0, max_overlap = s.max_overlap;
  std::uint64_t contacts = 0;
  std::uint32_t lo = s.lo, hi = s.hi;

  for (std::uint32_t i = begin; i < end; ++i) {
    const double xi = x[i], yi = y[i], zi = z[i], ri = rad[i];
    double fxi = 0, fyi = 0, fzi = 0, txi = 0, tyi = 0, tzi = 0;
    for (std::uint32_t k = start[i]; k < start[i + 1]; ++k) {
      const std::uint32_t j = pj[k];
      const double dx = xi - x[j];
      const double dy = kPeriodic ? yi - y[j] - shift[k] : yi - y[j];
      const double dz = zi - z[j];
      const double rs = ri + rad[j];
      const double d2 = dx * dx + dy * dy + dz * dz;
      if (d2 >= rs * rs) continue;
      const double d = std::sqrt(d2), inv = 1.0 / d;
      const double nx = dx * inv, ny = dy * inv, nz = dz * inv, delta = rs - d;
      const double rj = rad[j];
      // Contact-point velocity of i relative to j: v_i - v_j - (r_i w_i + r_j w_j) x n.
      const double ax = ri * wx[i] + rj * wx[j], ay = ri * wy[i] + rj * wy[j],
                   az = ri * wz[i] + rj * wz[j];
      const double ux = vx[i] - vx[j] - (ay * nz - az * ny);
      const double uy = vy[i] - vy[j] - (az * nx - ax * nz);
      const double uz = vz[i] - vz[j] - (ax * ny - ay * nx);
      double cfx, cfy, cfz;
      contact_force<kEnergy>(table.pair[sp[i] + sp[j]], delta, nx, ny, nz, ux, uy, uz, cfx, cfy,
                             cfz, &dissipation);
      ++contacts;
      if constexpr (kEnergy) elastic += 0.5 * table.pair[sp[i] + sp[j]].k_n * delta * delta;
      max_overlap = std::max(max_overlap, delta / (2.0 * std::min(ri, rj)));
      // Torque about each centre from the force at the contact point: -r (n x F).
      const double cx = ny * cfz - nz * cfy, cy = nz * cfx - nx * cfz, cz = nx * cfy - ny * cfx;
      fxi += cfx, fyi += cfy, fzi += cfz;
      txi -= ri * cx, tyi -= ri * cy, tzi -= ri * cz;
      if (j < end) {
        fx[j] -= cfx, fy[j] -= cfy, fz[j] -= cfz;
        tx[j] -= rj * cx, ty[j] -= rj * cy, tz[j] -= rj * cz;
      } else {
        s.fx[j] -= cfx, s.fy[j] -= cfy, s.fz[j] -= cfz;
        s.tx[j] -= rj * cx, s.ty[j] -= rj * cy, s.tz[j] -= rj * cz;
        lo = std::min(lo, j), hi = std::max(hi, j + 1);
      }
      if constexpr (kPressure) {
        if (sp[i] != sp[j]) {
          const bool i_big = sp[i] == big;
          const bool big_above = i_big ? dz > 0 : dz < 0;
          if (big_above) {
            // Contact point lies r_i along -n from grain i.
            const double py = yi - ri * ny, pz = zi - ri * nz;
            const double down = i_big ? -cfz : cfz; // force on small grain, downward positive
            s.interface.push_back({i_big ? j : i, i_big ? i : j, py, pz, down});
          }
        }
      }
    }
    fx[i] += fxi, fy[i] += fyi, fz[i] += fzi;
    tx[i] += txi, ty[i] += tyi, tz[i] += tzi;
  }
  s.lo = lo, s.hi = hi;
  s.dissipation += dissipation;
  s.elastic += elastic;
  s.max_overlap = max_overlap;
  s.pair_contacts += contacts;
}

template <bool kPeriodic>
void dispatch_flags(GrainStore& g, const NeighbourList& nl, const ContactTable& t, ForceFlags f,
                    std::uint32_t b, std::uint32_t e, ThreadScratch& s) {
  if (f.energy && f.pressure) return pair_kernel<kPeriodic, true, true>(g, nl, t, b, e, s);
  if (f.energy) return pair_kernel<kPeriodic, true, false>(g, nl, t, b, e, s);
  if (f.pressure) return pair_kernel<kPeriodic, false, true>(g, nl, t, b, e, s);
  pair_kernel<kPeriodic, false, false>(g, nl, t, b, e, s);
}

} // namespace

void compute_pair_forces(GrainStore& g, const NeighbourList& nl, const ContactTable& table,
                         bool periodic, ForceFlags flags, std::uint32_t begin, std::uint32_t end,
                         ThreadScratch& scratch) {
  if (periodic)
    dispatch_flags<true>(g, nl, table, flags, begin, end, scratch);
  else
    dispatch_flags<false>(g, nl, table, flags, begin, end, scratch);
}

} // namespace ratchet::dem
