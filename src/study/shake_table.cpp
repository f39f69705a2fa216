#include "railquake/study/shake_table.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "railquake/integrators/static_equilibrium.h"
#include "railquake/version.h"

namespace railquake {

bool ShakeTableStudy::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) { if (error) *error = m; return false; };
  std::string why;
  if (!vehicle.IsValid(&why)) return fail("vehicle: " + why);
  if (speeds_kmh.empty()) return fail("speeds_kmh must not be empty");
  for (double v : speeds_kmh)
    if (!(v >= 0.0) || !std::isfinite(v)) return fail("speeds_kmh entries must be >= 0");
  if (frequencies_hz.empty()) return fail("frequencies_hz must not be empty");
  for (double f : frequencies_hz)
    if (!(f > 0.0) || !std::isfinite(f)) return fail("frequencies_hz entries must be > 0");
  if (!(ramp_cycles >= 0.0) || !(cycles > 2.0 * ramp_cycles) || !std::isfinite(cycles))
    return fail("cycles must exceed 2 ramp_cycles, ramp_cycles >= 0");
  if (!(settle_time >= 0.0) || !std::isfinite(settle_time)) return fail("settle_time must be >= 0");
  if (!(amplitude_min >= 0.0) || !(amplitude_max > amplitude_min) || !std::isfinite(amplitude_max))
    return fail("need 0 <= amplitude_min < amplitude_max");
  if (!(resolution > 0.0) || !std::isfinite(resolution)) return fail("resolution must be > 0");
  IdaOptions o = ida;
  o.t_start = 0.0;
  o.t_end = 1.0;
  if (!o.IsValid(&why)) return fail("ida: " + why);
  if (!monitor.IsValid(&why)) return fail("monitor: " + why);
  return true;
}

double ShakeTableLimit::limit_acceleration() const {
  const double w = 2.0 * std::numbers::pi * frequency_hz;
  return limit_amplitude * w * w;
}

const char* to_string(ShakeTableLimit::Status s) {
  switch (s) {
    case ShakeTableLimit::Status::found: return "found";
    case ShakeTableLimit::Status::not_up_to_max: return "no_derailment_up_to_max";
    case ShakeTableLimit::Status::derails_at_min: return "derails_at_min";
    case ShakeTableLimit::Status::solver_failure: return "solver_failure";
  }
  return "?";
}

ShakeTableRun run_shake_table_case(const ShakeTableStudy& st, double speed_kmh,
                                   double frequency_hz, double amplitude) {
  ShakeTableRun out;
  out.amplitude = amplitude;
  PrescribedRailsSpec spec;
  spec.lateral = make_ramped_harmonic(amplitude, frequency_hz, st.cycles, st.ramp_cycles);
  System s;
  const TrainHandles h = build_train(s, st.vehicle, TrainSpec{1, speed_kmh / 3.6, 1, 0.0},
                                     std::make_shared<PrescribedRails>(spec));
  Assembler a(s);
  std::vector<double> y(static_cast<std::size_t>(a.size())), yp(y.size());
  a.initial_state(y, yp);
  out.summary = solve_train_static(a, st.vehicle, h, y, yp);
  if (!out.summary.ok()) return out;

  DerailmentMonitorOptions mo = st.monitor;
  mo.stop_at_derailment = true;
  DerailmentMonitor monitor(a, monitored_wheels(h), monitored_cars(h, st.vehicle), mo);
  IdaOptions o = st.ida;
  o.t_start = 0.0;
  o.t_end = st.cycles / frequency_hz + st.settle_time;
  o.output_interval = std::max(o.output_interval, 1e-3);
  out.summary = IdaIntegrator(o).run(a, y, yp, &monitor);
  out.event = monitor.first_derailment();
  out.derailed = out.event.derailed;
  for (const auto& m : monitor.wheel_maxima())
    out.max_lateral_displacement = std::max(out.max_lateral_displacement, m.lateral_displacement);
  return out;
}

namespace {

ShakeTableLimit bisect(const ShakeTableStudy& st, double speed, double freq) {
  const auto t0 = std::chrono::steady_clock::now();
  ShakeTableLimit r;
  r.speed_kmh = speed;
  r.frequency_hz = freq;
  auto run = [&](double amplitude) -> const ShakeTableRun* {
    r.runs.push_back(run_shake_table_case(st, speed, freq, amplitude));
    const ShakeTableRun& c = r.runs.back();
    if (!c.summary.ok()) {
      r.status = ShakeTableLimit::Status::solver_failure;
      r.message = "amplitude " + std::to_string(amplitude) + " m: " + to_string(c.summary.reason) +
                  ": " + c.summary.message;
      return nullptr;
    }
    return &c;
  };
  auto finish = [&] {
    r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
  };
  double lo = st.amplitude_min, hi = st.amplitude_max;
  const ShakeTableRun* top = run(hi);
  if (!top) return finish();
  if (!top->derailed) {
    r.status = ShakeTableLimit::Status::not_up_to_max;
    r.safe_amplitude = hi;
    return finish();
  }
  r.limit_amplitude = hi;
  r.mode = top->event.mode;
  if (lo > 0.0) {
    const ShakeTableRun* bottom = run(lo);
    if (!bottom) return finish();
    if (bottom->derailed) {
      r.status = ShakeTableLimit::Status::derails_at_min;
      r.limit_amplitude = lo;
      r.mode = bottom->event.mode;
      return finish();
    }
  }
  r.safe_amplitude = lo;
  while (hi - lo > st.resolution) {
    const double mid = 0.5 * (lo + hi);
    const ShakeTableRun* c = run(mid);
    if (!c) return finish();
    if (c->derailed) {
      hi = mid;
      r.limit_amplitude = mid;
      r.mode = c->event.mode;
    } else {
      lo = mid;
      r.safe_amplitude = mid;
    }
  }
  r.status = ShakeTableLimit::Status::found;
  return finish();
}

}  // namespace

std::vector<ShakeTableLimit> run_shake_table(const ShakeTableStudy& st, int jobs,
                                             const std::function<void(const ShakeTableProgress&)>& progress) {
  std::string why;
  if (!st.IsValid(&why)) throw std::invalid_argument("shake-table study: " + why);
  struct Task { double speed, freq; };
  std::vector<Task> tasks;
  for (double v : st.speeds_kmh)
    for (double f : st.frequencies_hz) tasks.push_back({v, f});
  std::vector<ShakeTableLimit> out(tasks.size());
  std::atomic<std::size_t> next{0};
  std::mutex lock;
  ShakeTableProgress p;
  p.total = static_cast<int>(tasks.size());
  auto worker = [&] {
    for (std::size_t i; (i = next.fetch_add(1)) < tasks.size();) {
      out[i] = bisect(st, tasks[i].speed, tasks[i].freq);
      std::lock_guard<std::mutex> g(lock);
      ++p.done;
      if (out[i].status == ShakeTableLimit::Status::solver_failure) ++p.failures;
      if (progress) progress(p);
    }
  };
  const int n = std::max(1, std::min<int>(jobs, static_cast<int>(tasks.size())));
  std::vector<std::thread> pool;
  for (int k = 1; k < n; ++k) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  return out;
}

std::string shake_table_csv(const std::vector<ShakeTableLimit>& limits) {
  std::ostringstream s;
  s.precision(10);
  s << "speed_kmh,frequency_hz,status,limit_amplitude_m,safe_amplitude_m,limit_acceleration_gal,mode,runs,wall_s\n";
  for (const auto& l : limits)
    s << l.speed_kmh << "," << l.frequency_hz << "," << to_string(l.status) << ","
      << l.limit_amplitude << "," << l.safe_amplitude << "," << 100.0 * l.limit_acceleration() << ","
      << to_string(l.mode) << "," << l.runs.size() << "," << l.wall_seconds << "\n";
  return s.str();
}

std::string shake_table_json(const ShakeTableStudy& st, const std::vector<ShakeTableLimit>& limits) {
  std::ostringstream s;
  s.precision(17);
  char hash[32];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(st.source_hash));
  s << "{\n  \"study\": \"" << json_escape(st.name) << "\", \"file\": \"" << json_escape(st.file) << "\", \"source_hash\": \"fnv1a64:"
    << hash << "\",\n  \"railquake_version\": \"" << kVersion << "\", \"sundials_build\": \""
    << kSundialsBuild << "\",\n  \"vehicle_file\": \"" << json_escape(st.vehicle_file) << "\", \"cycles\": " << st.cycles
    << ", \"ramp_cycles\": " << st.ramp_cycles << ", \"resolution_m\": " << st.resolution
    << ", \"lateral_limit_m\": " << st.monitor.lateral_limit << ",\n  \"limits\": [\n";
  for (std::size_t i = 0; i < limits.size(); ++i) {
    const auto& l = limits[i];
    s << "    {\"speed_kmh\": " << l.speed_kmh << ", \"frequency_hz\": " << l.frequency_hz
      << ", \"status\": \"" << to_string(l.status) << "\", \"limit_amplitude_m\": " << l.limit_amplitude
      << ", \"safe_amplitude_m\": " << l.safe_amplitude << ", \"mode\": \"" << to_string(l.mode)
      << "\", \"message\": \"" << json_escape(l.message) << "\", \"runs\": [";
    for (std::size_t k = 0; k < l.runs.size(); ++k) {
      const auto& r = l.runs[k];
      s << (k ? ", " : "") << "{\"amplitude_m\": " << r.amplitude << ", \"derailed\": "
        << (r.derailed ? "true" : "false") << ", \"time\": " << r.event.time
        << ", \"max_lateral_m\": " << r.max_lateral_displacement << ", \"summary\": " << r.summary.to_json() << "}";
    }
    s << "]}" << (i + 1 < limits.size() ? "," : "") << "\n";
  }
  s << "  ]\n}\n";
  return s.str();
}

}  // namespace railquake
