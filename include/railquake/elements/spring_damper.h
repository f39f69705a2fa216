// Linear spring and viscous damper between two end points (DOFs or ground):
//   force on a = -k (d - rest_length) - c d',  d = u_a - u_b;  b gets the opposite.
#pragma once

#include "railquake/elements/end_point.h"

namespace railquake {

class SpringDamper final : public Component {
 public:
  SpringDamper(EndPoint a, EndPoint b, double stiffness, double damping,
               double rest_length = 0.0);
  std::string_view type_name() const override { return "spring_damper"; }
  double stiffness() const { return k_; }
  double damping() const { return c_; }
  // Force the element exerts on end b (= tension positive when d > rest).
  double force(const LocalState& s) const;

 protected:
  EvalStatus DoResidual(const LocalState& s, LocalVector r) const override;
  EvalStatus DoJacobian(const LocalState& s, double cj, LocalMatrix J) const override;

 private:
  TwoEnds ends_;
  double k_, c_, rest_;
};

}  // namespace railquake
