#include "railquake/vehicle/connector.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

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
  const double norm = direction.norm();
  if (!direction.allFinite() || !(std::abs(norm - 1.0) <= 1e-6)) {
    std::ostringstream s;
    s << "connector: direction (" << direction.x() << ", " << direction.y() << ", " << direction.z()
      << ") has length " << norm << ": must be a unit vector (within 1e-6)";
    throw std::invalid_argument(s.str());
  }
  e_ = direction / norm;

  // G = row(a) - row(b), merged over DOFs that both points see (e.g. two points of one
  // body), exact zeros (cancellations) dropped.
  std::vector<DofId> dofs;
  std::vector<double> g;
  auto accumulate = [&](const BodyPoint& p, double sign) {
    for (auto [dof, c] : kinematic_row(p, e_)) {
      const auto it = std::find(dofs.begin(), dofs.end(), dof);
      if (it == dofs.end()) {
        dofs.push_back(dof);
        g.push_back(sign * c);
      } else {
        g[static_cast<std::size_t>(it - dofs.begin())] += sign * c;
      }
    }
  };
  accumulate(a_, 1.0);
  accumulate(b_, -1.0);
  std::vector<DofId> kept;
  for (std::size_t k = 0; k < dofs.size(); ++k) {
    if (g[k] == 0.0) continue;
    kept.push_back(dofs[k]);
    coefficient_.push_back(g[k]);
  }
  if (kept.empty())
    throw std::invalid_argument(
        "connector: moves no DOF (both points on the ground, or the direction has zero coefficient on every DOF "
        "of both bodies)");
  set_dofs(std::move(kept));
}

double Connector::relative_displacement(const LocalState& s) const {
  double d = 0.0;
  for (std::size_t k = 0; k < coefficient_.size(); ++k) d += coefficient_[k] * s.q[k];
  if (a_.has_ground_motion()) d += e_.dot(a_.ground_displacement(s.t));
  if (b_.has_ground_motion()) d -= e_.dot(b_.ground_displacement(s.t));
  return d;
}

double Connector::relative_rate(const LocalState& s) const {
  double w = 0.0;
  for (std::size_t k = 0; k < coefficient_.size(); ++k) w += coefficient_[k] * s.v[k];
  if (a_.has_ground_motion()) w += e_.dot(a_.ground_velocity(s.t));
  if (b_.has_ground_motion()) w -= e_.dot(b_.ground_velocity(s.t));
  return w;
}

ConnectorMotion Connector::motion(const LocalState& s) const {
  return ConnectorMotion{s.t, relative_displacement(s), relative_rate(s), s.z, s.zp};
}

double Connector::force(const LocalState& s) const { return law_->force(motion(s)); }

void Connector::roots(const LocalState& s, std::span<double> g) const { law_->roots(motion(s), g); }

EvalStatus Connector::DoResidual(const LocalState& s, LocalVector r) const {
  const ConnectorMotion m = motion(s);
  const double f = law_->force(m);
  const int nd = num_dofs();
  for (int k = 0; k < nd; ++k) r[k] = coefficient_[static_cast<std::size_t>(k)] * f;
  if (num_internal() > 0)
    law_->rate_residual(m, std::span<double>(r.data() + nd, static_cast<std::size_t>(num_internal())));
  return EvalStatus::ok;
}

EvalStatus Connector::DoJacobian(const LocalState& s, double cj, LocalMatrix J) const {
  ConnectorLawPartials p;
  law_->partials(motion(s), cj, p);
  const int nd = num_dofs(), nz = num_internal();
  for (int k = 0; k < nd; ++k) {
    const double gk = coefficient_[static_cast<std::size_t>(k)];
    for (int j = 0; j < nd; ++j) {
      const double gj = coefficient_[static_cast<std::size_t>(j)];
      J(k, j) = gk * p.force_displacement * gj;
      J(k, nd + j) = gk * p.force_rate * gj;
    }
    for (int m = 0; m < nz; ++m) J(k, 2 * nd + m) = gk * p.force_internal[static_cast<std::size_t>(m)];
  }
  for (int m = 0; m < nz; ++m) {
    const auto mm = static_cast<std::size_t>(m);
    for (int j = 0; j < nd; ++j) {
      const double gj = coefficient_[static_cast<std::size_t>(j)];
      J(nd + m, j) = p.rate_law_displacement[mm] * gj;
      J(nd + m, nd + j) = p.rate_law_rate[mm] * gj;
    }
    for (int n = 0; n < nz; ++n) J(nd + m, 2 * nd + n) = p.rate_law_internal(m, n);
  }
  return EvalStatus::ok;
}

}  // namespace railquake
