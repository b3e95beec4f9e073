// SPDX-License-Identifier: MIT
// Velocity-Verlet time integration and the force pipeline of one step. Inside advance() the
// state lives in the PackedState (see packed_state.h); the GrainStore is updated at the end.
#include "dem/dem_system.h"

#include "dem/pair_forces.h"
#include "dem/wall_forces.h"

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

/// The opening half kick v += h F/m and drift x += dt v of grains [b, e) on the GrainStore,
/// which holds the forces of the last evaluation; then the grains are packed for the time
/// loop. Returns the largest squared displacement since the last list build.
double opening_kick_drift(GrainStore& g, const NeighbourList& nl, PackedState& packed,
                          std::uint32_t b, std::uint32_t e, double h, double dt) {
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
    vx[i] += h * fx[i] * im, vy[i] += h * fy[i] * im, vz[i] += h * fz[i] * im;
    wx[i] += h * tx[i] * ii, wy[i] += h * ty[i] * ii, wz[i] += h * tz[i] * ii;
    x[i] += dt * vx[i], y[i] += dt * vy[i], z[i] += dt * vz[i];
    const double dx = x[i] - x0[i], dy = y[i] - y0[i], dz = z[i] - z0[i];
    max_d2 = std::max(max_d2, dx * dx + dy * dy + dz * dz);
  }
  packed.update(g, b, e, true);
  return max_d2;
}

/// What the end of a step needs besides the state.
struct StepConstants {
  double frame_acc;      ///< inertial acceleration along x (channel frame)
  double axial[2];       ///< extra axial body force per unit mass, per species
  double gravity, h, dt; ///< h = dt / 2
};

/// The end of a step for grains [b, e), on chunks of the packed state: the contact loads
/// (this thread's, with the other threads' already added) plus base contacts and body forces
/// give the total force; then `Kicks` half kicks v += h F/m (two fuse the closing half kick of
/// one step with the opening one of the next) and, if `Drift`, x += dt v. With `Store`, the
/// forces and the state also go back to the GrainStore.
template <int Kicks, bool Drift, bool Store, bool kEnergy>
FinishResult finish(GrainStore& g, const NeighbourList& nl, PackedState& packed,
                    const ContactTable& table, ForceFlags flags, const StepConstants& c,
                    std::size_t b, std::size_t e, ThreadScratch& s) {
  FinishResult result;
  StateChunk chunk;
  for (std::size_t cb = b; cb < e; cb += StateChunk::kSize) {
    const std::size_t n = std::min(StateChunk::kSize, e - cb);
    chunk.unpack(packed, s.load.data(), cb, n);
    const Species* __restrict sp = g.species.data() + cb;
    compute_base_forces(chunk, n, sp, table, flags, s);
    const double* __restrict mass = g.mass.data() + cb;
    const double* __restrict inv_m = g.inv_mass.data() + cb;
    const double* __restrict inv_i = g.inv_inertia.data() + cb;
    double* __restrict fx = chunk.fx;
    double* __restrict fy = chunk.fy;
    double* __restrict fz = chunk.fz;
    double* __restrict tx = chunk.tx;
    double* __restrict ty = chunk.ty;
    double* __restrict tz = chunk.tz;
    double* __restrict vx = chunk.vx;
    double* __restrict vy = chunk.vy;
    double* __restrict vz = chunk.vz;
    double* __restrict wx = chunk.wx;
    double* __restrict wy = chunk.wy;
    double* __restrict wz = chunk.wz;
    // Body forces: inertial (channel frame), the extra axial force per species, gravity.
#pragma omp simd
    for (std::size_t i = 0; i < n; ++i) {
      fx[i] += mass[i] * c.frame_acc;
      fy[i] += mass[i] * (sp[i] == big ? c.axial[big] : c.axial[small]);
      fz[i] -= mass[i] * c.gravity;
    }
    if constexpr (Store) {
      for (std::size_t i = 0; i < n; ++i) {
        g.fx[cb + i] = fx[i], g.fy[cb + i] = fy[i], g.fz[cb + i] = fz[i];
        g.tx[cb + i] = tx[i], g.ty[cb + i] = ty[i], g.tz[cb + i] = tz[i];
      }
    }
    for (int k = 0; k < Kicks; ++k) {
      const double h = c.h;
#pragma omp simd
      for (std::size_t i = 0; i < n; ++i) {
        vx[i] += h * fx[i] * inv_m[i], vy[i] += h * fy[i] * inv_m[i], vz[i] += h * fz[i] * inv_m[i];
        wx[i] += h * tx[i] * inv_i[i], wy[i] += h * ty[i] * inv_i[i], wz[i] += h * tz[i] * inv_i[i];
      }
      if (kEnergy && k == 0) {
        double body = 0;
#pragma omp simd reduction(+ : body)
        for (std::size_t i = 0; i < n; ++i)
          body += mass[i] * (sp[i] == big ? c.axial[big] : c.axial[small]) * vy[i];
        result.body_power += body;
      }
    }
    if constexpr (Drift) {
      double* __restrict x = chunk.x;
      double* __restrict y = chunk.y;
      double* __restrict z = chunk.z;
      const double* __restrict x0 = nl.x0.data() + cb;
      const double* __restrict y0 = nl.y0.data() + cb;
      const double* __restrict z0 = nl.z0.data() + cb;
      const double dt = c.dt;
      double max_d2 = result.max_d2;
#pragma omp simd reduction(max : max_d2)
      for (std::size_t i = 0; i < n; ++i) {
        x[i] += dt * vx[i], y[i] += dt * vy[i], z[i] += dt * vz[i];
        const double dx = x[i] - x0[i], dy = y[i] - y0[i], dz = z[i] - z0[i];
        max_d2 = std::max(max_d2, dx * dx + dy * dy + dz * dz);
      }
      result.max_d2 = max_d2;
    }
    if constexpr (Kicks > 0) chunk.pack(packed, cb, n, Drift);
    if constexpr (Store && Kicks > 0) packed.store(g, cb, cb + n);
  }
  return result;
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
    // A grain with a NaN position is "outside" too, but that is a broken state, not a loss:
    // it stays, and the caller stops the run once the parallel region is left.
    if (!std::isfinite(grains_.x[i]) || !std::isfinite(grains_.y[i]) ||
        !std::isfinite(grains_.z[i])) {
      nonfinite_grain_ = static_cast<std::int64_t>(grains_.id[i]);
      continue;
    }
    const bool outside =
        grains_.z[i] < -grains_.radius[i] || !geometry_.contains(grains_.x[i], grains_.y[i]);
    if (outside) {
      ++lost[grains_.species[i]];
      grains_.remove(i);
    }
  }
}

void DemSystem::throw_if_nonfinite() const {
  if (nonfinite_grain_ >= 0)
    throw std::runtime_error("non-finite position of grain " + std::to_string(nonfinite_grain_) +
                             " at t = " + std::to_string(time) +
                             "; the time step may be too large");
}

void DemSystem::rebuild() {
#pragma omp parallel num_threads(threads_)
  rebuild_team();
  throw_if_nonfinite();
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
    force_phase(t, flags);
#pragma omp barrier
    reduce_phase(t);
    finish_phase(t, time, flags, 0);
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
      displacement[t] = opening_kick_drift(g, nl_, packed_, nl_.split[t], nl_.split[t + 1], h, dt);
      if (t == 0) times_.integration += seconds_since(t0);
    }
    for (std::uint64_t k = 0; k < n; ++k) {
#pragma omp barrier
      double max_d2 = 0;
      for (double d : displacement) max_d2 = std::max(max_d2, d);
      if (max_d2 > threshold) { // same decision on every thread
        packed_.store(g, nl_.split[t], nl_.split[t + 1]);
#pragma omp barrier
        rebuild_team();
      }
      ForceFlags f = flags;
      f.pressure = pressure_on_last && k + 1 == n;
      const double tk = t_begin + static_cast<double>(k + 1) * dt;
      force_phase(t, f);
#pragma omp barrier
      const auto t1 = Clock::now();
      reduce_phase(t);
      // Closing half kick of this step and, unless it is the last, the opening half kick and
      // drift of the next.
      const FinishResult r = finish_phase(t, tk, f, k + 1 == n ? 1 : 2);
      displacement[t] = r.max_d2;
      if (f.energy) {
        // Lab-frame energy flows of this step, rectangle rule at the force evaluation time.
        const ThreadScratch& s = scratch_[t];
        partial[t].dissipated += dt * s.dissipation;
        partial[t].wall_work += dt * drive.velocity(tk - drive_start) * s.wall_force_x;
        partial[t].body_work += dt * r.body_power;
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
  throw_if_nonfinite();
}

void DemSystem::force_phase(int t, ForceFlags flags) {
  GrainStore& g = grains_;
  const std::uint32_t b = nl_.split[t], e = nl_.split[t + 1];
  ThreadScratch& s = scratch_[t];
  s.clear_scratch();
  s.dissipation = s.elastic = s.wall_force_x = s.base_force_z = 0;
  s.pair_contacts = s.wall_contacts = 0;
  s.interface.clear();
  for (int k = 0; k < 3; ++k) s.virial_yy[k] = s.virial_zz[k] = 0;
  const auto t0 = Clock::now();
  compute_pair_forces(g, nl_, packed_, table_, geometry_.periodic(), flags, b, e, s);
  const auto t1 = Clock::now();
  compute_wall_forces(g, nl_, packed_, table_, geometry_, flags, b, e, s);
  if (t == 0) {
    times_.pair_forces += std::chrono::duration<double>(t1 - t0).count();
    times_.wall_forces += seconds_since(t1);
  }
}

void DemSystem::reduce_phase(int t) {
  // Add the loads other threads put on this thread's grains to its own, in thread order.
  const std::uint32_t b = nl_.split[t], e = nl_.split[t + 1];
  GrainLoad* __restrict own = scratch_[t].load.data();
  for (int u = 0; u < threads_; ++u) {
    if (u == t) continue;
    const ThreadScratch& o = scratch_[u];
    const std::uint32_t lo = std::max(o.lo, b), hi = std::min(o.hi, e);
    for (std::size_t i = lo; i < hi; ++i)
      for (int k = 0; k < 3; ++k) own[i].f[k] += o.load[i].f[k], own[i].t[k] += o.load[i].t[k];
  }
}

FinishResult DemSystem::finish_phase(int t, double at_time, ForceFlags flags, int kicks) {
  const std::uint32_t b = nl_.split[t], e = nl_.split[t + 1];
  const StepConstants c{drive.frame_acceleration(at_time - drive_start),
                        {axial_force_[small], axial_force_[big]},
                        gravity,
                        0.5 * dt_,
                        dt_};
  GrainStore& g = grains_;
  ThreadScratch& s = scratch_[t];
  FinishResult r;
  if (kicks == 0)
    r = flags.energy ? finish<0, false, true, true>(g, nl_, packed_, table_, flags, c, b, e, s)
                     : finish<0, false, true, false>(g, nl_, packed_, table_, flags, c, b, e, s);
  else if (kicks == 1)
    r = flags.energy ? finish<1, false, true, true>(g, nl_, packed_, table_, flags, c, b, e, s)
                     : finish<1, false, true, false>(g, nl_, packed_, table_, flags, c, b, e, s);
  else
    r = flags.energy ? finish<2, true, false, true>(g, nl_, packed_, table_, flags, c, b, e, s)
                     : finish<2, true, false, false>(g, nl_, packed_, table_, flags, c, b, e, s);
  return r;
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
  if (r.empty() || r.size() % 2 != 1)
    throw std::runtime_error("checkpoint: wall push state of the wrong size");
  wall_push_steps_ = static_cast<std::uint64_t>(r[0]);
  for (auto& s : scratch_) s.wall_push[0] = s.wall_push[1] = 0;
  // Another thread count (--threads on resume): the sums go to thread 0, the same total.
  const std::size_t written = (r.size() - 1) / 2;
  for (std::size_t t = 0; t < written; ++t) {
    auto& target = scratch_[written == scratch_.size() ? t : 0].wall_push;
    target[0] += r[1 + 2 * t], target[1] += r[2 + 2 * t];
  }
}

void DemSystem::restore_bookkeeping(const StageTimes& times, std::size_t list_builds) {
  times_ = times;
  nl_.builds = list_builds;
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

ContactVirial DemSystem::contact_virial() const {
  ContactVirial v;
  for (const auto& s : scratch_)
    for (int k = 0; k < 3; ++k) v.yy[k] += s.virial_yy[k], v.zz[k] += s.virial_zz[k];
  return v;
}

std::vector<InterfaceContact> DemSystem::interface_contacts() const {
  std::vector<InterfaceContact> all;
  for (const auto& s : scratch_) all.insert(all.end(), s.interface.begin(), s.interface.end());
  return all;
}

} // namespace ratchet::dem
