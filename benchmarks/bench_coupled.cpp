// One coupled sub-case run of the fragility study (study/coupled_run.h): the 8-car train at
// 270 km/h over sub case 11 of the model line (units 88-95, x 2200-2400 m at the dominance
// time) under the L2 spectrum II wave scaled to 400 gal, with the study's options.
//   Coupled/deck/ida       the study default: rails follow the deck, IDA rtol 1e-4
//   Coupled/deck/newmark   the same residual, average acceleration at h = 2e-4 s
//   Coupled/beam/ida       rail beams on discrete fasteners over the whole section
//   Coupled/deck/ida_short and the beam run cover 2 s (1 s either side of the dominance
//   time), the others 6 s: the rail beams cost too much for the full window here.
//
// Protocol
//   Inputs    models/line_6300.csv; the spectrum II wave (seed 1, synthesised once outside the
//             timed region, baseline-corrected, scaled to 400 gal); dominance time from the
//             wave (seismic/dominance.h).
//   Timing    the wall time of the whole run_coupled (precursor, statics, coupled run) as
//             manual time; one iteration each (run-all: repetitions 1; these are minutes).
//   Counters  dofs, steps, jacobian_evaluations, nonlinear_failures, pattern_rebuilds,
//             max_lateral_mm (over the 8 cars), realtime_x (simulated seconds per wall
//             second of the coupled window).
#include <benchmark/benchmark.h>

#include "bench_model.h"

#include <algorithm>
#include <string>

#include "railquake/seismic/motion_processing.h"

namespace {

using namespace railquake;


// Spectrum II at 400 gal.
const GroundMotion& wave() {
  static const GroundMotion g = scale_to_pga(bench::spectrum_ii_wave(), 4.0);
  return g;
}

void run(benchmark::State& state, RailModel rails, CoupledIntegrator integrator, double half_window) {
  const CoupledCase c = bench::sub_case_11(wave());
  CoupledRunOptions o;
  o.rails = rails;
  o.integrator = integrator;
  o.post_derailment = rails == RailModel::deck;
  o.lead_time = half_window;
  o.tail_time = half_window;
  CoupledRunResult r;
  for (auto _ : state) {
    r = run_coupled(c, o);
    if (!r.summary.ok()) {
      state.SkipWithError(r.summary.message.c_str());
      return;
    }
    state.SetIterationTime(r.wall_seconds);
  }
  double lat = 0.0;
  for (const CarVerdict& v : r.cars) lat = std::max(lat, v.max_lateral_displacement);
  state.counters["dofs"] = r.dofs;
  state.counters["steps"] = static_cast<double>(r.summary.steps);
  state.counters["jacobian_evaluations"] = static_cast<double>(r.summary.jacobian_evaluations);
  state.counters["nonlinear_failures"] = static_cast<double>(r.summary.nonlinear_failures);
  state.counters["pattern_rebuilds"] = static_cast<double>(r.summary.pattern_rebuilds);
  state.counters["max_lateral_mm"] = 1e3 * lat;
  state.counters["realtime_x"] = (r.t_end - r.t_start) / r.wall_seconds;
}

void BM_CoupledDeckIda(benchmark::State& s) { run(s, RailModel::deck, CoupledIntegrator::ida, 3.0); }
void BM_CoupledDeckNewmark(benchmark::State& s) { run(s, RailModel::deck, CoupledIntegrator::newmark, 3.0); }
void BM_CoupledDeckIdaShort(benchmark::State& s) { run(s, RailModel::deck, CoupledIntegrator::ida, 1.0); }
void BM_CoupledBeamIdaShort(benchmark::State& s) { run(s, RailModel::beam, CoupledIntegrator::ida, 1.0); }
BENCHMARK(BM_CoupledDeckIda)->Name("Coupled/deck/ida")->UseManualTime()->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_CoupledDeckNewmark)->Name("Coupled/deck/newmark")->UseManualTime()->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_CoupledDeckIdaShort)->Name("Coupled/deck/ida_short")->UseManualTime()->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_CoupledBeamIdaShort)->Name("Coupled/beam/ida_short")->UseManualTime()->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
