// A suspension connector (model.md section 1): one element class for every spring, damper,
// Maxwell damper and stopper of the car, acting between attachment point a (on one body)
// and point b (on another body, or the ground with optional prescribed motion) along a
// fixed unit direction e.
//
// Kinematics (elements/body.h): the elongation along e is
//   d  = (u_a(q) - u_b(q)) . e + e . (u_ground,a(t) - u_ground,b(t)),
//   d' = sum_k G_k v_k + e . (v_ground,a(t) - v_ground,b(t)),   G_k = dd/dq_k,
// with u = u_cg + (R - I) r for finite rotations (then G depends on the state, and
// H_kj = d2d/dq_k dq_j is non-zero between the rotations of one body) or u = u_cg + theta x r
// for small ones (G constant: kinematic_row(a, e) - kinematic_row(b, e), H = 0).
// Loads: the law's tension f(d, d', z) acts as +f e on b and -f e on a, at the points where
// they are now. Its virtual work f e . (du_b - du_a) = -f dd = -f sum G_k dq_k gives the
// generalised force -f G_k on DOF k, so the residual rows are (F_v = M v' + f_int - f_ext)
//   F_v,k += G_k f,       F_z = the law's rate laws,
// and the Jacobian, by the chain rule on d and d' (dd'/dq_j = sum_m H_mj v_m),
//   dF_v,k/dq_j = G_k (f_d G_j + f_d' sum_m H_mj v_m) + f H_kj   (the last: geometric stiffness)
//   dF_v,k/dv_j = G_k f_d' G_j,  dF_v,k/dz = G_k f_z,
//   dF_z/dq_j = F_z,d G_j + F_z,d' sum_m H_mj v_m,  dF_z/dv_j = F_z,d' G_j,  dF_z/dz (+ cj dF_z/dz').
// The direction e stays fixed in the line frame: the connector's one approximation (its
// ends' relative rotation turns a real spring's axis by the bodies' relative roll, a few
// degrees between body and truck where the body's own roll is tens of degrees).
#pragma once

#include <array>
#include <memory>
#include <vector>

#include "railquake/system/component.h"
#include "railquake/elements/body.h"
#include "railquake/vehicle/connector_law.h"

namespace railquake {

class Connector final : public Component {
 public:
  // direction: unit vector (|e| within 1e-6 of 1, then normalised exactly: six typed
  // significant digits of a direction cosine leave |e| - 1 of order 1e-6 and no less).
  // std::invalid_argument on a null law, a law with too many internal variables, a
  // direction that is not unit or not finite, a non-finite offset, prescribed motion on a
  // point that lies on a body, or when the connector moves no DOF (both ends on the ground,
  // or e has zero coefficient on every DOF of both bodies).
  Connector(BodyPoint a, BodyPoint b, const Eigen::Vector3d& direction,
            std::shared_ptr<const ConnectorLaw> law);
  std::string_view type_name() const override { return "connector"; }
  bool reads_dof_rates() const override { return false; }  // never reads q', v' (component.h)

  const ConnectorLaw& law() const { return *law_; }
  const BodyPoint& point_a() const { return a_; }
  const BodyPoint& point_b() const { return b_; }
  const Eigen::Vector3d& direction() const { return e_; }
  // G_k per local DOF at zero angles. dofs(): a's, then b's not already listed, each in
  // BodyAxis order: the translations along which e has a component, and the rotations that
  // can move the point along e (for small rotations those with (r x e)_a != 0; for finite
  // ones every rotation of a body point off the CG), without DOFs whose merged coefficient
  // is exactly zero for small rotations.
  const std::vector<double>& coefficients() const { return coefficient_; }
  // True when an end lies on a body with finite rotations (G and H follow the state).
  bool finite_rotations() const { return finite_; }

  double relative_displacement(const LocalState& s) const;  // d
  double relative_rate(const LocalState& s) const;          // d'
  double force(const LocalState& s) const;                  // tension f on b along e

  bool internal_is_differential(int k) const override { return law_->internal_is_differential(k); }
  double internal_initial_value(int k) const override { return law_->internal_initial_value(k); }
  int num_roots() const override { return law_->num_roots(); }
  void roots(const LocalState& s, std::span<double> g) const override;

 protected:
  EvalStatus DoResidual(const LocalState& s, LocalVector r) const override;
  EvalStatus DoJacobian(const LocalState& s, double cj, LocalMatrix J) const override;

 private:
  static constexpr int kMaxDofs = 2 * kBodyAxes;
  // The state-dependent kinematics: G (num_dofs) and H (num_dofs^2, row-major).
  struct Kinematics {
    // Not initialised: kinematics() fills the first num_dofs() (squared) entries; H only
    // with finite rotations and with_hessian.
    std::array<double, kMaxDofs> G;
    std::array<double, kMaxDofs * kMaxDofs> H;
    double d = 0.0, rate = 0.0;
  };
  void kinematics(const LocalState& s, Kinematics& k, bool with_hessian) const;
  ConnectorMotion motion(const LocalState& s, const Kinematics& k) const;
  // (local DOF, body axis) of each end's DOFs.
  struct Term {
    int local = -1, axis = -1;
  };
  std::vector<Term> terms_a_, terms_b_;
  bool finite_ = false;
  bool a_moves_ = false, b_moves_ = false;  // a ground point with prescribed motion (set once)
  BodyPoint a_, b_;
  Eigen::Vector3d e_;
  std::shared_ptr<const ConnectorLaw> law_;
  std::vector<double> coefficient_;
};

}  // namespace railquake
