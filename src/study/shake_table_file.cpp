#include "railquake/study/shake_table_file.h"

#include <cmath>
#include <filesystem>

#include "../io/integrator_section.h"
#include "../io/yaml_schema.h"
#include "railquake/io/vehicle_file.h"

namespace railquake {

using io_detail::Bound;
using io_detail::MapReader;
using io_detail::SchemaContext;

namespace {

std::vector<double> read_frequencies(const MapReader& top) {
  const YAML::Node& node = top.value("frequencies_hz");
  if (node.IsSequence()) {
    std::vector<double> f = top.number_list("frequencies_hz", Bound::positive);
    if (f.empty()) top.fail("frequencies_hz", "frequencies_hz must not be empty", "empty-list");
    return f;
  }
  const MapReader r = top.open("frequencies_hz", "frequencies_hz", {"from", "to", "step"});
  const double from = r.number("from", Bound::positive), to = r.number("to", Bound::positive),
               step = r.number("step", Bound::positive);
  if (to < from) r.fail("to", "'to' (" + std::to_string(to) + ") must be >= 'from'", "range");
  const long n = static_cast<long>(std::floor((to - from) / step + 1e-9)) + 1;
  if (n > 1000) r.fail("step", "frequencies_hz would have more than 1000 entries", "range");
  std::vector<double> f;
  for (long k = 0; k < n; ++k) f.push_back(from + k * step);  // from + k step: no drift
  return f;
}

}  // namespace

ShakeTableStudy parse_shake_table_study(const std::string& text, const std::string& file) {
  const SchemaContext ctx(file);
  const YAML::Node doc = io_detail::load_single_document(ctx, text, "study file");
  const MapReader top(ctx, doc, "the study file",
                      {"study", "name", "description", "vehicle", "speeds_kmh", "frequencies_hz",
                       "input", "search", "ida", "monitor"});
  if (top.choice("study", {"shake_table"}) != "shake_table") top.fail("study", "unknown study", "enum");
  ShakeTableStudy st;
  st.file = file;
  st.source_hash = fnv1a64(text);
  st.name = top.string_or("name", st.name);

  // The vehicle file, relative to the study file.
  const std::string vehicle = top.string("vehicle");
  std::filesystem::path vp(vehicle);
  if (vp.is_relative()) vp = std::filesystem::path(file).parent_path() / vp;
  st.vehicle_file = vp.lexically_normal().string();
  const std::string vtext = io_detail::read_file_bytes(st.vehicle_file, "vehicle file '" + st.vehicle_file + "'",
                                                        &ctx, top.value_location("vehicle"));
  st.vehicle = parse_vehicle(vtext, st.vehicle_file);
  st.vehicle_hash = fnv1a64(vtext);

  st.speeds_kmh = top.number_list("speeds_kmh", Bound::non_negative);
  if (st.speeds_kmh.empty()) top.fail("speeds_kmh", "speeds_kmh must not be empty", "empty-list");
  // Past any wheel-rail vehicle (the record is 575 km/h): 1e300 km/h ran and reported "no
  // derailment".
  for (double v : st.speeds_kmh)
    if (v > kMaxTrainSpeedKmh)
      top.fail("speeds_kmh", "speed " + std::to_string(v) + " km/h is above the " + std::to_string(int(kMaxTrainSpeedKmh)) +
                                 " km/h a railway vehicle model is meant for", "range");
  st.frequencies_hz = read_frequencies(top);

  if (top.has("input")) {
    const MapReader in = top.open("input", "the input section", {"cycles", "ramp_cycles", "settle_time"});
    in.number_into("cycles", st.cycles, Bound::positive);
    in.number_into("ramp_cycles", st.ramp_cycles, Bound::non_negative);
    in.number_into("settle_time", st.settle_time, Bound::non_negative);
    if (!(st.cycles > 2.0 * st.ramp_cycles))
      in.fail(in.has("cycles") ? "cycles" : "ramp_cycles", "cycles must exceed 2 ramp_cycles", "range");
  }
  if (top.has("search")) {
    const MapReader s = top.open("search", "the search section",
                                 {"amplitude_min", "amplitude_max", "resolution", "sweep_points"});
    s.number_into("amplitude_min", st.amplitude_min, Bound::non_negative);
    s.number_into("amplitude_max", st.amplitude_max, Bound::positive);
    s.number_into("resolution", st.resolution, Bound::positive);
    // >= 2: both ends of the range; <= 1000: a sweep, not a grid search.
    s.integer_into("sweep_points", st.sweep_points, 2, 1000);
    if (!(st.amplitude_max > st.amplitude_min))
      s.fail("amplitude_max", "amplitude_max must exceed amplitude_min", "range");
    // The bisection halves the range down to the resolution: more than about 40 halvings
    // is below what the integrator resolves (resolution 1e-300 never ended).
    if (!(st.resolution >= 1e-12 * (st.amplitude_max - st.amplitude_min)))
      s.fail("resolution", "resolution must be at least 1e-12 of the amplitude range (" +
                               std::to_string(st.amplitude_max - st.amplitude_min) + " m)", "range");
  }
  st.ida.rtol = 1e-4;  // study default: maxima to ~0.1 % (tests/slow/vehicle_integrators_test)
  st.ida.atol = 1e-7;
  st.ida.max_steps = 400000;
  st.ida.min_step = 1e-10;
  io_detail::read_ida_section(top, st.ida);
  if (top.has("monitor")) {
    const MapReader m = top.open("monitor", "the monitor section",
                                 {"lateral_limit", "rise_limit", "mode_window", "quotient_min_load",
                                  "unloaded_load", "overturning_time", "roll_hysteresis",
                                  "climb_contact_time", "climb_quotient", "lift_window"});
    m.number_into("lateral_limit", st.monitor.lateral_limit, Bound::positive);
    m.number_into("rise_limit", st.monitor.rise_limit, Bound::positive);
    m.number_into("mode_window", st.monitor.mode_window, Bound::positive);
    m.number_into("quotient_min_load", st.monitor.quotient_min_load, Bound::non_negative);
    m.number_into("unloaded_load", st.monitor.unloaded_load, Bound::non_negative);
    m.number_into("overturning_time", st.monitor.overturning_time, Bound::positive);
    m.number_into("roll_hysteresis", st.monitor.roll_hysteresis, Bound::non_negative);
    m.number_into("climb_contact_time", st.monitor.climb_contact_time, Bound::non_negative);
    m.number_into("climb_quotient", st.monitor.climb_quotient, Bound::positive);
    m.number_into("lift_window", st.monitor.lift_window, Bound::positive);
  }
  std::string why;
  if (!st.IsValid(&why)) ctx.fail(top.location(), "invalid study: " + why, "study-option");
  return st;
}

ShakeTableStudy load_shake_table_study(const std::string& path) {
  return parse_shake_table_study(io_detail::read_file_bytes(path, "study file"), path);
}

}  // namespace railquake
