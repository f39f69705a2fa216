// A rigid body on small rotations (model.md section 1): mass on its translational DOFs,
// principal moments of inertia Ix, Iy, Iz at the CG on its rotations, gravity along -z,
// and optionally the gyroscopic coupling of a wheelset spinning about its axle.
//
// Residual rows (F_v = M v' + f_int - f_ext, component.h):
//   x, y : m v'          z : m (v' + g)         roll, pitch, yaw : I v'
//   roll : - I_spin Omega yaw'                   yaw : + I_spin Omega roll'
// Gravity acts through the z DOF only: a body without z has its vertical motion held, and
// its weight goes to whatever holds it.
//
// Gyroscopic terms. A wheelset rolling at speed V on radius r0 spins about its axle (body y)
// at Omega = V / r0 (rolling without slip: the contact point has zero velocity,
// V e_x + Omega e_y x (-r0 e_z) = (V - Omega r0) e_x = 0). Its spin angular momentum is
// H = I_spin Omega e_y', with the axle direction rotated by the small rotations theta:
//   e_y' = e_y + theta x e_y = (-yaw, 1, roll),   so   H = I_spin Omega (-yaw, 1, roll).
// Euler's law for the body (moments about the CG) is M_ext = dH/dt + (the Ix, Iz terms), so
// the moment needed to turn the spinning axle, dH/dt = I_spin Omega (-yaw', 0, roll'), sits
// beside the inertia on the left: + (-I_spin Omega yaw') on the roll row and
// + (I_spin Omega roll') on the yaw row: the linearised wheelset gyroscopic coupling
// (the I_wy V / r0 terms of the textbook wheelset equations, e.g. Wickens, Fundamentals of
// Rail Vehicle Dynamics, 2003), derived here so that its signs follow our axes. The two
// terms are workless: roll' (-I Omega yaw') + yaw' (I Omega roll') = 0.
#pragma once

#include "railquake/system/constants.h"

#include "railquake/system/component.h"
#include "railquake/vehicle/body.h"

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
  double gyro_ = 0.0;            // I_spin Omega
};

}  // namespace railquake
