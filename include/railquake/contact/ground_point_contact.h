// A point of a rigid body against a rigid, flat, level ground (the corner of a rocking block;
// a car body's edge on the ground after it overturns). The point's displacement u(q) follows
// the body's kinematics (elements/body.h, finite rotations where the body has them); the
// ground is the plane z = ground_height in the point's displacement (its reference position
// is at u_z = 0).
//   penetration p = ground_height - u_z;   normal force N = (p / G)^(3/2) for p > 0 (Hertz),
//   friction F_t = -mu N tanh(u'_t / slip_speed) on each horizontal axis t = x, y (a
//   regularised Coulomb law: sticking below slip_speed, sliding at mu N above).
// The force F = (F_x, F_y, N) acts at the point: generalised forces J^T F (J = du/dq), and the
// Jacobian by the chain rule with the point's Hessian (the lever arm turns with the body).
// Root function: p (contact on / off).
#pragma once

#include <string>

#include "railquake/system/component.h"
#include "railquake/elements/body.h"

namespace railquake {

struct GroundPointContactParameters {
  double hertz_G = 1.0e-8;      // p = G N^(2/3) [m/N^(2/3)]
  double friction = 0.7;        // mu
  double slip_speed = 1.0e-3;   // tanh regularisation [m/s]
  double ground_height = 0.0;   // [m], in the point's displacement
  bool IsValid(std::string* error) const;
};

class GroundPointContact final : public Component {
 public:
  // std::invalid_argument when the point is on the ground or the parameters are invalid.
  GroundPointContact(BodyPoint point, GroundPointContactParameters parameters);
  std::string_view type_name() const override { return "ground_point_contact"; }
  int num_roots() const override { return 1; }
  void roots(const LocalState& s, std::span<double> g) const override;
  double penetration(const LocalState& s) const;
  double normal_force(const LocalState& s) const;

 protected:
  EvalStatus DoResidual(const LocalState& s, LocalVector r) const override;
  EvalStatus DoJacobian(const LocalState& s, double cj, LocalMatrix J) const override;

 private:
  PointKinematics kinematics(const LocalState& s) const;
  BodyPoint point_;
  GroundPointContactParameters p_;
  std::vector<int> axis_;  // body axis of each local DOF
};

}  // namespace railquake
