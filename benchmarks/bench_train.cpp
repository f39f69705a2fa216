// An 8-car train (248 DOF + 64 yaw-damper strokes) at 270 km/h on track shaken laterally
// (1.5 Hz, 40 mm, 10 s: flange contact every half cycle, no derailment), from its static
// equilibrium. Wall time per simulated second for IDA (rtol 1e-4, 1e-6; event location on
// and off) and Newmark (h = 1e-3 and 1e-4 s, modified Newton), with the solver counters and
// the maximum wheel lateral displacement over the train (the quantity the studies use), so
// that accuracy can be compared at the same time as cost.
// Protocol: one iteration per case (each is seconds long; Google Benchmark's repetitions
// can be added with --benchmark_repetitions); a failed run is reported as an error, never
// dropped. Release build: benchmarks/run-all, or
//   build/bench/benchmarks/bench_train --benchmark_out=benchmarks/results/train.csv --benchmark_out_format=csv
#include <benchmark/benchmark.h>

#include <memory>

#include "bench_support.h"
#include "railquake/vehicle/derailment_monitor.h"
#include "railquake/integrators/ida.h"
#include "railquake/integrators/newmark.h"
#include "railquake/integrators/static_equilibrium.h"
#include "railquake/vehicle/car.h"

namespace railquake::bench {
namespace {

constexpr double kDuration = 10.0;

struct Train {
  System system;
  VehicleParameters vehicle;
  TrainHandles handles;
  std::unique_ptr<Assembler> assembler;
  std::vector<double> y, yp;
  Train() {
    PrescribedRailsSpec rails;
    rails.lateral = make_ramped_harmonic(0.040, 1.5, 15.0, 1.0);  // from rest, 10 s
    handles = build_train(system, vehicle, TrainSpec{8, 75.0, 1, 0.0},
                          std::make_shared<PrescribedRails>(rails));
    assembler = std::make_unique<Assembler>(system);
    y.assign(static_cast<std::size_t>(assembler->size()), 0.0);
    yp = y;
    assembler->initial_state(y, yp);
    static_ok = solve_train_static(*assembler, vehicle, handles, y, yp).ok();
  }
  bool static_ok = false;
  DerailmentMonitor monitor() {
    return DerailmentMonitor(*assembler, monitored_wheels(handles), monitored_cars(handles, vehicle));
  }
};

template <class Integrator, class Options>
void run_case(benchmark::State& state, Options o) {
  o.t_end = kDuration;
  o.output_interval = 0.01;
  RunSummary s;
  double lateral = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    Train t;
    if (!t.static_ok) {
      state.SkipWithError("the static equilibrium failed");
      return;
    }
    DerailmentMonitor m = t.monitor();
    state.ResumeTiming();
    s = Integrator(o).run(*t.assembler, t.y, t.yp, &m);
    for (const auto& w : m.wheel_maxima()) lateral = std::max(lateral, w.lateral_displacement);
  }
  if (report_failure(state, s)) return;
  set_solver_counters(state, s);
  state.counters["wall_per_sim_s"] = s.wall_seconds / kDuration;
  state.counters["max_lateral_mm"] = 1e3 * lateral;
}

void BM_Ida(benchmark::State& state) {
  IdaOptions o;
  o.rtol = state.range(0) == 4 ? 1e-4 : 1e-6;
  o.atol = o.rtol * 1e-3;
  o.event_location = state.range(1) != 0;
  run_case<IdaIntegrator>(state, o);
}
BENCHMARK(BM_Ida)->ArgsProduct({{4, 6}, {1, 0}})->ArgNames({"rtol_exp", "events"})
    ->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

void BM_Newmark(benchmark::State& state) {
  NewmarkOptions o;
  o.step = state.range(0) == 3 ? 1e-3 : 1e-4;
  o.force_tolerance = 1e-2;  // N, on forces of 1e4-1e5 N
  o.modified_newton = true;
  o.max_halvings = 8;
  run_case<NewmarkIntegrator>(state, o);
}
BENCHMARK(BM_Newmark)->Arg(3)->Arg(4)->ArgName("step_exp")->Iterations(1)
    ->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace
}  // namespace railquake::bench

BENCHMARK_MAIN();
