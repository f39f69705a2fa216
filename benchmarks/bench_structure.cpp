// The structure of the model line: one IDA run of the whole line (390 rows, 386 DOFs,
// tri-linear blocks, wave passage) under the L2 spectrum II wave at 800 gal, and the KINSOL
// statics of a 520 m section with its track (four rails on fasteners, ~6700 DOFs).
//
// Protocol
//   Inputs    models/line_6300.csv; the spectrum II wave (seed 1, synthesised once outside the
//             timed region, baseline-corrected, scaled to 800 gal); IDA rtol 1e-4, atol 1e-7
//             (the study's defaults), t_end = the record + the largest wave-passage delay.
//   Timing    the wall time of the run only (RunSummary::wall_seconds), as manual time;
//             repetitions from the command line (3 in benchmarks/run-all: quote the minimum).
//   Counters  dofs, steps, jacobian_evaluations, nonlinear_failures, error_test_failures,
//             realtime_x (simulated seconds per wall second).
#include <benchmark/benchmark.h>

#include "bench_model.h"

#include <string>

#include "railquake/integrators/ida.h"
#include "railquake/seismic/motion_processing.h"
#include "railquake/study/section_analysis.h"
#include "railquake/structure/viaduct.h"
#include "railquake/system/assembler.h"

namespace {

using namespace railquake;

using bench::model_line;

// Spectrum II at 800 gal.
const GroundMotion& wave() {
  static const GroundMotion g = scale_to_pga(bench::spectrum_ii_wave(), 8.0);
  return g;
}

void BM_WholeLineSpectrumII(benchmark::State& state) {
  const GroundMotion& g = wave();
  RunSummary r;
  int dofs = 0;
  double t_end = 0.0;
  for (auto _ : state) {
    System sys;
    Viaduct v(sys, model_line(), ViaductOptions{}, &g);
    Assembler a(sys);
    std::vector<double> y(static_cast<std::size_t>(a.size())), yp(y.size());
    a.initial_state(y, yp);
    IdaOptions o;
    o.rtol = 1e-4;
    o.atol = 1e-7;
    o.max_steps = 10000000;
    o.output_interval = 0.01;
    double delay = 0.0;
    for (int i = 0; i < v.num_blocks(); ++i) delay = std::max(delay, v.delay(i));
    o.t_end = t_end = g.duration() + delay;
    r = IdaIntegrator(o).run(a, y, yp, nullptr);
    if (!r.ok()) {
      state.SkipWithError(r.message.c_str());
      return;
    }
    dofs = sys.num_dofs();
    state.SetIterationTime(r.wall_seconds);
  }
  state.counters["dofs"] = dofs;
  state.counters["steps"] = static_cast<double>(r.steps);
  state.counters["jacobian_evaluations"] = static_cast<double>(r.jacobian_evaluations);
  state.counters["nonlinear_failures"] = static_cast<double>(r.nonlinear_failures);
  state.counters["error_test_failures"] = static_cast<double>(r.error_test_failures);
  state.counters["realtime_x"] = t_end / r.wall_seconds;
}
BENCHMARK(BM_WholeLineSpectrumII)->UseManualTime()->Unit(benchmark::kSecond)->Iterations(1);

void BM_SectionStaticsWithTrack(benchmark::State& state) {
  SectionAnalysisOptions o;
  o.seismic_coefficient = 0.6;
  o.track = true;
  SectionReport r;
  for (auto _ : state) {
    r = analyse_section(model_line(), 1700.0, 1800.0, o);
    if (!r.statics.ok()) {
      state.SkipWithError(r.statics.message.c_str());
      return;
    }
    state.SetIterationTime(r.statics.wall_seconds);
  }
  state.counters["dofs"] = r.dofs;
  state.counters["steps"] = static_cast<double>(r.statics.nonlinear_iterations);
  state.counters["jacobian_evaluations"] = static_cast<double>(r.statics.jacobian_evaluations);
  state.counters["nonlinear_failures"] = 0;
  state.counters["error_test_failures"] = 0;
  state.counters["realtime_x"] = 0;
}
BENCHMARK(BM_SectionStaticsWithTrack)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
