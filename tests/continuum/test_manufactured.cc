// SPDX-License-Identifier: MIT
// A manufactured solution of the full two-layer system: every term on (wall push on both
// layers, different mobilities, remixing on both, r and K away from 1), with the source that
// makes a chosen smooth, positive, time-dependent pair h_b, h_s exact.
#include "continuum/time_integration.h"
#include "continuum/two_layer_model.h"

#include <cmath>
#include <gtest/gtest.h>
#include <vector>

using namespace ratchet::continuum;

namespace {

constexpr double kPi = 3.14159265358979323846;

/// h_l(y, t) = g_l(y) + A_l(t) phi(y) on [0, L].
///  - phi = cos(4 pi y/L) - cos(2 pi y/L) vanishes with its slope at both ends and has zero
///    mean: the bubble moves mass inside the channel without touching the boundary values.
///  - g_l is the cubic Hermite interpolant of end values and end slopes. The slopes solve the
///    no-flux condition d mu_l/dy = 0 at each end, K g P_l' + (D_l/m_l) h_l'/h_l = f_l with
///    P_b = h_b + h_s and P_s = h_s + r h_b: the exact solution has zero flux at y = 0 and L
///    for all t, like the discrete model, so no boundary source is needed.
/// The source is S_l = dh_l/dt + dq_l/dy, q_l = -m_l (K g h_l P_l' + (D_l/m_l) h_l' - f_l h_l).
struct Manufactured {
  double L = 20;
  ClosureValues c;
  double end_value[2][2]; ///< [layer][end]: h at y = 0 and y = L
  double end_slope[2][2]; ///< from the no-flux condition
  double amplitude[2];    ///< of A_l(t) = amplitude sin(2 pi t / period)
  double period = 10;

  Manufactured() {
    c.wall_force_big = 0.05, c.wall_force_small = 0.02;
    c.mobility_big = 1.0, c.mobility_small = 0.4;
    c.diffusion_big = 0.02, c.diffusion_small = 0.01;
    c.pressure_factor = 0.6, c.density_ratio = 1.0, c.earth_pressure = 0.8;
    double values[2][2];
    values[big_layer][0] = 0.5, values[big_layer][1] = 0.9;
    values[small_layer][0] = 1.2, values[small_layer][1] = 0.7;
    amplitude[big_layer] = 0.1, amplitude[small_layer] = -0.12;
    const double Kg = c.earth_pressure, r = c.pressure_ratio();
    const double eb = c.diffusion_big / c.mobility_big, es = c.diffusion_small / c.mobility_small;
    for (int end = 0; end < 2; ++end) {
      const double hb = values[big_layer][end], hs = values[small_layer][end];
      end_value[big_layer][end] = hb, end_value[small_layer][end] = hs;
      // [[Kg + eb/hb, Kg], [r Kg, Kg + es/hs]] (s_b, s_s) = (f_b, f_s)
      const double a = Kg + eb / hb, b = Kg, d = r * Kg, e = Kg + es / hs;
      const double det = a * e - b * d;
      end_slope[big_layer][end] = (c.wall_force_big * e - b * c.wall_force_small) / det;
      end_slope[small_layer][end] = (a * c.wall_force_small - d * c.wall_force_big) / det;
    }
  }

  /// h, dh/dy, d2h/dy2 and dh/dt of layer l.
  struct Values {
    double h, h1, h2, ht;
  };
  Values at(Layer l, double y, double t) const {
    const double s = y / L;
    // Hermite basis and its derivatives in s.
    const double H[4] = {2 * s * s * s - 3 * s * s + 1, s * s * s - 2 * s * s + s,
                         -2 * s * s * s + 3 * s * s, s * s * s - s * s};
    const double H1[4] = {6 * s * s - 6 * s, 3 * s * s - 4 * s + 1, -6 * s * s + 6 * s,
                          3 * s * s - 2 * s};
    const double H2[4] = {12 * s - 6, 6 * s - 4, -12 * s + 6, 6 * s - 2};
    const double coef[4] = {end_value[l][0], L * end_slope[l][0], end_value[l][1],
                            L * end_slope[l][1]};
    Values v{0, 0, 0, 0};
    for (int k = 0; k < 4; ++k)
      v.h += coef[k] * H[k], v.h1 += coef[k] * H1[k] / L, v.h2 += coef[k] * H2[k] / (L * L);
    const double k1 = 2 * kPi / L, k2 = 4 * kPi / L, w = 2 * kPi / period;
    const double phi = std::cos(k2 * y) - std::cos(k1 * y);
    const double phi1 = -k2 * std::sin(k2 * y) + k1 * std::sin(k1 * y);
    const double phi2 = -k2 * k2 * std::cos(k2 * y) + k1 * k1 * std::cos(k1 * y);
    const double A = amplitude[l] * std::sin(w * t), At = amplitude[l] * w * std::cos(w * t);
    v.h += A * phi, v.h1 += A * phi1, v.h2 += A * phi2, v.ht = At * phi;
    return v;
  }

  double source(Layer l, double y, double t) const {
    const Values b = at(big_layer, y, t), s = at(small_layer, y, t);
    const Values& own = l == big_layer ? b : s;
    const double r = c.pressure_ratio(), Kg = c.earth_pressure;
    const double P1 = l == big_layer ? b.h1 + s.h1 : s.h1 + r * b.h1;
    const double P2 = l == big_layer ? b.h2 + s.h2 : s.h2 + r * b.h2;
    const double m = l == big_layer ? c.mobility_big : c.mobility_small;
    const double D = l == big_layer ? c.diffusion_big : c.diffusion_small;
    const double f = l == big_layer ? c.wall_force_big : c.wall_force_small;
    const double dq = -m * (Kg * own.h1 * P1 + Kg * own.h * P2 + (D / m) * own.h2 - f * own.h1);
    return own.ht + dq;
  }
};

} // namespace

// Expected order: one. The edge flux carries the upwind thickness,
//   F = m k xi h_up = m k xi (h_i + h_j)/2 + m k |xi| (h_i - h_j)/2,  xi = mu_i - mu_j,
// and with k = 1/dy, xi ~ mu' dy and h_i - h_j ~ h' dy the second term is a numerical
// diffusion flux m |mu'| h' dy / 2: first order wherever the layer moves (mu' != 0). At a
// steady state mu' = 0 on wet edges and the term vanishes, which is why the steady-state tests
// see second order; a transient does not. (Here m |mu'| dy / 2 is about 3e-3 against the
// physical m K g h of about 0.5 at 160 cells.) rtol 1e-10 puts the time error far below that.
// Asserted as for the Barenblatt profile: more than 2^0.8 on every halving, order >= 0.9 over
// the range. Invariants: each layer's volume is exact (the exact solution conserves it and the
// discrete source is made mass-neutral) and h stays positive; the energy is not monotone under
// forcing, so it is not checked.
TEST(ContinuumManufactured, FullTwoLayerSystemConvergesAtFirstOrder) {
  const Manufactured exact;
  const double t_end = 7.5; // three quarters of a forcing period: the bubble is at -amplitude
  std::vector<double> errors;
  for (unsigned int cells : {20u, 40u, 80u, 160u}) {
    TwoLayerModel model(exact.L, cells, exact.c);
    model.set_source([&](Layer l, double y, double t) { return exact.source(l, y, t); });
    Vector h(2 * model.nodes());
    for (Layer l : {big_layer, small_layer})
      for (unsigned int i = 0; i < model.nodes(); ++i)
        h[model.index(l, i)] = exact.at(l, model.node_positions()[i], 0.0).h;
    double volume[2];
    for (Layer l : {big_layer, small_layer}) volume[l] = model.volume(h, l);
    TimeParameters time;
    time.end_time = t_end, time.output_interval = 0.5;
    time.relative_tolerance = 1e-10, time.absolute_tolerance = 1e-13;
    const auto report = integrate(model, h, time);
    EXPECT_LT(report.max_volume_error[0], 1e-12);
    EXPECT_LT(report.max_volume_error[1], 1e-12);
    EXPECT_GT(report.min_thickness, 0.0);
    EXPECT_EQ(report.projections, 0);
    double e = 0;
    for (Layer l : {big_layer, small_layer})
      for (unsigned int i = 0; i < model.nodes(); ++i)
        e += model.node_areas()[i] *
             std::abs(h[model.index(l, i)] - exact.at(l, model.node_positions()[i], t_end).h);
    errors.push_back(e / (volume[big_layer] + volume[small_layer]));
    std::printf("cells %u: relative L1 error %.3e (%ld steps)\n", cells, errors.back(),
                report.steps);
  }
  for (std::size_t k = 1; k < errors.size(); ++k)
    EXPECT_GT(errors[k - 1] / errors[k], std::pow(2.0, 0.8)) << "halving " << k;
  const double order = std::log2(errors.front() / errors.back()) / (errors.size() - 1);
  std::printf("observed order over the range: %.2f\n", order);
  EXPECT_GT(order, 0.9);
}

// The source is what makes the solution exact: without it the same start drifts away from the
// manufactured solution by far more than the discretisation error (the test above cannot pass
// by accident of a solution that barely moves).
TEST(ContinuumManufactured, WithoutTheSourceTheSolutionIsNotReproduced) {
  const Manufactured exact;
  const double t_end = 7.5;
  double with = 0, without = 0;
  for (bool source : {true, false}) {
    TwoLayerModel model(exact.L, 80, exact.c);
    if (source)
      model.set_source([&](Layer l, double y, double t) { return exact.source(l, y, t); });
    Vector h(2 * model.nodes());
    for (Layer l : {big_layer, small_layer})
      for (unsigned int i = 0; i < model.nodes(); ++i)
        h[model.index(l, i)] = exact.at(l, model.node_positions()[i], 0.0).h;
    TimeParameters time;
    time.end_time = t_end, time.output_interval = 0.5;
    time.relative_tolerance = 1e-8, time.absolute_tolerance = 1e-11;
    integrate(model, h, time);
    double e = 0;
    for (Layer l : {big_layer, small_layer})
      for (unsigned int i = 0; i < model.nodes(); ++i)
        e = std::max(
            e, std::abs(h[model.index(l, i)] - exact.at(l, model.node_positions()[i], t_end).h));
    (source ? with : without) = e;
  }
  std::printf("max error with source %.3e, without %.3e\n", with, without);
  EXPECT_GT(without, 100 * with);
}
