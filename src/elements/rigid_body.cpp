#include "railquake/elements/rigid_body.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <ceres/jet.h>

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

// Generalised inertia forces K^T (I omega' + omega x (I omega + h e_y)) of Bryant angles
// (header), for angles, rates and accelerations a, w, dw (roll, pitch, yaw).
template <class T>
void rotation_rows(const T a[3], const T w[3], const T dw[3], const double inertia[3], double h, T Q[3]) {
  using std::cos;
  using std::sin;
  const T ct = cos(a[1]), st = sin(a[1]), cp = cos(a[2]), sp = sin(a[2]);
  // K columns: roll (ct cp, -ct sp, st), pitch (sp, cp, 0), yaw (0, 0, 1).
  const T om[3] = {ct * cp * w[0] + sp * w[1], -ct * sp * w[0] + cp * w[1], st * w[0] + w[2]};
  // omega' = K dw + (dK/dpitch pitch' + dK/dyaw yaw') w
  const T dom[3] = {
      ct * cp * dw[0] + sp * dw[1] + (-st * cp * w[1] - ct * sp * w[2]) * w[0] + cp * w[2] * w[1],
      -ct * sp * dw[0] + cp * dw[1] + (st * sp * w[1] - ct * cp * w[2]) * w[0] - sp * w[2] * w[1],
      st * dw[0] + dw[2] + ct * w[1] * w[0]};
  const T L[3] = {inertia[0] * om[0], inertia[1] * om[1] + h, inertia[2] * om[2]};
  const T M[3] = {inertia[0] * dom[0] + om[1] * L[2] - om[2] * L[1],
                  inertia[1] * dom[1] + om[2] * L[0] - om[0] * L[2],
                  inertia[2] * dom[2] + om[0] * L[1] - om[1] * L[0]};
  Q[0] = ct * cp * M[0] - ct * sp * M[1] + st * M[2];
  Q[1] = sp * M[0] + cp * M[1];
  Q[2] = M[2];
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
    if (a >= body_roll) local_rotation_[static_cast<std::size_t>(a - body_roll)] = local;
    ++local;
  }
  finite_ = dofs.rotations == RotationKinematics::finite &&
            (local_rotation_[0] >= 0 || local_rotation_[1] >= 0 || local_rotation_[2] >= 0);
  gyro_ = properties.spin_inertia * properties.spin_rate;
  rotational_inertia_ = {properties.roll_inertia, properties.pitch_inertia, properties.yaw_inertia};
}

std::vector<std::pair<int, int>> RigidBody::jacobian_structure() const {
  const int nd = num_dofs();
  std::vector<std::pair<int, int>> s;
  if (finite_) {
    for (int k = 0; k < nd; ++k)
      if (k != local_rotation_[0] && k != local_rotation_[1] && k != local_rotation_[2]) s.emplace_back(k, nd + k);
    for (int i : local_rotation_)
      for (int j : local_rotation_)
        if (i >= 0 && j >= 0) {
          s.emplace_back(i, j);
          s.emplace_back(i, nd + j);
        }
    return s;
  }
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
  if (finite_) {
    double a[3] = {0, 0, 0}, w[3] = {0, 0, 0}, dw[3] = {0, 0, 0}, Q[3];
    for (int k = 0; k < 3; ++k) {
      const int l = local_rotation_[static_cast<std::size_t>(k)];
      if (l < 0) continue;
      a[k] = s.q[static_cast<std::size_t>(l)];
      w[k] = s.v[static_cast<std::size_t>(l)];
      dw[k] = s.vp[static_cast<std::size_t>(l)];
    }
    rotation_rows(a, w, dw, rotational_inertia_.data(), gyro_, Q);
    for (int k = 0; k < 3; ++k) {
      const int l = local_rotation_[static_cast<std::size_t>(k)];
      if (l >= 0) r[l] = Q[k];
    }
    return EvalStatus::ok;
  }
  // dH/dt of the spin momentum (header): roll row -I Omega yaw', yaw row +I Omega roll'.
  if (local_roll_ >= 0 && local_yaw_ >= 0) {
    r[local_roll_] -= gyro_ * s.v[static_cast<std::size_t>(local_yaw_)];
    r[local_yaw_] += gyro_ * s.v[static_cast<std::size_t>(local_roll_)];
  }
  return EvalStatus::ok;
}

EvalStatus RigidBody::DoJacobian(const LocalState& s, double cj, LocalMatrix J) const {
  const int nd = num_dofs();
  for (int k = 0; k < nd; ++k) J(k, nd + k) = cj * inertia_[static_cast<std::size_t>(k)];
  if (finite_) {
    using Jet = ceres::Jet<double, 9>;  // d/d angles (0..2), rates (3..5), accelerations (6..8)
    Jet a[3], w[3], dw[3], Q[3];
    for (int k = 0; k < 3; ++k) {
      const int l = local_rotation_[static_cast<std::size_t>(k)];
      if (l < 0) {
        a[k] = w[k] = dw[k] = Jet(0.0);
        continue;
      }
      a[k] = Jet(s.q[static_cast<std::size_t>(l)], k);
      w[k] = Jet(s.v[static_cast<std::size_t>(l)], 3 + k);
      dw[k] = Jet(s.vp[static_cast<std::size_t>(l)], 6 + k);
    }
    rotation_rows(a, w, dw, rotational_inertia_.data(), gyro_, Q);
    for (int i = 0; i < 3; ++i) {
      const int li = local_rotation_[static_cast<std::size_t>(i)];
      if (li < 0) continue;
      for (int j = 0; j < 3; ++j) {
        const int lj = local_rotation_[static_cast<std::size_t>(j)];
        if (lj < 0) continue;
        J(li, lj) = Q[i].v[j];
        J(li, nd + lj) = Q[i].v[3 + j] + cj * Q[i].v[6 + j];
      }
    }
    return EvalStatus::ok;
  }
  if (local_roll_ >= 0 && local_yaw_ >= 0) {
    J(local_roll_, nd + local_yaw_) = -gyro_;
    J(local_yaw_, nd + local_roll_) = gyro_;
  }
  return EvalStatus::ok;
}

}  // namespace railquake
