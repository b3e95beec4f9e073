// SPDX-License-Identifier: MIT
// Time-dependent solutions against closed forms: the Barenblatt profile carried by a drift,
// and the decay of small cosine modes at the eigenvalues of the linearised system.
#include "continuum/time_integration.h"
#include "continuum/two_layer_model.h"
#include "tests/continuum/invariants.h"

#include <cmath>
#include <gtest/gtest.h>
#include <vector>

using namespace ratchet::continuum;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Single layer, D = 0, K g = 1: h_t = d/dy [m h (h_y - f)] is the porous-medium equation
// h_t = c (h^2)_yy, c = m/2, carried at speed m f. Its Barenblatt solution (Vazquez 2007,
// exponent 2 in 1D) is h = tau^(-1/3) (C - (y - y0 - m f t)^2 tau^(-2/3) / 12)^+, tau = c t.
struct Barenblatt {
  double m, f, C, y0;
  double operator()(double y, double t) const {
    const double tau = 0.5 * m * t, s = y - y0 - m * f * t;
    return std::max(0.0, std::pow(tau, -1.0 / 3) * (C - s * s * std::pow(tau, -2.0 / 3) / 12));
  }
};

} // namespace

// From t0 = 10 to t1 = 60 the support grows from 11.7 to 21.6 long and drifts by 5, staying
// inside [0, 40]. The fronts are contact lines where h falls linearly to zero inside a cell,
// so the reference notes (section 6) expect first order in L1: asserted over two halvings
// (>= 0.8 on each, to allow for where the fronts fall inside cells).
TEST(ContinuumTransient, BarenblattProfileWithDriftConverges) {
  const double L = 40, t0 = 10, t1 = 60;
  const Barenblatt exact{1.0, 0.1, 1.0, 12.0};
  std::vector<double> errors;
  for (unsigned int cells : {40u, 80u, 160u}) {
    ClosureValues c;
    c.wall_force_small = exact.f, c.mobility_small = exact.m, c.mobility_big = 1;
    c.pressure_factor = 0.5;
    TwoLayerModel model(L, cells, c);
    Vector h(2 * model.nodes());
    for (unsigned int i = 0; i < model.nodes(); ++i)
      h[model.index(small_layer, i)] = exact(model.node_positions()[i], t0);
    const double volume = model.volume(h, small_layer);
    TimeParameters time;
    time.end_time = t1 - t0, time.output_interval = 5;
    time.relative_tolerance = 1e-8, time.absolute_tolerance = 1e-11;
    const auto report = integrate(model, h, time);
    expect_invariants(report, model, h, time.relative_tolerance);
    errors.push_back(l1_distance(model, h, small_layer, [&](double y) { return exact(y, t1); }) /
                     volume);
    std::printf("cells %u: relative L1 error %.3e (%ld steps)\n", cells, errors.back(),
                report.steps);
  }
  for (std::size_t k = 1; k < errors.size(); ++k)
    EXPECT_GT(errors[k - 1] / errors[k], std::pow(2.0, 0.8)) << "halving " << k;
  std::printf("observed order over the range: %.2f\n",
              std::log2(errors.front() / errors.back()) / (errors.size() - 1));
}

// About flat layers with f = 0 the model linearises to dh/dt = d/dy (DD dh/dy) with
//   DD = [[m_b Kg h_b + D_b, m_b Kg h_b], [r m_s Kg h_s, m_s Kg h_s + D_s]]
// for independent layers; with the mobilities coupled (chi, cross mobilities m_bs and m_sb of
// ClosureValues::cross_mobilities) the flux of layer l is -h_l (m_ll mu_l' + m_lo mu_o'), so
// DD = H M A with H = diag(h_b, h_s), M = [[m_b, m_bs], [m_sb, m_s]] and A = d mu / d h =
// [[Kg + D_b/(m_b h_b), Kg], [r Kg, Kg + D_s/(m_s h_s)]].
// On a uniform mesh the lumped-Q1 Neumann Laplacian has cos(k pi y_i / L) as exact
// eigenvectors with eigenvalue mu_k = (2/dy^2)(1 - cos(k pi dy / L)), so the discrete mode
// along an eigenvector v of DD decays as exp(-lambda mu_k t): anything else is the time
// integrator's error or the nonlinearity. Sources of error and the bound asserted:
//  - time: ARKode holds the error near rtol |h|, that is rtol/eps of the mode's amplitude;
//  - nonlinearity: the upwind switch adds a term |xi| (h_i - h_j) of relative size O(eps).
// With eps = 1e-4 and rtol = 1e-10 the rate must match within 10 (rtol/eps + eps) = 1e-3.
TEST(ContinuumTransient, CosineModesDecayAtTheEigenvaluesOfTheLinearisedSystem) {
  const double L = 10, hb = 0.4, hs = 0.6, r = 0.5, eps = 1e-4, rtol = 1e-10;
  for (double chi : {0.0, 0.7}) {
    ClosureValues c;
    c.mobility_big = 1.0, c.mobility_small = 0.5, c.diffusion_big = 0.01, c.diffusion_small = 0.02;
    c.pressure_factor = r, c.density_ratio = 1, c.earth_pressure = 1, c.mobility_coupling = chi;
    const auto [m_bs, m_sb] = c.cross_mobilities(hb, hs);
    const double M[2][2] = {{c.mobility_big, m_bs}, {m_sb, c.mobility_small}};
    const double A[2][2] = {{1 + c.diffusion_big / (c.mobility_big * hb), 1},
                            {r, 1 + c.diffusion_small / (c.mobility_small * hs)}};
    const double H[2] = {hb, hs};
    double DD[2][2];
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) DD[i][j] = H[i] * (M[i][0] * A[0][j] + M[i][1] * A[1][j]);
    const double a11 = DD[0][0], a12 = DD[0][1], a21 = DD[1][0], a22 = DD[1][1];
    const double tr = a11 + a22, det = a11 * a22 - a12 * a21;
    const unsigned int cells = 20;
    const double dy = L / cells;
    for (int k : {1, 3}) {
      const double mu = 2 / (dy * dy) * (1 - std::cos(k * kPi * dy / L));
      for (double sign : {-1.0, 1.0}) {
        const double lambda = 0.5 * (tr + sign * std::sqrt(tr * tr - 4 * det));
        // Right eigenvector v (DD v = lambda v) and left eigenvector w (w DD = lambda w), w.v = 1.
        double v[2] = {a12, lambda - a11}, w[2] = {a21, lambda - a11};
        const double wv = w[0] * v[0] + w[1] * v[1];
        w[0] /= wv, w[1] /= wv;
        TwoLayerModel model(L, cells, c);
        Vector h(2 * model.nodes());
        auto mode = [&](unsigned int i) {
          return std::cos(k * kPi * model.node_positions()[i] / L);
        };
        for (unsigned int i = 0; i < model.nodes(); ++i) {
          h[model.index(big_layer, i)] = hb + eps * v[0] * mode(i);
          h[model.index(small_layer, i)] = hs + eps * v[1] * mode(i);
        }
        auto amplitude = [&](const Vector& y) {
          double a = 0, n = 0;
          for (unsigned int i = 0; i < model.nodes(); ++i) {
            const double M = model.node_areas()[i];
            a += M * mode(i) *
                 (w[0] * (y[model.index(big_layer, i)] - hb) +
                  w[1] * (y[model.index(small_layer, i)] - hs));
            n += M * mode(i) * mode(i);
          }
          return a / n;
        };
        const double a0 = amplitude(h), rate = lambda * mu;
        TimeParameters time;
        time.end_time = 1.0 / rate, time.output_interval = time.end_time / 4;
        time.initial_step = 1e-4 * time.end_time;
        time.relative_tolerance = rtol, time.absolute_tolerance = rtol * 1e-3;
        const auto report = integrate(model, h, time);
        const double measured = -std::log(amplitude(h) / a0) / time.end_time;
        std::printf("chi = %.1f, k = %d, lambda = %.4f: rate %.8e, expected %.8e, relative error "
                    "%.2e (%ld steps)\n",
                    chi, k, lambda, measured, rate, measured / rate - 1, report.steps);
        EXPECT_NEAR(measured / rate, 1.0, 10 * (rtol / eps + eps)) << "chi = " << chi;
        expect_invariants(report, model, h, rtol);
      }
    }
  }
}
