#include "railquake/integrators/run_summary.h"

#include <cstdio>
#include <sstream>

#include "railquake/base/json.h"
#include "railquake/integrators/linear_solver.h"

namespace railquake {

const char* to_string(TerminationReason r) {
  switch (r) {
    case TerminationReason::completed: return "completed";
    case TerminationReason::stopped_by_observer: return "stopped_by_observer";
    case TerminationReason::solver_failure: return "solver_failure";
    case TerminationReason::invalid_options: return "invalid_options";
  }
  return "unknown";
}

const char* to_string(LinearSolverKind k) { return k == LinearSolverKind::klu ? "klu" : "dense"; }

bool parse_linear_solver(const std::string& s, LinearSolverKind& out) {
  if (s == "klu") { out = LinearSolverKind::klu; return true; }
  if (s == "dense") { out = LinearSolverKind::dense; return true; }
  return false;
}

std::string RunSummary::report() const {
  std::ostringstream s;
  s << integrator << ": " << to_string(reason);
  if (solver_flag != 0) s << " (flag " << solver_flag << ")";
  if (!message.empty()) s << ": " << message;
  s << "\n  time            " << t_start << " -> " << t_final << " s"
    << "\n  steps           " << steps << " (last step " << last_step << " s)"
    << "\n  residual evals  " << residual_evaluations << " (" << rejected_residuals << " rejected)"
    << "\n  Jacobian evals  " << jacobian_evaluations
    << "\n  linear setups   " << linear_setups << " (" << forced_setups << " after coupling changes)"
    << "\n  Newton iters    " << nonlinear_iterations << ", failures " << nonlinear_failures
    << " (" << step_solve_failures << " cut the step)"
    << "\n  error-test fails " << error_test_failures
    << "\n  root stops      " << root_stops << ", restarts " << restarts
    << "\n  pattern rebuilds " << pattern_rebuilds << " (coupling changes " << coupling_changes << ")"
    << "\n  step halvings   " << step_halvings
    << "\n  wall time       " << wall_seconds << " s (CPU " << cpu_seconds << " s)\n";
  return s.str();
}

std::string RunSummary::to_json() const {
  std::ostringstream s;
  s.precision(17);
  s << "{\"integrator\":\"" << json_escape(integrator) << "\",\"termination\":\"" << to_string(reason)
    << "\",\"solver_flag\":" << solver_flag << ",\"message\":\"" << json_escape(message)
    << "\",\"t_start\":" << t_start << ",\"t_final\":" << t_final << ",\"steps\":" << steps
    << ",\"residual_evaluations\":" << residual_evaluations << ",\"rejected_residuals\":" << rejected_residuals
    << ",\"jacobian_evaluations\":" << jacobian_evaluations
    << ",\"linear_setups\":" << linear_setups << ",\"forced_setups\":" << forced_setups
    << ",\"nonlinear_iterations\":" << nonlinear_iterations
    << ",\"nonlinear_failures\":" << nonlinear_failures
    << ",\"step_solve_failures\":" << step_solve_failures
    << ",\"error_test_failures\":" << error_test_failures << ",\"root_stops\":" << root_stops
    << ",\"restarts\":" << restarts << ",\"pattern_rebuilds\":" << pattern_rebuilds
    << ",\"coupling_changes\":" << coupling_changes
    << ",\"step_halvings\":" << step_halvings << ",\"last_step\":" << last_step
    << ",\"wall_seconds\":" << wall_seconds << ",\"cpu_seconds\":" << cpu_seconds << "}";
  return s.str();
}

}  // namespace railquake
