#include "railquake/vehicle/connector.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/Geometry>  // cross()

namespace railquake {
namespace {

const std::shared_ptr<const ConnectorLaw>& checked_law(const std::shared_ptr<const ConnectorLaw>& law) {
  if (!law) throw std::invalid_argument("connector: needs a law");
  if (law->num_internal() < 0 || law->num_internal() > kMaxConnectorInternal)
    throw std::invalid_argument("connector: law '" + std::string(law->type_name()) + "' has " +
                                std::to_string(law->num_internal()) + " internal variables (at most " +
                                std::to_string(kMaxConnectorInternal) + ")");
  return law;
}

void check_point(const BodyPoint& p, const char* which) {
  if (!p.offset.allFinite())
    throw std::invalid_argument(std::string("connector: point ") + which + " has a non-finite offset");
  if (!p.is_ground() && p.has_ground_motion())
    throw std::invalid_argument(std::string("connector: point ") + which +
                                " lies on a body and has prescribed ground motion (only a ground point may move "
                                "prescribed)");
}

}  // namespace

Connector::Connector(BodyPoint a, BodyPoint b, const Eigen::Vector3d& direction,
                     std::shared_ptr<const ConnectorLaw> law)
    : Component({}, checked_law(law)->num_internal()), a_(std::move(a)), b_(std::move(b)), law_(std::move(law)) {
  check_point(a_, "a");
  check_point(b_, "b");
  a_moves_ = a_.has_ground_motion();
  b_moves_ = b_.has_ground_motion();
  const double norm = direction.norm();
  if (!direction.allFinite() || !(std::abs(norm - 1.0) <= 1e-6)) {
    std::ostringstream s;
    s << "connector: direction (" << direction.x() << ", " << direction.y() << ", " << direction.z()
      << ") has length " << norm << ": must be a unit vector (within 1e-6)";
    throw std::invalid_argument(s.str());
  }
  e_ = direction / norm;

  // Local DOFs: for small rotations those of row(a) - row(b), merged over DOFs that both
  // points see (e.g. two points of one body), exact zeros (cancellations) dropped; for a
  // body with finite rotations every rotation that moves its point (r != 0), since at a
  // rotated state any of them can move it along e.
  std::vector<DofId> dofs;
  std::vector<double> g;
  auto find_or_add = [&](DofId dof) {
    const auto it = std::find(dofs.begin(), dofs.end(), dof);
    if (it != dofs.end()) return static_cast<int>(it - dofs.begin());
    dofs.push_back(dof);
    g.push_back(0.0);
    return static_cast<int>(dofs.size()) - 1;
  };
  std::vector<std::pair<int, int>> raw_a, raw_b;  // (index into dofs, axis)
  auto accumulate = [&](const BodyPoint& p, double sign, std::vector<std::pair<int, int>>& raw) {
    if (p.is_ground()) return;
    const bool finite = p.body.rotations == RotationKinematics::finite && p.offset.squaredNorm() > 0.0;
    const Eigen::Vector3d r_cross_e = p.offset.cross(e_);
    for (int axis = 0; axis < kBodyAxes; ++axis) {
      if (!p.body.has(axis)) continue;
      const double c = axis < 3 ? e_[axis] : r_cross_e[axis - 3];
      if (c == 0.0 && !(finite && axis >= 3)) continue;
      const int k = find_or_add(p.body.dof[static_cast<std::size_t>(axis)]);
      g[static_cast<std::size_t>(k)] += sign * c;
      raw.emplace_back(k, axis);
      if (finite && axis >= 3) finite_ = true;
    }
  };
  accumulate(a_, 1.0, raw_a);
  accumulate(b_, -1.0, raw_b);
  // Keep DOFs with a non-zero merged coefficient, and every DOF of a finite rotation.
  std::vector<int> new_index(dofs.size(), -1);
  std::vector<DofId> kept;
  auto is_finite_rotation = [&](std::size_t k) {
    for (const auto& raw : {&raw_a, &raw_b})
      for (auto [idx, axis] : *raw) {
        const BodyPoint& p = raw == &raw_a ? a_ : b_;
        if (static_cast<std::size_t>(idx) == k && axis >= 3 && p.body.rotations == RotationKinematics::finite &&
            p.offset.squaredNorm() > 0.0)
          return true;
      }
    return false;
  };
  for (std::size_t k = 0; k < dofs.size(); ++k) {
    if (g[k] == 0.0 && !is_finite_rotation(k)) continue;
    new_index[k] = static_cast<int>(kept.size());
    kept.push_back(dofs[k]);
    coefficient_.push_back(g[k]);
  }
  for (auto [idx, axis] : raw_a)
    if (new_index[static_cast<std::size_t>(idx)] >= 0) terms_a_.push_back({new_index[static_cast<std::size_t>(idx)], axis});
  for (auto [idx, axis] : raw_b)
    if (new_index[static_cast<std::size_t>(idx)] >= 0) terms_b_.push_back({new_index[static_cast<std::size_t>(idx)], axis});
  if (kept.empty())
    throw std::invalid_argument(
        "connector: moves no DOF (both points on the ground, or the direction has zero coefficient on every DOF "
        "of both bodies)");
  set_dofs(std::move(kept));
}

void Connector::kinematics(const LocalState& s, Kinematics& k, bool with_hessian) const {
  const int nd = num_dofs();
  double ground_d = 0.0, ground_w = 0.0;
  if (a_moves_) {
    ground_d += e_.dot(a_.ground_displacement(s.t));
    ground_w += e_.dot(a_.ground_velocity(s.t));
  }
  if (b_moves_) {
    ground_d -= e_.dot(b_.ground_displacement(s.t));
    ground_w -= e_.dot(b_.ground_velocity(s.t));
  }
  if (!finite_) {
    double d = 0.0, w = 0.0;
    for (int i = 0; i < nd; ++i) {
      const auto ii = static_cast<std::size_t>(i);
      k.G[ii] = coefficient_[ii];
      d += coefficient_[ii] * s.q[ii];
      w += coefficient_[ii] * s.v[ii];
    }
    k.d = d + ground_d;
    k.rate = w + ground_w;
    return;
  }
  std::fill(k.G.begin(), k.G.begin() + nd, 0.0);
  if (with_hessian) std::fill(k.H.begin(), k.H.begin() + nd * nd, 0.0);
  double d = ground_d;
  auto add_point = [&](const BodyPoint& p, const std::vector<Term>& terms, double sign) {
    if (terms.empty()) return;
    std::array<double, kBodyAxes> axis_values{};
    for (const Term& t : terms) axis_values[static_cast<std::size_t>(t.axis)] = s.q[static_cast<std::size_t>(t.local)];
    PointProjection pk;
    project_point_kinematics(p, axis_values, e_, with_hessian, pk);
    d += sign * pk.d;
    for (const Term& t : terms) k.G[static_cast<std::size_t>(t.local)] += sign * pk.g[static_cast<std::size_t>(t.axis)];
    if (!with_hessian) return;
    for (const Term& ti : terms) {
      if (ti.axis < 3) continue;
      for (const Term& tj : terms) {
        if (tj.axis < 3) continue;
        const auto h = static_cast<std::size_t>(3 * (ti.axis - 3) + (tj.axis - 3));
        k.H[static_cast<std::size_t>(ti.local * nd + tj.local)] += sign * pk.h[h];
      }
    }
  };
  add_point(a_, terms_a_, 1.0);
  add_point(b_, terms_b_, -1.0);
  double w = ground_w;
  for (int i = 0; i < nd; ++i) w += k.G[static_cast<std::size_t>(i)] * s.v[static_cast<std::size_t>(i)];
  k.d = d;
  k.rate = w;
}

double Connector::relative_displacement(const LocalState& s) const {
  Kinematics k;
  kinematics(s, k, false);
  return k.d;
}

double Connector::relative_rate(const LocalState& s) const {
  Kinematics k;
  kinematics(s, k, false);
  return k.rate;
}

ConnectorMotion Connector::motion(const LocalState& s, const Kinematics& k) const {
  return ConnectorMotion{s.t, k.d, k.rate, s.z, s.zp};
}

double Connector::force(const LocalState& s) const {
  Kinematics k;
  kinematics(s, k, false);
  return law_->force(motion(s, k));
}

void Connector::roots(const LocalState& s, std::span<double> g) const {
  Kinematics k;
  kinematics(s, k, false);
  law_->roots(motion(s, k), g);
}

EvalStatus Connector::DoResidual(const LocalState& s, LocalVector r) const {
  Kinematics k;
  kinematics(s, k, false);
  const ConnectorMotion m = motion(s, k);
  const double f = law_->force(m);
  const int nd = num_dofs();
  for (int i = 0; i < nd; ++i) r[i] = k.G[static_cast<std::size_t>(i)] * f;
  if (num_internal() > 0)
    law_->rate_residual(m, std::span<double>(r.data() + nd, static_cast<std::size_t>(num_internal())));
  return EvalStatus::ok;
}

EvalStatus Connector::DoJacobian(const LocalState& s, double cj, LocalMatrix J) const {
  Kinematics k;
  kinematics(s, k, true);
  const ConnectorMotion m = motion(s, k);
  ConnectorLawPartials p;
  law_->partials(m, cj, p);
  const int nd = num_dofs(), nz = num_internal();
  // dd'/dq_j = sum_m H_mj v_m (zero for small rotations).
  std::array<double, kMaxDofs> rate_q{};
  if (finite_)
    for (int j = 0; j < nd; ++j)
      for (int i = 0; i < nd; ++i)
        rate_q[static_cast<std::size_t>(j)] += k.H[static_cast<std::size_t>(i * nd + j)] * s.v[static_cast<std::size_t>(i)];
  const double f = finite_ ? law_->force(m) : 0.0;
  for (int i = 0; i < nd; ++i) {
    const double gi = k.G[static_cast<std::size_t>(i)];
    for (int j = 0; j < nd; ++j) {
      const double gj = k.G[static_cast<std::size_t>(j)];
      J(i, j) = gi * (p.force_displacement * gj + p.force_rate * rate_q[static_cast<std::size_t>(j)]);
      if (finite_) J(i, j) += f * k.H[static_cast<std::size_t>(i * nd + j)];
      J(i, nd + j) = gi * p.force_rate * gj;
    }
    for (int mm = 0; mm < nz; ++mm) J(i, 2 * nd + mm) = gi * p.force_internal[static_cast<std::size_t>(mm)];
  }
  for (int mi = 0; mi < nz; ++mi) {
    const auto mm = static_cast<std::size_t>(mi);
    for (int j = 0; j < nd; ++j) {
      const double gj = k.G[static_cast<std::size_t>(j)];
      J(nd + mi, j) = p.rate_law_displacement[mm] * gj + p.rate_law_rate[mm] * rate_q[static_cast<std::size_t>(j)];
      J(nd + mi, nd + j) = p.rate_law_rate[mm] * gj;
    }
    for (int n = 0; n < nz; ++n) J(nd + mi, 2 * nd + n) = p.rate_law_internal(mi, n);
  }
  return EvalStatus::ok;
}

}  // namespace railquake
