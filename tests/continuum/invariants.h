// SPDX-License-Identifier: MIT
#pragma once
// Test support: the invariants every continuum test checks (docs/continuum.md): each layer's volume
// to 1e-12 relative, min h >= -1e-14, and the integrated energy rising between outputs by at most
// what the time error allows: dE = sum mu M dh with |dh| <= rtol |h|, so rtol |E|.
#include "time_integration.h"
#include "two_layer_model.h"

#include <cmath>
#include <functional>
#include <gtest/gtest.h>

inline void expect_invariants(const ratchet::continuum::IntegrationReport& report,
                              const ratchet::continuum::TwoLayerModel& model,
                              const ratchet::continuum::Vector& h, double rtol) {
  EXPECT_LT(report.max_volume_error[0], 1e-12);
  EXPECT_LT(report.max_volume_error[1], 1e-12);
  EXPECT_GE(report.min_thickness, -1e-14);
  EXPECT_LE(report.max_energy_rise, rtol * std::abs(model.energy(h)));
}

/// int W |h_l - exact| dy with the model's nodal (trapezoidal) weights M_i = int W phi_i.
inline double l1_distance(const ratchet::continuum::TwoLayerModel& model,
                          const ratchet::continuum::Vector& h, ratchet::continuum::Layer l,
                          const std::function<double(double)>& exact) {
  double d = 0;
  for (unsigned int i = 0; i < model.nodes(); ++i)
    d += model.node_areas()[i] * std::abs(h[model.index(l, i)] - exact(model.node_positions()[i]));
  return d;
}
