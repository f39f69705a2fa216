#include "railquake/integrators/static_equilibrium.h"

#include <chrono>
#include <cmath>
#include <sstream>
#include <vector>

#include <kinsol/kinsol.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include "railquake/base/cpu_time.h"

#include "sundials_support.h"

namespace railquake {

bool StaticOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) { if (error) *error = m; return false; };
  if (!std::isfinite(time)) return fail("time must be finite");
  if (!(function_tolerance > 0.0) || !std::isfinite(function_tolerance))
    return fail("function_tolerance (" + std::to_string(function_tolerance) + ") must be > 0");
  if (!(step_tolerance > 0.0) || !std::isfinite(step_tolerance))
    return fail("step_tolerance (" + std::to_string(step_tolerance) + ") must be > 0");
  if (max_iterations < 1) return fail("max_iterations (" + std::to_string(max_iterations) + ") must be >= 1");
  if (!(jacobian_shift >= 0.0) || !std::isfinite(jacobian_shift))
    return fail("jacobian_shift (" + std::to_string(jacobian_shift) + ") must be >= 0");
  return true;
}

namespace {

struct KinUserData {
  Assembler* a = nullptr;
  detail::ReducedJacobian* red = nullptr;
  LinearSolverKind kind = LinearSolverKind::klu;
  SUNLinearSolver solver = nullptr;
  std::uint64_t factor_generation = 0;
  double t = 0.0;
  double shift = 0.0;
  std::vector<double> y, yp, F, full, reduced;
  std::string last_error;
  std::string callback_error;  // an exception caught in a callback, kept past SUNDIALS' own message
  long evaluations = 0;         // residual evaluations so far
  long evaluation_cap = 0;      // beyond it the solve is stopped (KINSOL's line search can spin)

  // y from the unknowns u = [q, z]; v = 0, y' = 0 (at rest).
  void expand(std::span<const double> u) {
    std::fill(y.begin(), y.end(), 0.0);
    for (Assembler::Index k = 0; k < red->size(); ++k) y[red->full_unknown(k)] = u[k];
  }
};

int function_body(N_Vector u, N_Vector fval, KinUserData* d) {
  // KINSOL's line search on an overflowing residual (a seismic coefficient of 1e200, a
  // gravity of 1e300) evaluated the residual without end: a cap on evaluations, and a
  // residual that is not finite ends the solve with a message.
  if (d->evaluation_cap > 0 && ++d->evaluations > d->evaluation_cap) {
    d->callback_error = "more than " + std::to_string(d->evaluation_cap) +
                        " residual evaluations without convergence (the line search makes no progress)";
    return -1;
  }
  d->expand(detail::data(u));
  const EvalStatus st = d->a->residual(d->t, d->y, d->yp, d->F);
  auto out = detail::data(fval);
  for (Assembler::Index i = 0; i < d->a->size(); ++i) {
    const auto r = d->red->reduced_row(i);
    if (r >= 0) {
      if (!std::isfinite(d->F[i])) {
        d->callback_error = "the residual is not finite (row " + std::to_string(i) +
                            "): a load or a parameter far out of range overflows";
        return -1;
      }
      out[r] = d->F[i];
    }
  }
  return static_cast<int>(st);
}

int function_fn(N_Vector u, N_Vector fval, void* user) {
  auto* d = static_cast<KinUserData*>(user);
  return detail::guarded_callback("residual", d->callback_error, [&] { return function_body(u, fval, d); });
}

int jacobian_body(N_Vector u, SUNMatrix J, KinUserData* d) {
  d->expand(detail::data(u));
  const EvalStatus st = d->a->jacobian(d->t, d->y, d->yp, 0.0, d->full);
  d->reduced.resize(d->red->row_index().size());
  d->red->reduce(d->full, 0.0, 1.0, d->reduced, d->shift);
  const auto& cp = d->red->col_ptr();
  const auto& ri = d->red->row_index();
  if (d->kind == LinearSolverKind::klu) {
    detail::write_pattern(J, cp, ri);  // SUNMatZero wiped the index arrays
    if (d->factor_generation != d->red->generation()) {
      SUNLinSol_KLUReInit(d->solver, J, static_cast<sunindextype>(ri.size()), SUNKLU_REINIT_PARTIAL);
      d->factor_generation = d->red->generation();
    }
    std::copy(d->reduced.begin(), d->reduced.end(), SM_DATA_S(J));
  } else {
    detail::scatter_csc_to_dense(J, cp, ri, d->reduced);  // KINSOL zeroed J
  }
  return static_cast<int>(st);
}

int jacobian_fn(N_Vector u, N_Vector, SUNMatrix J, void* user, N_Vector, N_Vector) {
  auto* d = static_cast<KinUserData*>(user);
  return detail::guarded_callback("Jacobian", d->callback_error, [&] { return jacobian_body(u, J, d); });
}

void error_fn(int code, const char* module, const char* function, char* msg, void* user) {
  std::ostringstream s;
  auto* u = static_cast<KinUserData*>(user);
  s << module << "." << function << " (" << code << "): " << msg;
  if (!u->callback_error.empty()) s << " [" << u->callback_error << "]";
  u->last_error = s.str();
}

struct KinMemDeleter { void operator()(void* m) const { if (m) KINFree(&m); } };

}  // namespace

RunSummary solve_static_equilibrium(Assembler& a, const StaticOptions& o, std::span<double> y_io,
                                    std::span<double> yp_io) {
  const auto wall0 = std::chrono::steady_clock::now();
  const double cpu0 = thread_cpu_seconds();
  RunSummary sum;
  sum.integrator = "kinsol";
  sum.t_start = sum.t_final = o.time;
  const detail::AssemblerCounts counts0(a);
  auto finish = [&](TerminationReason r, int flag, std::string msg) {
    sum.reason = r;
    sum.solver_flag = flag;
    sum.message = std::move(msg);
    counts0.record(a, sum, /*with_coupling=*/false);
    sum.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    sum.cpu_seconds = thread_cpu_seconds() - cpu0;
    return sum;
  };
  std::string why;
  if (!o.IsValid(&why)) return finish(TerminationReason::invalid_options, 0, why);
  const auto n = static_cast<std::size_t>(a.size());
  if (y_io.size() != n || yp_io.size() != n)
    return finish(TerminationReason::invalid_options, 0, "state vectors have the wrong size");

  a.reset_to_time(o.time);
  detail::SunContext ctx;
  detail::ReducedJacobian red(a);
  KinUserData user;
  user.a = &a;
  user.red = &red;
  user.kind = o.linear_solver;
  user.t = o.time;
  user.shift = o.jacobian_shift;
  user.evaluation_cap = 100L * (static_cast<long>(o.max_iterations) + 1);
  user.y.assign(n, 0.0);
  user.yp.assign(n, 0.0);
  user.F.assign(n, 0.0);
  user.full.assign(a.nnz(), 0.0);

  std::vector<double> u0(red.size());
  for (Assembler::Index k = 0; k < red.size(); ++k) u0[k] = y_io[red.full_unknown(k)];
  auto u = detail::make_vector(u0, ctx);
  auto scale = detail::make_vector(std::vector<double>(red.size(), 1.0), ctx);

  std::unique_ptr<void, KinMemDeleter> mem(KINCreate(ctx));
  void* m = mem.get();
  int flag = KINInit(m, function_fn, u.get());
  if (flag != KIN_SUCCESS) return finish(TerminationReason::solver_failure, flag, "KINInit failed");
  // Every setter's flag is checked: the first that fails ends the solve with its name.
  detail::FirstFailedSetter set;
  auto setters_failed = [&] {
    return finish(TerminationReason::solver_failure, set.flag,
                  set.name + " failed: " + detail::take_flag_name(KINGetReturnFlagName(set.flag)) +
                      (user.last_error.empty() ? "" : " (" + user.last_error + ")"));
  };
  set(KINSetErrHandlerFn(m, error_fn, &user), "KINSetErrHandlerFn");
  set(KINSetUserData(m, &user), "KINSetUserData");
  set(KINSetFuncNormTol(m, o.function_tolerance), "KINSetFuncNormTol");
  set(KINSetScaledStepTol(m, o.step_tolerance), "KINSetScaledStepTol");
  set(KINSetNumMaxIters(m, o.max_iterations), "KINSetNumMaxIters");
  set(KINSetMaxSetupCalls(m, 1), "KINSetMaxSetupCalls");  // exact Newton: a fresh Jacobian every iteration
  if (set.failed()) return setters_failed();

  detail::MatrixPtr A;
  detail::SolverPtr LS;
  if (o.linear_solver == LinearSolverKind::klu) {
    A.reset(SUNSparseMatrix(red.size(), red.size(), std::max<std::size_t>(red.row_index().size(), 1), CSC_MAT, ctx));
    LS.reset(detail::make_klu(u.get(), A.get(), ctx));
  } else {
    A.reset(SUNDenseMatrix(red.size(), red.size(), ctx));
    LS.reset(SUNLinSol_Dense(u.get(), A.get(), ctx));
  }
  user.solver = LS.get();
  user.factor_generation = red.generation();
  if (!A || !LS) return finish(TerminationReason::solver_failure, 0, "could not create the linear solver");
  set(KINSetLinearSolver(m, LS.get(), A.get()), "KINSetLinearSolver");
  set(KINSetJacFn(m, jacobian_fn), "KINSetJacFn");
  if (set.failed()) return setters_failed();

  flag = KINSol(m, u.get(), o.line_search ? KIN_LINESEARCH : KIN_NONE, scale.get(), scale.get());
  long v = 0;
  KINGetNumNonlinSolvIters(m, &v); sum.nonlinear_iterations = v;
  KINGetNumJacEvals(m, &v); sum.linear_setups = v;  // one setup per Jacobian (max setup calls 1)
  sum.steps = sum.nonlinear_iterations;
  if (flag < 0) {
    return finish(TerminationReason::solver_failure, flag,
                  detail::take_flag_name(KINGetReturnFlagName(flag)) +
                      (user.last_error.empty() ? "" : ": " + user.last_error));
  }
  user.expand(detail::data(u.get()));
  std::copy(user.y.begin(), user.y.end(), y_io.begin());
  std::fill(yp_io.begin(), yp_io.end(), 0.0);
  return finish(TerminationReason::completed, flag, flag == KIN_SUCCESS ? std::string() : detail::take_flag_name(KINGetReturnFlagName(flag)));
}

}  // namespace railquake
