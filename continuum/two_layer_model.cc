// SPDX-License-Identifier: MIT
#include "continuum/two_layer_model.h"

#include <algorithm>
#include <cmath>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <limits>
#include <stdexcept>

namespace ratchet::continuum {

namespace {
/// The upwind weights of an edge with potential difference xi = mu_i - mu_j:
/// F = m k [upwind_i(xi) h_i - upwind_j(xi) h_j]. Exact upwinding (xi^+, xi^-) outside
/// |xi| < w; inside, |xi| is replaced by the C1 cubic a = 2 xi^2/w - |xi|^3/w^2 (a(0) = 0,
/// a(w) = w, a'(w) = 1), so the flux stays zero at xi = 0 (well balanced) and conservative.
/// Why: with the kinked exact switch Newton stalled where xi sits at the solver's noise level
/// and flips sign (the coexistence zone at steady state): 3,467 failed Newton solves in 5,487
/// steps, and the step size could not grow. With w = 1e-4 K d_s: 3 failures, 1,333 steps to
/// t = 1e6 instead of 45,967, and the steady-state errors of the tests unchanged to 4 digits.
/// The price: where a dry node's potential lies less than w above its wet neighbour's, an
/// O(w) leak; the accepted-step projection keeps h >= 0.
struct UpwindWeights {
  double i, j;   ///< weights of h_i and h_j
  double di, dj; ///< their derivatives in xi
};
UpwindWeights upwind(double xi, double w) {
  const double s = std::abs(xi);
  double a = s, da = xi > 0 ? 1 : -1;
  if (s < w) {
    a = 2 * s * s / w - s * s * s / (w * w);
    da = (xi > 0 ? 1 : -1) * (4 * s / w - 3 * s * s / (w * w));
  }
  return {0.5 * (xi + a), 0.5 * (a - xi), 0.5 * (1 + da), 0.5 * (da - 1)};
}
} // namespace

ChannelProfile ChannelProfile::uniform(double length, double width) {
  ChannelProfile p;
  p.length = length;
  p.width = [width](double) { return width; };
  return p;
}

std::vector<double> ChannelProfile::knots() const {
  std::vector<double> k{0.0};
  for (double b : breaks)
    if (b > 1e-12 * length && b < length * (1 - 1e-12)) k.push_back(b);
  k.push_back(length);
  std::sort(k.begin(), k.end());
  k.erase(
      std::unique(k.begin(), k.end(), [&](double a, double b) { return b - a < 1e-12 * length; }),
      k.end());
  return k;
}

double ChannelProfile::area() const {
  // Exact for W linear between breaks (Gauss, 2 points on each of 64 pieces per interval).
  const std::vector<double> knots = this->knots();
  const dealii::QGauss<1> gauss(2);
  double a = 0;
  for (std::size_t k = 0; k + 1 < knots.size(); ++k)
    for (int piece = 0; piece < 64; ++piece) {
      const double y0 = knots[k] + (knots[k + 1] - knots[k]) * piece / 64.0;
      const double dy = (knots[k + 1] - knots[k]) / 64.0;
      for (unsigned int q = 0; q < gauss.size(); ++q)
        a += gauss.weight(q) * dy * width(y0 + dy * gauss.point(q)[0]);
    }
  return a;
}

namespace {
/// Cell sizes for about `cells` elements over [0, L] with a node at every break.
std::vector<double> cell_sizes(const ChannelProfile& p, unsigned int cells) {
  const std::vector<double> knots = p.knots();
  const double target = p.length / cells;
  std::vector<double> sizes;
  for (std::size_t k = 0; k + 1 < knots.size(); ++k) {
    const double span = knots[k + 1] - knots[k];
    const auto n = static_cast<unsigned int>(std::max(1.0, std::round(span / target)));
    sizes.insert(sizes.end(), n, span / n);
  }
  return sizes;
}
} // namespace

TwoLayerModel::TwoLayerModel(const ChannelProfile& profile, unsigned int cells,
                             const ClosureValues& closures)
    : length_(profile.length), c_(closures), fe_(1), dofs_(mesh_),
      upwind_width_(kUpwindWidth *
                    std::max(closures.big_earth_pressure(), closures.small_earth_pressure())) {
  if (cells < 2) throw std::invalid_argument("continuum mesh needs at least 2 cells");
  if (closures.small_earth_pressure() < closures.big_earth_pressure())
    throw std::invalid_argument(
        "K_s = " + std::to_string(closures.small_earth_pressure()) +
        " < K_b = " + std::to_string(closures.big_earth_pressure()) +
        ": the interface traction would be anti-diffusive in the bottom layer (ill-posed)");
  // g_l = a_l H_o / (H_b + H_s) is the cross mobility over the own one (see cross_coupling).
  const double m_b = closures.mobility_big, m_s = closures.mobility_small;
  const double chi = closures.mobility_coupling, r = closures.pressure_ratio();
  if (chi != 0 && m_b > 0 && m_s > 0) {
    if (!(r > 0) || std::abs(chi) > 1)
      throw std::invalid_argument("mobility coupling needs |chi| <= 1 and r > 0");
    cross_scale_[big_layer] = 2 * chi * std::sqrt(m_s / (r * m_b));
    cross_scale_[small_layer] = 2 * chi * std::sqrt(r * m_b / m_s);
  }
  const std::vector<std::vector<double>> sizes{cell_sizes(profile, cells)};
  dealii::GridGenerator::subdivided_hyper_rectangle(mesh_, sizes, dealii::Point<1>(0.0),
                                                    dealii::Point<1>(length_));
  dofs_.distribute_dofs(fe_);
  const unsigned int n = dofs_.n_dofs();
  y_.assign(n, 0.0);
  lumped_mass_.assign(n, 0.0);
  node_width_.assign(n, 0.0);
  for (auto& mu : mu_) mu.assign(n, 0.0);
  {
    std::vector<dealii::Point<1>> support(n);
    dealii::DoFTools::map_dofs_to_support_points(dealii::MappingQ1<1>(), dofs_, support);
    for (unsigned int i = 0; i < n; ++i) y_[i] = support[i][0];
  }
  // Lumped mass M_i = int W phi_i and edge weights k_ij = -int W phi_i' phi_j', both with a
  // Gauss rule exact for W linear in the cell; W is sampled inside cells only, so a jump of W
  // at a node (a step) is taken from each side.
  const dealii::QGauss<1> gauss(3);
  dealii::FEValues<1> values(fe_, gauss,
                             dealii::update_values | dealii::update_gradients |
                                 dealii::update_quadrature_points | dealii::update_JxW_values);
  std::vector<dealii::types::global_dof_index> local(fe_.dofs_per_cell);
  std::vector<double> width_weight(n, 0.0);
  // The push's potential int_0^y g, cell by cell from the left (the cells of a 1D mesh from
  // subdivided_hyper_rectangle run left to right); g is sampled inside cells, like W.
  push_coordinate_.assign(n, 0.0);
  for (const auto& cell : dofs_.active_cell_iterators()) {
    cell->get_dof_indices(local);
    values.reinit(cell);
    double k = 0, push = 0;
    for (unsigned int q = 0; q < gauss.size(); ++q) {
      push += profile.push_weight(values.quadrature_point(q)[0]) * values.JxW(q);
      const double W = profile.width(values.quadrature_point(q)[0]);
      for (unsigned int a = 0; a < local.size(); ++a) {
        lumped_mass_[local[a]] += W * values.shape_value(a, q) * values.JxW(q);
        width_weight[local[a]] += values.shape_value(a, q) * values.JxW(q);
      }
      k -= W * values.shape_grad(0, q)[0] * values.shape_grad(1, q)[0] * values.JxW(q);
    }
    if (!(y_[local[1]] > y_[local[0]]) || (!edges_.empty() && edges_.back().j != local[0]))
      throw std::logic_error("continuum mesh: cells not ordered left to right");
    push_coordinate_[local[1]] = push_coordinate_[local[0]] + push;
    edges_.push_back({static_cast<unsigned int>(local[0]), static_cast<unsigned int>(local[1]), k});
  }
  for (unsigned int i = 0; i < n; ++i) node_width_[i] = lumped_mass_[i] / width_weight[i];
  for (double a : lumped_mass_) area_ += a;
  if (closures.pushes_depend_on_thickness()) push_.resize(edges_.size());
  // Jacobian pattern: every edge couples both nodes in both layers.
  dealii::DynamicSparsityPattern dsp(2 * n, 2 * n);
  for (unsigned int i = 0; i < 2 * n; ++i) dsp.add(i, i);
  for (const Edge& e : edges_)
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b)
        for (unsigned int p : {e.i, e.j})
          for (unsigned int q : {e.i, e.j}) dsp.add(a * n + p, b * n + q);
  sparsity_.copy_from(dsp);
  jacobian_.reinit(sparsity_);
}

TwoLayerModel::Overburden TwoLayerModel::overburden(const Vector& h, const Edge& e) const {
  const double rate = c_.small_overburden_rate;
  if (rate == 0) return {};
  const double Hb = 0.5 * (h[index(big_layer, e.i)] + h[index(big_layer, e.j)]);
  // No slope where h_b is clamped at 0 or the factor at its bounds (closures.cc).
  const bool sloped = Hb > 0 && std::abs(c_.small_overburden_exponent(Hb)) <
                                    ClosureValues::kOverburdenExponentLimit;
  return {c_.small_overburden_factor(Hb), sloped ? -0.5 * rate : 0.0};
}

TwoLayerModel::CrossCoupling TwoLayerModel::cross_coupling(const Vector& h, Layer l, const Edge& e,
                                                           const Overburden& ob) const {
  double a = cross_scale_[l];
  if (a == 0) return {};
  // a_b ~ sqrt(m_s), a_s ~ 1/sqrt(m_s): with the overburden, sqrt(phi) and 1/sqrt(phi).
  const double a_dlog = (l == big_layer ? 0.5 : -0.5) * ob.dlog; // d ln a / d h_b at a node
  if (ob.factor != 1) a *= l == big_layer ? std::sqrt(ob.factor) : 1 / std::sqrt(ob.factor);
  const Layer o = other(l);
  const double own = 0.5 * (h[index(l, e.i)] + h[index(l, e.j)]);
  const double oth = 0.5 * (h[index(o, e.i)] + h[index(o, e.j)]);
  const double Hl = std::max(own, 0.0), Ho = std::max(oth, 0.0);
  const double S = Hl + Ho + kLogFloor;
  const double d_own = own > 0 ? -0.5 * a * Ho / (S * S) : 0;
  const double d_oth = oth > 0 ? 0.5 * a * (Hl + kLogFloor) / (S * S) : 0;
  CrossCoupling g{a * Ho / S, {d_own, d_own, d_oth, d_oth}};
  if (a_dlog != 0) { // h_b is the own layer's for the top layer, the other's for the bottom one
    const int first = l == big_layer ? 0 : 2;
    g.dg[first] += g.g * a_dlog, g.dg[first + 1] += g.g * a_dlog;
  }
  return g;
}

Vector TwoLayerModel::make_state(double big_thickness, double small_thickness) const {
  Vector h(2 * nodes());
  for (unsigned int i = 0; i < nodes(); ++i)
    h[index(big_layer, i)] = big_thickness, h[index(small_layer, i)] = small_thickness;
  return h;
}

double TwoLayerModel::mobility(Layer l) const {
  return l == big_layer ? c_.mobility_big : c_.mobility_small;
}
double TwoLayerModel::earth_pressure(Layer l) const {
  return l == big_layer ? c_.big_earth_pressure() : c_.small_earth_pressure();
}
double TwoLayerModel::force(Layer l) const {
  return l == big_layer ? c_.wall_force_big : c_.wall_force_small;
}
double TwoLayerModel::entropy_weight(Layer l) const {
  const double m = mobility(l), D = l == big_layer ? c_.diffusion_big : c_.diffusion_small;
  return m > 0 ? D / m : 0.0;
}

double TwoLayerModel::remixing_potential(const Vector& h, Layer l, unsigned int i) const {
  const double ew = entropy_weight(l);
  return ew > 0 ? ew * std::log(std::max(h[index(l, i)], 0.0) + kLogFloor) : 0;
}

double TwoLayerModel::mechanical_potential(const Vector& h, Layer l, unsigned int i) const {
  const double Kg = earth_pressure(l); // g = 1
  const double hb = h[index(big_layer, i)], hs = h[index(small_layer, i)];
  const double head = l == big_layer ? hb + hs : hs + c_.pressure_ratio() * hb;
  return Kg * head - force(l) * push_coordinate_[i];
}

double TwoLayerModel::potential_slope(const Vector& h, Layer l, unsigned int i) const {
  const double ew = entropy_weight(l);
  return earth_pressure(l) + (ew > 0 ? ew / (std::max(h[index(l, i)], 0.0) + kLogFloor) : 0);
}

void TwoLayerModel::potentials(const Vector& h) const {
  // Once per node (each node has two edges), both layers (the coupling drives one by the other).
  for (Layer l : {big_layer, small_layer}) {
    if (!remixing_through_coupling_) remixing_[l].resize(nodes());
    for (unsigned int i = 0; i < nodes(); ++i) {
      const double remixing = remixing_potential(h, l, i);
      mu_[l][i] = mechanical_potential(h, l, i) + remixing;
      if (!remixing_through_coupling_) remixing_[l][i] = remixing;
    }
  }
  // Once per edge, for both layers' fluxes.
  if (c_.pushes_depend_on_thickness())
    for (std::size_t k = 0; k < edges_.size(); ++k) push_[k] = push_correction(h, edges_[k]);
  if (c_.earth_pressures_differ()) {
    interface_.resize(edges_.size());
    for (std::size_t k = 0; k < edges_.size(); ++k)
      interface_[k] = interface_traction(h, edges_[k]);
  }
}

TwoLayerModel::InterfaceTraction TwoLayerModel::interface_traction(const Vector& h,
                                                                   const Edge& e) const {
  const double dk = (earth_pressure(small_layer) - earth_pressure(big_layer)) * c_.pressure_ratio();
  const double hbi = h[index(big_layer, e.i)], hbj = h[index(big_layer, e.j)];
  const double Hb = 0.5 * (std::max(hbi, 0.0) + std::max(hbj, 0.0));
  const double si = std::max(h[index(small_layer, e.i)], 0.0) + kLogFloor;
  const double sj = std::max(h[index(small_layer, e.j)], 0.0) + kLogFloor;
  const double dlog = std::log(si) - std::log(sj);
  InterfaceTraction t;
  t.value = dk * Hb * dlog;
  t.dhs_i = dk * Hb / si, t.dhs_j = -dk * Hb / sj;
  t.dhb_i = hbi > 0 ? 0.5 * dk * dlog : 0, t.dhb_j = hbj > 0 ? 0.5 * dk * dlog : 0;
  return t;
}

const TwoLayerModel::InterfaceTraction& TwoLayerModel::edge_interface(const Edge& e) const {
  static const InterfaceTraction none;
  return interface_.empty() ? none : interface_[static_cast<std::size_t>(&e - edges_.data())];
}

const TwoLayerModel::PushCorrection& TwoLayerModel::edge_push(const Edge& e) const {
  static const PushCorrection none;
  return push_.empty() ? none : push_[static_cast<std::size_t>(&e - edges_.data())];
}

TwoLayerModel::PushCorrection TwoLayerModel::push_correction(const Vector& h, const Edge& e) const {
  const double Hb = 0.5 * (h[index(big_layer, e.i)] + h[index(big_layer, e.j)]);
  const double dG = push_coordinate_[e.i] - push_coordinate_[e.j];
  const auto [big, small] = c_.push_slopes(Hb);
  const double dh = std::max(Hb, 0.0) - c_.overburden_reference_thickness;
  PushCorrection pc;
  pc.value[big_layer] = -big * dh * dG, pc.value[small_layer] = -small * dh * dG;
  if (Hb > 0) // d/dh_b at either node: half the slope
    pc.dhb[big_layer] = -0.5 * big * dG, pc.dhb[small_layer] = -0.5 * small * dG;
  return pc;
}

double TwoLayerModel::potential_difference(Layer l, const Edge& e, const PushCorrection& pc) const {
  const double d = mu_[l][e.i] - mu_[l][e.j] + pc.value[l];
  return l == small_layer ? d + edge_interface(e).value : d;
}

double TwoLayerModel::coupled_difference(Layer l, const Edge& e, const PushCorrection& pc) const {
  const double d = potential_difference(l, e, pc);
  return remixing_through_coupling_ ? d : d - (remixing_[l][e.i] - remixing_[l][e.j]);
}

double TwoLayerModel::coupled_slope(const Vector& h, Layer l, unsigned int i) const {
  return remixing_through_coupling_ ? potential_slope(h, l, i) : earth_pressure(l);
}

double TwoLayerModel::driving_difference(Layer l, const Edge& e, double coupling,
                                         const PushCorrection& pc) const {
  return potential_difference(l, e, pc) + coupling * coupled_difference(other(l), e, pc);
}

void TwoLayerModel::rhs(const Vector& h, Vector& dhdt) const {
  dhdt.reinit(h.size());
  potentials(h);
  for (Layer l : {big_layer, small_layer}) {
    const double m0 = mobility(l);
    if (m0 == 0) continue;
    for (const Edge& e : edges_) {
      const Overburden ob = overburden(h, e); // once per edge: the flux and the cross scale
      const double m = l == small_layer ? m0 * ob.factor : m0;
      const double xi = driving_difference(l, e, cross_coupling(h, l, e, ob).g, edge_push(e));
      const UpwindWeights u = upwind(xi, upwind_width_);
      const double flux = m * e.k * (u.i * h[index(l, e.i)] - u.j * h[index(l, e.j)]);
      dhdt[index(l, e.i)] -= flux / lumped_mass_[e.i];
      dhdt[index(l, e.j)] += flux / lumped_mass_[e.j];
    }
  }
}

void TwoLayerModel::add_source(double t, Vector& dhdt) const {
  if (!source_) return;
  for (Layer l : {big_layer, small_layer}) {
    std::vector<double>& s = mu_[l]; // scratch
    double mean = 0;
    for (unsigned int i = 0; i < nodes(); ++i) {
      s[i] = source_(l, y_[i], t);
      mean += lumped_mass_[i] * s[i] / area_;
    }
    for (unsigned int i = 0; i < nodes(); ++i) dhdt[index(l, i)] += s[i] - mean;
  }
}

void TwoLayerModel::assemble_jacobian(const Vector& h) {
  jacobian_ = 0;
  const double Kb = earth_pressure(big_layer), Ks = earth_pressure(small_layer);
  potentials(h);
  for (Layer l : {big_layer, small_layer}) {
    const double m0 = mobility(l);
    if (m0 == 0) continue;
    const Layer o = other(l);
    // d mu_l / d h_o and d mu_o / d h_l: the head of the bottom layer holds r h_b.
    const double cross = l == big_layer ? Kb : Ks * c_.pressure_ratio();
    const double cross_o = l == big_layer ? Ks * c_.pressure_ratio() : Kb;
    for (const Edge& e : edges_) {
      const double hi = h[index(l, e.i)], hj = h[index(l, e.j)];
      const Overburden ob = overburden(h, e);
      const CrossCoupling g = cross_coupling(h, l, e, ob);
      const PushCorrection& pc = edge_push(e);
      const UpwindWeights u = upwind(driving_difference(l, e, g.g, pc), upwind_width_);
      const double up = u.di * hi - u.dj * hj; // dF/dxi / (m k): the upwind thickness
      // The overburden scales the bottom layer's own mobility only.
      const double a = m0 * (l == small_layer ? ob.factor : 1.0) * e.k;
      // d xi / du for u = h_l,i  h_l,j  h_o,i  h_o,j, xi = dmu_l + g dmu_o.
      const double dmu_o = coupled_difference(o, e, pc);
      double d_own[4] = {potential_slope(h, l, e.i), -potential_slope(h, l, e.j), cross, -cross};
      double d_oth[4] = {cross_o, -cross_o, coupled_slope(h, o, e.i), -coupled_slope(h, o, e.j)};
      const int hb_col = l == big_layer ? 0 : 2; // the pushes depend on h_b (cols or cols + 1)
      d_own[hb_col] += pc.dhb[l], d_own[hb_col + 1] += pc.dhb[l];
      d_oth[hb_col] += pc.dhb[o], d_oth[hb_col + 1] += pc.dhb[o];
      if (!interface_.empty()) { // in the bottom layer's difference: own or the other's
        const InterfaceTraction& it = edge_interface(e);
        double* d_small = l == small_layer ? d_own : d_oth;
        const int hs_col = l == small_layer ? 0 : 2;
        d_small[hs_col] += it.dhs_i, d_small[hs_col + 1] += it.dhs_j;
        d_small[hb_col] += it.dhb_i, d_small[hb_col + 1] += it.dhb_j;
      }
      const unsigned int cols[4] = {index(l, e.i), index(l, e.j), index(o, e.i), index(o, e.j)};
      double dxi[4];
      for (int c = 0; c < 4; ++c) dxi[c] = d_own[c] + g.g * d_oth[c] + dmu_o * g.dg[c];
      // Grouped as without the coupling, so that chi = 0 gives the uncoupled Jacobian bit for bit.
      double dF[4] = {a * (up * dxi[0] + u.i), a * (up * dxi[1] - u.j), a * up * dxi[2],
                      a * up * dxi[3]};
      if (l == small_layer && ob.dlog != 0) { // m_s depends on the top layer (cols 2, 3)
        const double flux = a * (u.i * hi - u.j * hj);
        dF[2] += flux * ob.dlog, dF[3] += flux * ob.dlog;
      }
      for (int c = 0; c < 4; ++c) {
        jacobian_.add(index(l, e.i), cols[c], -dF[c] / lumped_mass_[e.i]);
        jacobian_.add(index(l, e.j), cols[c], dF[c] / lumped_mass_[e.j]);
      }
    }
  }
}

double TwoLayerModel::volume(const Vector& h, Layer l) const {
  double v = 0;
  for (unsigned int i = 0; i < nodes(); ++i) v += lumped_mass_[i] * h[index(l, i)];
  return v;
}

double TwoLayerModel::centroid(const Vector& h, Layer l) const {
  double v = 0, m = 0;
  for (unsigned int i = 0; i < nodes(); ++i)
    v += lumped_mass_[i] * h[index(l, i)], m += lumped_mass_[i] * h[index(l, i)] * y_[i];
  return v > 0 ? m / v : 0.5 * length_;
}

double TwoLayerModel::segregation_index(const Vector& h) const {
  return 2.0 * (centroid(h, big_layer) - centroid(h, small_layer)) / length_;
}

double TwoLayerModel::energy(const Vector& h) const {
  const double Kg = c_.big_earth_pressure(), r = c_.pressure_ratio();
  auto phi = [](double v) {
    const double u = std::max(v, 0.0) + kLogFloor;
    return u * std::log(u) - v;
  };
  double E = 0;
  for (unsigned int i = 0; i < nodes(); ++i) {
    const double hb = h[index(big_layer, i)], hs = h[index(small_layer, i)];
    const double y = push_coordinate_[i];
    const double e = r * (0.5 * Kg * hb * hb - c_.wall_force_big * y * hb) + 0.5 * Kg * hs * hs -
                     c_.wall_force_small * y * hs + r * Kg * hb * hs +
                     r * entropy_weight(big_layer) * phi(hb) +
                     entropy_weight(small_layer) * phi(hs);
    E += lumped_mass_[i] * e;
  }
  return E;
}

double TwoLayerModel::relaxation_time(const Vector& h, Layer l) const {
  const double phi =
      l == small_layer ? c_.small_overburden_factor(volume(h, big_layer) / area_) : 1.0;
  const double D = phi * (l == big_layer ? c_.diffusion_big : c_.diffusion_small);
  // The bottom layer's interface traction, (K_s - K_b) r h_b d ln h_s/dy per unit mass,
  // spreads it with the diffusivity m_s (K_s - K_b) r g H_b more (its flux linearised).
  const double interface_weight = l == small_layer
                                      ? (earth_pressure(small_layer) - earth_pressure(big_layer)) *
                                            c_.pressure_ratio() * volume(h, big_layer) / area_
                                      : 0.0;
  const double rate =
      phi * mobility(l) * (earth_pressure(l) * volume(h, l) / area_ + interface_weight) + D;
  return rate > 0 ? length_ * length_ / rate : std::numeric_limits<double>::infinity();
}

double TwoLayerModel::min_thickness(const Vector& h) const {
  return h.size() ? *std::min_element(h.begin(), h.end()) : 0.0;
}

double TwoLayerModel::project_to_nonnegative(Vector& h, Layer l) const {
  double negative_part = 0, positive_part = 0;
  for (unsigned int i = 0; i < nodes(); ++i) {
    const double v = lumped_mass_[i] * h[index(l, i)];
    (v < 0 ? negative_part : positive_part) += v;
  }
  if (negative_part == 0) return 0;
  const double scale = positive_part > 0 ? (positive_part + negative_part) / positive_part : 0;
  for (unsigned int i = 0; i < nodes(); ++i) {
    double& v = h[index(l, i)];
    v = v < 0 ? 0 : v * std::max(scale, 0.0);
  }
  return -negative_part;
}

} // namespace ratchet::continuum
