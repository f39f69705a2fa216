#include "railquake/contact/ground_point_contact.h"

#include <cmath>
#include <stdexcept>

namespace railquake {

bool GroundPointContactParameters::IsValid(std::string* error) const {
  auto fail = [&](const char* m) { if (error) *error = m; return false; };
  if (!(hertz_G > 0.0) || !std::isfinite(hertz_G)) return fail("hertz_G must be > 0 and finite");
  if (!(friction >= 0.0) || !std::isfinite(friction)) return fail("friction must be >= 0 and finite");
  if (!(slip_speed > 0.0) || !std::isfinite(slip_speed)) return fail("slip_speed must be > 0 and finite");
  if (!std::isfinite(ground_height)) return fail("ground_height must be finite");
  return true;
}

GroundPointContact::GroundPointContact(BodyPoint point, GroundPointContactParameters parameters)
    : Component({}, 0), point_(std::move(point)), p_(parameters) {
  if (point_.is_ground()) throw std::invalid_argument("ground_point_contact: the point must lie on a body");
  std::string why;
  if (!p_.IsValid(&why)) throw std::invalid_argument("ground_point_contact: " + why);
  std::vector<DofId> dofs;
  for (int a = 0; a < kBodyAxes; ++a)
    if (point_.body.has(a)) {
      dofs.push_back(point_.body.dof[static_cast<std::size_t>(a)]);
      axis_.push_back(a);
    }
  set_dofs(std::move(dofs));
}

PointKinematics GroundPointContact::kinematics(const LocalState& s) const {
  std::array<double, kBodyAxes> q{};
  for (std::size_t k = 0; k < axis_.size(); ++k) q[static_cast<std::size_t>(axis_[k])] = s.q[k];
  return point_kinematics(point_, q);
}

double GroundPointContact::penetration(const LocalState& s) const {
  return p_.ground_height - kinematics(s).displacement.z();
}

double GroundPointContact::normal_force(const LocalState& s) const {
  const double p = penetration(s);
  if (p <= 0.0) return 0.0;
  const double x = p / p_.hertz_G;
  return x * std::sqrt(x);
}

void GroundPointContact::roots(const LocalState& s, std::span<double> g) const { g[0] = penetration(s); }

EvalStatus GroundPointContact::DoResidual(const LocalState& s, LocalVector r) const {
  const PointKinematics k = kinematics(s);
  const double p = p_.ground_height - k.displacement.z();
  if (p <= 0.0) return EvalStatus::ok;
  const int nd = num_dofs();
  const double x = p / p_.hertz_G, N = x * std::sqrt(x);
  Eigen::Vector3d rate = Eigen::Vector3d::Zero();
  for (int j = 0; j < nd; ++j) rate += k.jacobian.col(axis_[static_cast<std::size_t>(j)]) * s.v[static_cast<std::size_t>(j)];
  const Eigen::Vector3d F(-p_.friction * N * std::tanh(rate.x() / p_.slip_speed),
                          -p_.friction * N * std::tanh(rate.y() / p_.slip_speed), N);
  for (int i = 0; i < nd; ++i) r[i] = -k.jacobian.col(axis_[static_cast<std::size_t>(i)]).dot(F);
  return EvalStatus::ok;
}

EvalStatus GroundPointContact::DoJacobian(const LocalState& s, double, LocalMatrix J) const {
  const PointKinematics k = kinematics(s);
  const double p = p_.ground_height - k.displacement.z();
  if (p <= 0.0) return EvalStatus::ok;
  const int nd = num_dofs();
  const double x = p / p_.hertz_G, N = x * std::sqrt(x);
  const double dN_dp = 1.5 * std::sqrt(x) / p_.hertz_G;  // dN/du_z = -dN_dp
  Eigen::Vector3d rate = Eigen::Vector3d::Zero();
  for (int j = 0; j < nd; ++j) rate += k.jacobian.col(axis_[static_cast<std::size_t>(j)]) * s.v[static_cast<std::size_t>(j)];
  const double tx = std::tanh(rate.x() / p_.slip_speed), ty = std::tanh(rate.y() / p_.slip_speed);
  const Eigen::Vector3d F(-p_.friction * N * tx, -p_.friction * N * ty, N);
  // dF/du (only through N = N(-u_z)) and dF/du' (the tanh terms).
  Eigen::Matrix3d dF_du = Eigen::Matrix3d::Zero(), dF_dv = Eigen::Matrix3d::Zero();
  dF_du(0, 2) = p_.friction * dN_dp * tx;
  dF_du(1, 2) = p_.friction * dN_dp * ty;
  dF_du(2, 2) = -dN_dp;
  dF_dv(0, 0) = -p_.friction * N * (1.0 - tx * tx) / p_.slip_speed;
  dF_dv(1, 1) = -p_.friction * N * (1.0 - ty * ty) / p_.slip_speed;
  auto hess = [&](int a, int b) -> Eigen::Vector3d {
    if (a < 3 || b < 3) return Eigen::Vector3d::Zero();
    return k.hessian[static_cast<std::size_t>(3 * (a - 3) + (b - 3))];
  };
  for (int j = 0; j < nd; ++j) {
    const int aj = axis_[static_cast<std::size_t>(j)];
    const Eigen::Vector3d Jj = k.jacobian.col(aj);
    // du'/dq_j = sum_m H(m, j) v_m
    Eigen::Vector3d drate = Eigen::Vector3d::Zero();
    for (int m = 0; m < nd; ++m) drate += hess(axis_[static_cast<std::size_t>(m)], aj) * s.v[static_cast<std::size_t>(m)];
    const Eigen::Vector3d dF_dq = dF_du * Jj + dF_dv * drate, dF_dvj = dF_dv * Jj;
    for (int i = 0; i < nd; ++i) {
      const int ai = axis_[static_cast<std::size_t>(i)];
      J(i, j) = -(k.jacobian.col(ai).dot(dF_dq) + hess(ai, aj).dot(F));
      J(i, nd + j) = -k.jacobian.col(ai).dot(dF_dvj);
    }
  }
  return EvalStatus::ok;
}

}  // namespace railquake
