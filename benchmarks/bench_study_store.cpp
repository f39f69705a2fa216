// The overhead of the study store per case (study/fragility_store.h; the shared part in study/case_store.h): committing one finished
// case (8 units, 11 coupled runs: the model line's average sub case at 15 PGA levels) to a
// store on disk in WAL mode with synchronous=FULL (an fsync per commit), marking it running
// first as the engine does, and reading it back (the composition's find). Compare with a
// case's own cost: about 100 s of coupled runs on this machine (README "The fragility study").
//
// Protocol: the store in the build directory's disk (not tmpfs when /tmp is one: the fsync
// is the point); each iteration a new key (a growing store, as in a study); Release.
//   build/bench/benchmarks/bench_study_store
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include "railquake/study/fragility_store.h"

namespace railquake {
namespace {

StoredCase typical_case(int k) {
  StoredCase c;
  c.key = "II/" + std::to_string(k);
  c.motion = "II";
  c.sub_case = k;
  c.input_hash = hash_hex(static_cast<std::uint64_t>(k) * 0x9e3779b97f4a7c15ULL);
  c.code_version = railquake_code_identity();
  c.status = CaseStatus::done;
  c.worker = "thread 0";
  c.wall_seconds = 101.0;
  for (int u = 0; u < 8; ++u) {
    UnitLimit l;
    l.unit = 8 * k + u;
    l.x_centre = 212.5 + 25.0 * l.unit;
    l.pga_derailment = 6.0 + u;
    l.pga_deviation = u % 2 ? kNoLimit : 14.0;
    l.safe_derailment = 5.0 + u;
    l.mode = DerailmentMode::lower_centre_rolling;
    l.max_surface_force = 4.2e5;
    c.result.units.push_back(l);
  }
  for (int r = 0; r < 11; ++r) {
    SearchRun run;
    run.pga = 1.0 + r;
    run.steps = 19594;
    run.wall_seconds = 8.1;
    run.integrator = "ida";
    run.derailed = r % 8;
    c.result.runs.push_back(run);
  }
  return c;
}

std::filesystem::path store_path() {
  return std::filesystem::current_path() / "bench_study_store.sqlite";
}

void StoreCommitCase(benchmark::State& state) {
  const auto path = store_path();
  for (const char* ext : {"", "-wal", "-shm"}) std::filesystem::remove(path.string() + ext);
  StudyStore store(path.string());
  int k = 0;
  for (auto _ : state) {
    const StoredCase c = typical_case(k++);
    store.mark_running(c);
    store.commit(c);
  }
  state.counters["cases"] = k;
}
BENCHMARK(StoreCommitCase)->Unit(benchmark::kMillisecond)->Iterations(200);

void StoreFindCase(benchmark::State& state) {
  const auto path = store_path();
  for (const char* ext : {"", "-wal", "-shm"}) std::filesystem::remove(path.string() + ext);
  StudyStore store(path.string());
  for (int k = 0; k < 64; ++k) store.commit(typical_case(k));
  int k = 0;
  for (auto _ : state) {
    auto c = store.find("II/" + std::to_string(k++ % 64));
    benchmark::DoNotOptimize(c);
  }
}
BENCHMARK(StoreFindCase)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace railquake

BENCHMARK_MAIN();
