// The problem interface's evaluation cost from C++ (problem/problem.h), the baseline of
// the Python call path's overhead (benchmarks/external/python_overhead.py times the same
// calls through the module): one residual, one iteration matrix (dF/dy + cj dF/dy') and
// one explicit right-hand side y' = f(t, y) per iteration, at the state
// y = y0 + 1e-4 sin(1 + k), y' = y'0, t = t0 + 0.1 (t_end - t0), on four catalogue
// problems (fryba 160 unknowns, rocking_block 6, yielding_block 2, car_flange 66).
//
//   build/bench/benchmarks/bench_problem --benchmark_out=benchmarks/results/problem_calls.csv \
//     --benchmark_out_format=csv --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>
#include <vector>

#include "railquake/problem/problem.h"

namespace {

using railquake::Problem;

struct State {
  Problem p;
  std::vector<double> y, yp, F, J;
  double t;
  explicit State(const std::string& name) : p(Problem::open(name)) {
    y.assign(p.y0().begin(), p.y0().end());
    yp.assign(p.yp0().begin(), p.yp0().end());
    for (std::size_t k = 0; k < y.size(); ++k) y[k] += 1e-4 * std::sin(1.0 + static_cast<double>(k));
    F.resize(y.size());
    J.resize(static_cast<std::size_t>(p.nnz()));
    t = p.t0() + 0.1 * (p.t_end() - p.t0());
  }
};

const char* kNames[] = {"fryba", "rocking_block", "yielding_block", "car_flange"};

void BM_Residual(benchmark::State& st) {
  State s(kNames[st.range(0)]);
  for (auto _ : st) {
    s.p.residual(s.t, s.y, s.yp, s.F);
    benchmark::DoNotOptimize(s.F.data());
  }
  st.SetLabel(kNames[st.range(0)]);
}

void BM_Jacobian(benchmark::State& st) {
  State s(kNames[st.range(0)]);
  for (auto _ : st) {
    s.p.jacobian(s.t, s.y, s.yp, 250.0, s.J);
    benchmark::DoNotOptimize(s.J.data());
  }
  st.SetLabel(kNames[st.range(0)]);
}

void BM_Rhs(benchmark::State& st) {
  State s(kNames[st.range(0)]);
  for (auto _ : st) {
    s.p.rhs(s.t, s.y, s.F);
    benchmark::DoNotOptimize(s.F.data());
  }
  st.SetLabel(kNames[st.range(0)]);
}

BENCHMARK(BM_Residual)->Name("Problem/residual")->DenseRange(0, 3);
BENCHMARK(BM_Jacobian)->Name("Problem/jacobian")->DenseRange(0, 3);
BENCHMARK(BM_Rhs)->Name("Problem/rhs")->DenseRange(0, 3);

}  // namespace

BENCHMARK_MAIN();
