// SPDX-License-Identifier: MIT
#pragma once
// Test support: the invariants every continuum test checks (continuum::invariant_violations:
// volumes, min h, energy; docs/continuum.md) and an L1 distance to an exact profile.
#include "continuum/time_integration.h"
#include "continuum/two_layer_model.h"

#include <cmath>
#include <functional>
#include <gtest/gtest.h>

inline void expect_invariants(const ratchet::continuum::IntegrationReport& report,
                              const ratchet::continuum::TwoLayerModel& model,
                              const ratchet::continuum::Vector& h, double rtol) {
  for (const std::string& broken : ratchet::continuum::invariant_violations(
           report, model.energy(h), rtol, model.is_gradient_flow()))
    ADD_FAILURE() << "invariant broken: " << broken;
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
