#include "railquake/track/beam_element.h"

#include <cmath>
#include <stdexcept>

namespace railquake {
namespace {
std::vector<DofId> free_dofs(const std::array<DofId, 4>& nd) {
  std::vector<DofId> d;
  for (DofId x : nd)
    if (x >= 0) d.push_back(x);
  return d;
}
}  // namespace

BeamElement::BeamElement(std::array<DofId, 4> node_dofs, double length, const BeamSection& sec)
    : Component(free_dofs(node_dofs), 0) {
  if (!(length > 0.0) || !std::isfinite(length))
    throw std::invalid_argument("beam element length must be > 0");
  if (!(sec.EI > 0.0) || !std::isfinite(sec.EI)) throw std::invalid_argument("EI must be > 0");
  if (!(sec.mass_per_length > 0.0) || !std::isfinite(sec.mass_per_length))
    throw std::invalid_argument("mass_per_length must be > 0");
  if (!(sec.alpha_m >= 0.0) || !(sec.beta_k >= 0.0))
    throw std::invalid_argument("Rayleigh coefficients must be >= 0");
  int next = 0;
  for (int i = 0; i < 4; ++i) local_[i] = node_dofs[i] >= 0 ? next++ : -1;
  if (next == 0) throw std::invalid_argument("beam element with every DOF held");
  K_ = stiffness_matrix(length, sec.EI);
  M_ = mass_matrix(length, sec.mass_per_length);
  C_ = sec.alpha_m * M_ + sec.beta_k * K_;
}

Eigen::Matrix4d BeamElement::stiffness_matrix(double L, double EI) {
  Eigen::Matrix4d K;
  K << 12, 6 * L, -12, 6 * L,
       6 * L, 4 * L * L, -6 * L, 2 * L * L,
       -12, -6 * L, 12, -6 * L,
       6 * L, 2 * L * L, -6 * L, 4 * L * L;
  return K * (EI / (L * L * L));
}

Eigen::Matrix4d BeamElement::mass_matrix(double L, double m) {
  Eigen::Matrix4d M;
  M << 156, 22 * L, 54, -13 * L,
       22 * L, 4 * L * L, 13 * L, -3 * L * L,
       54, 13 * L, 156, -22 * L,
       -13 * L, -3 * L * L, -22 * L, 4 * L * L;
  return M * (m * L / 420.0);
}

Eigen::Vector4d BeamElement::shape(double xi, double L) {
  const double x2 = xi * xi, x3 = x2 * xi;
  return {1 - 3 * x2 + 2 * x3, L * (xi - 2 * x2 + x3), 3 * x2 - 2 * x3, L * (x3 - x2)};
}

Eigen::Vector4d BeamElement::shape_dx(double xi, double L) {
  const double x2 = xi * xi;
  return {(-6 * xi + 6 * x2) / L, 1 - 4 * xi + 3 * x2, (6 * xi - 6 * x2) / L, 3 * x2 - 2 * xi};
}

EvalStatus BeamElement::DoResidual(const LocalState& s, LocalVector r) const {
  if (!enabled_) return EvalStatus::ok;  // r is zeroed by the caller
  Eigen::Vector4d q = Eigen::Vector4d::Zero(), v = q, a = q;
  for (int i = 0; i < 4; ++i)
    if (local_[i] >= 0) {
      q[i] = s.q[local_[i]];
      v[i] = s.v[local_[i]];
      a[i] = s.vp[local_[i]];
    }
  if (offset_) {
    q += a_ + b_ * (s.t - t_a_);
    v += b_;
  }
  const Eigen::Vector4d f = M_ * a + C_ * v + K_ * q;
  for (int i = 0; i < 4; ++i)
    if (local_[i] >= 0) r[local_[i]] = f[i];
  return EvalStatus::ok;
}

EvalStatus BeamElement::DoJacobian(const LocalState&, double cj, LocalMatrix J) const {
  if (!enabled_) return EvalStatus::ok;  // J is zeroed by the caller
  const int nd = num_dofs();
  for (int i = 0; i < 4; ++i) {
    if (local_[i] < 0) continue;
    for (int j = 0; j < 4; ++j) {
      if (local_[j] < 0) continue;
      J(local_[i], local_[j]) = K_(i, j);
      J(local_[i], nd + local_[j]) = C_(i, j) + cj * M_(i, j);
    }
  }
  return EvalStatus::ok;
}

}  // namespace railquake
