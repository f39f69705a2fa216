// A prescribed force on one DOF: F_v -= f(t).
#pragma once

#include <memory>

#include "railquake/seismic/time_function.h"
#include "railquake/system/component.h"

namespace railquake {

class ExternalForce final : public Component {
 public:
  ExternalForce(DofId dof, std::shared_ptr<const TimeFunction> force);
  std::string_view type_name() const override { return "external_force"; }
  std::vector<std::pair<int, int>> jacobian_structure() const override { return {}; }

 protected:
  EvalStatus DoResidual(const LocalState& s, LocalVector r) const override;
  EvalStatus DoJacobian(const LocalState& s, double cj, LocalMatrix J) const override;

 private:
  std::shared_ptr<const TimeFunction> force_;
};

}  // namespace railquake
