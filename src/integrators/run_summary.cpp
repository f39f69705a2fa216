#include "railquake/integrators/run_summary.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <sstream>

#include "railquake/base/field_text.h"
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

std::vector<LeaderCount> group_leaders(const std::vector<LeaderCount>& leaders) {
  std::map<std::string, std::int64_t> sum;
  for (const LeaderCount& l : leaders) {
    std::string key;
    for (std::size_t i = 0; i < l.entry.size(); ++i) {
      const bool digit = l.entry[i] >= '0' && l.entry[i] <= '9';
      if (!digit) key += l.entry[i];
      else if (i == 0 || !(l.entry[i - 1] >= '0' && l.entry[i - 1] <= '9')) key += '#';
    }
    sum[key] += l.count;
  }
  std::vector<LeaderCount> out;
  for (const auto& [k, c] : sum) out.push_back({k, c});
  std::stable_sort(out.begin(), out.end(), [](const LeaderCount& a, const LeaderCount& b) { return a.count > b.count; });
  return out;
}

namespace {

// "car#.ws#.roll 65.2 %, car#.ws#.z 28.1 %, ..." for the first `shown` groups.
std::string leader_line(const std::vector<LeaderCount>& leaders, std::size_t shown) {
  const std::vector<LeaderCount> g = group_leaders(leaders);
  std::int64_t total = 0;
  for (const LeaderCount& l : g) total += l.count;
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(1);
  for (std::size_t i = 0; i < g.size() && i < shown; ++i)
    s << (i ? ", " : "") << g[i].entry << " " << 100.0 * static_cast<double>(g[i].count) / static_cast<double>(total) << " %";
  if (g.size() > shown) s << ", ...";
  s << " (of " << total << ")";
  return s.str();
}

void put_leaders_json(std::ostringstream& s, const char* key, const std::vector<LeaderCount>& leaders) {
  s << ",\"" << key << "\":[";
  for (std::size_t i = 0; i < leaders.size(); ++i)
    s << (i ? "," : "") << "{\"entry\":\"" << json_escape(leaders[i].entry) << "\",\"count\":" << leaders[i].count << "}";
  s << "]";
}

}  // namespace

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
  if (!step_leaders.empty()) s << "  step set by     " << leader_line(step_leaders, 5) << "\n";
  if (!newton_failure_leaders.empty())
    s << "  failures led by " << leader_line(newton_failure_leaders, 5) << "\n";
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
    << ",\"wall_seconds\":" << wall_seconds << ",\"cpu_seconds\":" << cpu_seconds;
  if (!step_leaders.empty()) put_leaders_json(s, "step_leaders", step_leaders);
  if (!newton_failure_leaders.empty()) put_leaders_json(s, "newton_failure_leaders", newton_failure_leaders);
  s << "}";
  return s.str();
}

void put_run_summary(std::string& o, const RunSummary& s) {
  put_field(o, s.integrator);
  put_field(o, static_cast<long long>(s.reason));
  put_field(o, static_cast<long long>(s.solver_flag));
  put_field(o, s.message);
  put_field(o, s.t_start);
  put_field(o, s.t_final);
  for (std::int64_t v : {s.steps, s.residual_evaluations, s.rejected_residuals, s.jacobian_evaluations, s.linear_setups,
                         s.forced_setups, s.nonlinear_iterations, s.nonlinear_failures, s.step_solve_failures,
                         s.error_test_failures, s.root_stops, s.restarts, s.pattern_rebuilds, s.coupling_changes,
                         s.step_halvings})
    put_field(o, static_cast<long long>(v));
  put_field(o, s.last_step);
  put_field(o, s.wall_seconds);
  put_field(o, s.cpu_seconds);
}

RunSummary read_run_summary(FieldReader& r) {
  RunSummary s;
  s.integrator = r.str();
  s.reason = static_cast<TerminationReason>(r.integer_in(0, static_cast<long long>(TerminationReason::invalid_options)));
  s.solver_flag = static_cast<int>(r.integer_in(-1000000, 1000000));
  s.message = r.str();
  s.t_start = r.real();
  s.t_final = r.real();
  for (std::int64_t* v : {&s.steps, &s.residual_evaluations, &s.rejected_residuals, &s.jacobian_evaluations,
                          &s.linear_setups, &s.forced_setups, &s.nonlinear_iterations, &s.nonlinear_failures,
                          &s.step_solve_failures, &s.error_test_failures, &s.root_stops, &s.restarts,
                          &s.pattern_rebuilds, &s.coupling_changes, &s.step_halvings})
    *v = r.integer();
  s.last_step = r.real();
  s.wall_seconds = r.real();
  s.cpu_seconds = r.real();
  return s;
}

}  // namespace railquake
