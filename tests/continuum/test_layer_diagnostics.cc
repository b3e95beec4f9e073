// SPDX-License-Identifier: MIT
// The paper's diagnostics from the layers, on profiles where they are known exactly.
#include "continuum/layer_diagnostics.h"

#include <cmath>
#include <gtest/gtest.h>

using namespace ratchet::continuum;

namespace {
ClosureValues with_pressure_ratio(double r) {
  ClosureValues c;
  c.pressure_factor = r, c.density_ratio = 1;
  return c;
}
} // namespace

// Flat layers: psi percent of the small volume lies in the last psi percent of the channel,
// so ybar_s(psi) = (psi/100) L / L_s = (psi/100) n exactly; sigma_s = 0 and P' = 0.
TEST(LayerDiagnostics, FlatLayers) {
  const int sections = 5;
  TwoLayerModel model(125.575, 50, with_pressure_ratio(0.9));
  const Vector h = model.make_state(0.7, 0.7);
  const auto d = diagnose(model, h, sections, {2.5, 5, 10, 15}, 0.86);
  EXPECT_NEAR(d.segregation_index, 0, 1e-14);
  const double psi[] = {2.5, 5, 10, 15};
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(d.scaled_shift[k], psi[k] / 100 * sections, 1e-12);
  EXPECT_NEAR(d.pressure_gradient, 0, 1e-14);
  for (double p : d.section_pressure) EXPECT_NEAR(p, 0.9 * 0.7, 1e-14);
}

// h_b linear in y: P = r h_b is linear, its section means lie on the same line, and the
// least-squares slope over the sections is r times the slope of h_b exactly; the scaled
// gradient divides by A omega^2 and kappa is its inverse.
TEST(LayerDiagnostics, LinearPressureGivesItsSlope) {
  const double L = 100, slope = 0.004, r = 0.8, drive = 0.5;
  TwoLayerModel model(L, 40, with_pressure_ratio(r));
  Vector h = model.make_state(0.0, 1.0);
  for (unsigned int i = 0; i < model.nodes(); ++i)
    h[model.index(big_layer, i)] = 0.2 + slope * model.node_positions()[i];
  const auto d = diagnose(model, h, 4, {5}, drive);
  EXPECT_NEAR(d.pressure_gradient, r * slope, 1e-14);
  EXPECT_NEAR(d.scaled_gradient, r * slope / drive, 1e-13);
  EXPECT_NEAR(d.kappa, drive / (r * slope), 1e-9);
}

// Undefined values are NaN, as in the DEM: one section gives one section mean and no slope
// (P', its scaled value and kappa NaN); an empty big layer gives P = 0 everywhere, P' = 0
// exactly and no kappa = A omega^2 / P'; no drive (A omega^2 = 0) gives no scaled gradient.
TEST(LayerDiagnostics, UndefinedGradientAndKappaAreNaN) {
  TwoLayerModel model(100, 40, with_pressure_ratio(0.8));
  const Vector layers = model.make_state(0.3, 0.7);
  const auto one = diagnose(model, layers, 1, {5}, 0.5);
  ASSERT_EQ(one.section_pressure.size(), 1u);
  EXPECT_NEAR(one.section_pressure[0], 0.8 * 0.3, 1e-14);
  EXPECT_TRUE(std::isnan(one.pressure_gradient)) << one.pressure_gradient;
  EXPECT_TRUE(std::isnan(one.scaled_gradient)) << one.scaled_gradient;
  EXPECT_TRUE(std::isnan(one.kappa)) << one.kappa;

  const auto flat = diagnose(model, model.make_state(0.0, 0.7), 4, {5}, 0.5);
  EXPECT_EQ(flat.pressure_gradient, 0.0);
  EXPECT_TRUE(std::isnan(flat.kappa)) << flat.kappa;

  const auto still = diagnose(model, layers, 4, {5}, 0.0);
  EXPECT_TRUE(std::isnan(still.scaled_gradient)) << still.scaled_gradient;
  EXPECT_TRUE(std::isnan(still.kappa)) << still.kappa;
}

// The relaxation time is L^2 / lambda with lambda = m K g H + D, H the mean thickness: the
// coefficient of the single layer linearised about flat (as in the cosine-mode test), whose
// slowest mode decays at lambda (pi/L)^2, i.e. after T / pi^2. Infinite for an immobile layer.
TEST(LayerDiagnostics, RelaxationTimeIsTheDiffusiveTimeOfTheLayer) {
  ClosureValues c;
  c.mobility_small = 0.3, c.diffusion_small = 0.01, c.earth_pressure = 0.8;
  const double L = 40, H = 0.5;
  TwoLayerModel model(L, 80, c);
  const Vector h = model.make_state(0.0, H);
  const double lambda = 0.3 * 0.8 * H + 0.01;
  EXPECT_NEAR(model.relaxation_time(h, small_layer), L * L / lambda, 1e-9 * L * L / lambda);
  EXPECT_TRUE(std::isinf(model.relaxation_time(h, big_layer))); // m_b = D_b = 0

  // With each layer's own K the bottom layer's flux also carries its interface traction,
  // -m_s (K_s - K_b) r g h_b dh_s/dy linearised about flat: a diffusivity (K_s - K_b) r H_b
  // m_s more (docs/continuum.md); the top layer's stays m_b K_b H_b + D_b.
  c.earth_pressure_big = 1.0, c.earth_pressure_small = 2.0, c.mobility_big = 0.2;
  const double Hb = 0.4, r = c.pressure_ratio();
  TwoLayerModel layered(L, 80, c);
  const Vector hl = layered.make_state(Hb, H);
  const double lambda_s = 0.3 * (2.0 * H + (2.0 - 1.0) * r * Hb) + 0.01;
  EXPECT_NEAR(layered.relaxation_time(hl, small_layer), L * L / lambda_s, 1e-9 * L * L / lambda_s);
  const double lambda_b = 0.2 * 1.0 * Hb + c.diffusion_big;
  EXPECT_NEAR(layered.relaxation_time(hl, big_layer), L * L / lambda_b, 1e-9 * L * L / lambda_b);
}
