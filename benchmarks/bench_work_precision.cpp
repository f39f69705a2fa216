// Work-precision: IDA vs Newmark on Fryba's moving-force problem.
//
// Protocol
//   Problem    a simply supported Euler-Bernoulli beam crossed by a constant force P at
//              constant speed c, from rest, the force entering at x = 0 at t = 0 (Fryba,
//              Vibration of Solids and Structures under Moving Loads, 3rd ed., sec. 1.3):
//              the JIS 60 rail section (EI = 6.3654e6 N m^2, mu = 60.8 kg/m), undamped, span
//              L = 25 m in 40 elements of 0.625 m, P = 56.4 kN, speed parameter
//              a = omega / omega_1 = 0.5 (omega = pi c / L, omega_1 = (pi / L)^2 sqrt(EI/mu):
//              f_1 = 0.813 Hz, c = 20.3 m/s), simulated over the whole crossing
//              0 <= t <= L / c, which for a = 0.5 equals T_1 = 2 pi / omega_1 = 1.229 s.
//              The moving force's window spans the whole beam (window_elements = 41): with
//              the default re-anchoring a step may not advance the load by a whole element,
//              which Newmark's coarse fixed steps do (README.md, "problems found"); the rows
//              newmark_window3 keep that failure on record (3-element window, 1 run each).
//   Reference  Fryba's series for the undamped beam (eq. 1.30 with omega_b = 0), midspan:
//                w(L/2, t) = v0 sum_j [sin(j omega t) - (a / j) sin(j^2 omega_1 t)]
//                            sin(j pi / 2) / (j^2 (j^2 - a^2)),  v0 = 2 P L^3 / (pi^4 EI),
//              400 terms (terms fall as j^-4: truncation below 1e-9 v0).
//   Error      error = max over output times of |w_num - w_ref| / max |w_ref| (denominator:
//              max over the T_1/640 grid, the same for every run), at the midspan node
//              (node 20, the exact location). Output times: IDA every T_1/640, interpolated
//              by IDA (IDAGetDky); Newmark at every step (output interval = step, no
//              interpolation). err_grid20: the same measure on the grid k T_1/20 that both
//              methods hit exactly. err_vs_fe: the same measure against the converged
//              40-element FE solution instead of Fryba (IDA, BDF max order 2, displacement
//              error test, rtol 1e-10, run once outside the timings: row fe_reference), i.e.
//              the time-integration error alone, free of the spatial error.
//   FE floor   error of the time-converged FE solution against Fryba, i.e. the spatial
//              discretisation error: fe_reference (40 elements, rtol 1e-10) and fe_floor
//              rows (IDA as for fe_reference at rtol 1e-9, 20 / 40 / 80 elements over the same
//              span, one timed run each). An error near this floor says nothing more about
//              the integrator: read err_vs_fe there.
//   Settings   IDA rtol in {1e-3, ..., 1e-8}, atol = 1e-3 rtol v0 (relative above 0.1 % of
//              the peak), KLU, five variants:
//                ida_all_o5 : every component of y in the error test, max order 5 (defaults);
//                ida_q_o5   : displacements_only error test, max order 5;
//                ida_q_o3   : displacements_only error test, max order 3;
//                ida_q_o2   : displacements_only error test, max order 2 (numerics.md's
//                             setting for the train model; the IdaOptions defaults now);
//                ida_q_o1   : displacements_only error test, max order 1 (backward Euler).
//              Newmark average acceleration (beta 1/4, gamma 1/2), full Newton, force
//              tolerance 1e-6 N (library defaults), KLU, fixed step T_1 / k, k = 20 ... 2560.
//   Timing     wall time of the integrator's run() only (RunSummary::wall_seconds; model and
//              reference outside), as manual time; Google Benchmark repetitions (3 unless
//              --benchmark_repetitions says otherwise; fe_floor: 1) with mean / median /
//              stddev / min: quote the minimum. cpu_s: thread CPU time of the same run.
//   Failures   kept as failures: state.SkipWithError(RunSummary reason, flag, message) and
//              a CSV row whose status is "failed: ...".
//   Counters   error, err_grid20, err_vs_fe, cpu_s, steps, res_evals, jac_evals, lin_setups,
//              nl_iters, nl_fails, err_test_fails, pattern_rebuilds.
//   CSV        --csv=PATH (or environment RAILQUAKE_WORK_PRECISION_CSV=PATH) writes one row
//              per setting: method, setting, elements, error, err_grid20, err_vs_fe, wall_s
//              and cpu_s (minimum over all timed runs of the setting), steps, residual
//              evals, Jacobian evals, linear setups, nonlinear iterations, nonlinear
//              (convergence) failures, error test failures, status.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "railquake/base/cpu_time.h"
#include "railquake/integrators/sundials_library.h"
#include "bench_support.h"
#include "railquake/integrators/ida.h"
#include "railquake/integrators/newmark.h"

namespace railquake::bench {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kSpeedParameter = 0.5;
constexpr int kElements = 40;
constexpr double kSpan = kElements * kElementLength;  // 25 m
constexpr int kIdaOutputs = 640;     // IDA output grid T1/640
constexpr int kCommonOutputs = 20;   // grid every run hits exactly
constexpr int kFinestGrid = 2560;    // every output time is a multiple of T1/2560
constexpr int kSeriesTerms = 400;
constexpr double kReferenceRtol = 1e-10;

struct Fryba {
  double L, EI, mu, P, a;
  double omega1() const { return (kPi / L) * (kPi / L) * std::sqrt(EI / mu); }
  double omega() const { return a * omega1(); }
  double speed() const { return omega() * L / kPi; }
  double v0() const { return 2.0 * P * L * L * L / (std::pow(kPi, 4) * EI); }
  double crossing_time() const { return L / speed(); }  // = T_1 for a = 0.5
  // Midspan deflection (Fryba eq. 1.30, undamped), valid for 0 <= t <= L / c.
  double midspan(double t) const {
    double s = 0.0;
    for (int j = 1; j <= kSeriesTerms; j += 2) {  // even j vanish at midspan
      const double sj = (j % 4 == 1) ? 1.0 : -1.0;  // sin(j pi / 2)
      const double jj = static_cast<double>(j) * j;
      s += (std::sin(j * omega() * t) - (a / j) * std::sin(jj * omega1() * t)) * sj /
           (jj * (jj - a * a));
    }
    return v0() * s;
  }
};

const Fryba& problem() {
  static const Fryba f{kSpan, kRailEI, kRailMassPerLength, kWheelLoad, kSpeedParameter};
  return f;
}

// Denominator of every error: max |w_ref| on the T1/640 grid.
double reference_peak() {
  static const double peak = [] {
    const Fryba& f = problem();
    double m = 0.0;
    for (int k = 0; k <= kIdaOutputs; ++k)
      m = std::max(m, std::abs(f.midspan(k * f.crossing_time() / kIdaOutputs)));
    return m;
  }();
  return peak;
}

enum class Method { ida_all_o5, ida_q_o5, ida_q_o3, ida_q_o2, ida_q_o1, newmark };
const char* method_name(Method m) {
  switch (m) {
    case Method::ida_all_o5: return "ida_all_o5";
    case Method::ida_q_o5: return "ida_q_o5";
    case Method::ida_q_o3: return "ida_q_o3";
    case Method::ida_q_o2: return "ida_q_o2";
    case Method::ida_q_o1: return "ida_q_o1";
    case Method::newmark: return "newmark";
  }
  return "?";
}

struct Model {
  std::unique_ptr<RailModel> rail;
  Assembler::Index midspan = 0;
};
// window 0: the whole beam (elements + 1).
Model make_model(int elements, int window = 0) {
  const Fryba& f = problem();
  Model m;
  m.rail = make_rail(elements, 0.0, false, f.P, 0.0, f.speed(), window > 0 ? window : elements + 1,
                     f.EI, f.mu, kSpan / elements);
  m.midspan = m.rail->assembler->q_index(m.rail->line->deflection_dof(elements / 2));
  return m;
}

// One run of a method. value: rtol for IDA, steps per T1 for Newmark.
RunSummary run_once(Method method, double value, Model& m, Recorder& rec, int ida_outputs) {
  const Fryba& f = problem();
  const double T = f.crossing_time();
  Assembler& a = *m.rail->assembler;
  std::vector<double> y(static_cast<std::size_t>(a.size())), yp(y.size());
  a.initial_state(y, yp);
  rec.clear();
  if (method == Method::newmark) {
    NewmarkOptions o;
    o.t_end = T;
    o.step = T / value;
    o.output_interval = o.step;
    return NewmarkIntegrator(o).run(a, y, yp, &rec);
  }
  IdaOptions o;
  o.t_end = T;
  o.output_interval = T / ida_outputs;
  o.rtol = value;
  o.atol = 1e-3 * value * f.v0();
  o.error_test = method == Method::ida_all_o5 ? ErrorTestScope::all
                                              : ErrorTestScope::displacements_only;
  o.max_order = method == Method::ida_q_o1 ? 1 : method == Method::ida_q_o2 ? 2 : method == Method::ida_q_o3 ? 3 : 5;
  return IdaIntegrator(o).run(a, y, yp, &rec);
}

struct Errors {
  double vs_fryba = 0.0, grid20 = 0.0, vs_fe = 0.0;
};

// The converged 40-element FE solution on the T1/2560 grid (computed once, untimed).
struct FeReference {
  std::vector<double> w;  // empty if the run failed
  RunSummary summary;
  Errors errors;
};
Errors measure(const Recorder& rec, const std::vector<double>* fe);
const FeReference& fe_reference() {
  static const FeReference ref = [] {
    FeReference r;
    Model m = make_model(kElements);
    Recorder rec({m.midspan});
    r.summary = run_once(Method::ida_q_o2, kReferenceRtol, m, rec, kFinestGrid);
    if (r.summary.ok() && rec.times.size() == kFinestGrid + 1) {
      r.w = rec.values;
      r.errors = measure(rec, nullptr);
    } else {
      std::fprintf(stderr, "bench_work_precision: FE reference failed: %s\n",
                   r.summary.report().c_str());
    }
    return r;
  }();
  return ref;
}

// Errors of a recorded midspan history against Fryba and, when given, against the FE
// reference on the T1/2560 grid.
Errors measure(const Recorder& rec, const std::vector<double>* fe) {
  const Fryba& f = problem();
  const double T = f.crossing_time(), peak = reference_peak();
  Errors e;
  if (!fe || fe->empty()) e.vs_fe = kNaN;
  for (std::size_t k = 0; k < rec.times.size(); ++k) {
    const double t = rec.times[k];
    const double d = std::abs(rec.value(k) - f.midspan(t)) / peak;
    e.vs_fryba = std::max(e.vs_fryba, d);
    const double g = t / T * kCommonOutputs;
    if (std::abs(g - std::round(g)) < 1e-6) e.grid20 = std::max(e.grid20, d);
    if (fe && !fe->empty()) {
      const double i = t / T * kFinestGrid;
      const long idx = std::lround(i);
      if (std::abs(i - static_cast<double>(idx)) < 1e-6 && idx >= 0 && idx <= kFinestGrid)
        e.vs_fe = std::max(e.vs_fe, std::abs(rec.value(k) - (*fe)[idx]) / peak);
      else
        e.vs_fe = kNaN;  // an output off the reference grid (not with these settings)
    }
  }
  return e;
}

struct Row {
  std::string method, setting;
  int elements = 0;
  Errors errors{kNaN, kNaN, kNaN};
  double wall_s = std::numeric_limits<double>::infinity();
  double cpu_s = std::numeric_limits<double>::infinity();
  RunSummary summary;
  std::string status = "not run";
};
std::map<std::string, Row>& rows() {
  static std::map<std::string, Row> r;
  return r;
}
std::vector<std::string>& row_order() {
  static std::vector<std::string> o;
  return o;
}

void run_case(benchmark::State& state, const std::string& key, Method method, double value,
              int elements, bool compare_with_fe, int window) {
  if (compare_with_fe) fe_reference();  // built before the first timed run
  Model m = make_model(elements, window);
  Recorder rec({m.midspan});
  Row& row = rows()[key];
  RunSummary last;
  for (auto _ : state) {
    const double cpu0 = thread_cpu_seconds();
    last = run_once(method, value, m, rec, kIdaOutputs);
    const double cpu = thread_cpu_seconds() - cpu0;
    if (!last.ok()) {
      row.summary = last;
      row.status = "failed: " + std::string(to_string(last.reason)) +
                   (last.solver_flag ? " (flag " + std::to_string(last.solver_flag) + ")" : "") +
                   (last.message.empty() ? "" : " " + last.message);
      report_failure(state, last);
      return;
    }
    state.SetIterationTime(last.wall_seconds);
    row.wall_s = std::min(row.wall_s, last.wall_seconds);
    row.cpu_s = std::min(row.cpu_s, cpu);
  }
  // Errors of the last run (runs are deterministic).
  const Errors e = measure(rec, compare_with_fe ? &fe_reference().w : nullptr);
  row.errors = e;
  row.summary = last;
  row.status = "ok";
  set_solver_counters(state, last);
  state.counters["error"] = e.vs_fryba;
  state.counters["err_grid20"] = e.grid20;
  state.counters["err_vs_fe"] = e.vs_fe;
  state.counters["cpu_s"] = row.cpu_s;
}

std::string format_rtol(double r) {
  char b[32];
  std::snprintf(b, sizeof b, "rtol=%.0e", r);
  return b;
}

void add(const std::string& prefix, Method m, double value, int elements,
         const std::string& setting, bool compare_with_fe, int repetitions, int window = 0) {
  const std::string key = prefix + "/" + setting + "/elements:" + std::to_string(elements);
  Row& r = rows()[key];
  r.method = prefix;
  r.setting = setting;
  r.elements = elements;
  row_order().push_back(key);
  auto* b = benchmark::RegisterBenchmark(key.c_str(), [=](benchmark::State& s) {
    run_case(s, key, m, value, elements, compare_with_fe, window);
  });
  b->UseManualTime()->Unit(benchmark::kMillisecond)->MinTime(0.2);
  if (repetitions > 0) b->Repetitions(repetitions);
  b->ComputeStatistics("min", statistic_min);
}

void register_all() {
  for (Method m : {Method::ida_all_o5, Method::ida_q_o5, Method::ida_q_o3, Method::ida_q_o2, Method::ida_q_o1})
    for (int e = 3; e <= 8; ++e) {
      const double rtol = std::pow(10.0, -e);
      add(method_name(m), m, rtol, kElements, format_rtol(rtol), true, 0);
    }
  for (int k = 20; k <= kFinestGrid; k *= 2)
    add("newmark", Method::newmark, k, kElements, "h=T1/" + std::to_string(k), true, 0);
  // The default 3-element window (re-anchored every 2 elements) with Newmark steps that
  // move the load 2 and exactly 1 element: expected to fail until MovingBeamLoad looks
  // ahead by the step (README.md, problems found). Kept as a record, not as a timing.
  for (int k : {20, 40})
    add("newmark_window3", Method::newmark, k, kElements, "h=T1/" + std::to_string(k), true, 1, 3);
  for (int e : {20, 40, 80})
    add("fe_floor", Method::ida_q_o2, 1e-9, e, format_rtol(1e-9), false, 1);
}

bool write_csv(const std::string& path) {
  std::ofstream out(path);
  if (!out) {
    std::fprintf(stderr, "bench_work_precision: cannot write %s\n", path.c_str());
    return false;
  }
  out.precision(6);
  out << "method,setting,elements,error,err_grid20,err_vs_fe,wall_s,cpu_s,steps,"
         "residual_evals,jacobian_evals,linear_setups,nonlinear_iterations,"
         "nonlinear_failures,error_test_failures,status\n";
  auto line = [&](const std::string& method, const std::string& setting, int elements,
                  const Errors& e, double wall, double cpu, const RunSummary& s,
                  std::string status) {
    std::replace(status.begin(), status.end(), '"', '\'');
    auto num = [](double x) { return std::isfinite(x) ? std::to_string(x) : std::string("nan"); };
    char err[96];
    std::snprintf(err, sizeof err, "%.6g,%.6g,%.6g", e.vs_fryba, e.grid20, e.vs_fe);
    out << method << "," << setting << "," << elements << "," << err << "," << num(wall) << ","
        << num(cpu) << "," << s.steps << "," << s.residual_evaluations << ","
        << s.jacobian_evaluations << "," << s.linear_setups << "," << s.nonlinear_iterations
        << "," << s.nonlinear_failures << "," << s.error_test_failures << ",\"" << status << "\"\n";
  };
  bool any_fe = false;
  for (const auto& key : row_order()) {
    const Row& r = rows()[key];
    if (r.status == "not run") continue;  // filtered out
    any_fe = any_fe || std::isfinite(r.errors.vs_fe);
    line(r.method, r.setting, r.elements, r.errors, r.wall_s, r.cpu_s, r.summary, r.status);
  }
  if (any_fe) {
    const FeReference& ref = fe_reference();
    line("fe_reference", format_rtol(kReferenceRtol), kElements,
         Errors{ref.errors.vs_fryba, ref.errors.grid20, 0.0}, ref.summary.wall_seconds, kNaN,
         ref.summary, ref.w.empty() ? "failed: " + ref.summary.message : "ok");
  }
  return static_cast<bool>(out);
}

}  // namespace
}  // namespace railquake::bench

int main(int argc, char** argv) {
  // Our own flag out first (Google Benchmark rejects flags it does not know); defaults in
  // front, so that the command line overrides them (later flags win).
  std::string csv;
  if (const char* env = std::getenv("RAILQUAKE_WORK_PRECISION_CSV")) csv = env;
  static char reps[] = "--benchmark_repetitions=3";
  std::vector<char*> args{argv[0], reps};
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "--csv=", 6) == 0) csv = argv[i] + 6;
    else args.push_back(argv[i]);
  }
  int n = static_cast<int>(args.size());
  railquake::bench::register_all();
  benchmark::Initialize(&n, args.data());
  if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 1;
  benchmark::AddCustomContext("railquake_sundials", railquake::linked_sundials().label());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  if (!csv.empty()) {
    if (!railquake::bench::write_csv(csv)) return 1;
    std::printf("wrote %s\n", csv.c_str());
  }
  return 0;
}
