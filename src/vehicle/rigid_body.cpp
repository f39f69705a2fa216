#include "railquake/vehicle/rigid_body.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace railquake {
namespace {

bool fail(std::string* error, const std::string& message) {
  if (error) *error = message;
  return false;
}

std::string describe(const char* field, double value, const char* rule) {
  std::ostringstream s;
  s << field << " = " << value << ": " << rule;
  return s.str();
}

std::vector<DofId> present_dofs(const BodyDofs& b) {
  std::vector<DofId> d;
  for (DofId id : b.dof)
    if (id >= 0) d.push_back(id);
  return d;
}

}  // namespace

bool RigidBodyProperties::IsValid(const BodyDofs& dofs, std::string* error) const {
  if (!(mass > 0.0) || !std::isfinite(mass)) return fail(error, describe("mass", mass, "must be > 0 and finite"));
  const struct { int axis; const char* field; double value; } rotations[] = {
      {body_roll, "roll_inertia (Ix)", roll_inertia},
      {body_pitch, "pitch_inertia (Iy)", pitch_inertia},
      {body_yaw, "yaw_inertia (Iz)", yaw_inertia}};
  for (const auto& r : rotations) {
    if (!std::isfinite(r.value)) return fail(error, describe(r.field, r.value, "must be finite"));
    if (dofs.has(r.axis) && !(r.value > 0.0))
      return fail(error, describe(r.field, r.value, "must be > 0 for a body with that rotation"));
  }
  if (!(gravity >= 0.0) || !std::isfinite(gravity))
    return fail(error, describe("gravity", gravity, "must be >= 0 and finite"));
  if (!(spin_inertia >= 0.0) || !std::isfinite(spin_inertia))
    return fail(error, describe("spin_inertia", spin_inertia, "must be >= 0 and finite"));
  if (!std::isfinite(spin_rate)) return fail(error, describe("spin_rate", spin_rate, "must be finite"));
  return true;
}

double wheelset_spin_rate(double speed, double wheel_radius) {
  if (!(wheel_radius > 0.0) || !std::isfinite(wheel_radius))
    throw std::invalid_argument(describe("wheel_radius", wheel_radius, "must be > 0 and finite"));
  if (!std::isfinite(speed)) throw std::invalid_argument(describe("speed", speed, "must be finite"));
  return speed / wheel_radius;
}

RigidBody::RigidBody(const BodyDofs& dofs, const RigidBodyProperties& properties)
    : Component(present_dofs(dofs), 0), body_(dofs), properties_(properties) {
  if (dofs.is_ground()) throw std::invalid_argument("rigid_body: the body has no DOF");
  std::string error;
  if (!properties.IsValid(dofs, &error)) throw std::invalid_argument("rigid_body: " + error);
  for (int a = 0; a < kBodyAxes; ++a)
    for (int b = a + 1; b < kBodyAxes; ++b)
      if (dofs.has(a) && dofs.dof[static_cast<std::size_t>(a)] == dofs.dof[static_cast<std::size_t>(b)])
        throw std::invalid_argument("rigid_body: axes " + std::string(body_axis_name(a)) + " and " +
                                    std::string(body_axis_name(b)) + " share DOF " +
                                    std::to_string(dofs.dof[static_cast<std::size_t>(a)]));
  const double axis_inertia[kBodyAxes] = {properties.mass, properties.mass, properties.mass,
                                          properties.roll_inertia, properties.pitch_inertia,
                                          properties.yaw_inertia};
  int local = 0;
  for (int a = 0; a < kBodyAxes; ++a) {
    if (!dofs.has(a)) continue;
    inertia_.push_back(axis_inertia[a]);
    if (a == body_z) local_z_ = local;
    if (a == body_roll) local_roll_ = local;
    if (a == body_yaw) local_yaw_ = local;
    ++local;
  }
  gyro_ = properties.spin_inertia * properties.spin_rate;
}

std::vector<std::pair<int, int>> RigidBody::jacobian_structure() const {
  const int nd = num_dofs();
  std::vector<std::pair<int, int>> s;
  for (int k = 0; k < nd; ++k) s.emplace_back(k, nd + k);  // cj * inertia
  if (gyro_ != 0.0 && local_roll_ >= 0 && local_yaw_ >= 0) {
    s.emplace_back(local_roll_, nd + local_yaw_);
    s.emplace_back(local_yaw_, nd + local_roll_);
  }
  return s;
}

EvalStatus RigidBody::DoResidual(const LocalState& s, LocalVector r) const {
  const int nd = num_dofs();
  for (int k = 0; k < nd; ++k) r[k] = inertia_[static_cast<std::size_t>(k)] * s.vp[static_cast<std::size_t>(k)];
  if (local_z_ >= 0) r[local_z_] += properties_.mass * properties_.gravity;  // weight, along -z
  // dH/dt of the spin momentum (header): roll row -I Omega yaw', yaw row +I Omega roll'.
  if (local_roll_ >= 0 && local_yaw_ >= 0) {
    r[local_roll_] -= gyro_ * s.v[static_cast<std::size_t>(local_yaw_)];
    r[local_yaw_] += gyro_ * s.v[static_cast<std::size_t>(local_roll_)];
  }
  return EvalStatus::ok;
}

EvalStatus RigidBody::DoJacobian(const LocalState&, double cj, LocalMatrix J) const {
  const int nd = num_dofs();
  for (int k = 0; k < nd; ++k) J(k, nd + k) = cj * inertia_[static_cast<std::size_t>(k)];
  if (local_roll_ >= 0 && local_yaw_ >= 0) {
    J(local_roll_, nd + local_yaw_) = -gyro_;
    J(local_yaw_, nd + local_roll_) = gyro_;
  }
  return EvalStatus::ok;
}

}  // namespace railquake
