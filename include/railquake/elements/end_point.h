// One end of a two-ended element: a DOF of the system, or the ground with a prescribed
// displacement (and its rate), e.g. a support moving with the earthquake.
#pragma once

#include <memory>

#include "railquake/seismic/time_function.h"
#include "railquake/system/component.h"

namespace railquake {

struct EndPoint {
  DofId dof = -1;                                // >= 0: a system DOF
  std::shared_ptr<const TimeFunction> ground;    // used when dof < 0; null = fixed ground

  static EndPoint at(DofId d) { return EndPoint{d, nullptr}; }
  static EndPoint fixed() { return EndPoint{-1, nullptr}; }
  static EndPoint moving(std::shared_ptr<const TimeFunction> u) { return EndPoint{-1, std::move(u)}; }
  bool is_dof() const { return dof >= 0; }
  double ground_displacement(double t) const { return ground ? ground->value(t) : 0.0; }
  double ground_velocity(double t) const { return ground ? ground->rate(t) : 0.0; }
};

// Helper for two-ended elements: the DOF list and where each end sits in it.
struct TwoEnds {
  EndPoint a, b;
  int local_a = -1, local_b = -1;  // local DOF index, -1 for ground
  std::vector<DofId> dofs() const;
  TwoEnds(EndPoint a_in, EndPoint b_in);
  // Relative displacement and velocity u_a - u_b (and rates), from the local state.
  double relative_displacement(const LocalState& s) const;
  double relative_velocity(const LocalState& s) const;
};

}  // namespace railquake
