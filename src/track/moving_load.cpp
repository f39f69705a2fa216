#include "railquake/track/moving_load.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace railquake {

MovingBeamLoad::MovingBeamLoad(const BeamLine& line, MovingLoadPath path,
                               std::vector<DofId> extra_dofs)
    : Component(extra_dofs, 0), line_(line), path_(path), extra_(std::move(extra_dofs)),
      num_extra_(static_cast<int>(extra_.size())) {
  if (path.window_elements < 2)
    throw std::invalid_argument("window_elements must be >= 2 (the element and one ahead)");
  if (!std::isfinite(path.x0) || !std::isfinite(path.speed))
    throw std::invalid_argument("moving load x0 and speed must be finite");
  reset_to_time(0.0);
}

void MovingBeamLoad::anchor_at(int lo) {
  if (lo == anchor_) return;
  anchor_ = lo;
  std::vector<DofId> dofs = extra_;
  window_local_.clear();
  if (lo >= 0) {
    const int hi = std::min(lo + path_.window_elements, line_.num_elements());
    for (int e = lo; e < hi; ++e) {
      for (DofId d : line_.element_dofs(e)) {
        if (d < 0) {
          window_local_.push_back(-1);
          continue;
        }
        auto it = std::find(dofs.begin(), dofs.end(), d);
        if (it == dofs.end()) {
          dofs.push_back(d);
          window_local_.push_back(static_cast<int>(dofs.size()) - 1);
        } else {
          window_local_.push_back(static_cast<int>(it - dofs.begin()));
        }
      }
    }
  }
  set_dofs(std::move(dofs));
}

// Window [lo, lo + W - 1] holding the load's element e with room ahead in the direction
// of travel for at least `ahead` more elements; re-anchor only when that room is used up.
void MovingBeamLoad::reset_to_time(double t) {
  last_accepted_t_ = t;
  anchor_for(t, 1);
}

void MovingBeamLoad::anchor_for(double t, int ahead) {
  const int n = line_.num_elements(), W = path_.window_elements;
  const double x = path_.position(t);
  int e = line_.element_at(x);
  const bool forward = path_.speed >= 0.0;
  if (e < 0) {
    const bool before = forward ? x < line_.x_start() : x > line_.x_end();
    if (!before) {  // left the beam for good
      anchor_at(-1);
      return;
    }
    e = forward ? 0 : n - 1;  // the element it will enter
  }
  const bool room = anchor_ >= 0 && (forward ? (e >= anchor_ && e + ahead <= anchor_ + W - 1)
                                             : (e - ahead >= anchor_ && e <= anchor_ + W - 1));
  if (room) return;
  int lo = forward ? e : e - (W - 1);
  lo = std::clamp(lo, 0, std::max(0, n - W));
  anchor_at(lo);
}

// Look ahead by the distance the last accepted step covered (plus the element itself), so
// that a next step as long as the last stays inside the window: a fixed-step integrator
// advancing more than one element per step is then not rejected at every re-anchoring.
void MovingBeamLoad::accept_step(const LocalState& s) {
  const double travelled = std::abs(path_.speed) * std::max(0.0, s.t - last_accepted_t_);
  last_accepted_t_ = s.t;
  const int ahead = 1 + static_cast<int>(std::ceil(travelled / line_.element_length()));
  anchor_for(s.t, std::min(ahead, path_.window_elements - 1));
}

EvalStatus MovingBeamLoad::locate(double t, int& element, double& xi,
                                  std::array<int, 4>& local) const {
  const double x = path_.position(t);
  element = line_.element_at(x);
  if (element < 0) return EvalStatus::ok;
  const int k = element - anchor_;
  const int in_window = anchor_ < 0 ? 0 : static_cast<int>(window_local_.size()) / 4;
  if (anchor_ < 0 || k < 0 || k >= in_window) return EvalStatus::recoverable;
  xi = line_.local_coordinate(element, x);
  for (int i = 0; i < 4; ++i) local[i] = window_local_[4 * k + i];
  return EvalStatus::ok;
}

MovingForce::MovingForce(const BeamLine& line, MovingLoadPath path,
                         std::shared_ptr<const TimeFunction> P)
    : MovingBeamLoad(line, path, {}), P_(std::move(P)) {
  if (!P_) throw std::invalid_argument("moving_force needs a force function");
}

EvalStatus MovingForce::DoResidual(const LocalState& s, LocalVector r) const {
  int e;
  double xi = 0.0;
  std::array<int, 4> local{};
  const EvalStatus st = locate(s.t, e, xi, local);
  if (st != EvalStatus::ok || e < 0) return st;
  const Eigen::Vector4d N = BeamElement::shape(xi, element_length());
  const double P = P_->value(s.t);
  for (int i = 0; i < 4; ++i)
    if (local[i] >= 0) r[local[i]] -= P * N[i];
  return EvalStatus::ok;
}

EvalStatus MovingForce::DoJacobian(const LocalState&, double, LocalMatrix) const {
  return EvalStatus::ok;  // a prescribed force: no state dependence
}

MovingSpring::MovingSpring(const BeamLine& line, MovingLoadPath path, DofId rider,
                           double stiffness, double damping)
    : MovingBeamLoad(line, path, {rider}), k_(stiffness), c_(damping) {
  if (!(stiffness > 0.0) || !std::isfinite(stiffness))
    throw std::invalid_argument("moving_spring stiffness must be > 0");
  if (!(damping >= 0.0) || !std::isfinite(damping))
    throw std::invalid_argument("moving_spring damping must be >= 0");
}

EvalStatus MovingSpring::DoResidual(const LocalState& s, LocalVector r) const {
  int e;
  double xi = 0.0;
  std::array<int, 4> local{};
  const EvalStatus st = locate(s.t, e, xi, local);
  if (st != EvalStatus::ok || e < 0) return st;  // off the beam: the rider is free
  const double L = element_length();
  const Eigen::Vector4d N = BeamElement::shape(xi, L), Nx = BeamElement::shape_dx(xi, L);
  const int nd = num_dofs();
  double w = 0.0, wdot = 0.0;
  for (int i = 0; i < 4; ++i)
    if (local[i] >= 0) {
      w += N[i] * s.q[local[i]];
      wdot += N[i] * s.v[local[i]] + path().speed * Nx[i] * s.q[local[i]];
    }
  (void)nd;
  const double f = k_ * (s.q[0] - w) + c_ * (s.v[0] - wdot);
  r[0] += f;
  for (int i = 0; i < 4; ++i)
    if (local[i] >= 0) r[local[i]] -= N[i] * f;
  return EvalStatus::ok;
}

EvalStatus MovingSpring::DoJacobian(const LocalState& s, double, LocalMatrix J) const {
  int e;
  double xi = 0.0;
  std::array<int, 4> local{};
  const EvalStatus st = locate(s.t, e, xi, local);
  if (st != EvalStatus::ok || e < 0) return st;
  const double L = element_length();
  const Eigen::Vector4d N = BeamElement::shape(xi, L), Nx = BeamElement::shape_dx(xi, L);
  const int nd = num_dofs();
  // Gradient of f over local columns, then rows rider (+1) and beam DOFs (-N_i).
  auto add_row = [&](int row, double weight) {
    J(row, 0) += weight * k_;
    J(row, nd + 0) += weight * c_;
    for (int i = 0; i < 4; ++i)
      if (local[i] >= 0) {
        J(row, local[i]) += weight * (-k_ * N[i] - c_ * path().speed * Nx[i]);
        J(row, nd + local[i]) += weight * (-c_ * N[i]);
      }
  };
  add_row(0, 1.0);
  for (int i = 0; i < 4; ++i)
    if (local[i] >= 0) add_row(local[i], -N[i]);
  return EvalStatus::ok;
}

}  // namespace railquake
