// SPDX-License-Identifier: MIT
#pragma once
// The paper's contact law (appendix A): linear spring-dashpot normal force clamped at zero,
// dashpot-only tangential force capped by Coulomb friction, no contact history.

#include "coupling/base/parameter_registry.h"

#include <cmath>

namespace ratchet::dem {

struct ContactParameters {
  double normal_stiffness = 1e6; ///< k_n [rho_s g d_s^2]
  double restitution = 0.8;      ///< nominal e_n of the unclamped law [-]
  double friction = 0.3;         ///< Coulomb mu [-]
  double tangential_ratio = 1.0; ///< c_t / c_n [-]; the paper uses 1

  void declare(ParameterRegistry& r);
};

/// Coefficients of one contact type (a species pair, or a species and a wall).
struct ContactCoefficients {
  double k_n = 0; ///< normal stiffness
  double c_n = 0; ///< normal damping, 2 sqrt(ln^2 e m_e k_n)/sqrt(pi^2 + ln^2 e)
  double c_t = 0; ///< tangential damping
  double mu = 0;  ///< friction coefficient
};

ContactCoefficients make_coefficients(const ContactParameters& p, double effective_mass);

/// Effective mass of a pair; a wall is a pair with infinite mass (m_e = m_i).
inline double effective_mass(double m_i, double m_j) {
  return m_i * m_j / (m_i + m_j);
}

/// Closed forms of the clamped linear spring-dashpot law (Schwager & Poeschel 2007), with
/// beta = c_n/(2 m_e), omega_0 = sqrt(k_n/m_e), omega = sqrt(omega_0^2 - beta^2).
struct NormalImpactTheory {
  double beta, omega0, omega;
  NormalImpactTheory(double k_n, double c_n, double m_e);
  double unclamped_duration() const;              ///< pi/omega: overlap returns to zero
  double clamped_duration() const;                ///< force returns to zero
  double clamped_restitution() const;             ///< exp(-beta t_c), clamped
  double overlap(double t, double v0) const;      ///< delta(t) for impact speed v0
  double overlap_rate(double t, double v0) const; ///< d delta / dt
  double peak_overlap(double v0) const;           ///< max delta over the contact
};

/// Force on grain i of one contact. n points from the partner (or wall) towards grain i,
/// delta > 0 is the overlap, (vx,vy,vz) is the velocity of i's contact point relative to the
/// partner's. Returns the magnitude of the clamped normal force; dissipated power goes to
/// *dissipation when asked (it is >= 0 by construction).
template <bool kTrackEnergy>
inline double contact_force(const ContactCoefficients& c, double delta, double nx, double ny,
                            double nz, double vx, double vy, double vz, double& fx, double& fy,
                            double& fz, double* dissipation = nullptr) {
  const double vn = vx * nx + vy * ny + vz * nz; // < 0 while approaching
  double fn = c.k_n * delta - c.c_n * vn;
  fn = fn > 0.0 ? fn : 0.0; // no attraction while rebounding
  const double tx = vx - vn * nx, ty = vy - vn * ny, tz = vz - vn * nz;
  const double vt2 = tx * tx + ty * ty + tz * tz;
  double gamma = c.c_t;
  const double cap = c.mu * fn;
  if (gamma * gamma * vt2 > cap * cap) gamma = cap / std::sqrt(vt2);
  fx = fn * nx - gamma * tx;
  fy = fn * ny - gamma * ty;
  fz = fn * nz - gamma * tz;
  if constexpr (kTrackEnergy) {
    // Power into the contact minus the rate of elastic storage k delta d(delta)/dt.
    *dissipation += -fn * vn + c.k_n * delta * vn + gamma * vt2;
  }
  return fn;
}

} // namespace ratchet::dem
