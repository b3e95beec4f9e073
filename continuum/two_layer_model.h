// SPDX-License-Identifier: MIT
#pragma once
// The semi-discrete two-layer model: continuous Q1 elements on a 1D mesh of the channel axis,
// lumped mass, and edge fluxes in potential form with upwind thickness (Bailo, Carrillo & Hu
// 2020). For layer l with chemical potential mu_l = w_l + (D_l/m_l) ln h_l,
//   M_i dh_i/dt = - sum_j F_ij,   F_ij = m k_ij [ (mu_i - mu_j)^+ h_i - (mu_i - mu_j)^- h_j ],
// with k_ij = -int phi_i' phi_j' >= 0. This is conservative (F_ij = -F_ji), keeps h >= 0 (the
// flux out of a node carries that node's thickness), is well balanced (constant mu gives zero
// flux exactly) and dissipates the energy E below for any r in [0, 1]. With the layers'
// mobilities coupled (closures' chi != 0) each layer's flux is driven by xi = dmu_l + g dmu_o
// and upwinded by it: still conservative, positive and well balanced; the energy's
// dissipation is then checked (tests), not guaranteed edge by edge (docs/continuum.md). An
// overburden rate beta makes the bottom layer's mobility m_s exp(-beta (h_b - h_ref)) on each
// edge, its cross scale following as sqrt of it: the mobility matrix stays symmetric positive
// semi-definite, so the flow stays a gradient flow of the same energy. Pushes that depend on
// h_b (the closures' push slopes) enter each edge's potential difference as a correction with
// no potential: still conservative and positive, no longer a gradient flow.

#include "continuum/closures.h"

#include <array>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>
#include <deal.II/lac/vector.h>
#include <functional>
#include <vector>

namespace ratchet::continuum {

using Vector = dealii::Vector<double>;

/// Layers in the order of the DEM species (dem::Species: small = 0, big = 1).
enum Layer { small_layer = 0, big_layer = 1 };

/// The channel as the model sees it: its length and width W(y). The homogenised variant has a
/// constant W (the section-averaged width); the width-resolved one the sawtooth of the real
/// channel, with `breaks` (section ends, stagger offsets) where W jumps or kinks: the mesh has
/// a node at each, so that W is smooth inside every cell.
struct ChannelProfile {
  double length = 1;
  std::function<double(double)> width = [](double) { return 1.0; };
  std::vector<double> breaks;
  /// Where along y the wall push acts, relative to its mean: layer l feels f_l g(y), with
  /// (1/L) int g dy = 1 so that f_l stays the channel-averaged push the closures give. 1 for
  /// the homogenised channel; the width-resolved one pushes where the sidewalls slant.
  std::function<double(double)> push_weight = [](double) { return 1.0; };
  static ChannelProfile uniform(double length, double width = 1.0);
  double area() const; ///< int W dy
  /// 0, the breaks inside (0, L) and L, sorted, without duplicates: W is smooth between them.
  std::vector<double> knots() const;
};

/// Mass balance d/dt (W h_l) + d/dy (W q_l) = 0 for both layers, discretised as above with
/// W-weighted lumped mass M_i = int W phi_i and edge weights k_ij = -int W phi_i' phi_j'.
class TwoLayerModel {
public:
  /// Channel `profile` meshed with about `cells` elements (a node at every break).
  TwoLayerModel(const ChannelProfile& profile, unsigned int cells, const ClosureValues& closures);
  /// Homogenised channel of length L and unit width.
  TwoLayerModel(double length, unsigned int cells, const ClosureValues& closures)
      : TwoLayerModel(ChannelProfile::uniform(length), cells, closures) {}

  unsigned int nodes() const { return static_cast<unsigned int>(y_.size()); }
  /// State vector layout: h_b at the nodes, then h_s (the top layer's block first; the block
  /// order sets the sparse LU's pivots, and so the round-off of every step).
  unsigned int index(Layer l, unsigned int node) const {
    return (l == big_layer ? 0 : nodes()) + node;
  }
  Vector make_state(double big_thickness, double small_thickness) const;
  const std::vector<double>& node_positions() const { return y_; }
  /// M_i = int W phi_i: node i's share of the base area.
  const std::vector<double>& node_areas() const { return lumped_mass_; }
  double width_at_node(unsigned int i) const { return node_width_[i]; }
  double length() const { return length_; }
  const ClosureValues& closures() const { return c_; }
  const dealii::DoFHandler<1>& dof_handler() const { return dofs_; }

  /// dh/dt = f(h).
  void rhs(const Vector& h, Vector& dhdt) const;

  /// A prescribed source S_l(y, t) [d_s / sqrt(d_s/g)] added to dh_l/dt, for manufactured
  /// solutions (verification only; the physical model has none).
  using Source = std::function<double(Layer, double y, double t)>;
  void set_source(Source s) { source_ = std::move(s); }
  bool has_source() const { return static_cast<bool>(source_); }
  /// dhdt += S at the nodes, minus each layer's area-weighted mean so that volumes stay exact
  /// (a zero-mean S loses O(dy^2) to the nodal quadrature; removing it keeps the order).
  void add_source(double t, Vector& dhdt) const;
  /// J = df/dh at h, into jacobian().
  void assemble_jacobian(const Vector& h);
  const dealii::SparseMatrix<double>& jacobian() const { return jacobian_; }
  const dealii::SparsityPattern& sparsity() const { return sparsity_; }

  /// Whether the coupling carries the other layer's remixing term (the default): each layer
  /// is driven by g times the other's whole potential difference, the gradient flow of E. Off:
  /// only by the other's mechanical part (pressure head and push), so that each layer's
  /// remixing flux is its own -D_l dh_l/dy, as the calibration measures D_l (each species'
  /// own mean-square displacement); no longer a gradient flow.
  void set_remixing_through_coupling(bool on) { remixing_through_coupling_ = on; }
  bool remixing_through_coupling() const { return remixing_through_coupling_; }
  /// Whether the flow is the gradient flow of energy(): pushes independent of h_b, one K for
  /// both layers and the remixing through the coupling (or no coupling).
  bool is_gradient_flow() const {
    const bool coupled = cross_scale_[0] != 0 || cross_scale_[1] != 0;
    return !c_.pushes_depend_on_thickness() && !c_.earth_pressures_differ() &&
           (remixing_through_coupling_ || !coupled);
  }

  double volume(const Vector& h, Layer l) const; ///< int W h_l dy
  double centroid(const Vector& h, Layer l) const;
  /// sigma_s = 2 (y_b^c - y_s^c) / L, the DEM's definition.
  double segregation_index(const Vector& h) const;
  /// E = int r (K g h_b^2/2 - f_b G h_b) + K g h_s^2/2 - f_s G h_s + r K g h_b h_s
  ///       + r (D_b/m_b) phi(h_b) + (D_s/m_s) phi(h_s),  phi(h) = (h+e) ln(h+e) - h,
  /// G(y) = int_0^y g (y itself for a uniform push),
  /// so that dE/dh_b = r mu_b and dE/dh_s = mu_s: non-increasing along the flow (with pushes
  /// independent of h_b; otherwise they have no potential and E, taken at f_l, need not fall).
  /// With K_b != K_s it is evaluated with K = K_b and is no Lyapunov function of the flow
  /// (is_gradient_flow() is false).
  double energy(const Vector& h) const;
  double min_thickness(const Vector& h) const;
  /// L^2 / (m_l K_l g H_l + D_l), H_l the layer's mean thickness (m_s and D_s at the mean h_b;
  /// the bottom layer's rate also m_s (K_s - K_b) r g H_b, its interface traction linearised):
  /// the diffusive time of the layer linearised about flat, the scale on which it approaches
  /// its steady state. Infinite for an immobile layer.
  double relaxation_time(const Vector& h, Layer l) const;
  /// Sets the negative nodes of layer l to zero and scales its positive nodes so that the
  /// volume is unchanged; returns the volume moved (0 if there was no negative node).
  double project_to_nonnegative(Vector& h, Layer l) const;

  /// Regularisation e of ln(h) in the remixing potential (a dry node has h = 0), in d_s. With
  /// 1e-12 the exponentially thin tails of a nearly absent layer (slope D/(m h) up to 1e10)
  /// made Newton fail and steps be rejected, the more the finer the mesh (docs/continuum.md).
  static constexpr double kLogFloor = 1e-6;
  /// Potential difference, in units of K g d_s (the larger K_l), below which the upwind switch
  /// is smoothed.
  static constexpr double kUpwindWidth = 1e-4;

private:
  struct Edge {
    unsigned int i, j;
    double k; ///< -int phi_i' phi_j' dy
  };
  /// The ratio g of layer l's cross mobility to its own on an edge, and its derivatives in
  /// (h_l,i, h_l,j, h_o,i, h_o,j): g = a_l H_o / (H_b + H_s + e), H the edge's mean thickness
  /// (the model's m_bs = 2 chi sqrt(m_b m_s/r) h_s/(h_b + h_s) over m_b, and so on). Layer l's
  /// flux is upwinded by its total driving difference xi = dmu_l + g dmu_o, so that the flux
  /// out of a node still carries that node's thickness (h >= 0 is kept with the coupling on).
  struct CrossCoupling {
    double g = 0;
    double dg[4] = {0, 0, 0, 0};
  };
  /// The bottom layer's overburden factor phi = exp(-beta (H_b - h_ref)) on an edge (H_b its
  /// mean h_b), which multiplies m_s (and so D_s: the entropy weight D_s/m_s stays), and
  /// d ln phi / d h_b at either node of the edge.
  struct Overburden {
    double factor = 1, dlog = 0;
  };
  Overburden overburden(const Vector& h, const Edge& e) const;
  /// `ob`: the edge's overburden(h, e), which scales the cross scales by sqrt(phi)^(+-1).
  CrossCoupling cross_coupling(const Vector& h, Layer l, const Edge& e, const Overburden& ob) const;
  /// Each layer's push beyond f_l on an edge: -(f_l(H_b) - f_l) (G_i - G_j), added to its
  /// potential difference (G the push coordinate, H_b the edge's mean h_b), and its derivative
  /// in h_b at either node. Edge-local, so it has no potential.
  struct PushCorrection {
    std::array<double, 2> value{{0, 0}}, dhb{{0, 0}}; ///< by Layer
  };
  PushCorrection push_correction(const Vector& h, const Edge& e) const;
  /// With K_s != K_b, sigma_yy jumps at the interface from K_b P to K_s P; depth-integrating
  /// each layer's sigma_yy with the top layer's K_b P as the traction on the interface leaves
  /// the bottom layer the force -(K_s - K_b) r h_b d ln h_s/dy per unit mass beyond its head.
  /// On an edge: (K_s - K_b) r H_b (ln h_s,i - ln h_s,j), H_b the edge's mean h_b, added to
  /// the bottom layer's potential difference, and its derivatives in h_s and h_b at each node.
  struct InterfaceTraction {
    double value = 0, dhs_i = 0, dhs_j = 0, dhb_i = 0, dhb_j = 0;
  };
  InterfaceTraction interface_traction(const Vector& h, const Edge& e) const;
  /// Edge e's interface traction from the last potentials() (none with one K).
  const InterfaceTraction& edge_interface(const Edge& e) const;
  /// Both layers' mu at the nodes, into mu_, and each edge's push correction and interface
  /// traction, into push_ and interface_.
  void potentials(const Vector& h) const;
  /// Edge e's push correction from the last potentials() (none without push slopes).
  const PushCorrection& edge_push(const Edge& e) const;
  /// Layer l's potential difference on edge e (with its push correction from `pc`).
  double potential_difference(Layer l, const Edge& e, const PushCorrection& pc) const;
  /// The part of layer l's potential difference on edge e that drives the other layer through
  /// the coupling: all of it, or without its remixing term (set_remixing_through_coupling).
  double coupled_difference(Layer l, const Edge& e, const PushCorrection& pc) const;
  /// d/dh_l at a node of that part of mu_l.
  double coupled_slope(const Vector& h, Layer l, unsigned int node) const;
  /// xi = dmu_l + coupling dmu_o on edge e, from mu_ (dmu_o its coupled_difference).
  double driving_difference(Layer l, const Edge& e, double coupling,
                            const PushCorrection& pc) const;
  static Layer other(Layer l) { return l == big_layer ? small_layer : big_layer; }
  /// mu_l at a node is the sum of these: pressure head and push, and the remixing's ln h part.
  double mechanical_potential(const Vector& h, Layer l, unsigned int node) const;
  double remixing_potential(const Vector& h, Layer l, unsigned int node) const;
  double potential_slope(const Vector& h, Layer l, unsigned int node) const; ///< d mu / d h_l
  double entropy_weight(Layer l) const; ///< D_l / m_l (0 for an immobile layer)
  double mobility(Layer l) const;
  double earth_pressure(Layer l) const; ///< K_l, the head's weight in layer l's potential
  double force(Layer l) const;

  double length_;
  ClosureValues c_;
  dealii::Triangulation<1> mesh_;
  dealii::FE_Q<1> fe_;
  dealii::DoFHandler<1> dofs_;
  std::vector<double> y_, lumped_mass_, node_width_;
  std::vector<double> push_coordinate_; ///< int_0^y g: the wall push's potential is -f_l times it
  double area_ = 0;                     ///< sum of the lumped masses: int W dy
  std::vector<Edge> edges_;
  mutable std::array<std::vector<double>, 2> mu_; ///< scratch: each layer's potential at the nodes
  /// scratch: each layer's remixing term (D_l/m_l) ln h_l at the nodes, filled only when the
  /// coupling does not carry it
  mutable std::array<std::vector<double>, 2> remixing_;
  bool remixing_through_coupling_ = true;
  /// scratch: each edge's push correction (empty without push slopes)
  mutable std::vector<PushCorrection> push_;
  /// scratch: each edge's interface traction (empty with one K)
  mutable std::vector<InterfaceTraction> interface_;
  /// a_l of cross_coupling: 2 chi sqrt(m_s/(r m_b)) for the top layer, 2 chi sqrt(r m_b/m_s) for
  /// the bottom one; 0 without coupling or with an immobile layer.
  std::array<double, 2> cross_scale_{{0, 0}};
  Source source_;
  double upwind_width_; ///< |xi| below which the upwind switch is smoothed
  dealii::SparsityPattern sparsity_;
  dealii::SparseMatrix<double> jacobian_;
};

} // namespace ratchet::continuum
