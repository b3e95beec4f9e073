// SPDX-License-Identifier: MIT
// Velocity-Verlet time integration and the force pipeline of one step.
#include "dem_system.h"
#include "simd_transpose.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace ratchet::dem {

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}
/// Threads to use: the requested number, or for 0 one per 3000 grains, at most all cores.
int choose_threads(int requested, long long grains) {
  if (requested > 0) return requested;
#ifdef _OPENMP
  const long long wanted = std::max(1LL, grains / 3000);
  return static_cast<int>(std::min<long long>(omp_get_max_threads(), wanted));
#else
  (void)grains;
  return 1;
#endif
}

/// Velocity-Verlet kicks and drift of grains [b, e): `Kicks` half kicks v += h F/m (two fuse
/// the closing half kick of one step with the opening one of the next: the same arithmetic as
/// two passes, one sweep through memory), then, if `Drift`, x += dt v. Returns the largest
/// squared displacement since the last list build (0 without drift).
template <int Kicks, bool Drift>
double kick_drift(GrainStore& g, const NeighbourList& nl, PackedState& packed, std::uint32_t b,
                  std::uint32_t e, double h, double dt) {
  double* __restrict x = g.x.data();
  double* __restrict y = g.y.data();
  double* __restrict z = g.z.data();
  double* __restrict vx = g.vx.data();
  double* __restrict vy = g.vy.data();
  double* __restrict vz = g.vz.data();
  double* __restrict wx = g.wx.data();
  double* __restrict wy = g.wy.data();
  double* __restrict wz = g.wz.data();
  const double* __restrict fx = g.fx.data();
  const double* __restrict fy = g.fy.data();
  const double* __restrict fz = g.fz.data();
  const double* __restrict tx = g.tx.data();
  const double* __restrict ty = g.ty.data();
  const double* __restrict tz = g.tz.data();
  const double* __restrict inv_m = g.inv_mass.data();
  const double* __restrict inv_i = g.inv_inertia.data();
  const double* __restrict x0 = nl.x0.data();
  const double* __restrict y0 = nl.y0.data();
  const double* __restrict z0 = nl.z0.data();
  double max_d2 = 0;
  // size_t index: with a 32-bit one GCC has to allow wrap-around and emits gathers.
#pragma omp simd reduction(max : max_d2)
  for (std::size_t i = b; i < e; ++i) {
    const double im = inv_m[i], ii = inv_i[i];
    for (int k = 0; k < Kicks; ++k) {
      vx[i] += h * fx[i] * im, vy[i] += h * fy[i] * im, vz[i] += h * fz[i] * im;
      wx[i] += h * tx[i] * ii, wy[i] += h * ty[i] * ii, wz[i] += h * tz[i] * ii;
    }
    if constexpr (Drift) {
      x[i] += dt * vx[i], y[i] += dt * vy[i], z[i] += dt * vz[i];
      const double dx = x[i] - x0[i], dy = y[i] - y0[i], dz = z[i] - z0[i];
      max_d2 = std::max(max_d2, dx * dx + dy * dy + dz * dz);
    }
  }
  packed.update(g, b, e, Drift);
  return max_d2;
}

int thread_id() {
#ifdef _OPENMP
  return omp_get_thread_num();
#else
  return 0;
#endif
}
} // namespace

void IntegrationParameters::declare(ParameterRegistry& r) {
  RegistrySection s(r, "integration");
  r.add("steps per collision", steps_per_collision, "-", 2.0, 1e5,
        "Time step dt = t_c / this, with t_c the small-small contact duration (1.611e-3 at "
        "k_n = 1e6); the paper's choice is 50.");
  r.add("skin", skin, "d_s", 0.01, 5.0,
        "Verlet skin: lists are rebuilt once a grain has moved half of it.");
  r.add("threads", threads, "-", 0, 1024,
        "OpenMP threads; 0 chooses one thread per 3000 grains, at most all cores (below that, "
        "the two barriers per step cost more than a second thread gains).");
}

DemSystem::DemSystem(const SpeciesParameters& species, const ContactParameters& contact,
                     const ChannelGeometry& geometry, const IntegrationParameters& integration,
                     const ShakingParameters& shaking)
    : species_(species), geometry_(geometry), table_(contact, species),
      search_(geometry, integration.skin,
              choose_threads(integration.threads, species.small_count + species.big_count)),
      skin_(integration.skin),
      threads_(choose_threads(integration.threads, species.small_count + species.big_count)) {
  const double m_ss = effective_mass(species.mass(small), species.mass(small));
  // t_c as the paper's reference defines it: pi / sqrt(k_n/m_e - (c_n/2m_e)^2).
  collision_time_ =
      NormalImpactTheory(table_.pair[0].k_n, table_.pair[0].c_n, m_ss).unclamped_duration();
  dt_ = collision_time_ / integration.steps_per_collision;
  drive.amplitude = shaking.amplitude;
  drive.omega = shaking.omega();
  drive.on = false;
  axial_force_ = {shaking.small_axial_force, shaking.big_axial_force};
  scratch_.resize(threads_);
}

void DemSystem::remove_lost_grains() {
  for (std::size_t i = grains_.size(); i-- > 0;) {
    const bool outside =
        grains_.z[i] < -grains_.radius[i] || !geometry_.contains(grains_.x[i], grains_.y[i]);
    if (outside) {
      ++lost[grains_.species[i]];
      grains_.remove(i);
    }
  }
}

void DemSystem::rebuild() {
#pragma omp parallel num_threads(threads_)
  rebuild_team();
}

void DemSystem::rebuild_team() {
  const auto t0 = Clock::now();
#pragma omp single
  remove_lost_grains();
  search_.build_team(grains_, nl_);
#pragma omp single
  {
    for (auto& s : scratch_)
      if (s.load.size() != grains_.size()) s.resize(grains_.size());
    packed_.fill(grains_);
    times_.broad_search += seconds_since(t0);
  }
}

void DemSystem::prepare() {
  grains_.resize_forces();
  rebuild();
  evaluate_forces({});
}

void DemSystem::evaluate_forces(ForceFlags flags) {
#pragma omp parallel num_threads(threads_)
  {
    const int t = thread_id();
    force_phase(t, time, flags);
#pragma omp barrier
    reduce_phase(t);
  }
}

void DemSystem::step(ForceFlags flags) {
  advance(1, flags, flags.pressure);
}

void DemSystem::advance(std::uint64_t n, ForceFlags flags, bool pressure_on_last) {
  if (n == 0) return;
  const double t_begin = time, dt = dt_, h = 0.5 * dt_;
  const double threshold = 0.25 * skin_ * skin_;
  std::vector<double> displacement(threads_, 0.0);
  std::vector<EnergyLedger> partial(threads_);
  // One parallel region for all n steps: threads meet at two barriers per step instead of
  // forking and joining twice.
#pragma omp parallel num_threads(threads_)
  {
    const int t = thread_id();
    GrainStore& g = grains_;
    {
      const auto t0 = Clock::now();
      displacement[t] = kick_drift<1, true>(g, nl_, packed_, nl_.split[t], nl_.split[t + 1], h, dt);
      if (t == 0) times_.integration += seconds_since(t0);
    }
    for (std::uint64_t k = 0; k < n; ++k) {
#pragma omp barrier
      double max_d2 = 0;
      for (double d : displacement) max_d2 = std::max(max_d2, d);
      if (max_d2 > threshold) rebuild_team(); // same decision on every thread
      ForceFlags f = flags;
      f.pressure = pressure_on_last && k + 1 == n;
      const double tk = t_begin + static_cast<double>(k + 1) * dt;
      force_phase(t, tk, f);
#pragma omp barrier
      const auto t1 = Clock::now();
      reduce_phase(t);
      // Closing half kick of this step and, unless it is the last, the opening half kick and
      // drift of the next.
      const std::uint32_t b = nl_.split[t], e = nl_.split[t + 1];
      const bool last = k + 1 == n;
      double body = 0;
      if (f.energy || last) {
        kick_drift<1, false>(g, nl_, packed_, b, e, h, dt);
        if (f.energy)
          for (std::uint32_t i = b; i < e; ++i)
            body += g.mass[i] * axial_force_[g.species[i]] * g.vy[i];
        max_d2 = last ? 0 : kick_drift<1, true>(g, nl_, packed_, b, e, h, dt);
      } else {
        max_d2 = kick_drift<2, true>(g, nl_, packed_, b, e, h, dt);
      }
      displacement[t] = max_d2;
      if (f.energy) {
        // Lab-frame energy flows of this step, rectangle rule at the force evaluation time.
        const ThreadScratch& s = scratch_[t];
        partial[t].dissipated += dt * s.dissipation;
        partial[t].wall_work += dt * drive.velocity(tk - drive_start) * s.wall_force_x;
        partial[t].body_work += dt * body;
      }
      if (t == 0) times_.integration += seconds_since(t1);
    }
  }
  time = t_begin + static_cast<double>(n) * dt;
  steps += n;
  wall_push_steps_ += n;
  for (const auto& p : partial) {
    ledger.dissipated += p.dissipated;
    ledger.wall_work += p.wall_work;
    ledger.body_work += p.body_work;
  }
}

void DemSystem::force_phase(int t, double at_time, ForceFlags flags) {
  GrainStore& g = grains_;
  const std::uint32_t b = nl_.split[t], e = nl_.split[t + 1];
  const double frame_acc = drive.frame_acceleration(at_time - drive_start);
  ThreadScratch& s = scratch_[t];
  s.clear_scratch();
  s.dissipation = s.elastic = s.wall_force_x = s.base_force_z = 0;
  s.pair_contacts = s.wall_contacts = 0;
  s.interface.clear();
  const auto t0 = Clock::now();
  compute_pair_forces(g, nl_, packed_, table_, geometry_.periodic(), flags, b, e, s);
  const auto t1 = Clock::now();
  compute_wall_forces(g, nl_, table_, geometry_, flags, b, e, s);
  {
    // Contact loads plus the body forces: inertial (channel frame), the extra axial force per
    // species, gravity.
    double* __restrict fx = g.fx.data();
    double* __restrict fy = g.fy.data();
    double* __restrict fz = g.fz.data();
    double* __restrict tx = g.tx.data();
    double* __restrict ty = g.ty.data();
    double* __restrict tz = g.tz.data();
    const double* __restrict mass = g.mass.data();
    const Species* __restrict sp = g.species.data();
    GrainLoad* __restrict load = s.load.data();
    const double a_small = axial_force_[small], a_big = axial_force_[big], grav = gravity;
    std::size_t i = b;
#ifdef __AVX512F__
    // Eight grains at a time: their records transposed to one vector per component.
    for (; i + 8 <= e; i += 8) {
      __m512d record[8], component[8];
      for (int k = 0; k < 8; ++k) {
        record[k] = _mm512_load_pd(load[i + k].f);
        _mm512_store_pd(load[i + k].f, _mm512_setzero_pd());
      }
      transpose8x8(record, component);
      const __m512d m = _mm512_loadu_pd(mass + i);
      const __m512i species =
          _mm512_cvtepu8_epi64(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(sp + i)));
      const __mmask8 is_big = _mm512_cmpeq_epi64_mask(species, _mm512_set1_epi64(big));
      const __m512d axial =
          _mm512_mask_blend_pd(is_big, _mm512_set1_pd(a_small), _mm512_set1_pd(a_big));
      _mm512_storeu_pd(fx + i, _mm512_fmadd_pd(m, _mm512_set1_pd(frame_acc), component[0]));
      _mm512_storeu_pd(fy + i, _mm512_fmadd_pd(m, axial, component[1]));
      _mm512_storeu_pd(fz + i, _mm512_fnmadd_pd(m, _mm512_set1_pd(grav), component[2]));
      _mm512_storeu_pd(tx + i, component[4]);
      _mm512_storeu_pd(ty + i, component[5]);
      _mm512_storeu_pd(tz + i, component[6]);
    }
#endif
    for (; i < e; ++i) {
      const double m = mass[i];
      GrainLoad& l = load[i];
      fx[i] = m * frame_acc + l.f[0];
      fy[i] = m * (sp[i] == big ? a_big : a_small) + l.f[1];
      fz[i] = l.f[2] - m * grav;
      tx[i] = l.t[0], ty[i] = l.t[1], tz[i] = l.t[2];
      l = GrainLoad{};
    }
  }
  compute_base_forces(g, table_, flags, b, e, s);
  if (t == 0) {
    times_.pair_forces += std::chrono::duration<double>(t1 - t0).count();
    times_.wall_forces += seconds_since(t1);
  }
}

void DemSystem::reduce_phase(int t) {
  // Add the forces other threads put on this thread's grains, in thread order.
  GrainStore& g = grains_;
  const std::uint32_t b = nl_.split[t], e = nl_.split[t + 1];
  for (int u = 0; u < threads_; ++u) {
    if (u == t) continue;
    const ThreadScratch& o = scratch_[u];
    const std::uint32_t lo = std::max(o.lo, b), hi = std::min(o.hi, e);
    for (std::size_t i = lo; i < hi; ++i) {
      const GrainLoad& l = o.load[i];
      g.fx[i] += l.f[0], g.fy[i] += l.f[1], g.fz[i] += l.f[2];
      g.tx[i] += l.t[0], g.ty[i] += l.t[1], g.tz[i] += l.t[2];
    }
  }
}

double DemSystem::max_overlap() const {
  double m = 0;
  for (const auto& s : scratch_) m = std::max(m, s.max_overlap);
  return m;
}

std::vector<double> DemSystem::wall_push_state() const {
  std::vector<double> r{static_cast<double>(wall_push_steps_)};
  for (const auto& s : scratch_) r.push_back(s.wall_push[0]), r.push_back(s.wall_push[1]);
  return r;
}

void DemSystem::restore_wall_push_state(const std::vector<double>& r) {
  if (r.size() != 1 + 2 * scratch_.size())
    throw std::runtime_error("checkpoint was written with another thread count");
  wall_push_steps_ = static_cast<std::uint64_t>(r[0]);
  for (std::size_t t = 0; t < scratch_.size(); ++t)
    scratch_[t].wall_push[0] = r[1 + 2 * t], scratch_[t].wall_push[1] = r[2 + 2 * t];
}

std::array<double, 2> DemSystem::take_wall_push() {
  double sum[2] = {0, 0}, mass[2] = {0, 0};
  for (auto& s : scratch_) {
    sum[0] += s.wall_push[0], sum[1] += s.wall_push[1];
    s.wall_push[0] = s.wall_push[1] = 0;
  }
  for (std::size_t i = 0; i < grains_.size(); ++i) mass[grains_.species[i]] += grains_.mass[i];
  std::array<double, 2> push{0, 0};
  for (int sp = 0; sp < 2; ++sp)
    push[sp] = mass[sp] > 0 && wall_push_steps_ > 0 ? sum[sp] / (wall_push_steps_ * mass[sp]) : 0;
  wall_push_steps_ = 0;
  return push;
}

void DemSystem::restore_max_overlap(double m) {
  reset_max_overlap();
  if (scratch_.empty()) scratch_.resize(threads_);
  scratch_[0].max_overlap = m;
}

void DemSystem::reset_max_overlap() {
  for (auto& s : scratch_) s.max_overlap = 0;
}

std::uint64_t DemSystem::contacts() const {
  std::uint64_t c = 0;
  for (const auto& s : scratch_) c += s.pair_contacts + s.wall_contacts;
  return c;
}

double DemSystem::elastic_energy() const {
  double e = 0;
  for (const auto& s : scratch_) e += s.elastic;
  return e;
}

double DemSystem::base_force() const {
  double f = 0;
  for (const auto& s : scratch_) f += s.base_force_z;
  return f;
}

std::vector<InterfaceContact> DemSystem::interface_contacts() const {
  std::vector<InterfaceContact> all;
  for (const auto& s : scratch_) all.insert(all.end(), s.interface.begin(), s.interface.end());
  return all;
}

} // namespace ratchet::dem
