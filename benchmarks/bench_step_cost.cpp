// The cost of one implicit step on the default coupled sub case, against its floor.
//
// The problem: bench_integrators' coupled problem (sub case 11 of models/line_6300.csv, 8
// cars at 270 km/h on rails that follow the deck, post-derailment contact on, the L2
// spectrum II wave of seed 1 at 300 gal, 10 s of strong motion: 5 s either side of the
// dominance time, 314 DOFs), run as the fragility study runs it (run_coupled) with the
// study's IDA settings (rtol 1e-4, order 2, displacements in the error test).
//
// What it measures (thread CPU time; each line its own minimum over --repeats):
//   run      one run_coupled: the integrator's CPU (RunSummary::cpu_seconds, the precursor
//            and statics outside), steps, residuals, Jacobians, KLU setups; us per step;
//            the 8 cars' maximum wheel lateral displacement (what the verdict reads).
//   floor    at the state of that run at the dominance time (a run to t_d with the same
//            settings; every wheel on its rail, flange contacts on): one residual, one
//            Jacobian assembly, one KLU refactorisation and one KLU solve, each timed over
//            many calls (SUNDIALS' own KLU linear solver, as IDA calls it: the first setup
//            does the symbolic analysis and is left out; AMD ordering, as the integrators
//            use it, and the three prices again under each of KLU's orderings), then the
//            refactorisation and solve of the reduced Newton system the integrators use
//            (reduced_*, src/integrators/reduced_klu.h). The floor of an implicit step is
//            one Jacobian + one reduced refactor + one reduced solve + one residual; the run's cost per
//            step divided by that floor is the headroom left in the step count and the
//            per-step overheads (error test, interpolation, accepted-step hooks,
//            coupling changes, failed Newton iterations). IDA reuses its Jacobian over
//            steps, so a step can cost less than that floor; priced_counters_s prices the
//            run's own counts (residuals, Jacobians, setups, solves, pattern rebuilds) at
//            these unit costs, and priced_share is the part of the run's CPU they explain.
//
// Usage: bench_step_cost [--repeats N] [--csv PATH] [--pga GAL] [--profile residual|jacobian N]
//   --profile: only N residuals or N Jacobians at the state at t_d, nothing else (for perf).
// CSV (one row per quantity): quantity,value,unit.
#include "bench_args.h"
#include "bench_model.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_klu.h>

#include "reduced_klu.h"  // src/integrators (internal): its prices against SUNDIALS' KLU
#include <sunmatrix/sunmatrix_sparse.h>

#include "railquake/base/cpu_time.h"
#include "railquake/integrators/ida.h"
#include "railquake/seismic/motion_processing.h"

namespace {

using namespace railquake;

double g_pga_gal = 300.0;

CoupledRunOptions study_options() {
  CoupledRunOptions o;
  o.lead_time = 5.0;
  o.tail_time = 5.0;
  o.newmark_after_ida_failure = false;
  o.ida.output_interval = 0.01;
  return o;
}

struct Row {
  std::string quantity;
  double value;
  std::string unit;
};

// Minimum over `repeats` of the CPU per call of `f`, called `calls` times per repeat.
template <class F>
double per_call(int repeats, int calls, F&& f) {
  double best = 1e300;
  for (int r = 0; r < repeats; ++r) {
    const double t0 = thread_cpu_seconds();
    for (int k = 0; k < calls; ++k) f();
    best = std::min(best, (thread_cpu_seconds() - t0) / calls);
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  int repeats = 3;
  std::string csv, profile;
  long profile_calls = 0;
  bench::Args args("bench_step_cost", argc, argv);
  while (args.next()) {
    const std::string& a = args.option();
    if (a == "--repeats") repeats = static_cast<int>(args.whole(1, 1000));
    else if (a == "--csv") csv = args.value();
    else if (a == "--pga") g_pga_gal = args.number(1.0);
    else if (a == "--profile") {
      profile = args.value();
      if (profile != "residual" && profile != "jacobian") args.fail(profile + ": expected residual or jacobian, then N");
      profile_calls = args.whole(1, 1'000'000'000);
    }
    else {
      std::cerr << "usage: bench_step_cost [--repeats N] [--csv PATH] [--pga GAL] [--profile residual|jacobian N]\n";
      return 2;
    }
  }
  const GroundMotion g = scale_to_pga(bench::spectrum_ii_wave(), g_pga_gal / 100.0);
  const CoupledCase c = bench::sub_case_11(g);
  const CoupledRunOptions o = study_options();
  std::vector<Row> rows;

  // --- the run ---------------------------------------------------------------------------
  CoupledRunResult best;
  double best_cpu = 1e300;
  for (int r = 0; r < (profile.empty() ? repeats : 0); ++r) {
    CoupledRunResult res = run_coupled(c, o);
    if (!res.summary.ok()) {
      std::cerr << "bench_step_cost: the run failed: " << res.summary.message << "\n";
      return 1;
    }
    if (res.summary.cpu_seconds < best_cpu) {
      best_cpu = res.summary.cpu_seconds;
      best = std::move(res);
    }
  }
  const RunSummary& s = best.summary;
  const double simulated = best.t_end - best.t_start;
  const double us_per_step = s.steps > 0 ? 1e6 * best_cpu / static_cast<double>(s.steps) : 0.0;
  if (profile.empty()) {
    rows.push_back({"dofs", static_cast<double>(best.dofs), "1"});
    rows.push_back({"simulated", simulated, "s"});
    rows.push_back({"run_cpu", best_cpu, "s"});
    rows.push_back({"realtime_x", simulated / best_cpu, "1"});
    rows.push_back({"steps", static_cast<double>(s.steps), "1"});
    rows.push_back({"residuals", static_cast<double>(s.residual_evaluations), "1"});
    rows.push_back({"jacobians", static_cast<double>(s.jacobian_evaluations), "1"});
    rows.push_back({"linear_setups", static_cast<double>(s.linear_setups), "1"});
    rows.push_back({"nonlinear_iterations", static_cast<double>(s.nonlinear_iterations), "1"});
    rows.push_back({"nonlinear_failures", static_cast<double>(s.nonlinear_failures), "1"});
    rows.push_back({"error_test_failures", static_cast<double>(s.error_test_failures), "1"});
    rows.push_back({"pattern_rebuilds", static_cast<double>(s.pattern_rebuilds), "1"});
    rows.push_back({"coupling_changes", static_cast<double>(s.coupling_changes), "1"});
    rows.push_back({"us_per_step", us_per_step, "us"});
    for (std::size_t k = 0; k < best.cars.size(); ++k)
      rows.push_back({"max_lateral_car" + std::to_string(k + 1), 1e3 * best.cars[k].max_lateral_displacement, "mm"});
  }

  // --- the floor at t_d -----------------------------------------------------------------
  CoupledStart st = prepare_coupled(c, o);
  if (!st.ok) {
    std::cerr << "bench_step_cost: the start failed: " << st.failure.message << "\n";
    return 1;
  }
  Assembler& a = *st.assembler;
  IdaOptions io = o.ida;
  io.t_start = st.t_start;
  io.t_end = c.dominance_time;
  const RunSummary to_td = IdaIntegrator(io).run(a, st.y, st.yp);
  if (!to_td.ok()) {
    std::cerr << "bench_step_cost: the run to t_d failed: " << to_td.message << "\n";
    return 1;
  }
  const double t = c.dominance_time, cj = 1.0 / 2e-3;  // a typical step: cj = 1/h at order 1
  const auto n = static_cast<sunindextype>(a.size());
  const auto nnz = static_cast<sunindextype>(a.nnz());
  std::vector<double> F(static_cast<std::size_t>(n));
  const int calls = 2000;
  if (profile == "residual" || profile == "jacobian") {
    std::vector<double> v(static_cast<std::size_t>(a.nnz()));
    for (long k = 0; k < profile_calls; ++k) {
      if (profile == "residual") a.residual(t, st.y, st.yp, F);
      else a.jacobian(t, st.y, st.yp, cj, v);
    }
    return 0;
  }
  const double t_res = per_call(repeats, calls, [&] { a.residual(t, st.y, st.yp, F); });

  SUNContext ctx = nullptr;
  SUNContext_Create(nullptr, &ctx);
  SUNMatrix J = SUNSparseMatrix(n, n, nnz, CSC_MAT, ctx);
  N_Vector b = N_VNew_Serial(n, ctx), x = N_VNew_Serial(n, ctx);
  auto write_pattern = [&] {
    std::copy(a.col_ptr().begin(), a.col_ptr().end(), SM_INDEXPTRS_S(J));
    std::copy(a.row_index().begin(), a.row_index().end(), SM_INDEXVALS_S(J));
  };
  write_pattern();
  std::span<double> values(SM_DATA_S(J), static_cast<std::size_t>(nnz));
  const double t_jac = per_call(repeats, calls, [&] { a.jacobian(t, st.y, st.yp, cj, values); });
  SUNLinearSolver ls = SUNLinSol_KLU(b, J, ctx);
  SUNLinSol_KLUSetOrdering(ls, 0);  // AMD, as the integrators set it (sundials_support.h)
  SUNLinSolInitialize(ls);
  SUNLinSolSetup(ls, J);  // the symbolic analysis and the first factorisation: not timed
  const double t_refactor = per_call(repeats, calls, [&] { SUNLinSolSetup(ls, J); });
  std::copy(F.begin(), F.end(), N_VGetArrayPointer(b));
  const double t_solve = per_call(repeats, calls, [&] { SUNLinSolSolve(ls, J, x, b, 0.0); });
  // A full symbolic + numeric factorisation, as after a pattern change.
  const double t_analyse = per_call(repeats, 200, [&] {
    SUNLinSol_KLUReInit(ls, J, nnz, SUNKLU_REINIT_PARTIAL);
    SUNLinSolSetup(ls, J);
  });
  SUNLinSolFree(ls);
  // The same prices with the kinematic rows eliminated (IdaOptions::reduced_newton_system,
  // the integrators' default: src/integrators/reduced_klu.h): KLU on num_dofs + internal
  // unknowns; its setup includes forming the reduced matrix, its solve the right-hand side's
  // J[:, v] b_q term and the back-substitution of dv.
  double t_red_refactor = 0.0, t_red_solve = 0.0, red_size = 0.0;
  {
    detail::ReducedKlu red(a, ctx);
    red.set_cj(cj);
    SUNLinSolSetup(red.get(), J);  // analysis and first factorisation: not timed
    t_red_refactor = per_call(repeats, calls, [&] { SUNLinSolSetup(red.get(), J); });
    t_red_solve = per_call(repeats, calls, [&] { SUNLinSolSolve(red.get(), J, x, b, 0.0); });
    red_size = static_cast<double>(a.size() - a.num_dofs());
  }
  // The same three prices under KLU's other fill-reducing orderings (SUNDIALS' default is
  // COLAMD, 1): 0 AMD, 1 COLAMD, 2 natural.
  double order_refactor[3], order_solve[3], order_analyse[3];
  for (int ordering = 0; ordering < 3; ++ordering) {
    SUNLinearSolver lo = SUNLinSol_KLU(b, J, ctx);
    SUNLinSol_KLUSetOrdering(lo, ordering);
    SUNLinSolInitialize(lo);
    SUNLinSolSetup(lo, J);
    order_refactor[ordering] = per_call(repeats, calls, [&] { SUNLinSolSetup(lo, J); });
    order_solve[ordering] = per_call(repeats, calls, [&] { SUNLinSolSolve(lo, J, x, b, 0.0); });
    order_analyse[ordering] = per_call(repeats, 200, [&] {
      SUNLinSol_KLUReInit(lo, J, nnz, SUNKLU_REINIT_PARTIAL);
      SUNLinSolSetup(lo, J);
    });
    SUNLinSolFree(lo);
  }
  N_VDestroy(b);
  N_VDestroy(x);
  SUNMatDestroy(J);
  SUNContext_Free(&ctx);

  // The floor at the prices the integrator pays: the reduced system's (its default).
  const double floor = t_res + t_jac + t_red_refactor + t_red_solve;
  rows.push_back({"ida_size", static_cast<double>(n), "1"});
  rows.push_back({"nnz", static_cast<double>(nnz), "1"});
  rows.push_back({"residual_us", 1e6 * t_res, "us"});
  rows.push_back({"jacobian_us", 1e6 * t_jac, "us"});
  rows.push_back({"klu_refactor_us", 1e6 * t_refactor, "us"});
  rows.push_back({"klu_solve_us", 1e6 * t_solve, "us"});
  rows.push_back({"klu_analyse_factor_us", 1e6 * t_analyse, "us"});
  rows.push_back({"reduced_size", red_size, "1"});
  rows.push_back({"reduced_refactor_us", 1e6 * t_red_refactor, "us"});
  rows.push_back({"reduced_solve_us", 1e6 * t_red_solve, "us"});
  const char* order_name[3] = {"amd", "colamd", "natural"};
  for (int k = 0; k < 3; ++k) {
    rows.push_back({std::string("klu_refactor_us_") + order_name[k], 1e6 * order_refactor[k], "us"});
    rows.push_back({std::string("klu_solve_us_") + order_name[k], 1e6 * order_solve[k], "us"});
    rows.push_back({std::string("klu_analyse_factor_us_") + order_name[k], 1e6 * order_analyse[k], "us"});
  }
  rows.push_back({"floor_us", 1e6 * floor, "us"});
  rows.push_back({"step_over_floor", us_per_step / (1e6 * floor), "1"});
  // What the run's counters cost at the measured unit prices, against its CPU.
  const double priced = static_cast<double>(s.residual_evaluations) * t_res +
                        static_cast<double>(s.jacobian_evaluations) * (t_jac) +
                        static_cast<double>(s.linear_setups) * t_red_refactor +
                        static_cast<double>(s.nonlinear_iterations) * t_red_solve +
                        static_cast<double>(s.pattern_rebuilds) * t_analyse;
  rows.push_back({"priced_counters_s", priced, "s"});
  rows.push_back({"priced_share", priced / best_cpu, "1"});

  std::ostream* out = &std::cout;
  std::ofstream f;
  if (!csv.empty()) {
    f.open(csv + ".tmp");
    out = &f;
  }
  *out << "quantity,value,unit\n";
  for (const Row& r : rows) {
    char v[64];
    std::snprintf(v, sizeof v, "%.6g", r.value);
    *out << r.quantity << "," << v << "," << r.unit << "\n";
    if (!csv.empty()) std::printf("%-24s %12s %s\n", r.quantity.c_str(), v, r.unit.c_str());
  }
  if (!csv.empty()) {
    f.close();
    if (!f || std::rename((csv + ".tmp").c_str(), csv.c_str()) != 0) {
      std::cerr << "bench_step_cost: cannot write " << csv << "\n";
      return 1;
    }
  }
  return 0;
}
