// Ground-motion processing costs: the response spectrum, the baseline correction, the
// band-pass filter, and the spectrum-compatible synthesis of the two L2 targets.
//
// Protocol
//   Inputs    chinohills_2008_rsn8883_360.AT2 (16396 samples at 0.005 s, tests/data, a copy of shared/data) for the
//             spectrum, baseline and filter; models/motions/l2_spectrum_{I,II}_g2.yaml for
//             the synthesis (seed 1; 16384 and 4096 samples at 0.01 s).
//   Spectrum  111 log-spaced periods 0.01-10 s, 5 % damping: the exact default (40 points
//             per period, Hermite peak) and PEER's procedure (10 points, peak at the points).
//   Timing    Google Benchmark's CPU time per call; repetitions as given on the command line
//             (benchmarks/run-all: 3, quote the minimum). The synthesis is deterministic:
//             every repetition does the same iterations (the counter says how many).
//   Counters  periods, samples; for the synthesis: iterations, max_deviation (in the band
//             0.1-5 s at the 200 control periods), within_tolerance (1/0).
#include <benchmark/benchmark.h>

#include <string>

#include "railquake/io/record_reader.h"
#include "railquake/io/synthesis_file.h"
#include "railquake/seismic/motion_processing.h"
#include "railquake/seismic/response_spectrum.h"
#include "railquake/seismic/synthesis.h"

namespace {

using namespace railquake;

// Google Benchmark's CSV needs the same counters in every row: all start at 0.
void counters(benchmark::State& state, double periods, double samples, double iterations = 0.0,
              double max_deviation = 0.0, double within_tolerance = 0.0) {
  state.counters["periods"] = periods;
  state.counters["samples"] = samples;
  state.counters["iterations"] = iterations;
  state.counters["max_deviation"] = max_deviation;
  state.counters["within_tolerance"] = within_tolerance;
}

const GroundMotion& record() {
  static const GroundMotion g = read_record(std::string(RAILQUAKE_SOURCE_DIR) +
                                            "/tests/data/records/chinohills_2008_rsn8883_360.AT2");
  return g;
}

void spectrum(benchmark::State& state, bool peer) {
  const GroundMotion& g = record();
  const std::vector<double> periods = log_spaced_periods(0.01, 10.0, 111);
  const SpectrumOptions o = peer ? peer_spectrum_options(0.05) : SpectrumOptions{};
  for (auto _ : state) benchmark::DoNotOptimize(response_spectrum(g, periods, o));
  counters(state, static_cast<double>(periods.size()), static_cast<double>(g.size()));
}
void BM_SpectrumExact(benchmark::State& s) { spectrum(s, false); }
void BM_SpectrumPeerProcedure(benchmark::State& s) { spectrum(s, true); }
BENCHMARK(BM_SpectrumExact)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SpectrumPeerProcedure)->Unit(benchmark::kMillisecond);

void BM_BaselineDegree6(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(baseline_correct(record()));
  counters(state, 0.0, static_cast<double>(record().size()));
}
BENCHMARK(BM_BaselineDegree6)->Unit(benchmark::kMillisecond);

void BM_BandPass01To25Hz(benchmark::State& state) {
  BandPassOptions o;
  o.low_hz = 0.1;
  o.high_hz = 25.0;
  for (auto _ : state) benchmark::DoNotOptimize(band_pass(record(), o));
  counters(state, 0.0, static_cast<double>(record().size()));
}
BENCHMARK(BM_BandPass01To25Hz)->Unit(benchmark::kMillisecond);

void synthesis(benchmark::State& state, const char* target) {
  SynthesisFile f = load_synthesis_file(std::string(RAILQUAKE_SOURCE_DIR) + "/models/motions/" + target);
  f.options.seed = 1;
  SynthesisResult r;
  for (auto _ : state) r = synthesise(f.target, f.options);
  counters(state, static_cast<double>(f.options.control_points), static_cast<double>(r.motion.size()),
           r.iterations, r.max_deviation, r.converged ? 1.0 : 0.0);
}
void BM_SynthesisSpectrumII(benchmark::State& s) { synthesis(s, "l2_spectrum_II_g2.yaml"); }
void BM_SynthesisSpectrumI(benchmark::State& s) { synthesis(s, "l2_spectrum_I_g2.yaml"); }
BENCHMARK(BM_SynthesisSpectrumII)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_SynthesisSpectrumI)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
