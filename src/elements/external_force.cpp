#include "railquake/elements/external_force.h"

#include <stdexcept>

namespace railquake {

ExternalForce::ExternalForce(DofId dof, std::shared_ptr<const TimeFunction> force)
    : Component({dof}, 0), force_(std::move(force)) {
  if (!force_) throw std::invalid_argument("external_force needs a force function");
}

EvalStatus ExternalForce::DoResidual(const LocalState& s, LocalVector r) const {
  r[0] = -force_->value(s.t);
  return EvalStatus::ok;
}

EvalStatus ExternalForce::DoJacobian(const LocalState&, double, LocalMatrix) const {
  return EvalStatus::ok;  // the force does not depend on the state
}

}  // namespace railquake
