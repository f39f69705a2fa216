// Internal: SUNDIALS' Newton nonlinear solver behind a thin wrapper that can demand a
// fresh Jacobian at the next solve, and count which entries of y lead its convergence
// failures (IdaOptions::count_leaders). IDA itself decides when to call the linear solver's
// setup (first step, cj ratio outside (1 - dcj)/(1 + dcj) .. its inverse, a convergence
// failure); it has no public call that says "the system changed, refactor". A wheel that
// changes its coupling (a rail element, a flange regime) on an accepted step leaves IDA
// with the Jacobian of the old coupling until Newton fails on it. The wrapper passes
// callLSetup = true to the Newton solver on the first solve after request_setup(), which
// is the same path IDA takes on its own first step (idaNlsLSetup: the Jacobian function,
// then the factorisation).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <sundials/sundials_context.h>
#include <sundials/sundials_nonlinearsolver.h>
#include <sundials/sundials_nvector.h>

namespace railquake::detail {

class ForcedSetupNewton {
 public:
  ForcedSetupNewton(N_Vector y_template, SUNContext ctx);
  ~ForcedSetupNewton();
  ForcedSetupNewton(const ForcedSetupNewton&) = delete;
  ForcedSetupNewton& operator=(const ForcedSetupNewton&) = delete;

  // Null if SUNDIALS could not create the solver.
  SUNNonlinearSolver get() const { return outer_; }
  // The next solve starts with a fresh Jacobian and factorisation.
  void request_setup();
  // Solves that were made to start with a setup they would not have had otherwise.
  long forced_setups() const;
  // From now on, count for each entry of y how many Newton convergence failures it led:
  // the entry with the largest weighted correction |del_i| ewt_i in the iteration that
  // failed (the integrator's convergence test said diverging, or the iteration limit was
  // reached without convergence). n is the length of y. A failure the solver recovers from
  // with a fresh Jacobian at the same step is counted too, as in SUNDIALS' count; a solve
  // ended by a failed residual, setup or linear solve is in SUNDIALS' count but has no
  // leader (there is no failing iteration).
  void count_failure_leaders(std::size_t n);
  const std::vector<std::int64_t>& failure_leaders() const { return state_.failure_leaders; }

  struct State {
    SUNNonlinearSolver inner = nullptr;
    bool pending = false;
    long forced = 0;
    // The integrator's convergence test, called through ours.
    SUNNonlinSolConvTestFn ctest = nullptr;
    void* ctest_data = nullptr;
    int max_iters = 3;  // SUNDIALS' default until the integrator sets its own
    bool count_leaders = false;
    std::vector<std::int64_t> failure_leaders;
  };

 private:
  SUNNonlinearSolver outer_ = nullptr;
  State state_;
};

}  // namespace railquake::detail
