// Mass or rotary inertia on one DOF: F_v += m v' + m g_dof, where g_dof is the
// component of gravity along the DOF (e.g. +9.80665 for a vertical-up DOF, 0 for lateral):
// gravity pulls along -g_dof.
#pragma once

#include "railquake/system/component.h"

namespace railquake {

class PointMass final : public Component {
 public:
  PointMass(DofId dof, double mass, double gravity = 0.0);
  std::string_view type_name() const override { return "point_mass"; }
  double mass() const { return mass_; }
  std::vector<std::pair<int, int>> jacobian_structure() const override;

 protected:
  EvalStatus DoResidual(const LocalState& s, LocalVector r) const override;
  EvalStatus DoJacobian(const LocalState& s, double cj, LocalMatrix J) const override;

 private:
  double mass_, gravity_;
};

}  // namespace railquake
