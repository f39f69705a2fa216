// What every integrator run reports: a typed termination reason, solver counters always
// filled, wall time, and a readable report (in the manner of ceres::Solver::Summary).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "railquake/base/field_text.h"

namespace railquake {

enum class TerminationReason {
  completed,            // reached t_end
  stopped_by_observer,  // an observer asked to stop (e.g. a derailment criterion)
  solver_failure,       // the integrator gave up; solver_flag and message say why
  invalid_options,      // options did not validate; message says which and why
};
const char* to_string(TerminationReason r);

// An entry of the integrator's state y and how often it led (RunSummary's leaders).
struct LeaderCount {
  std::string entry;
  std::int64_t count = 0;
};
// The leaders summed over the entries whose names differ only in their digits
// (car3.ws2.roll and car1.ws4.roll are car#.ws#.roll), by count descending, then by name.
std::vector<LeaderCount> group_leaders(const std::vector<LeaderCount>& leaders);

struct RunSummary {
  std::string integrator;  // "ida", "newmark", "kinsol"
  TerminationReason reason = TerminationReason::invalid_options;
  int solver_flag = 0;     // the library's return flag (IDA_..., KIN_...), 0 if none
  std::string message;
  double t_start = 0.0, t_final = 0.0;

  std::int64_t steps = 0;
  std::int64_t residual_evaluations = 0;       // counted by the assembler, all callers
  std::int64_t rejected_residuals = 0;         // of those, rejected by a component (recoverable)
  std::int64_t jacobian_evaluations = 0;
  std::int64_t linear_setups = 0;              // factorisations
  // IDA: setups made at the first step after a coupling change (a wheel onto another rail
  // element, a flange regime), which IDA would otherwise have skipped (IdaOptions::
  // fresh_jacobian_after_coupling_change); Newmark: refactorisations for the same reason.
  std::int64_t forced_setups = 0;
  std::int64_t nonlinear_iterations = 0;
  // Newton convergence failures, those that the nonlinear solver recovered from by a fresh
  // Jacobian at the same step included (SUNDIALS' count).
  std::int64_t nonlinear_failures = 0;
  std::int64_t step_solve_failures = 0;        // IDA: failures that cut the step (IDAGetNumStepSolveFails)
  std::int64_t error_test_failures = 0;        // IDA only
  std::int64_t root_stops = 0;                 // event stops (IDA with event location)
  std::int64_t restarts = 0;                   // IDAReInit after events
  std::int64_t pattern_rebuilds = 0;           // sparsity pattern changes
  std::int64_t coupling_changes = 0;           // accepted steps on which a component's coupling changed
  std::int64_t step_halvings = 0;              // Newmark only
  double last_step = 0.0;
  double wall_seconds = 0.0;
  double cpu_seconds = 0.0;  // CPU time of the calling thread over the run
  // What limited the run (IDA with IdaOptions::count_leaders; empty otherwise, and a study's
  // store does not keep them). Entries of y are named by their DOF (its displacement q),
  // the DOF's name and ' (its velocity v), or <component>.z<k> (an internal variable).
  //  * step_leaders: on how many accepted steps the entry had the largest weighted estimate
  //    of the local error, |e_i| w_i (IDAGetEstLocalErrors, IDAGetErrWeights), of the
  //    entries in the local error test: what set the step size.
  //  * newton_failure_leaders: in how many Newton convergence failures the entry had the
  //    largest weighted correction |del_i| w_i of the iteration that failed (their sum is
  //    nonlinear_failures less the solves that a rejected residual or a failed linear
  //    setup or solve ended).
  // Entries with a count > 0 only, by count descending, then by name.
  std::vector<LeaderCount> step_leaders, newton_failure_leaders;

  bool ok() const {
    return reason == TerminationReason::completed ||
           reason == TerminationReason::stopped_by_observer;
  }
  std::string report() const;  // multi-line, human readable
  std::string to_json() const; // one JSON object
};

// A summary as field text (base/field_text.h, exact doubles), and read back (what a study
// kind keeps of its runs); std::invalid_argument on malformed text.
void put_run_summary(std::string& out, const RunSummary& s);
RunSummary read_run_summary(FieldReader& in);

}  // namespace railquake
