#include "railquake/vehicle/anti_roll_bar.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace railquake {
namespace {

std::vector<DofId> roll_dofs(const BodyDofs& body, const BodyDofs& truck) {
  if (!body.has(body_roll)) throw std::invalid_argument("anti_roll_bar: the body has no roll DOF");
  if (!truck.has(body_roll)) throw std::invalid_argument("anti_roll_bar: the truck has no roll DOF");
  const DofId a = body.dof[body_roll], b = truck.dof[body_roll];
  if (a == b) throw std::invalid_argument("anti_roll_bar: body and truck share roll DOF " + std::to_string(a));
  return {a, b};
}

void require(bool ok, const char* field, double value, const char* rule) {
  if (ok) return;
  std::ostringstream s;
  s << "anti_roll_bar: " << field << " = " << value << ": " << rule;
  throw std::invalid_argument(s.str());
}

}  // namespace

AntiRollBar::AntiRollBar(const BodyDofs& body, const BodyDofs& truck, double roll_stiffness, double roll_damping)
    : Component(roll_dofs(body, truck), 0), k_(roll_stiffness), c_(roll_damping) {
  require(std::isfinite(roll_stiffness) && roll_stiffness >= 0.0, "roll_stiffness", roll_stiffness,
          "must be >= 0 and finite");
  require(std::isfinite(roll_damping) && roll_damping >= 0.0, "roll_damping", roll_damping, "must be >= 0 and finite");
  if (roll_stiffness == 0.0 && roll_damping == 0.0)
    throw std::invalid_argument("anti_roll_bar: roll_stiffness and roll_damping are both 0 (the bar would do nothing)");
}

double AntiRollBar::moment(const LocalState& s) const {
  return k_ * (s.q[0] - s.q[1]) + c_ * (s.v[0] - s.v[1]);
}

EvalStatus AntiRollBar::DoResidual(const LocalState& s, LocalVector r) const {
  const double m = moment(s);
  r[0] += m;
  r[1] -= m;
  return EvalStatus::ok;
}

EvalStatus AntiRollBar::DoJacobian(const LocalState&, double, LocalMatrix J) const {
  // Local columns [q_body, q_truck, v_body, v_truck]; no y' dependence (no cj term).
  for (int row = 0; row < 2; ++row) {
    const double sign = row == 0 ? 1.0 : -1.0;
    J(row, 0) += sign * k_;
    J(row, 1) -= sign * k_;
    J(row, 2) += sign * c_;
    J(row, 3) -= sign * c_;
  }
  return EvalStatus::ok;
}

std::vector<std::pair<int, int>> AntiRollBar::jacobian_structure() const {
  std::vector<std::pair<int, int>> s;
  for (int row = 0; row < 2; ++row) {
    if (k_ != 0.0) { s.emplace_back(row, 0); s.emplace_back(row, 1); }
    if (c_ != 0.0) { s.emplace_back(row, 2); s.emplace_back(row, 3); }
  }
  return s;
}

}  // namespace railquake
