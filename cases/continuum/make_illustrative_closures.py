#!/usr/bin/env python3
"""Write closures_illustrative.csv: placeholder closures in N for the 60-degree channel.

These are NOT measured. They follow the forms of ../../../shared/reference/continuum-model.md
(section 3.6), scaled to the paper's channel, until the coupling part calibrates them from DEM:
  Gamma = A omega^2 (A = 14 d_s, omega = 2 pi N/60 sqrt(d_s/g), d_s = 5 mm),
  Phi_i = max(0, 1 - Gamma_c,i / Gamma), Gamma_c,b = 0.3, Gamma_c,s = 0.5,
  f_b = G Gamma Phi_b, f_s = 0.8 G Gamma Phi_s, G = 0.06     (push vs hydrostatics B ~ 1-6),
  m_b = m0 Phi_b, m_s = m0 Phi_s^2, m0 = 1,
  D_i = D0 sqrt(Gamma) Phi_i, D0 = 0.02,  kappa_P = 0.95, K = 1.
Usage: make_illustrative_closures.py > closures_illustrative.csv
"""
import math

A, d_s = 14.0, 5e-3
time_unit = math.sqrt(d_s / 9.81)
print("# Illustrative placeholder closures (not measured): see make_illustrative_closures.py")
print("frequency,wall_force_big,wall_force_small,mobility_big,mobility_small,"
      "diffusion_big,diffusion_small,pressure_factor,earth_pressure")
for n in range(70, 145, 5):
    omega = 2 * math.pi * n / 60 * time_unit
    gamma = A * omega ** 2
    phi_b = max(0.0, 1 - 0.3 / gamma)
    phi_s = max(0.0, 1 - 0.5 / gamma)
    G, m0, D0 = 0.06, 1.0, 0.02
    row = [n, G * gamma * phi_b, 0.8 * G * gamma * phi_s, m0 * phi_b, m0 * phi_s ** 2,
           D0 * math.sqrt(gamma) * phi_b, D0 * math.sqrt(gamma) * phi_s, 0.95, 1.0]
    print(",".join(f"{v:.6g}" for v in row))
