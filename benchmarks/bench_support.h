// Shared pieces of the railquake benchmarks: the rail models, an output recorder, the
// RunSummary -> Google Benchmark counters mapping, and the failure convention.
// Benchmarks only: nothing here is part of the library.
#pragma once

#include <benchmark/benchmark.h>

#include <cmath>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include "railquake/base/cpu_time.h"
#include "railquake/elements/spring_damper.h"
#include "railquake/integrators/observer.h"
#include "railquake/integrators/run_summary.h"
#include "railquake/system/assembler.h"
#include "railquake/system/system.h"
#include "railquake/track/beam_line.h"
#include "railquake/track/moving_load.h"

namespace railquake::bench {

// JIS 60 kg rail, vertical bending (parameters.md [S]): E = 206 GPa, I = 3090 cm^4,
// 60.8 kg/m; fastener spacing = element length 0.625 m [E].
inline constexpr double kRailE = 206e9;            // [Pa]
inline constexpr double kRailI = 3090e-8;          // [m^4]
inline constexpr double kRailEI = kRailE * kRailI;  // 6.3654e6 N m^2
inline constexpr double kRailMassPerLength = 60.8;  // [kg/m]
inline constexpr double kElementLength = 0.625;     // [m]
// Static wheel load (parameters.md [D]) and the running speed (270 km/h).
inline constexpr double kWheelLoad = 56.4e3;        // [N]
inline constexpr double kSpeed = 75.0;              // [m/s]
// Rail seat (fastener) per node: 60 MN/m vertical (parameters.md [E]); parameters.md gives
// no fastener damping: 1e4 N s/m here, an engineering estimate [E].
inline constexpr double kFastenerStiffness = 60e6;  // [N/m]
inline constexpr double kFastenerDamping = 1e4;     // [N s/m]

// A rail model: the system, its beam line and the assembler over it.
struct RailModel {
  System system;
  std::unique_ptr<BeamLine> line;
  std::unique_ptr<Assembler> assembler;
};

// Straight rail of `elements` elements pinned at both ends (deflection DOFs of the end
// nodes held, rotations free: n_DOF = 2 (elements + 1) - 2 = 2 elements), optionally on a
// fastener spring-damper to fixed ground at every interior node, loaded by a constant
// moving force P at x(t) = x0 + V t over a window of `window` elements (3: re-anchored
// every 2 elements; elements + 1: the whole beam, never re-anchored).
inline std::unique_ptr<RailModel> make_rail(int elements, double beta_k, bool fastened,
                                            double force, double x0, double speed,
                                            int window = 3, double EI = kRailEI,
                                            double mass_per_length = kRailMassPerLength,
                                            double element_length = kElementLength) {
  auto m = std::make_unique<RailModel>();
  const BeamSection section{EI, mass_per_length, 0.0, beta_k};
  m->line = std::make_unique<BeamLine>(m->system, "rail", 0.0, element_length, elements,
                                       section, BeamSupports{{0, elements}, {}});
  if (fastened)
    for (int i = 1; i < elements; ++i)
      m->system.add<SpringDamper>(EndPoint::at(m->line->deflection_dof(i)), EndPoint::fixed(),
                                  kFastenerStiffness, kFastenerDamping);
  m->system.add<MovingForce>(*m->line, MovingLoadPath{x0, speed, window}, make_constant(force));
  m->assembler = std::make_unique<Assembler>(m->system);
  return m;
}

// Records chosen entries of y at every output time (Observer::on_output) and, optionally,
// after every accepted step (Observer::on_step).
class Recorder final : public Observer {
 public:
  explicit Recorder(std::vector<Assembler::Index> indices) : indices_(std::move(indices)) {}
  bool on_output(double t, std::span<const double> y, std::span<const double>) override {
    times.push_back(t);
    for (auto i : indices_) values.push_back(y[i]);
    return true;
  }
  void clear() { times.clear(); values.clear(); }
  double value(std::size_t output, std::size_t k = 0) const {
    return values[output * indices_.size() + k];
  }
  std::vector<double> times;
  std::vector<double> values;  // output-major

 private:
  std::vector<Assembler::Index> indices_;
};

// The solver counters of a run beside the time (style.md, benchmarks).
inline void set_solver_counters(benchmark::State& state, const RunSummary& s) {
  state.counters["steps"] = static_cast<double>(s.steps);
  state.counters["res_evals"] = static_cast<double>(s.residual_evaluations);
  state.counters["jac_evals"] = static_cast<double>(s.jacobian_evaluations);
  state.counters["lin_setups"] = static_cast<double>(s.linear_setups);
  state.counters["nl_iters"] = static_cast<double>(s.nonlinear_iterations);
  state.counters["nl_fails"] = static_cast<double>(s.nonlinear_failures);
  state.counters["err_test_fails"] = static_cast<double>(s.error_test_failures);
  state.counters["pattern_rebuilds"] = static_cast<double>(s.pattern_rebuilds);
}

// A failed run stays a failure: the benchmark reports it with the RunSummary's reason and
// no time.
inline bool report_failure(benchmark::State& state, const RunSummary& s) {
  if (s.ok()) return false;
  std::string why = s.integrator + " " + to_string(s.reason);
  if (s.solver_flag != 0) why += " (flag " + std::to_string(s.solver_flag) + ")";
  if (!s.message.empty()) why += ": " + s.message;
  why += " [t_final " + std::to_string(s.t_final) + " s, steps " + std::to_string(s.steps) + "]";
  state.SkipWithError(why.c_str());
  return true;
}

// CPU time of the calling thread [s]: beside the wall time because the benchmark machine
// is shared (the integrators are single-threaded, so CPU time is what a quiet machine's
// wall time would be).
inline double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

inline double statistic_min(const std::vector<double>& v) {
  double m = v.empty() ? 0.0 : v.front();
  for (double x : v) m = std::min(m, x);
  return m;
}

}  // namespace railquake::bench
