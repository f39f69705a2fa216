#include "railquake/elements/point_mass.h"

#include <cmath>
#include <stdexcept>

namespace railquake {

PointMass::PointMass(DofId dof, double mass, double gravity)
    : Component({dof}, 0), mass_(mass), gravity_(gravity) {
  if (!(mass > 0.0) || !std::isfinite(mass)) throw std::invalid_argument("mass must be > 0");
  if (!std::isfinite(gravity)) throw std::invalid_argument("gravity must be finite");
}

std::vector<std::pair<int, int>> PointMass::jacobian_structure() const { return {{0, 1}}; }

EvalStatus PointMass::DoResidual(const LocalState& s, LocalVector r) const {
  r[0] = mass_ * (s.vp[0] + gravity_);
  return EvalStatus::ok;
}

EvalStatus PointMass::DoJacobian(const LocalState&, double cj, LocalMatrix J) const {
  J(0, 1) = cj * mass_;  // d(m v')/dv' * cj
  return EvalStatus::ok;
}

}  // namespace railquake
