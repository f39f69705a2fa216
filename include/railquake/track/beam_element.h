// Euler-Bernoulli beam element in one bending plane: 2 nodes, DOFs (w1, r1, w2, r2) with
// w the deflection and r = dw/dx the rotation; Hermite cubic shape functions, consistent
// mass (m L / 420 [...]) and stiffness (EI / L^3 [...]) (Przemieniecki; Cook et al. 4th ed.
// eq. 11.3-5). Optional Rayleigh damping C = alpha_m M + beta_k K of the element.
// A DOF given as -1 is held at zero (a pinned support, a clamped rotation).
#pragma once

#include <array>

#include <Eigen/Core>

#include "railquake/system/component.h"

namespace railquake {

struct BeamSection {
  double EI = 0.0;                // bending stiffness [N m^2]
  double mass_per_length = 0.0;   // [kg/m]
  double alpha_m = 0.0;           // mass-proportional damping [1/s]
  double beta_k = 0.0;            // stiffness-proportional damping [s]
};

class BeamElement final : public Component {
 public:
  BeamElement(std::array<DofId, 4> node_dofs, double length, const BeamSection& section);
  std::string_view type_name() const override { return "beam_element"; }

  static Eigen::Matrix4d stiffness_matrix(double length, double EI);
  static Eigen::Matrix4d mass_matrix(double length, double mass_per_length);
  // Hermite shape functions N(xi) and dN/dx at xi = (x - x_left) / length in [0, 1].
  static Eigen::Vector4d shape(double xi, double length);
  static Eigen::Vector4d shape_dx(double xi, double length);

  // A disabled element contributes nothing (residual and Jacobian zero; its pattern entries
  // stay, as explicit zeros): the seam of a moving rail window (rail_track.h), where the
  // front node's slot meets the back's. Enabled by default. Change it only outside a
  // residual (accept_step of the component that owns the window).
  void set_enabled(bool enabled) { enabled_ = enabled; }
  bool enabled() const { return enabled_; }
  // Node offsets (a rail node of a moving window, re-seated at another x, rail_track.h):
  // the element's nodal values are q + a + b (t - t_a) and their rates v + b, per local node
  // DOF [w1, r1, w2, r2]; the residual is M v' + C (v + b) + K (q + a + b (t - t_a)), the
  // Jacobian unchanged. Zero by default (then bit for bit the plain element). Outside a
  // residual only.
  void set_offsets(const Eigen::Vector4d& a, const Eigen::Vector4d& b, double t_a) {
    a_ = a;
    b_ = b;
    t_a_ = t_a;
    offset_ = !(a.isZero(0.0) && b.isZero(0.0));
  }

 protected:
  EvalStatus DoResidual(const LocalState& s, LocalVector r) const override;
  EvalStatus DoJacobian(const LocalState& s, double cj, LocalMatrix J) const override;

 private:
  // Rows/cols of the 4x4 element matrices that are free, and their local DOF index.
  std::array<int, 4> local_;  // -1 where held
  Eigen::Matrix4d K_, M_, C_;
  bool enabled_ = true;
  bool offset_ = false;
  Eigen::Vector4d a_ = Eigen::Vector4d::Zero(), b_ = Eigen::Vector4d::Zero();
  double t_a_ = 0.0;
};

}  // namespace railquake
