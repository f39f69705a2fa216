#include "railquake/structure/block_support.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "railquake/seismic/time_function.h"

namespace railquake {

bool BlockSupportParameters::IsValid(std::string* error) const {
  std::ostringstream s;
  std::string why;
  if (!(mass > 0.0) || !std::isfinite(mass)) s << "mass must be > 0, got " << mass;
  else if (!(yaw_inertia >= 0.0) || !std::isfinite(yaw_inertia)) s << "yaw_inertia must be >= 0, got " << yaw_inertia;
  else if (!skeleton.IsValid(&why)) s << "skeleton: " << why;
  else if (!(unloading_exponent >= 0.0 && unloading_exponent <= 1.0)) s << "unloading_exponent must be in [0, 1], got " << unloading_exponent;
  else if (!(yaw_radius >= 0.0) || !std::isfinite(yaw_radius)) s << "yaw_radius must be >= 0, got " << yaw_radius;
  else if (yaw_radius > 0.0 && !(yaw_inertia > 0.0)) s << "yaw_inertia must be > 0 with a yaw spring (yaw_radius " << yaw_radius << ")";
  else if (!(damping_ratio >= 0.0 && damping_ratio < 1.0)) s << "damping_ratio must be in [0, 1), got " << damping_ratio;
  if (error) *error = s.str();
  return s.str().empty();
}

double BlockSupportParameters::initial_stiffness() const {
  return law == SupportLaw::trilinear ? skeleton.k1 : skeleton.secant_yield_stiffness();
}

namespace {
const BlockSupportParameters& checked(const BlockSupportParameters& p) {
  if (std::string e; !p.IsValid(&e)) throw std::invalid_argument("block_support: " + e);
  return p;
}
std::vector<DofId> dof_list(DofId lateral, DofId yaw) {
  if (lateral < 0) throw std::invalid_argument("block_support: the lateral DOF is required");
  if (yaw >= 0) return {lateral, yaw};
  return {lateral};
}
}  // namespace

BlockSupport::BlockSupport(DofId lateral, DofId yaw, const BlockSupportParameters& p,
                           std::shared_ptr<const TimeFunction> ground)
    : Component(dof_list(lateral, yaw), 0),
      p_(checked(p)),
      ground_(std::move(ground)),
      has_yaw_(yaw >= 0 && p.yaw_radius > 0.0),
      lateral_(p.skeleton, p.unloading_exponent),
      yaw_(p.skeleton, p.unloading_exponent) {
  if (yaw >= 0 && !(p.yaw_radius > 0.0))
    throw std::invalid_argument("block_support: a yaw DOF needs yaw_radius > 0");
  const double k = p_.initial_stiffness();
  c_ = 2.0 * p_.damping_ratio * std::sqrt(k * p_.mass);
  if (has_yaw_) c_yaw_ = 2.0 * p_.damping_ratio * std::sqrt(p_.yaw_radius * p_.yaw_radius * k * p_.yaw_inertia);
}

TrilinearHysteresis::Response BlockSupport::lateral_force(double d) const {
  if (p_.law == SupportLaw::linear) {
    const double k = p_.skeleton.secant_yield_stiffness();
    return {k * d, k};
  }
  return lateral_.trial(d);
}

TrilinearHysteresis::Response BlockSupport::yaw_force(double d) const {
  if (p_.law == SupportLaw::linear) {
    const double k = p_.skeleton.secant_yield_stiffness();
    return {k * d, k};
  }
  return yaw_.trial(d);
}

double BlockSupport::relative_displacement(const LocalState& s) const {
  return s.q[0] - (ground_ ? ground_->value(s.t) : 0.0);
}

EvalStatus BlockSupport::DoResidual(const LocalState& s, LocalVector r) const {
  const double yg = ground_ ? ground_->value(s.t) : 0.0;
  const double vg = ground_ ? ground_->rate(s.t) : 0.0;
  r[0] = lateral_force(s.q[0] - yg).force + c_ * (s.v[0] - vg);
  if (has_yaw_) {
    const double rad = p_.yaw_radius;
    r[1] = rad * yaw_force(rad * s.q[1]).force + c_yaw_ * s.v[1];
  }
  return EvalStatus::ok;
}

EvalStatus BlockSupport::DoJacobian(const LocalState& s, double, LocalMatrix J) const {
  const int n = num_dofs();
  const double yg = ground_ ? ground_->value(s.t) : 0.0;
  J(0, 0) = lateral_force(s.q[0] - yg).stiffness;
  J(0, n + 0) = c_;
  if (has_yaw_) {
    const double rad = p_.yaw_radius;
    J(1, 1) = rad * rad * yaw_force(rad * s.q[1]).stiffness;
    J(1, n + 1) = c_yaw_;
  }
  return EvalStatus::ok;
}

std::vector<std::pair<int, int>> BlockSupport::jacobian_structure() const {
  const int n = num_dofs();
  std::vector<std::pair<int, int>> e = {{0, 0}, {0, n}};
  if (n == 2) {
    e.push_back({1, 1});
    e.push_back({1, n + 1});
  }
  return e;
}

void BlockSupport::accept_step(const LocalState& s) {
  const double d = relative_displacement(s);
  lateral_.commit(d);
  max_rel_ = std::max(max_rel_, std::abs(d));
  if (has_yaw_) {
    yaw_.commit(p_.yaw_radius * s.q[1]);
    max_yaw_ = std::max(max_yaw_, std::abs(s.q[1]));
  }
}

void BlockSupport::copy_history(const BlockSupport& from) {
  if (from.has_yaw_ != has_yaw_ || from.p_.initial_stiffness() != p_.initial_stiffness() ||
      from.p_.yaw_radius != p_.yaw_radius)
    throw std::invalid_argument("block support: copy_history from a support with other parameters");
  lateral_ = from.lateral_;
  yaw_ = from.yaw_;
  max_rel_ = from.max_rel_;
  max_yaw_ = from.max_yaw_;
}

void BlockSupport::reset_history() {
  lateral_.reset();
  yaw_.reset();
  max_rel_ = max_yaw_ = 0.0;
}

}  // namespace railquake
