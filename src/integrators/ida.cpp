#include "railquake/integrators/ida.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <sstream>
#include <vector>

#include <ida/ida.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include "railquake/base/cpu_time.h"

#include "forced_setup_newton.h"
#include "reduced_klu.h"
#include "sundials_support.h"

namespace railquake {
namespace {

using detail::data;

int to_flag(EvalStatus s) { return static_cast<int>(s); }

struct IdaUserData {
  Assembler* assembler = nullptr;
  LinearSolverKind kind = LinearSolverKind::klu;
  SUNLinearSolver solver = nullptr;
  detail::ReducedKlu* reduced = nullptr;  // IdaOptions::reduced_newton_system
  std::uint64_t factor_generation = 0;  // pattern the KLU symbolic analysis was made for
  std::vector<double> values;           // dense path: CSC values before the copy
  std::string last_error;
  std::string callback_error;  // an exception caught in a callback, kept past SUNDIALS' own message
};

int residual_fn(sunrealtype t, N_Vector y, N_Vector yp, N_Vector rr, void* user) {
  auto* u = static_cast<IdaUserData*>(user);
  return detail::guarded_callback("residual", u->callback_error, [&] {
    return to_flag(u->assembler->residual(t, data(y), data(yp), data(rr)));
  });
}

int jacobian_body(sunrealtype t, sunrealtype cj, N_Vector y, N_Vector yp, SUNMatrix J,
                  IdaUserData* u) {
  Assembler& a = *u->assembler;
  if (u->kind == LinearSolverKind::klu) {
    // SUNMatZero wiped the index arrays too: write the pattern back every time. When the
    // pattern changed since KLU's symbolic analysis, reallocate and redo the analysis at
    // the setup that follows this call (SUNLinSol_KLUReInit, partial).
    detail::write_pattern(J, a.col_ptr(), a.row_index());
    if (u->reduced) {
      u->reduced->set_cj(cj);  // it redoes its analysis itself after a pattern change
    } else if (u->factor_generation != a.pattern_generation()) {
      SUNLinSol_KLUReInit(u->solver, J, a.nnz(), SUNKLU_REINIT_PARTIAL);
      u->factor_generation = a.pattern_generation();
    }
    std::span<double> values(SM_DATA_S(J), static_cast<std::size_t>(a.nnz()));
    return to_flag(a.jacobian(t, data(y), data(yp), cj, values));
  }
  u->values.resize(static_cast<std::size_t>(a.nnz()));
  const EvalStatus st = a.jacobian(t, data(y), data(yp), cj, u->values);
  detail::scatter_csc_to_dense(J, a.col_ptr(), a.row_index(), u->values);  // IDA zeroed J
  return to_flag(st);
}

int jacobian_fn(sunrealtype t, sunrealtype cj, N_Vector y, N_Vector yp, N_Vector, SUNMatrix J,
                void* user, N_Vector, N_Vector, N_Vector) {
  auto* u = static_cast<IdaUserData*>(user);
  return detail::guarded_callback("Jacobian", u->callback_error,
                                  [&] { return jacobian_body(t, cj, y, yp, J, u); });
}

int root_fn(sunrealtype t, N_Vector y, N_Vector yp, sunrealtype* g, void* user) {
  auto* u = static_cast<IdaUserData*>(user);
  return detail::guarded_callback("root function", u->callback_error, [&] {
    u->assembler->roots(t, data(y), data(yp),
                        std::span<double>(g, static_cast<std::size_t>(u->assembler->num_roots())));
    return 0;
  });
}

void error_fn(int code, const char* module, const char* function, char* msg, void* user) {
  auto* u = static_cast<IdaUserData*>(user);
  std::ostringstream s;
  s << module << "." << function << " (" << code << "): " << msg;
  if (!u->callback_error.empty()) s << " [" << u->callback_error << "]";
  u->last_error = s.str();
}

struct IdaMemDeleter { void operator()(void* m) const { if (m) IDAFree(&m); } };

void add_counters(void* mem, RunSummary& s) {
  long v = 0;
  IDAGetNumLinSolvSetups(mem, &v); s.linear_setups += v;
  IDAGetNumNonlinSolvIters(mem, &v); s.nonlinear_iterations += v;
  IDAGetNumNonlinSolvConvFails(mem, &v); s.nonlinear_failures += v;
  IDAGetNumStepSolveFails(mem, &v); s.step_solve_failures += v;
  IDAGetNumErrTestFails(mem, &v); s.error_test_failures += v;
}

// The name of entry i of y: the DOF (q), the DOF and ' (v), <component>.z<k> (internal).
std::string entry_name(const Assembler& a, std::size_t i) {
  const auto nd = static_cast<std::size_t>(a.num_dofs());
  if (i < nd) return a.system().dof_name(static_cast<DofId>(i));
  if (i < 2 * nd) return a.system().dof_name(static_cast<DofId>(i - nd)) + "'";
  const auto& comps = a.system().components();
  for (std::size_t c = 0; c < comps.size(); ++c)
    for (int k = 0; k < comps[c]->num_internal(); ++k)
      if (static_cast<std::size_t>(a.z_index(static_cast<int>(c), k)) == i)
        return (comps[c]->name().empty() ? std::string(comps[c]->type_name()) + "#" + std::to_string(c)
                                         : comps[c]->name()) +
               ".z" + std::to_string(k);
  return "y[" + std::to_string(i) + "]";
}

// The entries with a count > 0, by count descending, then by name.
std::vector<LeaderCount> leader_counts(const Assembler& a, const std::vector<std::int64_t>& counts) {
  std::vector<LeaderCount> out;
  for (std::size_t i = 0; i < counts.size(); ++i)
    if (counts[i] > 0) out.push_back({entry_name(a, i), counts[i]});
  std::sort(out.begin(), out.end(), [](const LeaderCount& x, const LeaderCount& y) {
    return x.count != y.count ? x.count > y.count : x.entry < y.entry;
  });
  return out;
}

}  // namespace

bool IdaOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) { if (error) *error = m; return false; };
  auto finite = [](double x) { return std::isfinite(x); };
  if (!finite(t_start) || !finite(t_end)) return fail("t_start and t_end must be finite");
  if (!(t_end > t_start)) return fail("t_end (" + std::to_string(t_end) + ") must be > t_start (" + std::to_string(t_start) + ")");
  if (!(output_interval > 0.0) || !finite(output_interval)) return fail("output_interval (" + std::to_string(output_interval) + ") must be > 0");
  if (!(rtol > 0.0) || !(rtol < 1.0)) return fail("rtol (" + std::to_string(rtol) + ") must be in (0, 1)");
  if (!(atol > 0.0) || !finite(atol)) return fail("atol (" + std::to_string(atol) + ") must be > 0");
  if (max_order < 1 || max_order > 5) return fail("max_order (" + std::to_string(max_order) + ") must be in 1..5");
  if (!(max_step >= 0.0) || !finite(max_step)) return fail("max_step (" + std::to_string(max_step) + ") must be >= 0 (0 = no limit)");
  if (!(initial_step >= 0.0) || !finite(initial_step)) return fail("initial_step (" + std::to_string(initial_step) + ") must be >= 0 (0 = IDA's choice)");
  if (!(min_step >= 0.0) || !finite(min_step)) return fail("min_step (" + std::to_string(min_step) + ") must be >= 0 (0 = none)");
  if (max_step > 0.0 && min_step > max_step) return fail("min_step (" + std::to_string(min_step) + ") must be <= max_step (" + std::to_string(max_step) + ")");
  if (max_steps < 1) return fail("max_steps (" + std::to_string(max_steps) + ") must be >= 1");
  if (stall_steps < 0) return fail("stall_steps (" + std::to_string(stall_steps) + ") must be >= 0 (0 = off)");
  if (!(stall_advance >= 0.0) || !finite(stall_advance))
    return fail("stall_advance (" + std::to_string(stall_advance) + ") must be >= 0");
  if (stall_steps > 0 && !(stall_advance > 0.0))
    return fail("stall_advance must be > 0 when stall_steps (" + std::to_string(stall_steps) + ") is set");
  return true;
}

RunSummary IdaIntegrator::run(Assembler& a, std::span<double> y_io, std::span<double> yp_io,
                              Observer* observer) const {
  const auto wall0 = std::chrono::steady_clock::now();
  const double cpu0 = thread_cpu_seconds();
  RunSummary sum;
  sum.integrator = "ida";
  sum.t_start = sum.t_final = options_.t_start;
  const detail::AssemblerCounts counts0(a);
  // IdaOptions::count_leaders: per entry of y, the steps it set and the Newton failures it led.
  std::vector<std::int64_t> step_lead;
  const std::vector<std::int64_t>* newton_lead = nullptr;
  auto finish = [&](TerminationReason r, int flag, std::string msg) {
    sum.reason = r;
    sum.solver_flag = flag;
    sum.message = std::move(msg);
    counts0.record(a, sum);
    if (!step_lead.empty()) sum.step_leaders = leader_counts(a, step_lead);
    if (newton_lead && !newton_lead->empty()) sum.newton_failure_leaders = leader_counts(a, *newton_lead);
    sum.wall_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    sum.cpu_seconds = thread_cpu_seconds() - cpu0;
    return sum;
  };
  std::string why;
  if (!options_.IsValid(&why)) return finish(TerminationReason::invalid_options, 0, why);
  const auto n = static_cast<std::size_t>(a.size());
  if (y_io.size() != n || yp_io.size() != n)
    return finish(TerminationReason::invalid_options, 0, "state vectors have the wrong size");

  detail::SunContext ctx;
  a.reset_to_time(options_.t_start);
  auto y = detail::make_vector(y_io, ctx), yp = detail::make_vector(yp_io, ctx);
  // Declared before the IDA memory, so that it outlives it.
  detail::ForcedSetupNewton newton(y.get(), ctx);
  std::optional<detail::ReducedKlu> reduced;  // made below when it is the linear solver
  std::unique_ptr<void, IdaMemDeleter> mem(IDACreate(ctx));
  IdaUserData user;
  user.assembler = &a;
  user.kind = options_.linear_solver;
  void* m = mem.get();
  int flag = IDAInit(m, residual_fn, options_.t_start, y.get(), yp.get());
  if (flag != IDA_SUCCESS) return finish(TerminationReason::solver_failure, flag, "IDAInit failed");
  // Every setter's flag is checked: the first that fails ends the run with its name.
  detail::FirstFailedSetter set;
  auto setters_failed = [&] {
    return finish(TerminationReason::solver_failure, set.flag,
                  set.name + " failed: " + detail::take_flag_name(IDAGetReturnFlagName(set.flag)) +
                      (user.last_error.empty() ? "" : " (" + user.last_error + ")"));
  };
  set(IDASetErrHandlerFn(m, error_fn, &user), "IDASetErrHandlerFn");
  set(IDASetUserData(m, &user), "IDASetUserData");
  set(IDASStolerances(m, options_.rtol, options_.atol), "IDASStolerances");
  set(IDASetMaxOrd(m, options_.max_order), "IDASetMaxOrd");
  if (options_.max_step > 0.0) set(IDASetMaxStep(m, options_.max_step), "IDASetMaxStep");
  if (options_.initial_step > 0.0) set(IDASetInitStep(m, options_.initial_step), "IDASetInitStep");
  if (options_.min_step > 0.0) set(IDASetMinStep(m, options_.min_step), "IDASetMinStep");
  set(IDASetMaxNumSteps(m, options_.max_steps), "IDASetMaxNumSteps");
  set(IDASetStopTime(m, options_.t_end), "IDASetStopTime");
  if (!newton.get()) return finish(TerminationReason::solver_failure, 0, "could not create the Newton solver");
  if (options_.count_leaders) {
    newton.count_failure_leaders(n);
    newton_lead = &newton.failure_leaders();
  }
  set(IDASetNonlinearSolver(m, newton.get()), "IDASetNonlinearSolver");
  if (set.failed()) return setters_failed();

  detail::MatrixPtr A;
  detail::SolverPtr LS;
  SUNLinearSolver ls = nullptr;
  if (options_.linear_solver == LinearSolverKind::klu) {
    A.reset(SUNSparseMatrix(a.size(), a.size(), a.nnz(), CSC_MAT, ctx));
    if (options_.reduced_newton_system) {
      ls = reduced.emplace(a, ctx).get();
      user.reduced = &*reduced;
    } else {
      LS.reset(detail::make_klu(y.get(), A.get(), ctx));
    }
  } else {
    A.reset(SUNDenseMatrix(a.size(), a.size(), ctx));
    LS.reset(SUNLinSol_Dense(y.get(), A.get(), ctx));
  }
  if (!ls) ls = LS.get();
  if (!A || !ls) return finish(TerminationReason::solver_failure, 0, "could not create the linear solver");
  user.solver = ls;
  user.factor_generation = a.pattern_generation();
  flag = IDASetLinearSolver(m, ls, A.get());
  if (flag != IDA_SUCCESS) return finish(TerminationReason::solver_failure, flag, "IDASetLinearSolver failed");
  set(IDASetJacFn(m, jacobian_fn), "IDASetJacFn");

  const bool events = options_.event_location && a.num_roots() > 0;
  if (events) set(IDARootInit(m, a.num_roots(), root_fn), "IDARootInit");

  std::vector<double> id_values(n);
  a.differential_mask(id_values);
  auto id = detail::make_vector(id_values, ctx);
  set(IDASetId(m, id.get()), "IDASetId");
  if (set.failed()) return setters_failed();
  if (options_.calc_initial_derivative) {
    const double tout1 = options_.t_start + std::min(options_.output_interval, options_.t_end - options_.t_start);
    flag = IDACalcIC(m, IDA_YA_YDP_INIT, tout1);
    if (flag < 0)
      return finish(TerminationReason::solver_failure, flag,
                    "IDACalcIC: " + detail::take_flag_name(IDAGetReturnFlagName(flag)) + " " + user.last_error);
    flag = IDAGetConsistentIC(m, y.get(), yp.get());
    if (flag != IDA_SUCCESS)
      return finish(TerminationReason::solver_failure, flag,
                    "IDAGetConsistentIC: " + detail::take_flag_name(IDAGetReturnFlagName(flag)));
  }
  // The local error test's components: with displacements_only, q and the differential z
  // (v counts as "algebraic" for the test); without the DOFs the system took out of it
  // (System::exclude_from_error_test), q and v.
  std::vector<double> error_mask = id_values;
  bool masked = options_.error_test == ErrorTestScope::displacements_only;
  if (masked)
    for (DofId d = 0; d < a.num_dofs(); ++d) error_mask[a.v_index(d)] = 0.0;
  for (DofId d = 0; d < a.num_dofs(); ++d)
    if (!a.system().in_error_test(d)) {
      error_mask[a.q_index(d)] = error_mask[a.v_index(d)] = 0.0;
      masked = true;
    }
  auto idq = detail::make_vector(error_mask, ctx);
  detail::NVectorPtr local_error, error_weights;  // count_leaders only
  if (options_.count_leaders) {
    step_lead.assign(n, 0);
    local_error.reset(N_VClone(y.get()));
    error_weights.reset(N_VClone(y.get()));
  }
  if (masked) {
    set(IDASetId(m, idq.get()), "IDASetId");
    set(IDASetSuppressAlg(m, SUNTRUE), "IDASetSuppressAlg");
    if (set.failed()) return setters_failed();
  }
  // A component switched its law on an accepted step (Component::request_restart, e.g. a
  // wheel to its post-derailment contact): restart BDF there with y' made consistent with
  // the new residual (IDACalcIC, as at t_start).
  auto restart_after_switch = [&](double t_now) -> int {
    int f = IDAReInit(m, t_now, y.get(), yp.get());
    if (f != IDA_SUCCESS || !options_.calc_initial_derivative) return f;
    const double span = std::min(options_.output_interval, options_.t_end - t_now);
    if (!(span > 1e-12 * std::max(1.0, std::abs(t_now)))) return IDA_SUCCESS;
    if ((f = IDASetId(m, id.get())) != IDA_SUCCESS) return f;
    if ((f = IDASetSuppressAlg(m, SUNFALSE)) != IDA_SUCCESS) return f;
    f = IDACalcIC(m, IDA_YA_YDP_INIT, t_now + span);
    if (f >= 0) f = IDAGetConsistentIC(m, y.get(), yp.get());
    if (f < 0) return f;
    if (masked) {
      if ((f = IDASetId(m, idq.get())) != IDA_SUCCESS) return f;
      if ((f = IDASetSuppressAlg(m, SUNTRUE)) != IDA_SUCCESS) return f;
    }
    return IDA_SUCCESS;
  };

  auto yout = detail::make_vector(std::vector<double>(n, 0.0), ctx);
  auto ypout = detail::make_vector(std::vector<double>(n, 0.0), ctx);
  long output_index = 0;
  const double t0 = options_.t_start, dt_out = options_.output_interval;
  auto next_output = [&] { return t0 + output_index * dt_out; };
  const double eps_t = 1e-12 * std::max(1.0, std::abs(options_.t_end));
  if (observer) {
    ++output_index;
    if (!observer->on_output(t0, data(y.get()), data(yp.get()))) {
      std::copy(data(y.get()).begin(), data(y.get()).end(), y_io.begin());
      return finish(TerminationReason::stopped_by_observer, 0, "observer stopped at start");
    }
  } else {
    output_index = 1;
  }

  double t = t0;
  double t_block = t0;  // t at the start of the current block of stall_steps steps
  TerminationReason reason = TerminationReason::completed;
  int fail_flag = 0;
  std::string fail_msg;
  while (true) {
    double tret = t;
    flag = IDASolve(m, options_.t_end, &tret, y.get(), yp.get(), IDA_ONE_STEP);
    if (flag < 0) {
      reason = TerminationReason::solver_failure;
      fail_flag = flag;
      fail_msg = detail::take_flag_name(IDAGetReturnFlagName(flag)) + " at t = " + std::to_string(tret) +
                 (user.last_error.empty() ? "" : ": " + user.last_error);
      break;
    }
    ++sum.steps;
    IDAGetLastStep(m, &sum.last_step);
    if (options_.count_leaders && local_error && error_weights &&
        IDAGetEstLocalErrors(m, local_error.get()) == IDA_SUCCESS &&
        IDAGetErrWeights(m, error_weights.get()) == IDA_SUCCESS) {
      // Among the entries in the local error test (error_mask when it is masked).
      const std::ptrdiff_t lead = detail::largest_weighted_entry(
          detail::data(local_error.get()), detail::data(error_weights.get()),
          masked ? std::span<const double>(error_mask) : std::span<const double>());
      if (lead >= 0) ++step_lead[static_cast<std::size_t>(lead)];
    }
    bool stop = false;
    if (observer) {
      while (next_output() <= tret + eps_t && next_output() <= options_.t_end + eps_t) {
        const double to = std::min(next_output(), tret);
        int fd = IDAGetDky(m, to, 0, yout.get());
        if (fd == IDA_SUCCESS) fd = IDAGetDky(m, to, 1, ypout.get());
        if (fd != IDA_SUCCESS) {
          reason = TerminationReason::solver_failure;
          fail_flag = fd;
          fail_msg = "IDAGetDky at t = " + std::to_string(to) + ": " +
                     detail::take_flag_name(IDAGetReturnFlagName(fd));
          break;
        }
        ++output_index;
        if (!observer->on_output(to, data(yout.get()), data(ypout.get()))) { stop = true; break; }
      }
      if (reason == TerminationReason::solver_failure) break;
      if (!stop && !observer->on_step(tret, data(y.get()))) stop = true;
    }
    t = tret;
    const auto couplings_before = a.coupling_changes();
    a.accept_step(tret, data(y.get()), data(yp.get()));
    if (options_.fresh_jacobian_after_coupling_change && a.coupling_changes() != couplings_before)
      newton.request_setup();  // a new pattern, or other couplings in the same one
    const bool switched = a.take_restart_request();
    if (stop) { reason = TerminationReason::stopped_by_observer; break; }
    if (flag == IDA_TSTOP_RETURN || tret >= options_.t_end - eps_t) break;
    if (options_.stall_steps > 0 && sum.steps % options_.stall_steps == 0) {
      if (tret - t_block < options_.stall_advance) {
        reason = TerminationReason::solver_failure;
        std::ostringstream msg;
        msg << "stalled: steps " << sum.steps - options_.stall_steps + 1 << "-" << sum.steps << " advanced t by "
            << tret - t_block << " s (from " << t_block << " to " << tret << "), less than stall_advance ("
            << options_.stall_advance << " s); last step " << sum.last_step << " s";
        fail_msg = msg.str();
        break;
      }
      t_block = tret;
    }
    if (switched) {
      ++sum.restarts;
      add_counters(m, sum);
      flag = restart_after_switch(tret);
      if (flag != IDA_SUCCESS) {
        reason = TerminationReason::solver_failure;
        fail_flag = flag;
        fail_msg = "restart after a switch of law at t = " + std::to_string(tret) + " failed: " +
                   detail::take_flag_name(IDAGetReturnFlagName(flag)) + " " + user.last_error;
        break;
      }
      continue;
    }
    if (flag == IDA_ROOT_RETURN) ++sum.root_stops;
    if (flag == IDA_ROOT_RETURN && options_.restart_at_events) {
      // Restart at the event so that BDF does not carry its history across the kink.
      add_counters(m, sum);
      flag = IDAReInit(m, tret, y.get(), yp.get());
      if (flag != IDA_SUCCESS) {
        reason = TerminationReason::solver_failure;
        fail_flag = flag;
        fail_msg = "IDAReInit failed after an event";
        break;
      }
      ++sum.restarts;
    }
    if (sum.steps >= options_.max_steps) {
      reason = TerminationReason::solver_failure;
      fail_msg = "max_steps (" + std::to_string(options_.max_steps) + ") reached at t = " + std::to_string(tret);
      break;
    }
  }
  add_counters(m, sum);
  sum.forced_setups = newton.forced_setups();
  sum.t_final = t;
  std::copy(data(y.get()).begin(), data(y.get()).end(), y_io.begin());
  std::copy(data(yp.get()).begin(), data(yp.get()).end(), yp_io.begin());
  return finish(reason, fail_flag, fail_msg);
}

}  // namespace railquake
