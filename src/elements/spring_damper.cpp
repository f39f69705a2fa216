#include "railquake/elements/spring_damper.h"

#include <cmath>
#include <stdexcept>

namespace railquake {

SpringDamper::SpringDamper(EndPoint a, EndPoint b, double stiffness, double damping,
                           double rest_length)
    : Component({}, 0), ends_(std::move(a), std::move(b)), k_(stiffness), c_(damping),
      rest_(rest_length) {
  if (!(stiffness >= 0.0) || !std::isfinite(stiffness))
    throw std::invalid_argument("stiffness must be >= 0");
  if (!(damping >= 0.0) || !std::isfinite(damping))
    throw std::invalid_argument("damping must be >= 0");
  if (!std::isfinite(rest_length)) throw std::invalid_argument("rest_length must be finite");
  set_dofs(ends_.dofs());
}

double SpringDamper::force(const LocalState& s) const {
  return k_ * (ends_.relative_displacement(s) - rest_) + c_ * ends_.relative_velocity(s);
}

EvalStatus SpringDamper::DoResidual(const LocalState& s, LocalVector r) const {
  const double f = force(s);  // internal force; on a: -f, on b: +f; F_v = ... + f_int
  if (ends_.local_a >= 0) r[ends_.local_a] += f;
  if (ends_.local_b >= 0) r[ends_.local_b] -= f;
  return EvalStatus::ok;
}

EvalStatus SpringDamper::DoJacobian(const LocalState&, double, LocalMatrix J) const {
  const int nd = num_dofs();
  const int la = ends_.local_a, lb = ends_.local_b;
  // df/du_a = k, df/du_b = -k, df/dv_a = c, df/dv_b = -c
  auto add = [&](int row, double sign) {
    if (la >= 0) {
      J(row, la) += sign * k_;
      J(row, nd + la) += sign * c_;
    }
    if (lb >= 0) {
      J(row, lb) -= sign * k_;
      J(row, nd + lb) -= sign * c_;
    }
  };
  if (la >= 0) add(la, 1.0);
  if (lb >= 0) add(lb, -1.0);
  return EvalStatus::ok;
}

}  // namespace railquake
