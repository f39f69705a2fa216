// Loads that travel along a BeamLine at constant speed, position x(t) = x0 + V t.
// The coupled DOFs change as the load passes nodes. Each load couples a window of
// `window_elements` consecutive elements (>= 2: the element under the load and at least
// one ahead, so that a step may cross one node); when the load nears the end of its window
// (checked in accept_step, never inside the residual) the window is re-anchored at the
// load's element, which changes the coupling and makes assembly rebuild the pattern.
//   window_elements = 2 : the exact coupling, re-built at every node crossing;
//   window_elements = k : a superset pattern, re-anchored every k-1 elements.
// The room kept ahead is what the last accepted step covered, so a fixed step of k elements
// needs window_elements >= k + 2. A load found outside its window returns
// EvalStatus::recoverable (the step was too long for the window): the integrator retries
// with a shorter step (IDA cuts it; Newmark needs max_halvings > 0).
#pragma once

#include <memory>

#include "railquake/seismic/time_function.h"
#include "railquake/track/beam_line.h"

namespace railquake {

struct MovingLoadPath {
  double x0 = 0.0;       // position at t = 0 [m]
  double speed = 0.0;    // [m/s], may be negative
  int window_elements = 2;
  double position(double t) const { return x0 + speed * t; }
};

// Base of the moving loads: window bookkeeping shared by both.
class MovingBeamLoad : public Component {
 public:
  bool keeps_step_history() const override { return true; }
  void accept_step(const LocalState& s) override;
  void reset_to_time(double t) override;
  int anchor_element() const { return anchor_; }
  const MovingLoadPath& path() const { return path_; }

 protected:
  MovingBeamLoad(const BeamLine& line, MovingLoadPath path, std::vector<DofId> extra_dofs);
  // Element under the load at t and the local (w1, r1, w2, r2) positions of its DOFs in
  // dofs() (-1 where held); false when the load is off the beam. Status recoverable when
  // the element is outside the current window.
  EvalStatus locate(double t, int& element, double& xi, std::array<int, 4>& local) const;
  int num_extra() const { return num_extra_; }
  double element_length() const { return line_.element_length(); }  // element length

 private:
  void anchor_at(int element);
  void anchor_for(double t, int ahead);
  double last_accepted_t_ = 0.0;
  BeamLine line_;  // a copy: small (DOF ids), and no lifetime tie to the caller
  MovingLoadPath path_;
  std::vector<DofId> extra_;
  int num_extra_;
  int anchor_ = -2;  // -1: off the beam
  std::vector<int> window_local_;  // for each window element, 4 local indices
};

// A force of magnitude P(t) along +w at x(t) (Fryba's moving force).
class MovingForce final : public MovingBeamLoad {
 public:
  MovingForce(const BeamLine& line, MovingLoadPath path, std::shared_ptr<const TimeFunction> P);
  std::string_view type_name() const override { return "moving_force"; }
  std::vector<std::pair<int, int>> jacobian_structure() const override { return {}; }

 protected:
  EvalStatus DoResidual(const LocalState& s, LocalVector r) const override;
  EvalStatus DoJacobian(const LocalState& s, double cj, LocalMatrix J) const override;

 private:
  std::shared_ptr<const TimeFunction> P_;
};

// A linear spring-damper between a rider DOF (a moving mass, e.g. a wheel) and the beam
// deflection under it: d = u_rider - w(x(t), t), force on the rider -k d - c d', the beam
// gets the opposite distributed by the shape functions; d' includes the convective term
// V dw/dx.
class MovingSpring final : public MovingBeamLoad {
 public:
  MovingSpring(const BeamLine& line, MovingLoadPath path, DofId rider, double stiffness,
               double damping);
  std::string_view type_name() const override { return "moving_spring"; }

 protected:
  EvalStatus DoResidual(const LocalState& s, LocalVector r) const override;
  EvalStatus DoJacobian(const LocalState& s, double cj, LocalMatrix J) const override;

 private:
  double k_, c_;
};

}  // namespace railquake
