// SUNDIALS IDA (variable-order, variable-step BDF) on the assembled residual, with KLU on
// SUNMatrix_Sparse (or a dense LU for comparison). Driven in one-step mode so that history
// changes only on accepted steps (Assembler::accept_step); outputs are interpolated on a
// fixed grid with IDAGetDky. With event location on, component root functions stop IDA at
// each event and it restarts there (IDAReInit); off, it steps through the kinks.
#pragma once

#include <string>

#include "railquake/integrators/linear_solver.h"
#include "railquake/integrators/observer.h"
#include "railquake/integrators/run_summary.h"
#include "railquake/system/assembler.h"

namespace railquake {

enum class ErrorTestScope {
  all,                // every component of y in IDA's local error test
  // q and the differential internal variables z (a damper stroke, a hysteretic
  // displacement) in the test; the velocities v are marked algebraic for the test alone
  // (IDASetId + IDASetSuppressAlg).
  displacements_only
};

struct IdaOptions {
  double t_start = 0.0;
  double t_end = 1.0;
  double output_interval = 1e-3;  // > 0
  double rtol = 1e-6;
  double atol = 1e-9;
  // Order <= 2 by default: BDF3-5 are not A-stable, and the barely damped structural
  // modes (eigenvalues near the imaginary axis) then force tiny steps. Measured on the
  // moving-force beam (tests/moving_load_test.cpp, 82 DOF, rtol 1e-6): order 2 took 3306
  // steps, order 5 76832 steps (23x).
  int max_order = 2;              // 1..5
  double max_step = 0.0;          // 0 = no limit
  double initial_step = 0.0;      // 0 = IDA's choice
  // A floor on |h| (IDASetMinStep): a run that needs smaller steps fails with
  // IDA_ERR_FAIL/IDA_CONV_FAIL instead of creeping (e.g. towards a limit a component
  // keeps rejecting). 0 = none.
  double min_step = 0.0;
  long max_steps = 1'000'000;     // over the whole run
  // A stall: the run fails (solver_failure, "stalled") when a block of stall_steps accepted
  // steps (steps stall_steps k + 1 .. stall_steps (k + 1)) advanced t by less than
  // stall_advance: IDA creeping with ever shorter steps towards a state that a component
  // keeps rejecting or a contact chattering, which max_steps alone lets run for minutes.
  // The check runs at step counts that are multiples of stall_steps only, so a run of fewer
  // steps is never affected. 0 = off.
  long stall_steps = 0;
  double stall_advance = 0.0;     // s, > 0 when stall_steps > 0
  // Off by default, chosen by benchmark (benchmarks/bench_train.cpp, 8-car train, 10 s of
  // shaking at rtol 1e-4): with event location 13.7 s of CPU, without 1.12 s, the maximum
  // wheel lateral displacement equal to 0.1 %. A train has hundreds of root functions (contacts,
  // stoppers, damper knees) and every stop restarts BDF at order 1. Verification cases of
  // single impacts turn it on (tests/impact_test.cpp).
  bool event_location = false;
  // With event location: restart BDF at every root stop (IDAReInit: order 1, a small step;
  // the history is not carried across the kink), or keep going at the current order and
  // step (IDA's error test then handles the kink). A component that switches its law
  // (Component::request_restart) is restarted either way.
  bool restart_at_events = true;
  // Displacements only by default: velocities of high rail modes otherwise dominate the
  // error test (numerics.md, prototype: about 15x fewer steps).
  ErrorTestScope error_test = ErrorTestScope::displacements_only;
  LinearSolverKind linear_solver = LinearSolverKind::klu;
  // With KLU: factorise the Newton matrix with its kinematic rows (F_q = q' - v) eliminated,
  // num_dofs + internal unknowns instead of 2 num_dofs + internal (src/integrators/
  // reduced_klu.h); the same solution to round-off. false: SUNDIALS' KLU on the whole matrix.
  bool reduced_newton_system = true;
  // After an accepted step on which a component changed its coupling (Assembler::
  // accept_step: a wheel onto the next rail element, a contact into or out of a regime),
  // start the next step's Newton iteration from a fresh Jacobian and factorisation. IDA by
  // itself keeps the old coupling's Jacobian until Newton fails on it (the same step is
  // then retried with a fresh one, or cut). Newmark does the same (driver.invalidate).
  bool fresh_jacobian_after_coupling_change = true;
  // Compute consistent y' at t_start with IDACalcIC (y given, y' solved).
  bool calc_initial_derivative = true;
  // A diagnostic, off by default (a pass over y on every accepted step and every failed
  // Newton iteration): the summary names the entries of y that set the step size and those
  // that failed the Newton iterations (RunSummary::step_leaders, newton_failure_leaders).
  // The run itself is the same to the bit.
  bool count_leaders = false;

  // Ceres style: false with a message naming the option, its value and the rule.
  bool IsValid(std::string* error) const;
};

class IdaIntegrator {
 public:
  explicit IdaIntegrator(IdaOptions options) : options_(std::move(options)) {}
  // y holds the initial state on entry (e.g. from static equilibrium) and the final one
  // on return; yp likewise (an initial guess if calc_initial_derivative).
  RunSummary run(Assembler& assembler, std::span<double> y, std::span<double> yp,
                 Observer* observer = nullptr) const;
  const IdaOptions& options() const { return options_; }

 private:
  IdaOptions options_;
};

}  // namespace railquake
