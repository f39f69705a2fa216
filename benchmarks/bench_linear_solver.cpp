// IDA + KLU (sparse) vs IDA + dense LU on a growing rail model.
//
// Protocol
//   Model     JIS 60 rail as Euler-Bernoulli beam elements of 0.625 m (EI = 206e9 * 3090e-8
//             N m^2, 60.8 kg/m; bench_support.h), pinned at both ends, n_DOF = 2 * elements
//             for n_DOF = 100, 300, 1000, 3000, 10000 (IDA's state y = [q, v] has 2 n_DOF
//             entries). Stiffness-proportional damping beta_k = 1e-5 s (about 20 % of
//             critical at the highest element mode, about 7 kHz; negligible below 100 Hz).
//             Two support cases:
//               simply_supported : end supports only;
//               fastened         : plus a fastener spring-damper to ground at every interior
//                                  node, 60 MN/m (parameters.md [E]) and 1e4 N s/m (an
//                                  estimate [E]: parameters.md has no fastener damping);
//                                  the realistic case.
//             Load: a constant moving force of 56.4 kN (static wheel load) entering at
//             x0 = 0 at 75 m/s (MovingForce, window of 3 elements).
//   Run       IDA from rest over t in [0, 0.02 s], IdaOptions rtol 1e-6, atol 1e-9,
//             error_test displacements_only, max_order 2, event location on (no roots in
//             this model), output every 1 ms (one recorded probe).
//   Solvers   KLU at every size; dense LU (SUNDIALS' own, SUNLinSol_Dense) only up to
//             n_DOF = 1000 (a 2000 x 2000 matrix, 32 MB, O(n^3) per factorisation): at
//             3000 DOF the matrix is 6000 x 6000 (288 MB) and each factorisation costs 27x
//             the 1000-DOF one, i.e. minutes per run (README.md gives the measured numbers;
//             environment RAILQUAKE_BENCH_DENSE_MAX=3000 runs it anyway).
//   Timing    the wall time of IdaIntegrator::run only (RunSummary::wall_seconds, model
//             built outside the timed region), reported as manual time; Google Benchmark's
//             repetitions (3 by default here, --benchmark_repetitions overrides) with
//             mean / median / stddev / min; quote the minimum (the machine is shared).
//             wall_per_sim_s = wall time per simulated second, realtime_x = its inverse,
//             cpu_per_sim_s = the same in thread CPU time (the machine is shared),
//             us_per_step = wall time per IDA step.
//   Failures  kept as failures: a run that does not complete is reported with
//             state.SkipWithError(RunSummary reason, flag and message), never retried.
//   Assembly  assembly_residual / assembly_jacobian: one Assembler::residual / ::jacobian of
//             the fastened model (Google Benchmark's own timing, CPU time, iterations chosen
//             by it): railquake's share of a step, the same with either SUNDIALS build.
//   Counters  steps, res_evals, jac_evals, lin_setups, nl_iters, nl_fails, err_test_fails,
//             pattern_rebuilds (from RunSummary), n_dof, ida_size, nnz, and the probe
//             w_probe_mm (deflection of node 2, x = 1.25 m, at t = 0.02 s) that must agree
//             between KLU and dense.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "railquake/base/cpu_time.h"
#include "railquake/integrators/sundials_library.h"
#include "bench_support.h"
#include "railquake/integrators/ida.h"

namespace railquake::bench {
namespace {

constexpr double kBetaK = 1e-5;     // [s]
constexpr double kSimTime = 0.02;   // [s]

void run_case(benchmark::State& state, int n_dof, bool fastened, LinearSolverKind solver) {
  const int elements = n_dof / 2;
  auto model = make_rail(elements, kBetaK, fastened, kWheelLoad, 0.0, kSpeed);
  Assembler& a = *model->assembler;
  IdaOptions o;
  o.t_start = 0.0;
  o.t_end = kSimTime;
  o.output_interval = 1e-3;
  o.rtol = 1e-6;
  o.atol = 1e-9;
  o.error_test = ErrorTestScope::displacements_only;
  o.max_order = 2;
  o.linear_solver = solver;
  const IdaIntegrator ida(o);
  Recorder probe({a.q_index(model->line->deflection_dof(2))});
  std::vector<double> y(static_cast<std::size_t>(a.size())), yp(y.size());
  RunSummary last;
  double wall = 0.0, cpu = 0.0;
  std::int64_t runs = 0;
  for (auto _ : state) {
    a.initial_state(y, yp);
    probe.clear();
    const double cpu0 = thread_cpu_seconds();
    last = ida.run(a, y, yp, &probe);
    cpu += thread_cpu_seconds() - cpu0;
    if (report_failure(state, last)) return;
    state.SetIterationTime(last.wall_seconds);
    wall += last.wall_seconds;
    ++runs;
  }
  set_solver_counters(state, last);
  state.counters["n_dof"] = a.num_dofs();
  state.counters["ida_size"] = static_cast<double>(a.size());
  state.counters["nnz"] = static_cast<double>(a.nnz());
  state.counters["wall_per_sim_s"] = wall / (static_cast<double>(runs) * kSimTime);
  state.counters["realtime_x"] = static_cast<double>(runs) * kSimTime / wall;
  state.counters["cpu_per_sim_s"] = cpu / (static_cast<double>(runs) * kSimTime);
  state.counters["us_per_step"] =
      1e6 * wall / (static_cast<double>(runs) * static_cast<double>(std::max<std::int64_t>(1, last.steps)));
  state.counters["w_probe_mm"] = probe.values.empty() ? 0.0 : 1e3 * probe.values.back();
}

// One residual or one Jacobian evaluation of the assembled model at a non-trivial state:
// railquake's own share of an IDA step (IDA calls the residual once per Newton iteration),
// which is the same whichever SUNDIALS build is linked.
void assembly_case(benchmark::State& state, int n_dof, bool fastened, bool jacobian) {
  auto model = make_rail(n_dof / 2, kBetaK, fastened, kWheelLoad, 0.0, kSpeed);
  Assembler& a = *model->assembler;
  std::vector<double> y(static_cast<std::size_t>(a.size())), yp(y.size()), F(y.size()),
      J(static_cast<std::size_t>(a.nnz()));
  for (std::size_t i = 0; i < y.size(); ++i) {
    y[i] = 1e-4 * std::sin(0.37 * static_cast<double>(i));
    yp[i] = 1e-3 * std::cos(0.21 * static_cast<double>(i));
  }
  const double t = 0.01, cj = 2e4;
  a.reset_to_time(t);
  for (auto _ : state) {
    const EvalStatus st = jacobian ? a.jacobian(t, y, yp, cj, J) : a.residual(t, y, yp, F);
    if (st != EvalStatus::ok) {
      state.SkipWithError("assembly returned a non-ok status");
      return;
    }
    benchmark::DoNotOptimize(jacobian ? J.data() : F.data());
    benchmark::ClobberMemory();
  }
  // Only counters that the IDA cases also have: Google Benchmark's CSV reporter aborts on
  // a counter missing from its header (built from the first case).
  state.counters["n_dof"] = a.num_dofs();
  state.counters["nnz"] = static_cast<double>(a.nnz());
}

void register_all() {
  const int sizes[] = {100, 300, 1000, 3000, 10000};
  // Dense LU only while feasible (see the protocol); RAILQUAKE_BENCH_DENSE_MAX raises it.
  int kDenseMax = 1000;
  if (const char* env = std::getenv("RAILQUAKE_BENCH_DENSE_MAX")) kDenseMax = std::atoi(env);
  for (const bool fastened : {true, false}) {
    const std::string support = fastened ? "fastened" : "simply_supported";
    for (const LinearSolverKind solver : {LinearSolverKind::klu, LinearSolverKind::dense}) {
      for (const int n : sizes) {
        if (solver == LinearSolverKind::dense && n > kDenseMax) continue;
        const std::string name =
            std::string("ida_") + to_string(solver) + "/" + support + "/n_dof:" + std::to_string(n);
        benchmark::RegisterBenchmark(name.c_str(), [=](benchmark::State& s) {
          run_case(s, n, fastened, solver);
        })
            ->UseManualTime()
            ->Unit(benchmark::kMillisecond)
            ->MinTime(0.3)
            ->ComputeStatistics("min", statistic_min);
      }
    }
  }
  for (const bool jacobian : {false, true})
    for (const int n : sizes) {
      const std::string name = std::string(jacobian ? "assembly_jacobian" : "assembly_residual") +
                               "/fastened/n_dof:" + std::to_string(n);
      benchmark::RegisterBenchmark(name.c_str(), [=](benchmark::State& s) {
        assembly_case(s, n, true, jacobian);
      })
          ->Unit(benchmark::kMicrosecond)
          ->MinTime(0.1)
          ->ComputeStatistics("min", statistic_min);
    }
}

}  // namespace
}  // namespace railquake::bench

int main(int argc, char** argv) {
  // Defaults in front, so that the command line overrides them (later flags win).
  static char reps[] = "--benchmark_repetitions=3";
  std::vector<char*> args{argv[0], reps};
  for (int i = 1; i < argc; ++i) args.push_back(argv[i]);
  int n = static_cast<int>(args.size());
  railquake::bench::register_all();
  benchmark::Initialize(&n, args.data());
  if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 1;
  benchmark::AddCustomContext("railquake_sundials", railquake::linked_sundials().label());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
