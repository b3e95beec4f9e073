// SPDX-License-Identifier: MIT
#include "dem/run_diagnostics.h"

#include "dem/interfacial_pressure.h"
#include "dem/run.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

namespace ratchet::dem {

namespace {

/// sigma_s, the centroids, R_s and ybar_s(psi).
class Segregation : public RunDiagnostic {
public:
  explicit Segregation(std::vector<double> psi) : psi_(std::move(psi)) {}
  std::vector<std::string> columns(const DemSystem&) const override {
    std::vector<std::string> c{"sigma_s", "small_centroid", "big_centroid", "R_s"};
    for (double p : psi_) {
      char buf[48];
      std::snprintf(buf, sizeof buf, "ybar_s_%g", p);
      c.push_back(buf);
    }
    return c;
  }
  void start(DemSystem& system, RunState& state) override {
    state.initial_small_in_last_section =
        measure_segregation(system.grains(), system.geometry(), {}, 0).small_in_last_section;
  }
  void sample(DemSystem& system, RunState& state, bool, std::vector<double>& row) override {
    const auto s = measure_segregation(system.grains(), system.geometry(), psi_, 0);
    const double s0 = static_cast<double>(state.initial_small_in_last_section);
    row.insert(row.end(), {s.sigma, s.small_centroid, s.big_centroid,
                           s0 > 0 ? 100.0 * s.small_in_last_section / s0
                                  : std::numeric_limits<double>::quiet_NaN()});
    row.insert(row.end(), s.scaled_shift.begin(), s.scaled_shift.end());
  }

private:
  std::vector<double> psi_;
};

/// sigma_s^l(z) in layers one d_s high.
class Layerwise : public RunDiagnostic {
public:
  explicit Layerwise(int layers) : layers_(layers) {}
  std::vector<std::string> columns(const DemSystem&) const override {
    std::vector<std::string> c;
    for (int l = 0; l < layers_; ++l) c.push_back("sigma_layer_" + std::to_string(l));
    return c;
  }
  void sample(DemSystem& system, RunState&, bool, std::vector<double>& row) override {
    const auto s = measure_segregation(system.grains(), system.geometry(), {}, layers_);
    row.insert(row.end(), s.layer_sigma.begin(), s.layer_sigma.end());
  }

private:
  int layers_;
};

/// P', its scaled value, kappa and the section means; the window sums of the bin profile.
/// Undefined values (P' of one section, kappa of a flat profile) are NaN: window means skip
/// them and summary.json shows null.
class Pressure : public RunDiagnostic {
public:
  explicit Pressure(int bins_per_section) : bins_(bins_per_section) {}
  std::vector<std::string> columns(const DemSystem& system) const override {
    std::vector<std::string> c{"pressure_gradient", "scaled_pressure_gradient", "kappa"};
    for (int s = 0; s < system.geometry().sections(); ++s)
      c.push_back("pressure_section_" + std::to_string(s));
    return c;
  }
  ForceFlags needs() const override { return {false, true}; }
  void sample(DemSystem& system, RunState& state, bool in_window,
              std::vector<double>& row) override {
    const auto p = measure_interfacial_pressure(system, system.interface_contacts(), bins_);
    row.insert(row.end(), {p.gradient, p.scaled_gradient, p.kappa});
    row.insert(row.end(), p.section_mean.begin(), p.section_mean.end());
    if (in_window && state.shaking_step > 0) {
      state.pressure_bins_sum.resize(p.bin_y.size(), 0.0);
      for (std::size_t b = 0; b < p.bin_y.size(); ++b)
        state.pressure_bins_sum[b] += p.collisional[b] + p.kinetic[b];
      ++state.pressure_bins_count;
    }
  }

private:
  int bins_;
};

/// Lab-frame energies, the cumulative flows and the balance residual.
class Energy : public RunDiagnostic {
public:
  std::vector<std::string> columns(const DemSystem&) const override {
    return {"kinetic_translational",
            "kinetic_rotational",
            "potential",
            "elastic",
            "wall_work",
            "body_work",
            "dissipated",
            "energy_balance_residual"};
  }
  ForceFlags needs() const override { return {true, false}; }
  void sample(DemSystem& system, RunState& state, bool, std::vector<double>& row) override {
    const auto e = measure_energy(system);
    if (state.shaking_step == 0) state.initial_energy = e.total();
    const auto& l = system.ledger;
    const double residual =
        e.total() - state.initial_energy - l.wall_work - l.body_work + l.dissipated;
    row.insert(row.end(), {e.kinetic_translational, e.kinetic_rotational, e.potential, e.elastic,
                           l.wall_work, l.body_work, l.dissipated, residual});
  }
};

/// The wall push of the closures, the largest overlap and the contacts since the last sample,
/// and the grains lost so far. Reading them resets the running sums.
class Health : public RunDiagnostic {
public:
  std::vector<std::string> columns(const DemSystem&) const override {
    return {"wall_push_small", "wall_push_big", "max_overlap",
            "contacts",        "lost_small",    "lost_big"};
  }
  void start(DemSystem& system, RunState&) override {
    system.take_wall_push(); // the first row averages nothing: discard the settling sums
  }
  void sample(DemSystem& system, RunState&, bool, std::vector<double>& row) override {
    const auto push = system.take_wall_push();
    row.insert(row.end(),
               {push[0], push[1], system.max_overlap(), static_cast<double>(system.contacts()),
                static_cast<double>(system.lost[0]), static_cast<double>(system.lost[1])});
    system.reset_max_overlap();
  }
};

/// Axial transport per species, for the mobility and remixing closures: the mean axial
/// displacement since shaking began and its variance about that mean (the drift-corrected
/// mean-square displacement, 2 D t for diffusion). A periodic channel wraps y, so displacements
/// are unwrapped between samples by the nearest image: exact while no grain moves L_t/2 between
/// two samples. The last y and the displacement of each grain id live in the run state, so a
/// checkpoint carries them.
class AxialTransport : public RunDiagnostic {
public:
  std::vector<std::string> columns(const DemSystem&) const override {
    return {"axial_shift_small", "axial_shift_big", "axial_msd_small", "axial_msd_big"};
  }
  void start(DemSystem& system, RunState& state) override {
    const GrainStore& g = system.grains();
    std::uint32_t ids = 0;
    for (auto id : g.id) ids = std::max(ids, id + 1);
    auto& m = state.memory[kName];
    m.assign(2 * std::size_t{ids}, 0.0); // per id: last y, displacement
    for (std::size_t i = 0; i < g.size(); ++i) m[2 * g.id[i]] = g.y[i];
  }
  void sample(DemSystem& system, RunState& state, bool, std::vector<double>& row) override {
    const GrainStore& g = system.grains();
    const ChannelGeometry& geometry = system.geometry();
    auto& m = state.memory[kName];
    std::array<double, 2> sum{0, 0};
    std::array<std::size_t, 2> n{0, 0};
    for (std::size_t i = 0; i < g.size(); ++i) {
      if (2 * std::size_t{g.id[i]} + 1 >= m.size())
        throw std::runtime_error("axial transport: grain " + std::to_string(g.id[i]) +
                                 " has no recorded start (sampled before start?)");
      double& last = m[2 * g.id[i]];
      double dy = g.y[i] - last;
      if (geometry.periodic()) dy -= geometry.length() * std::round(dy / geometry.length());
      last = g.y[i];
      m[2 * g.id[i] + 1] += dy;
      sum[g.species[i]] += m[2 * g.id[i] + 1], ++n[g.species[i]];
    }
    std::array<double, 2> mean, var{0, 0};
    for (int s = 0; s < 2; ++s) mean[s] = n[s] ? sum[s] / n[s] : std::nan("");
    for (std::size_t i = 0; i < g.size(); ++i) {
      const double d = m[2 * g.id[i] + 1] - mean[g.species[i]];
      var[g.species[i]] += d * d;
    }
    for (int s = 0; s < 2; ++s) var[s] = n[s] ? var[s] / n[s] : std::nan("");
    row.insert(row.end(), {mean[small], mean[big], var[small], var[big]});
  }

private:
  static constexpr const char* kName = "axial_transport";
};

} // namespace

/// K = sigma_yy / sigma_zz from the stress sums over the bed: the contact virial by pair class
/// (the volume cancels in the ratio, which is the ratio of depth-integrated stresses the
/// depth-averaged model uses) plus sum m v'v' about each species' mean velocity. Per layer:
/// its own contacts and half the mixed ones. NaN where sigma_zz is zero (no contacts, no
/// motion).
class EarthPressure : public RunDiagnostic {
public:
  std::vector<std::string> columns(const DemSystem&) const override {
    return {"earth_pressure", "earth_pressure_small", "earth_pressure_big"};
  }
  ForceFlags needs() const override { return {false, true}; }
  void sample(DemSystem& system, RunState&, bool, std::vector<double>& row) override {
    const ContactVirial w = system.contact_virial();
    const GrainStore& g = system.grains();
    double kyy[2] = {0, 0}, kzz[2] = {0, 0};
    for (const Species sp : {small, big}) {
      double m = 0, py = 0, pz = 0;
      for (std::size_t i = 0; i < g.size(); ++i)
        if (g.species[i] == sp)
          m += g.mass[i], py += g.mass[i] * g.vy[i], pz += g.mass[i] * g.vz[i];
      if (m <= 0) continue;
      const double uy = py / m, uz = pz / m;
      for (std::size_t i = 0; i < g.size(); ++i)
        if (g.species[i] == sp) {
          kyy[sp] += g.mass[i] * (g.vy[i] - uy) * (g.vy[i] - uy);
          kzz[sp] += g.mass[i] * (g.vz[i] - uz) * (g.vz[i] - uz);
        }
    }
    auto ratio = [](double yy, double zz) {
      return zz != 0 ? yy / zz : std::numeric_limits<double>::quiet_NaN();
    };
    const double yy_s = w.yy[0] + 0.5 * w.yy[1] + kyy[small],
                 zz_s = w.zz[0] + 0.5 * w.zz[1] + kzz[small];
    const double yy_b = w.yy[2] + 0.5 * w.yy[1] + kyy[big],
                 zz_b = w.zz[2] + 0.5 * w.zz[1] + kzz[big];
    row.insert(row.end(), {ratio(yy_s + yy_b, zz_s + zz_b), ratio(yy_s, zz_s), ratio(yy_b, zz_b)});
  }
};

RunDiagnostics make_diagnostics(const DiagnosticsParameters& p) {
  RunDiagnostics d;
  if (p.segregation) d.push_back(std::make_unique<Segregation>(p.shift_percentages));
  if (p.layerwise) d.push_back(std::make_unique<Layerwise>(p.layers));
  if (p.pressure) {
    d.push_back(std::make_unique<Pressure>(p.pressure_bins_per_section));
    d.push_back(std::make_unique<EarthPressure>());
  }
  if (p.energy) d.push_back(std::make_unique<Energy>());
  if (p.transport) d.push_back(std::make_unique<AxialTransport>());
  d.push_back(std::make_unique<Health>());
  return d;
}

} // namespace ratchet::dem
