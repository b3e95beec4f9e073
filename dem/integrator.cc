// SPDX-License-Identifier: MIT
// Velocity-Verlet time integration and the force pipeline of one step.
#include "dem_system.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace ratchet::dem {

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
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
  r.add("threads", threads, "-", 0, 1024, "OpenMP threads; 0 uses all available cores.");
}

DemSystem::DemSystem(const SpeciesParameters& species, const ContactParameters& contact,
                     const ChannelGeometry& geometry, const IntegrationParameters& integration,
                     const ShakingParameters& shaking)
    : species_(species), geometry_(geometry), table_(contact, species),
      search_(geometry, integration.skin,
#ifdef _OPENMP
              integration.threads > 0 ? integration.threads : omp_get_max_threads()
#else
              1
#endif
              ),
      skin_(integration.skin) {
#ifdef _OPENMP
  threads_ = integration.threads > 0 ? integration.threads : omp_get_max_threads();
#endif
  const double m_ss = effective_mass(species.mass(small), species.mass(small));
  // t_c as the paper's reference defines it: pi / sqrt(k_n/m_e - (c_n/2m_e)^2).
  collision_time_ = NormalImpactTheory(table_.pair[0].k_n, table_.pair[0].c_n, m_ss)
                        .unclamped_duration();
  dt_ = collision_time_ / integration.steps_per_collision;
  drive.amplitude = shaking.amplitude;
  drive.omega = shaking.omega();
  drive.on = false;
  axial_force_ = {shaking.small_axial_force, shaking.big_axial_force};
  scratch_.resize(threads_);
}

void DemSystem::remove_lost_grains() {
  for (std::size_t i = grains_.size(); i-- > 0;) {
    const bool outside = grains_.z[i] < -grains_.radius[i] ||
                         !geometry_.contains(grains_.x[i], grains_.y[i]);
    if (outside) {
      ++lost[grains_.species[i]];
      grains_.remove(i);
    }
  }
}

void DemSystem::rebuild() {
  const auto t0 = Clock::now();
  remove_lost_grains();
  search_.build(grains_, nl_);
  for (auto& s : scratch_)
    if (s.fx.size() != grains_.size()) s.resize(grains_.size());
  times_.broad_search += seconds_since(t0);
}

void DemSystem::prepare() {
  grains_.resize_forces();
  rebuild();
  compute_forces({}, false);
}

void DemSystem::step(ForceFlags flags) {
  const auto t0 = Clock::now();
  const double h = 0.5 * dt_, dt = dt_;
  GrainStore& g = grains_;
  const std::size_t n = g.size();
  double max_d2 = 0;
  const double* __restrict x0 = nl_.x0.data();
  const double* __restrict y0 = nl_.y0.data();
  const double* __restrict z0 = nl_.z0.data();
#pragma omp parallel for num_threads(threads_) schedule(static) reduction(max : max_d2)
  for (std::size_t i = 0; i < n; ++i) {
    const double im = g.inv_mass[i], ii = g.inv_inertia[i];
    g.vx[i] += h * g.fx[i] * im, g.vy[i] += h * g.fy[i] * im, g.vz[i] += h * g.fz[i] * im;
    g.wx[i] += h * g.tx[i] * ii, g.wy[i] += h * g.ty[i] * ii, g.wz[i] += h * g.tz[i] * ii;
    g.x[i] += dt * g.vx[i], g.y[i] += dt * g.vy[i], g.z[i] += dt * g.vz[i];
    const double dx = g.x[i] - x0[i], dy = g.y[i] - y0[i], dz = g.z[i] - z0[i];
    max_d2 = std::max(max_d2, dx * dx + dy * dy + dz * dz);
  }
  time += dt;
  ++steps;
  times_.integration += seconds_since(t0);
  if (max_d2 > 0.25 * skin_ * skin_) rebuild();
  compute_forces(flags, true);
}

void DemSystem::compute_forces(ForceFlags flags, bool kick) {
  GrainStore& g = grains_;
  const int T = static_cast<int>(nl_.split.size()) - 1;
  const double frame_acc = drive.frame_acceleration(drive_time());
  const double h = 0.5 * dt_;
  const bool periodic = geometry_.periodic();
  double pair_s = 0, wall_s = 0, integrate_s = 0, body_power = 0;
#pragma omp parallel num_threads(T) reduction(+ : body_power)
  {
    const int t = thread_id();
    const std::uint32_t b = nl_.split[t], e = nl_.split[t + 1];
    ThreadScratch& s = scratch_[t];
    s.clear_scratch();
    s.dissipation = s.elastic = s.wall_force_x = s.base_force_z = 0;
    s.pair_contacts = s.wall_contacts = 0;
    s.interface.clear();
    auto t0 = Clock::now();
    for (std::uint32_t i = b; i < e; ++i) {
      const double m = g.mass[i];
      g.fx[i] = m * frame_acc, g.fy[i] = m * axial_force_[g.species[i]], g.fz[i] = -m * gravity;
      g.tx[i] = g.ty[i] = g.tz[i] = 0;
    }
    compute_pair_forces(g, nl_, table_, periodic, flags, b, e, s);
    const auto t1 = Clock::now();
    compute_wall_forces(g, nl_, table_, geometry_, flags, b, e, s);
    const auto t2 = Clock::now();
#pragma omp barrier
    for (int u = 0; u < T; ++u) {
      if (u == t) continue;
      const ThreadScratch& o = scratch_[u];
      const std::uint32_t lo = std::max(o.lo, b), hi = std::min(o.hi, e);
      for (std::uint32_t i = lo; i < hi; ++i) {
        g.fx[i] += o.fx[i], g.fy[i] += o.fy[i], g.fz[i] += o.fz[i];
        g.tx[i] += o.tx[i], g.ty[i] += o.ty[i], g.tz[i] += o.tz[i];
      }
    }
    if (kick) {
      for (std::uint32_t i = b; i < e; ++i) {
        const double im = g.inv_mass[i], ii = g.inv_inertia[i];
        g.vx[i] += h * g.fx[i] * im, g.vy[i] += h * g.fy[i] * im, g.vz[i] += h * g.fz[i] * im;
        g.wx[i] += h * g.tx[i] * ii, g.wy[i] += h * g.ty[i] * ii, g.wz[i] += h * g.tz[i] * ii;
      }
      if (flags.energy)
        for (std::uint32_t i = b; i < e; ++i)
          body_power += g.mass[i] * axial_force_[g.species[i]] * g.vy[i];
    }
    if (t == 0) {
      pair_s = std::chrono::duration<double>(t1 - t0).count();
      wall_s = std::chrono::duration<double>(t2 - t1).count();
      integrate_s = seconds_since(t2);
    }
  }
  times_.pair_forces += pair_s, times_.wall_forces += wall_s, times_.integration += integrate_s;
  if (flags.energy && kick) {
    double diss = 0, wall_fx = 0;
    for (const auto& s : scratch_) diss += s.dissipation, wall_fx += s.wall_force_x;
    ledger.dissipated += dt_ * diss;
    ledger.wall_work += dt_ * frame_velocity() * wall_fx;
    ledger.body_work += dt_ * body_power;
  }
}

double DemSystem::max_overlap() const {
  double m = 0;
  for (const auto& s : scratch_) m = std::max(m, s.max_overlap);
  return m;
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
