// Watches a run: called at every output time (on a fixed grid, interpolated by the
// integrator) and after every accepted step. Returning false stops the run
// (TerminationReason::stopped_by_observer).
#pragma once

#include <span>

namespace railquake {

class Observer {
 public:
  virtual ~Observer() = default;
  virtual bool on_output(double t, std::span<const double> y, std::span<const double> yp) = 0;
  virtual bool on_step(double /*t*/, std::span<const double> /*y*/) { return true; }
};

}  // namespace railquake
