// A rigid body (model.md section 1): mass on its translational DOFs, principal moments of
// inertia Ix, Iy, Iz at the CG, gravity along -z, and optionally the gyroscopic coupling of
// a wheelset spinning about its axle.
//
// Finite rotations (BodyDofs::rotations = finite, the default; Bryant angles q = (roll,
// pitch, yaw), elements/body.h): with the body-frame angular velocity omega = K(q) q' and
// Euler's moment about the CG
//   M = I omega' + omega x (I omega + h),   omega' = K q'' + K' q',   I = diag(Ix, Iy, Iz),
// (h = I_spin Omega e_y, the spin momentum of a wheelset rolling at Omega about its axle,
// body frame), the rotation rows are the generalised inertia forces K^T M (Lagrange's
// equations with T = 1/2 omega . I omega: the virtual rotation is K dq). Absent angles are
// held at zero (their reaction is the holder's). The Jacobian of these rows is forward-mode
// AD (ceres::Jet) of the same function.
//
// Small rotations (RotationKinematics::small): the linearisation at rest,
//   roll, pitch, yaw : I v'     roll : - I_spin Omega yaw'      yaw : + I_spin Omega roll'
// the finite rows' first-order terms (K = I, omega x I omega dropped).
//
// Translation rows (both): x, y : m v';  z : m (v' + g). Gravity acts on the CG through the
// z DOF only, and so exactly: a leaning body's weight still acts at its CG, and the lever
// arms of what holds it (connectors, contacts) turn with the body. A body without z has its
// vertical motion held, and its weight goes to whatever holds it.
//
// Gyroscopic terms. A wheelset rolling at speed V on radius r0 spins about its axle (body y)
// at Omega = V / r0 (rolling without slip: the contact point has zero velocity,
// V e_x + Omega e_y x (-r0 e_z) = (V - Omega r0) e_x = 0). Its spin angular momentum
// h = I_spin Omega e_y (body frame) adds omega x h to M. For a wheelset (roll, yaw; no
// pitch) K^T (omega x h) = I_spin Omega (-cos(yaw) yaw', 0, cos(yaw) roll'): at small yaw the
// linearised wheelset gyroscopic coupling (the I_wy V / r0 terms of the textbook wheelset
// equations, e.g. Wickens, Fundamentals of Rail Vehicle Dynamics, 2003). The terms are
// workless: roll' (-I Omega c yaw') + yaw' (I Omega c roll') = 0.
#pragma once

#include <array>

#include "railquake/system/constants.h"

#include "railquake/system/component.h"
#include "railquake/elements/body.h"

namespace railquake {


struct RigidBodyProperties {
  double mass = 0.0;           // kg, > 0
  double roll_inertia = 0.0;   // Ix, kg m^2, > 0 if the body has roll
  double pitch_inertia = 0.0;  // Iy, kg m^2, > 0 if the body has pitch
  double yaw_inertia = 0.0;    // Iz, kg m^2, > 0 if the body has yaw
  double gravity = kStandardGravity;  // m/s^2 along -z, >= 0 (0 switches gravity off)
  double spin_inertia = 0.0;   // I_spin about the body y axis (axle), kg m^2, >= 0
  double spin_rate = 0.0;      // Omega, rad/s about +y, signed (V / r0; negative in reverse)

  // Ceres style: false with a message naming the field, its value and the rule. `dofs`
  // says which inertias are needed.
  bool IsValid(const BodyDofs& dofs, std::string* error) const;
};

// Omega = V / r0 for a wheelset rolling at speed V on wheel radius r0 (r0 > 0, finite V).
double wheelset_spin_rate(double speed, double wheel_radius);

class RigidBody final : public Component {
 public:
  // std::invalid_argument when the body has no DOF, two axes share a DOF, or the
  // properties do not validate.
  RigidBody(const BodyDofs& dofs, const RigidBodyProperties& properties);
  std::string_view type_name() const override { return "rigid_body"; }
  const BodyDofs& body() const { return body_; }
  const RigidBodyProperties& properties() const { return properties_; }
  // Mass or moment of inertia on each local DOF (dofs() order).
  const std::vector<double>& local_inertia() const { return inertia_; }
  std::vector<std::pair<int, int>> jacobian_structure() const override;

 protected:
  EvalStatus DoResidual(const LocalState& s, LocalVector r) const override;
  EvalStatus DoJacobian(const LocalState& s, double cj, LocalMatrix J) const override;

 private:
  BodyDofs body_;
  RigidBodyProperties properties_;
  std::vector<double> inertia_;  // per local DOF
  int local_z_ = -1, local_roll_ = -1, local_yaw_ = -1;
  std::array<int, 3> local_rotation_{-1, -1, -1};  // local index of roll, pitch, yaw
  bool finite_ = false;  // finite rotations with at least one rotation DOF
  std::array<double, 3> rotational_inertia_{};
  double gyro_ = 0.0;            // I_spin Omega
};

}  // namespace railquake
