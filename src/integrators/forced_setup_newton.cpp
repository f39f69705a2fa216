#include "forced_setup_newton.h"

#include <sunnonlinsol/sunnonlinsol_newton.h>

#include "sundials_support.h"

namespace railquake::detail {
namespace {

using State = ForcedSetupNewton::State;

State& state(SUNNonlinearSolver s) { return *static_cast<State*>(s->content); }
SUNNonlinearSolver inner(SUNNonlinearSolver s) { return state(s).inner; }

SUNNonlinearSolver_Type get_type(SUNNonlinearSolver s) { return SUNNonlinSolGetType(inner(s)); }
int initialize(SUNNonlinearSolver s) { return SUNNonlinSolInitialize(inner(s)); }
int setup(SUNNonlinearSolver s, N_Vector y, void* mem) { return SUNNonlinSolSetup(inner(s), y, mem); }
int solve(SUNNonlinearSolver s, N_Vector y0, N_Vector y, N_Vector w, realtype tol,
          booleantype call_setup, void* mem) {
  State& st = state(s);
  if (st.pending) {
    if (!call_setup) ++st.forced;
    call_setup = SUNTRUE;
    st.pending = false;
  }
  return SUNNonlinSolSolve(st.inner, y0, y, w, tol, call_setup, mem);
}
// The wrapper is freed by ForcedSetupNewton, never by the integrator (it does not own a
// solver it was given); this only satisfies the interface.
int free_op(SUNNonlinearSolver) { return SUN_NLS_SUCCESS; }
int set_sys(SUNNonlinearSolver s, SUNNonlinSolSysFn f) { return SUNNonlinSolSetSysFn(inner(s), f); }
int set_lsetup(SUNNonlinearSolver s, SUNNonlinSolLSetupFn f) { return SUNNonlinSolSetLSetupFn(inner(s), f); }
int set_lsolve(SUNNonlinearSolver s, SUNNonlinSolLSolveFn f) { return SUNNonlinSolSetLSolveFn(inner(s), f); }
// The integrator's test, and, when counting, the leader of an iteration that fails: the
// inner Newton solver stops on anything but SUN_NLS_CONTINUE from the test, and after a
// CONTINUE at iteration m (0-based) when m + 1 reaches its limit.
int leader_ctest(SUNNonlinearSolver nls, N_Vector y, N_Vector del, realtype tol, N_Vector ewt, void* self) {
  State& st = *static_cast<State*>(self);
  const int r = st.ctest(nls, y, del, tol, ewt, st.ctest_data);
  if (!st.count_leaders) return r;
  int m = 0;
  if (SUNNonlinSolGetCurIter(nls, &m) != SUN_NLS_SUCCESS) return r;
  const bool failed = r == SUN_NLS_CONV_RECVR || (r == SUN_NLS_CONTINUE && m + 1 >= st.max_iters);
  if (!failed) return r;
  const std::ptrdiff_t lead = largest_weighted_entry(data(del), data(ewt));
  if (lead >= 0 && static_cast<std::size_t>(lead) < st.failure_leaders.size())
    ++st.failure_leaders[static_cast<std::size_t>(lead)];
  return r;
}
int set_ctest(SUNNonlinearSolver s, SUNNonlinSolConvTestFn f, void* d) {
  State& st = state(s);
  st.ctest = f;
  st.ctest_data = d;
  return SUNNonlinSolSetConvTestFn(st.inner, f ? leader_ctest : nullptr, f ? &st : nullptr);
}
int set_max_iters(SUNNonlinearSolver s, int m) {
  const int r = SUNNonlinSolSetMaxIters(inner(s), m);
  if (r == SUN_NLS_SUCCESS) state(s).max_iters = m;
  return r;
}
int num_iters(SUNNonlinearSolver s, long* n) { return SUNNonlinSolGetNumIters(inner(s), n); }
int cur_iter(SUNNonlinearSolver s, int* i) { return SUNNonlinSolGetCurIter(inner(s), i); }
int num_conv_fails(SUNNonlinearSolver s, long* n) { return SUNNonlinSolGetNumConvFails(inner(s), n); }

}  // namespace

ForcedSetupNewton::ForcedSetupNewton(N_Vector y_template, SUNContext ctx) {
  state_.inner = SUNNonlinSol_Newton(y_template, ctx);
  if (!state_.inner) return;
  outer_ = SUNNonlinSolNewEmpty(ctx);
  if (!outer_) return;
  outer_->content = &state_;
  SUNNonlinearSolver_Ops ops = outer_->ops;
  const SUNNonlinearSolver_Ops in = state_.inner->ops;
  // Only the operations the Newton solver has: the integrator tests for null ones.
  ops->gettype = get_type;
  ops->initialize = in->initialize ? initialize : nullptr;
  ops->setup = in->setup ? setup : nullptr;
  ops->solve = solve;
  ops->free = free_op;
  ops->setsysfn = set_sys;
  ops->setlsetupfn = in->setlsetupfn ? set_lsetup : nullptr;
  ops->setlsolvefn = in->setlsolvefn ? set_lsolve : nullptr;
  ops->setctestfn = in->setctestfn ? set_ctest : nullptr;
  ops->setmaxiters = in->setmaxiters ? set_max_iters : nullptr;
  ops->getnumiters = in->getnumiters ? num_iters : nullptr;
  ops->getcuriter = in->getcuriter ? cur_iter : nullptr;
  ops->getnumconvfails = in->getnumconvfails ? num_conv_fails : nullptr;
}

ForcedSetupNewton::~ForcedSetupNewton() {
  if (outer_) {
    outer_->content = nullptr;
    SUNNonlinSolFreeEmpty(outer_);
  }
  if (state_.inner) SUNNonlinSolFree(state_.inner);
}

void ForcedSetupNewton::request_setup() { state_.pending = true; }
long ForcedSetupNewton::forced_setups() const { return state_.forced; }
void ForcedSetupNewton::count_failure_leaders(std::size_t n) {
  state_.count_leaders = true;
  state_.failure_leaders.assign(n, 0);
}

}  // namespace railquake::detail
