#include "railquake/study/shake_table.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "railquake/base/json.h"

#include "railquake/integrators/static_equilibrium.h"
#include "railquake/integrators/sundials_library.h"
#include "railquake/io/results_writer.h"  // json_number
#include "railquake/version.h"

namespace railquake {

bool ShakeTableStudy::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) { if (error) *error = m; return false; };
  std::string why;
  if (!vehicle.IsValid(&why)) return fail("vehicle: " + why);
  if (speeds_kmh.empty()) return fail("speeds_kmh must not be empty");
  for (double v : speeds_kmh)
    if (!(v >= 0.0) || !(v <= kMaxTrainSpeedKmh)) return fail("speeds_kmh entries must be in [0, 1000]");
  if (frequencies_hz.empty()) return fail("frequencies_hz must not be empty");
  for (double f : frequencies_hz)
    if (!(f > 0.0) || !std::isfinite(f)) return fail("frequencies_hz entries must be > 0");
  if (!(ramp_cycles >= 0.0) || !(cycles > 2.0 * ramp_cycles) || !std::isfinite(cycles))
    return fail("cycles must exceed 2 ramp_cycles, ramp_cycles >= 0");
  if (!(settle_time >= 0.0) || !std::isfinite(settle_time)) return fail("settle_time must be >= 0");
  if (!(amplitude_min >= 0.0) || !(amplitude_max > amplitude_min) || !std::isfinite(amplitude_max))
    return fail("need 0 <= amplitude_min < amplitude_max");
  if (!(resolution > 0.0) || !std::isfinite(resolution)) return fail("resolution must be > 0");
  if (!(resolution >= 1e-12 * (amplitude_max - amplitude_min)))
    return fail("resolution must be at least 1e-12 of the amplitude range");
  if (sweep_points < 2) return fail("sweep_points must be >= 2 (both ends of the amplitude range)");
  if (!post.IsValid(&why)) return fail("post_derailment: " + why);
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
  // The same switch as the coupled runs: each wheel carries an inactive post-derailment
  // contact on the prescribed rails (no deck) that its derail switch activates.
  TrainRails rails;
  rails.prescribed = std::make_shared<PrescribedRails>(spec);
  rails.post_derailment = &st.post;
  const TrainHandles h = build_train(s, st.vehicle, TrainSpec{1, speed_kmh / 3.6, 1, 0.0}, rails);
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
  if (out.derailed && out.event.wheel >= 0)
    out.wheel = monitor.wheels()[static_cast<std::size_t>(out.event.wheel)].label;
  out.max_rise = -std::numeric_limits<double>::infinity();
  out.min_wheel_load = std::numeric_limits<double>::infinity();
  for (const auto& m : monitor.wheel_maxima()) {
    out.max_lateral_displacement = std::max(out.max_lateral_displacement, m.lateral_displacement);
    out.max_rise = std::max(out.max_rise, m.rise);
    out.time_above_flange = std::max(out.time_above_flange, m.time_above_rise_limit);
    out.min_wheel_load = std::min(out.min_wheel_load, m.min_vertical_force);
    if (m.rise_exceeded_at >= 0.0 && (out.rise_exceeded_at < 0.0 || m.rise_exceeded_at < out.rise_exceeded_at))
      out.rise_exceeded_at = m.rise_exceeded_at;
  }
  if (!std::isfinite(out.max_rise)) out.max_rise = 0.0;  // no step was checked
  if (!std::isfinite(out.min_wheel_load)) out.min_wheel_load = 0.0;
  for (const auto& c : monitor.car_maxima()) {
    out.max_body_roll = std::max(out.max_body_roll, c.body_roll);
    out.max_wheelset_roll = std::max(out.max_wheelset_roll, c.wheelset_roll);
  }
  return out;
}

std::vector<double> shake_table_sweep(const ShakeTableStudy& st) {
  std::vector<double> a;
  const int n = std::max(2, st.sweep_points);
  for (int k = 0; k < n; ++k) {
    // Exact ends; amplitude_min + k step in between (no accumulated drift).
    a.push_back(k == n - 1 ? st.amplitude_max
                           : st.amplitude_min + k * (st.amplitude_max - st.amplitude_min) / (n - 1));
  }
  return a;
}

ShakeTableLimit search_shake_table_limit(const ShakeTableStudy& st, double speed, double freq,
                                         const ShakeTableRunner& run_case) {
  const auto t0 = std::chrono::steady_clock::now();
  ShakeTableLimit r;
  r.speed_kmh = speed;
  r.frequency_hz = freq;
  auto finish = [&] {
    r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
  };
  auto failure_text = [](const ShakeTableRun& c) {
    char amp[64];
    std::snprintf(amp, sizeof amp, "amplitude %.6g m: ", c.amplitude);
    return amp + std::string(to_string(c.summary.reason)) + ": " + c.summary.message;
  };
  auto fail_with = [&](const ShakeTableRun& c) {
    r.status = ShakeTableLimit::Status::solver_failure;
    r.message = failure_text(c) + (r.message.empty() ? "" : "; " + r.message);
    return finish();
  };
  auto take_limit = [&](const ShakeTableRun& c) {
    r.limit_amplitude = c.amplitude;
    r.mode = c.event.mode;
    r.mechanism = c.event.mechanism;
    r.criterion = c.event.criterion;
  };

  // 1. The sweep, all of it (a safe amplitude above a derailing one is worth knowing).
  const std::vector<double> sweep = shake_table_sweep(st);
  std::vector<int> outcome(sweep.size(), 0);  // 0 safe, 1 derailed, -1 failed
  std::vector<std::size_t> run_of(sweep.size(), 0);
  for (std::size_t k = 0; k < sweep.size(); ++k) {
    if (sweep[k] <= 0.0) continue;  // no input: safe by assumption, not run
    r.runs.push_back(run_case(sweep[k]));
    const ShakeTableRun& c = r.runs.back();
    run_of[k] = r.runs.size() - 1;
    outcome[k] = !c.summary.ok() ? -1 : (c.derailed ? 1 : 0);
  }
  std::size_t first = sweep.size();
  for (std::size_t k = 0; k < sweep.size(); ++k)
    if (outcome[k] == 1) { first = k; break; }
  // A failure at or below the first derailing amplitude leaves the bracket unknown.
  for (std::size_t k = 0; k < sweep.size() && k <= first; ++k)
    if (outcome[k] == -1) return fail_with(r.runs[run_of[k]]);
  for (std::size_t k = first + 1; k < sweep.size(); ++k) {
    if (outcome[k] == 0) r.non_monotonic_amplitudes.push_back(sweep[k]);
    if (outcome[k] == -1) r.message += (r.message.empty() ? "" : "; ") + failure_text(r.runs[run_of[k]]);
  }
  r.non_monotonic = !r.non_monotonic_amplitudes.empty();
  if (first == sweep.size()) {
    r.status = ShakeTableLimit::Status::not_up_to_max;
    r.safe_amplitude = st.amplitude_max;
    return finish();
  }
  take_limit(r.runs[run_of[first]]);
  if (first == 0) {
    r.status = ShakeTableLimit::Status::derails_at_min;
    return finish();
  }

  // 2. Bisection in the lowest derailing bracket.
  double lo = sweep[first - 1], hi = sweep[first];
  r.safe_amplitude = lo;
  while (hi - lo > st.resolution) {
    const double mid = 0.5 * (lo + hi);
    r.runs.push_back(run_case(mid));
    const ShakeTableRun& c = r.runs.back();
    if (!c.summary.ok()) return fail_with(c);
    if (c.derailed) {
      hi = mid;
      take_limit(c);
    } else {
      lo = mid;
      r.safe_amplitude = mid;
    }
  }
  r.status = ShakeTableLimit::Status::found;
  return finish();
}

namespace {

std::string amplitude_list(const std::vector<double>& a, const char* sep) {
  std::ostringstream s;
  s.precision(10);
  for (std::size_t k = 0; k < a.size(); ++k) s << (k ? sep : "") << a[k];
  return s.str();
}

// CSV fields hold labels and solver messages: quote those that need it (RFC 4180).
std::string csv_field(const std::string& v) {
  if (v.find_first_of(",\"\n\r") == std::string::npos) return v;
  std::string q = "\"";
  for (char c : v) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace

namespace {
// What a row knows: a limit where a derailing amplitude was found (found, derails_at_min),
// a safe amplitude where a non-derailing one was (found, not_up_to_max). Otherwise the
// field is empty (CSV) or null (JSON), never a 0 that reads as a limit.
bool has_limit(const ShakeTableLimit& l) {
  return l.status == ShakeTableLimit::Status::found || l.status == ShakeTableLimit::Status::derails_at_min;
}
bool has_safe(const ShakeTableLimit& l) {
  return l.status == ShakeTableLimit::Status::found || l.status == ShakeTableLimit::Status::not_up_to_max;
}
std::string field(bool known, double x) {
  if (!known || !std::isfinite(x)) return "";
  std::ostringstream s;
  s.precision(10);
  s << x;
  return s.str();
}
std::string json_value(bool known, double x) { return known ? json_number(x) : "null"; }
}  // namespace

std::string shake_table_csv(const std::vector<ShakeTableLimit>& limits) {
  std::ostringstream s;
  s.precision(10);
  s << "speed_kmh,frequency_hz,status,limit_amplitude_m,safe_amplitude_m,limit_acceleration_gal,mode,runs,wall_s,"
       "criterion,mechanism,non_monotonic,non_monotonic_amplitudes_m\n";
  for (const auto& l : limits)
    s << l.speed_kmh << "," << l.frequency_hz << "," << to_string(l.status) << ","
      << field(has_limit(l), l.limit_amplitude) << "," << field(has_safe(l), l.safe_amplitude) << ","
      << field(has_limit(l), 100.0 * l.limit_acceleration()) << ","
      << to_string(l.mode) << "," << l.runs.size() << "," << l.wall_seconds << "," << to_string(l.criterion)
      << "," << to_string(l.mechanism) << "," << (l.non_monotonic ? 1 : 0) << ","
      << amplitude_list(l.non_monotonic_amplitudes, ";") << "\n";
  return s.str();
}

std::string shake_table_runs_csv(const std::vector<ShakeTableLimit>& limits) {
  std::ostringstream s;
  s.precision(10);
  s << "speed_kmh,frequency_hz,amplitude_m,ok,derailed,criterion,mode,mechanism,time_s,wheel,max_lateral_m,"
       "max_rise_m,time_above_flange_s,min_wheel_load_n,max_body_roll_rad,max_wheelset_roll_rad,reason\n";
  for (const auto& l : limits)
    for (const auto& r : l.runs) {
      s << l.speed_kmh << "," << l.frequency_hz << "," << r.amplitude << "," << (r.summary.ok() ? 1 : 0) << ","
        << (r.derailed ? 1 : 0) << "," << to_string(r.event.criterion) << "," << to_string(r.event.mode) << ","
        << to_string(r.event.mechanism) << ",";
      if (r.derailed) s << r.event.time;
      s << "," << csv_field(r.wheel) << "," << r.max_lateral_displacement << "," << r.max_rise << ","
        << r.time_above_flange << "," << r.min_wheel_load << "," << r.max_body_roll << "," << r.max_wheelset_roll
        << "," << to_string(r.summary.reason) << "\n";
    }
  return s.str();
}

std::string shake_table_json(const ShakeTableStudy& st, const std::vector<ShakeTableLimit>& limits) {
  std::ostringstream s;
  s.precision(17);
  char hash[32];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(st.source_hash));
  s << "{\n  \"study\": \"" << json_escape(st.name) << "\", \"file\": \"" << json_escape(st.file) << "\", \"source_hash\": \"fnv1a64:"
    << hash << "\",\n  \"railquake_version\": \"" << kVersion << "\", \"sundials_build\": \""
    << json_escape(linked_sundials().label()) << "\",\n  \"vehicle_file\": \"" << json_escape(st.vehicle_file) << "\", \"cycles\": " << st.cycles
    << ", \"ramp_cycles\": " << st.ramp_cycles << ", \"resolution_m\": " << st.resolution
    << ", \"sweep_points\": " << st.sweep_points << ", \"sweep_m\": [" << amplitude_list(shake_table_sweep(st), ", ")
    << "], \"lateral_limit_m\": " << st.monitor.lateral_limit << ", \"rise_limit_m\": " << st.monitor.rise_limit
    << ", \"post_derailment\": true,\n  \"limits\": [\n";
  for (std::size_t i = 0; i < limits.size(); ++i) {
    const auto& l = limits[i];
    s << "    {\"speed_kmh\": " << l.speed_kmh << ", \"frequency_hz\": " << l.frequency_hz
      << ", \"status\": \"" << to_string(l.status) << "\", \"limit_amplitude_m\": " << json_value(has_limit(l), l.limit_amplitude)
      << ", \"safe_amplitude_m\": " << json_value(has_safe(l), l.safe_amplitude) << ", \"mode\": \"" << to_string(l.mode)
      << "\", \"criterion\": \"" << to_string(l.criterion) << "\", \"mechanism\": \"" << to_string(l.mechanism)
      << "\", \"non_monotonic\": " << (l.non_monotonic ? "true" : "false") << ", \"non_monotonic_amplitudes_m\": ["
      << amplitude_list(l.non_monotonic_amplitudes, ", ") << "]"
      << ", \"message\": \"" << json_escape(l.message) << "\", \"runs\": [";
    for (std::size_t k = 0; k < l.runs.size(); ++k) {
      const auto& r = l.runs[k];
      s << (k ? ",\n      " : "\n      ") << "{\"amplitude_m\": " << r.amplitude << ", \"derailed\": "
        << (r.derailed ? "true" : "false") << ", \"criterion\": \"" << to_string(r.event.criterion)
        << "\", \"mode\": \"" << to_string(r.event.mode) << "\", \"mechanism\": \"" << to_string(r.event.mechanism)
        << "\", \"time\": ";
      if (r.derailed) s << r.event.time; else s << "null";
      s << ", \"wheel\": ";
      if (r.derailed && !r.wheel.empty()) s << "\"" << json_escape(r.wheel) << "\""; else s << "null";
      s << ", \"max_lateral_m\": " << r.max_lateral_displacement << ", \"max_rise_m\": " << r.max_rise
        << ", \"time_above_flange_s\": " << r.time_above_flange << ", \"rise_exceeded_at\": ";
      if (r.rise_exceeded_at >= 0.0) s << r.rise_exceeded_at; else s << "null";
      s << ", \"min_wheel_load_n\": " << r.min_wheel_load << ", \"max_body_roll_rad\": " << r.max_body_roll
        << ", \"max_wheelset_roll_rad\": " << r.max_wheelset_roll << ", \"summary\": " << r.summary.to_json() << "}";
    }
    s << "]}" << (i + 1 < limits.size() ? "," : "") << "\n";
  }
  s << "  ]\n}\n";
  return s.str();
}

}  // namespace railquake
