// Work-precision and scaling of the integrators on three of the benchmark problems (the
// fourth, the moving-force beam, is bench_work_precision.cpp): every setting is run on the
// same assembled residual, its error measured against a reference run, its cost measured as
// the integrator's own CPU time (RunSummary::cpu_seconds, the calling thread's CPU clock).
//
//   car     one car at 270 km/h on track shaken laterally, 1.5 Hz, 60 mm amplitude (10
//           cycles, 2-cycle cosine ramps, 1 s after): flange contact every half cycle, no
//           derailment; 7.67 s simulated. Channels: the 8 wheels' lateral displacement
//           relative to their rail.
//   block   one rigid-frame block (500 t, kh 0.6, Teq 0.7 s, tri-linear support) under the
//           Kobe JMA NS record at 0.8 g (tests/data/records): it yields (ductility ~3);
//           the whole record as stored, 150 s. Channel: the block's lateral displacement
//           relative to the ground.
//   coupled one coupled sub case of the fragility study (study/coupled_run.h): sub case 11
//           of the model line, 8 cars at 270 km/h, rails following the deck, the L2 spectrum
//           II wave (seed 1) scaled to --pga gal (default 300: flange contacts, no
//           derailment), 10 s of strong motion (5 s either side of the dominance time).
//           Channels: car 1's 8 wheels (lateral displacement relative to the rail, every
//           10 ms), plus per car the maximum over its wheels.
//
// Settings: IDA with rtol 1e-2 .. 1e-6 at max order 1, 2, 3 and 5, error test on
// displacements (the default) or on every component, event location off/on (on: with a BDF
// restart at every root, or without: `_norestart`), KLU or dense LU
// (dense on the car and the block only); Newmark average acceleration at fixed steps, full
// Newton and modified Newton, and HHT-alpha (alpha = -0.05).
//
// Error measures (in mm; the block's in mm of displacement):
//   err_peak   |max over time and channels of |x|  -  the reference's|: what a verdict reads;
//              for the coupled problem the maximum over the 8 cars of each car's error;
//   err_hist   max over the output grid and channels of |x(t) - x_ref(t)|;
//   err_final  max over channels of |x(t_end) - x_ref(t_end)|.
// Reference: IDA at rtol 1e-8 (car, block) or 1e-7 (coupled), max order 2, atol 1e-12 /
// 1e-11; its distance to Newmark at the finest step is written as the row `reference_check`
// (the reference's own uncertainty is below that).
//
// Timing: thread CPU time of the integration alone (the car's statics, the coupled run's
// structure-only precursor and statics are outside), the median of --repeats runs after one
// warm-up run of the same setting (--repeats 1: one run, no warm-up; used for the coupled
// problem, whose runs take seconds to minutes). A failed run is kept as a failure (status
// column), with its counters, and no error.
//
// Scaling (--scaling): the coupled problem with the default IDA settings for 1, 2, 4, 8, 16
// cars, and with the section margin 30, 230, 530, 1030 m (more structure DOFs at 8 cars);
// CPU per simulated second; the exponents by least squares in log-log.
//
// Usage: bench_integrators [--problem car|block|coupled|all] [--repeats N] [--pga GAL]
//                          [--csv PATH] [--scaling PATH] [--quick] [--only TEXT] [--no-check]
//   --only TEXT   only the settings whose "family setting" contains TEXT (reference still run)
//   --no-check    skip the reference check (Newmark at a quarter of the finest step)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "bench_args.h"
#include "bench_model.h"
#include "railquake/contact/wheel_rail_contact.h"
#include "railquake/elements/point_mass.h"
#include "railquake/integrators/ida.h"
#include "railquake/integrators/newmark.h"
#include "railquake/io/record_reader.h"
#include "railquake/seismic/motion_processing.h"
#include "railquake/seismic/time_function.h"
#include "railquake/structure/block_support.h"
#include "railquake/structure/trilinear.h"
#include "railquake/study/coupled_run.h"
#include "railquake/system/constants.h"
#include "railquake/vehicle/car.h"

namespace {

using namespace railquake;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A run's channels on its output grid.
struct Trace {
  std::vector<double> t;
  std::vector<std::vector<double>> x;  // per output, per channel [m]
  std::vector<double> peaks;           // per group (car) the max |x| over time [m]
};

struct Outcome {
  RunSummary summary;
  double cpu = kNaN;  // integration CPU time [s]
  Trace trace;
  int dofs = 0;
  double simulated = 0.0;
};

enum class Method { ida, newmark };
struct Setting {
  std::string name;   // family, e.g. ida_o2_q, ida_o2_q_events, newmark_mod
  std::string value;  // rtol=1e-4 or h=5e-4
  Method method = Method::ida;
  IdaOptions ida;
  NewmarkOptions newmark;
};

double group_peak(const Trace& tr, int first, int count) {
  double p = 0.0;
  for (const auto& row : tr.x)
    for (int k = first; k < first + count && k < static_cast<int>(row.size()); ++k) p = std::max(p, std::abs(row[k]));
  return p;
}

struct Errors {
  double peak = kNaN, hist = kNaN, final_ = kNaN;
};

Errors errors(const Trace& a, const Trace& ref) {
  Errors e;
  if (a.x.empty() || ref.x.empty()) return e;
  e.peak = 0.0;
  for (std::size_t g = 0; g < std::min(a.peaks.size(), ref.peaks.size()); ++g)
    e.peak = std::max(e.peak, std::abs(a.peaks[g] - ref.peaks[g]));
  // The grids are the same output grid (t0 + k dt); match by time.
  e.hist = 0.0;
  std::size_t j = 0;
  for (std::size_t i = 0; i < a.t.size(); ++i) {
    while (j + 1 < ref.t.size() && ref.t[j] < a.t[i] - 1e-7) ++j;
    if (std::abs(ref.t[j] - a.t[i]) > 1e-7) continue;
    for (std::size_t k = 0; k < a.x[i].size(); ++k) e.hist = std::max(e.hist, std::abs(a.x[i][k] - ref.x[j][k]));
  }
  e.final_ = 0.0;
  if (std::abs(a.t.back() - ref.t.back()) < 1e-7)
    for (std::size_t k = 0; k < a.x.back().size(); ++k)
      e.final_ = std::max(e.final_, std::abs(a.x.back()[k] - ref.x.back()[k]));
  else
    e.final_ = kNaN;
  return e;
}

// Records channel values on the output grid.
class ChannelRecorder final : public Observer {
 public:
  using Read = std::function<void(double, std::span<const double>, std::span<const double>, std::vector<double>&)>;
  explicit ChannelRecorder(Read read) : read_(std::move(read)) {}
  bool on_output(double t, std::span<const double> y, std::span<const double> yp) override {
    trace.t.push_back(t);
    trace.x.emplace_back();
    read_(t, y, yp, trace.x.back());
    return true;
  }
  Trace trace;

 private:
  Read read_;
};

RunSummary integrate(const Setting& s, Assembler& a, std::vector<double>& y, std::vector<double>& yp, double t0,
                     double t1, double dt_out, Observer* obs) {
  if (s.method == Method::ida) {
    IdaOptions o = s.ida;
    o.t_start = t0;
    o.t_end = t1;
    o.output_interval = dt_out;
    return IdaIntegrator(o).run(a, y, yp, obs);
  }
  NewmarkOptions o = s.newmark;
  o.t_start = t0;
  o.t_end = t1;
  o.output_interval = dt_out;
  return NewmarkIntegrator(o).run(a, y, yp, obs);
}

// Integrates [0, out.simulated] with outputs every 2 ms into `out`: summary, CPU time, the
// recorded channels and their peak.
void run_recorded(const Setting& s, Assembler& a, std::vector<double>& y, std::vector<double>& yp,
                  ChannelRecorder& rec, int channels, Outcome& out) {
  out.summary = integrate(s, a, y, yp, 0.0, out.simulated, 2e-3, &rec);
  out.cpu = out.summary.cpu_seconds;
  out.trace = std::move(rec.trace);
  out.trace.peaks = {group_peak(out.trace, 0, channels)};
}

// --- problem: one car on the shaken track ---------------------------------------------
Outcome run_car(const Setting& s) {
  const double f = 1.5, cycles = 10.0;
  PrescribedRailsSpec spec;
  spec.lateral = make_ramped_harmonic(0.060, f, cycles, 2.0);
  System sys;
  VehicleParameters vehicle;
  const TrainHandles h = build_train(sys, vehicle, TrainSpec{1, 75.0, 1, 0.0}, std::make_shared<PrescribedRails>(spec));
  Assembler a(sys);
  std::vector<double> y(static_cast<std::size_t>(a.size())), yp(y.size());
  a.initial_state(y, yp);
  Outcome out;
  out.dofs = a.num_dofs();
  out.summary = solve_train_static(a, vehicle, h, y, yp);
  if (!out.summary.ok()) return out;
  const auto& wheels = h.cars[0].wheels;
  ChannelRecorder rec([&](double t, std::span<const double> yy, std::span<const double> yyp, std::vector<double>& v) {
    for (const WheelRailContact* w : wheels) v.push_back(w->state(a.local_state(*w, t, yy, yyp)).lateral_displacement);
  });
  out.simulated = cycles / f + 1.0;
  run_recorded(s, a, y, yp, rec, 8, out);
  return out;
}

// --- problem: a yielding block under a record -------------------------------------------
const GroundMotion& kobe() {
  static const GroundMotion g = baseline_correct(scale_to_pga(
      read_record(std::string(RAILQUAKE_SOURCE_DIR) + "/tests/data/records/kobe_jma_1995_ns_rsn1106.AT2"),
      0.8 * kStandardGravity));
  return g;
}

Outcome run_block(const Setting& s) {
  const GroundMotion& g = kobe();
  System sys;
  const DofId yd = sys.add_dof("y");
  BlockSupportParameters p;
  p.mass = 500e3;
  p.yaw_inertia = p.mass * (24.0 * 24.0 + 11.6 * 11.6) / 12.0;
  p.skeleton = skeleton_from_block(p.mass, 0.6, 0.7);
  p.law = SupportLaw::trilinear;
  p.yaw_radius = 0.0;
  sys.add<PointMass>(yd, p.mass);
  const auto ground = make_motion_function(g, MotionQuantity::displacement);
  sys.add<BlockSupport>(yd, -1, p, ground);
  Assembler a(sys);
  std::vector<double> y(static_cast<std::size_t>(a.size())), yp(y.size());
  a.initial_state(y, yp);
  ChannelRecorder rec([&](double t, std::span<const double> yy, std::span<const double>, std::vector<double>& v) {
    v.push_back(yy[static_cast<std::size_t>(a.q_index(yd))] - ground->value(t));
  });
  Outcome out;
  out.dofs = a.num_dofs();
  out.simulated = g.duration();
  run_recorded(s, a, y, yp, rec, 1, out);
  return out;
}

// --- problem: one coupled sub case ------------------------------------------------------

double g_pga_gal = 300.0;

const GroundMotion& spectrum_ii() {
  static const GroundMotion g = scale_to_pga(bench::spectrum_ii_wave(), g_pga_gal / 100.0);
  return g;
}

struct CoupledShape {
  int cars = 8;
  double margin = 30.0;
};

Outcome run_coupled_setting(const Setting& s, CoupledShape shape = {}) {
  CoupledCase c = bench::sub_case_11(spectrum_ii());
  c.series_car = 0;
  c.series_interval = 0.01;
  CoupledRunOptions o;
  o.cars = shape.cars;
  o.section_margin = shape.margin;
  o.lead_time = 5.0;
  o.tail_time = 5.0;
  o.newmark_after_ida_failure = false;
  if (s.method == Method::ida) {
    o.integrator = CoupledIntegrator::ida;
    const double keep_max_steps = o.ida.max_steps;
    o.ida = s.ida;
    o.ida.max_steps = std::max<long>(static_cast<long>(keep_max_steps), s.ida.max_steps);
    o.ida.output_interval = 0.01;
  } else {
    o.integrator = CoupledIntegrator::newmark;
    o.newmark = s.newmark;
    o.newmark.output_interval = 0.01;
  }
  Outcome out;
  const CoupledRunResult r = run_coupled(c, o);
  out.summary = r.summary;
  out.dofs = r.dofs;
  out.simulated = r.t_end - r.t_start;
  if (!r.summary.ok()) return out;
  out.cpu = r.summary.cpu_seconds;
  for (const SeriesSample& smp : r.series) {
    out.trace.t.push_back(smp.t);
    out.trace.x.push_back(smp.wheel_lateral);
  }
  for (const CarVerdict& v : r.cars) out.trace.peaks.push_back(v.max_lateral_displacement);
  return out;
}

// --- settings ---------------------------------------------------------------------------
std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.0e", v);
  return b;
}

Setting ida_setting(double rtol, int order, bool q_only, bool events, LinearSolverKind ls, double atol_scale) {
  Setting s;
  s.method = Method::ida;
  s.ida.rtol = rtol;
  s.ida.atol = atol_scale * rtol;
  s.ida.max_order = order;
  s.ida.error_test = q_only ? ErrorTestScope::displacements_only : ErrorTestScope::all;
  s.ida.event_location = events;
  s.ida.linear_solver = ls;
  s.ida.max_steps = 3'000'000;
  s.name = "ida_o" + std::to_string(order) + (q_only ? "_q" : "_all") + (events ? "_events" : "") +
           (ls == LinearSolverKind::dense ? "_dense" : "");
  s.value = "rtol=" + fmt(rtol);
  return s;
}

Setting newmark_setting(double h, bool modified, double alpha) {
  Setting s;
  s.method = Method::newmark;
  s.newmark.step = h;
  s.newmark.modified_newton = modified;
  s.newmark.hht_alpha = alpha;
  s.newmark.max_halvings = 6;
  s.name = std::string(alpha != 0.0 ? "hht" : "newmark") + (modified ? "_mod" : "_full");
  char b[32];
  std::snprintf(b, sizeof b, "h=%.3g", h);
  s.value = b;
  return s;
}

struct Problem {
  std::string name;
  std::function<Outcome(const Setting&)> run;
  double atol_scale;           // atol = atol_scale * rtol [m]
  double ref_rtol, ref_atol;
  std::vector<double> steps;   // Newmark
  bool dense;                  // dense LU feasible
  bool events;                 // has root functions
};

std::vector<Setting> settings_for(const Problem& p, bool quick) {
  std::vector<Setting> out;
  const std::vector<double> rtols = {1e-2, 3e-3, 1e-3, 3e-4, 1e-4, 3e-5, 1e-5, 1e-6};
  // --quick (the coupled problem): order 2 over rtol 1e-2 .. 3e-5, the other orders at 1e-3, 1e-4.
  const std::vector<double> o2 = quick ? std::vector<double>{1e-2, 3e-3, 1e-3, 3e-4, 1e-4, 3e-5} : rtols;
  for (double r : o2) out.push_back(ida_setting(r, 2, true, false, LinearSolverKind::klu, p.atol_scale));
  for (int order : {1, 3, 5})
    for (double r : quick ? std::vector<double>{1e-3, 1e-4} : rtols)
      out.push_back(ida_setting(r, order, true, false, LinearSolverKind::klu, p.atol_scale));
  for (double r : {1e-3, 1e-4, 1e-5})
    out.push_back(ida_setting(r, 2, false, false, LinearSolverKind::klu, p.atol_scale));
  if (p.events)
    for (bool restart : {true, false})
      for (double r : {1e-3, 1e-4}) {
        Setting e = ida_setting(r, 2, true, true, LinearSolverKind::klu, p.atol_scale);
        e.ida.restart_at_events = restart;
        if (!restart) e.name += "_norestart";
        out.push_back(e);
      }
  // IDA as it was before the fresh Jacobian after coupling changes (issue 16): the old
  // coupling's Jacobian kept until Newton fails on it.
  for (double r : {1e-3, 1e-4}) {
    Setting e = ida_setting(r, 2, true, false, LinearSolverKind::klu, p.atol_scale);
    e.ida.fresh_jacobian_after_coupling_change = false;
    e.name += "_stalejac";
    out.push_back(e);
  }
  if (p.dense)
    for (double r : {1e-3, 1e-4, 1e-5}) out.push_back(ida_setting(r, 2, true, false, LinearSolverKind::dense, p.atol_scale));
  for (double h : p.steps) out.push_back(newmark_setting(h, true, 0.0));
  for (double h : p.steps) out.push_back(newmark_setting(h, false, 0.0));
  for (double h : p.steps) out.push_back(newmark_setting(h, true, -0.05));
  return out;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

void header(std::ostream& os) {
  os << "problem,method,setting,dofs,simulated_s,cpu_s,cpu_per_sim_s,realtime_x,runs,err_peak_mm,err_hist_mm,"
        "err_final_mm,peak_mm,steps,res_evals,jac_evals,lin_setups,forced_setups,nl_iters,nl_fails,step_solve_fails,"
        "err_test_fails,root_stops,restarts,pattern_rebuilds,coupling_changes,step_halvings,status\n";
}

void row(std::ostream& os, const std::string& problem, const Setting& s, const Outcome& o, int runs, const Errors& e) {
  const RunSummary& m = o.summary;
  auto num = [](double v) {
    if (!std::isfinite(v)) return std::string("nan");
    char b[32];
    std::snprintf(b, sizeof b, "%.6g", v);
    return std::string(b);
  };
  std::string status = m.ok() ? "ok" : std::string("failed: ") + to_string(m.reason) + " " + m.message;
  std::replace(status.begin(), status.end(), ',', ';');
  std::replace(status.begin(), status.end(), '\n', ' ');
  const double peak = o.trace.peaks.empty() ? kNaN : *std::max_element(o.trace.peaks.begin(), o.trace.peaks.end());
  os << problem << ',' << s.name << ',' << s.value << ',' << o.dofs << ',' << num(o.simulated) << ',' << num(o.cpu)
     << ',' << num(o.cpu / o.simulated) << ',' << num(o.simulated / o.cpu) << ',' << runs << ',' << num(1e3 * e.peak)
     << ',' << num(1e3 * e.hist) << ',' << num(1e3 * e.final_) << ',' << num(1e3 * peak) << ',' << m.steps << ','
     << m.residual_evaluations << ',' << m.jacobian_evaluations << ',' << m.linear_setups << ',' << m.forced_setups << ','
     << m.nonlinear_iterations << ',' << m.nonlinear_failures << ',' << m.step_solve_failures << ','
     << m.error_test_failures << ',' << m.root_stops << ',' << m.restarts << ',' << m.pattern_rebuilds << ','
     << m.coupling_changes << ',' << m.step_halvings << ',' << status << '\n';
  os.flush();
}

Outcome timed(const Problem& p, const Setting& s, int repeats, int& runs) {
  if (repeats <= 1) {
    runs = 1;
    return p.run(s);
  }
  Outcome first = p.run(s);  // warm-up (and the trace)
  if (!first.summary.ok()) {
    runs = 1;
    return first;
  }
  std::vector<double> cpu;
  for (int k = 0; k < repeats; ++k) cpu.push_back(p.run(s).cpu);
  first.cpu = median(cpu);
  runs = repeats;
  return first;
}

std::string g_only;        // --only: settings whose "name setting" contains this
bool g_check = true;       // --no-check: skip the reference check

void work_precision(const Problem& p, int repeats, bool quick, std::ostream& csv) {
  Setting ref = ida_setting(p.ref_rtol, 2, true, false, LinearSolverKind::klu, 1.0);
  ref.ida.atol = p.ref_atol;
  ref.name = "reference";
  std::cerr << p.name << ": reference (" << ref.value << ")\n";
  const Outcome r = p.run(ref);
  if (!r.summary.ok()) {
    std::cerr << p.name << ": the reference failed: " << r.summary.report();
    row(csv, p.name, ref, r, 1, Errors{});
    return;
  }
  row(csv, p.name, ref, r, 1, errors(r.trace, r.trace));
  // Newmark at the finest step against the reference: the reference's own check.
  if (g_check) {
    Setting chk = newmark_setting(p.steps.back() / 4.0, false, 0.0);
    chk.name = "reference_check";
    const Outcome c = p.run(chk);
    row(csv, p.name, chk, c, 1, c.summary.ok() ? errors(c.trace, r.trace) : Errors{});
  }
  for (const Setting& s : settings_for(p, quick)) {
    if (!g_only.empty() && (s.name + " " + s.value).find(g_only) == std::string::npos) continue;
    int runs = 0;
    const Outcome o = timed(p, s, repeats, runs);
    const Errors e = o.summary.ok() ? errors(o.trace, r.trace) : Errors{};
    std::cerr << p.name << " " << s.name << " " << s.value << ": cpu " << o.cpu << " s, err_peak " << 1e3 * e.peak
              << " mm, " << (o.summary.ok() ? "ok" : o.summary.message) << "\n";
    row(csv, p.name, s, o, runs, e);
  }
}

double slope(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double lx = std::log(x[i]), ly = std::log(y[i]);
    sx += lx; sy += ly; sxx += lx * lx; sxy += lx * ly;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

void scaling(std::ostream& os) {
  os << "sweep,cars,margin_m,dofs,simulated_s,cpu_s,cpu_per_sim_s,steps,jac_evals,pattern_rebuilds,status\n";
  Setting s = ida_setting(1e-4, 2, true, false, LinearSolverKind::klu, 1e-3);
  const IdaOptions defaults = CoupledRunOptions().ida;
  s.ida = defaults;
  s.name = "default";
  auto one = [&](const std::string& sweep, CoupledShape shape, std::vector<double>& xs, std::vector<double>& ys, double x) {
    const Outcome o = run_coupled_setting(s, shape);
    os << sweep << ',' << shape.cars << ',' << shape.margin << ',' << o.dofs << ',' << o.simulated << ',' << o.cpu << ','
       << o.cpu / o.simulated << ',' << o.summary.steps << ',' << o.summary.jacobian_evaluations << ','
       << o.summary.pattern_rebuilds << ',' << (o.summary.ok() ? "ok" : "failed") << '\n';
    os.flush();
    std::cerr << sweep << " cars " << shape.cars << " margin " << shape.margin << ": dofs " << o.dofs << ", cpu/sim "
              << o.cpu / o.simulated << "\n";
    if (o.summary.ok()) {
      xs.push_back(x);
      ys.push_back(o.cpu / o.simulated);
    }
    return o.dofs;
  };
  std::vector<double> xc, yc, xd, yd;
  for (int cars : {1, 2, 4, 8, 16}) one("cars", {cars, 30.0}, xc, yc, cars);
  for (double m : {30.0, 230.0, 530.0, 1030.0}) {
    std::vector<double> dummy_x, dummy_y;
    const int dofs = one("margin", {8, m}, dummy_x, dummy_y, 0.0);
    if (!dummy_y.empty()) {
      xd.push_back(dofs);
      yd.push_back(dummy_y[0]);
    }
  }
  if (xc.size() >= 2) os << "# exponent cpu_per_sim_s ~ cars^" << slope(xc, yc) << "\n";
  if (xd.size() >= 2) os << "# exponent cpu_per_sim_s ~ dofs^" << slope(xd, yd) << " (8 cars, section margin varied)\n";
}

}  // namespace

int main(int argc, char** argv) {
  std::string problem = "all", csv_path = "benchmarks/results/integrators.csv", scaling_path;
  int repeats = 3;
  bool quick = false;
  bench::Args args("bench_integrators", argc, argv);
  while (args.next()) {
    const std::string& a = args.option();
    if (a == "--problem") {
      problem = args.value();
      if (problem != "all" && problem != "car" && problem != "block" && problem != "coupled")
        args.fail(problem + ": expected car, block, coupled or all");
    } else if (a == "--repeats") {
      repeats = static_cast<int>(args.whole(1, 1000));
    }
    else if (a == "--pga") g_pga_gal = args.number(1.0);
    else if (a == "--csv") csv_path = args.value();
    else if (a == "--scaling") scaling_path = args.value();
    else if (a == "--quick") quick = true;
    else if (a == "--only") g_only = args.value();
    else if (a == "--no-check") g_check = false;
    else {
      std::cerr << "usage: bench_integrators [--problem car|block|coupled|all] [--repeats N] [--pga GAL] [--csv PATH]"
                   " [--scaling PATH] [--quick] [--only TEXT] [--no-check]\n";
      return 2;
    }
  }
  if (!scaling_path.empty()) {
    std::ofstream os(scaling_path);
    scaling(os);
    return 0;
  }
  std::ofstream csv(csv_path);
  if (!csv) {
    std::cerr << "bench_integrators: cannot write " << csv_path << "\n";
    return 2;
  }
  header(csv);
  const std::vector<Problem> problems = {
      {"car", run_car, 1e-3, 1e-8, 1e-11, {2e-3, 1e-3, 5e-4, 2.5e-4, 1.25e-4}, true, true},
      {"block", run_block, 1e-3, 1e-9, 1e-12, {2e-3, 1e-3, 5e-4, 2.5e-4, 1.25e-4}, true, true},
      {"coupled", [](const Setting& s) { return run_coupled_setting(s); }, 1e-3, 1e-7, 1e-11,
       {1e-3, 5e-4, 2.5e-4, 1.25e-4}, false, true},
  };
  for (const Problem& p : problems) {
    if (problem != "all" && problem != p.name) continue;
    work_precision(p, p.name == "coupled" ? 1 : repeats, quick || p.name == "coupled", csv);
  }
  return 0;
}
