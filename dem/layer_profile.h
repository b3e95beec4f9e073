// SPDX-License-Identifier: MIT
#pragma once
// Layer thickness profiles h_b(y), h_s(y) of a bed: the solid-equivalent thickness (grain volume
// per unit base area, the continuum model's h), coarse-grained along the channel axis.

#include "dem/channel_geometry.h"
#include "dem/grain_store.h"

#include <vector>

namespace ratchet::dem {

struct LayerProfile {
  std::vector<double> y;              ///< axial positions [d_s]
  std::vector<double> h_small, h_big; ///< h_s(y), h_b(y) [d_s]
  /// The kernel-weighted grain volume per unit length, lambda_l(y) [d_s^2]: h times the width
  /// for a model whose width is W(y) (a homogenised one: the mean width).
  std::vector<double> line_small, line_big;
  double kernel_width = 0; ///< standard deviation of the Gaussian kernel [d_s]
};

/// h_l(y) = sum_i V_i G(y - y_i) / int G(y - y') W(y') dy' over the grains i of species l: the
/// kernel-weighted grain volume over the kernel-weighted base area, so that a bed of uniform
/// thickness h gives h in a channel of any shape. G is a Gaussian of standard deviation
/// `kernel_width`, reflected at closed end walls (images), wrapped in a periodic channel; so
/// every grain's weight integrates to its volume over [0, L_t]. V_i = pi d^3 / 6 of its species.
/// lambda_l(y) = sum_i V_i G(y - y_i), the numerator, comes with it.
/// Throws std::invalid_argument for a kernel width outside (0, L_t / 2] or a y outside [0, L_t]
/// (by more than 1e-9 L_t).
LayerProfile measure_layer_profile(const GrainStore& g, const SpeciesParameters& grains,
                                   const ChannelGeometry& geometry, const std::vector<double>& y,
                                   double kernel_width);

} // namespace ratchet::dem
