// SPDX-License-Identifier: MIT
#include "dem/contact_law.h"

#include "coupling/base/units.h"

#include <stdexcept>
#include <string>

namespace ratchet::dem {

void ContactParameters::declare(ParameterRegistry& r) {
  RegistrySection s(r, "contact");
  r.add("normal stiffness", normal_stiffness, "rho_s g d_s^2", 1e2, 1e9,
        "k_n of the linear normal spring; the paper uses 1e6.");
  r.add("restitution", restitution, "-", 0.01, 1.0,
        "Nominal normal restitution e_n that sets c_n; the clamp raises the effective value "
        "(0.80810 for 0.8).");
  r.add("friction", friction, "-", 0.0, 10.0, "Coulomb friction coefficient mu.");
  r.add("tangential damping ratio", tangential_ratio, "-", 0.0, 10.0,
        "c_t / c_n; the paper sets c_t = c_n.");
}

ContactCoefficients make_coefficients(const ContactParameters& p, double m_e) {
  const double ln_e = std::log(p.restitution);
  ContactCoefficients c;
  c.k_n = p.normal_stiffness;
  c.c_n = 2.0 * std::sqrt(ln_e * ln_e * m_e * p.normal_stiffness) /
          std::sqrt(units::pi * units::pi + ln_e * ln_e);
  c.c_t = p.tangential_ratio * c.c_n;
  c.mu = p.friction;
  return c;
}

NormalImpactTheory::NormalImpactTheory(double k_n, double c_n, double m_e) {
  beta = c_n / (2.0 * m_e);
  omega0 = std::sqrt(k_n / m_e);
  omega = std::sqrt(omega0 * omega0 - beta * beta);
}

double NormalImpactTheory::unclamped_duration() const {
  return units::pi / omega;
}

double NormalImpactTheory::clamped_duration() const {
  // Force k delta + c delta' vanishes where tan(omega t) = -2 beta omega/(omega^2 - beta^2).
  const double phase = std::atan2(2.0 * beta * omega, omega * omega - beta * beta);
  return (units::pi - phase) / omega;
}

double NormalImpactTheory::clamped_restitution() const {
  return std::exp(-beta * clamped_duration());
}

double NormalImpactTheory::overlap(double t, double v0) const {
  return v0 / omega * std::exp(-beta * t) * std::sin(omega * t);
}

double NormalImpactTheory::overlap_rate(double t, double v0) const {
  return v0 * std::exp(-beta * t) * (std::cos(omega * t) - beta / omega * std::sin(omega * t));
}

double NormalImpactTheory::peak_overlap(double v0) const {
  const double t_peak = std::atan2(omega, beta) / omega; // where the overlap rate vanishes
  return overlap(t_peak, v0);
}

} // namespace ratchet::dem
