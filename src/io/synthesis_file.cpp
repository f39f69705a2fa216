#include "railquake/io/synthesis_file.h"

#include "railquake/io/model_file.h"
#include "yaml_schema.h"

namespace railquake {

using io_detail::Bound;
using io_detail::KeyLocations;
using io_detail::MapReader;
using io_detail::SchemaContext;

namespace {

// [min, max] with 0 < min < max.
std::pair<double, double> read_range(const MapReader& m, const std::string& key) {
  const std::vector<double> r = m.number_list(key, Bound::positive);
  if (r.size() != 2 || !(r[1] > r[0])) {
    m.fail(key, m.field(key) + " must be [min, max] with 0 < min < max", "range");
  }
  return {r[0], r[1]};
}

}  // namespace

SynthesisFile parse_synthesis_file(const std::string& text, const std::string& file) {
  const SchemaContext ctx(file);
  const YAML::Node doc = io_detail::load_single_document(ctx, text, "synthesis target file");
  const MapReader top(ctx, doc, "the synthesis target file",
                      {"name", "description", "standard_pga_gal", "target", "record", "envelope",
                       "matching", "baseline", "spectrum"});
  SynthesisFile out;
  out.file = file;
  out.source_hash = fnv1a64(text);
  out.name = top.string("name");
  out.description = top.string_or("description", "");
  if (top.has("standard_pga_gal")) out.standard_pga = 0.01 * top.number("standard_pga_gal", Bound::positive);

  {
    const MapReader t = top.open("target", "the target section", {"damping", "unit", "periods", "sa"});
    TargetSpectrum& ts = out.target;
    ts.name = out.name;
    t.number_into("damping", ts.damping, Bound::non_negative);
    if (!(ts.damping < 1.0)) t.fail("damping", "'damping' in the target section must be < 1", "range");
    const std::string unit_text = t.choice("unit", {"g", "gal", "m/s2"});
    const double factor = metres_per_second2(*parse_acceleration_unit(unit_text));
    ts.periods = t.number_list("periods", Bound::positive);
    ts.sa = t.number_list("sa", Bound::positive);
    if (ts.periods.size() < 2) t.fail("periods", "the target needs at least 2 periods", "table");
    if (ts.sa.size() != ts.periods.size()) {
      t.fail("sa", "'sa' has " + std::to_string(ts.sa.size()) + " values for " +
                       std::to_string(ts.periods.size()) + " periods", "table");
    }
    for (std::size_t i = 1; i < ts.periods.size(); ++i) {
      if (!(ts.periods[i] > ts.periods[i - 1])) {
        const auto items = t.sequence("periods");
        ctx.fail(t.item_location("periods", items[i]), "periods must increase strictly (" +
                 std::to_string(ts.periods[i]) + " after " + std::to_string(ts.periods[i - 1]) + ")", "table");
      }
    }
    for (double& s : ts.sa) s *= factor;
  }

  SynthesisOptions& o = out.options;
  {
    const MapReader r = top.open("record", "the record section", {"duration", "dt"});
    o.duration = r.number("duration", Bound::positive);
    o.dt = r.number("dt", Bound::positive);
  }
  {
    const MapReader e = top.open("envelope", "the envelope section", {"t0", "tb", "tc", "decay"});
    o.envelope.t0 = e.number("t0", Bound::non_negative);
    o.envelope.tb = e.number("tb", Bound::positive);
    o.envelope.tc = e.number("tc", Bound::positive);
    o.envelope.decay = e.number("decay", Bound::positive);
    if (std::string err; !o.envelope.IsValid(&err)) ctx.fail(e.location(), err, "envelope");
  }
  KeyLocations written;
  SourceLocation section = top.location();
  if (top.has("matching")) {
    const MapReader m = top.open("matching", "the matching section",
                                 {"band", "tolerance", "match_tolerance", "control_points",
                                  "control_range", "fourier_iterations", "max_iterations",
                                  "peak_factor"});
    section = m.location();
    if (m.has("band")) std::tie(o.band_min, o.band_max) = read_range(m, "band");
    if (m.has("control_range")) std::tie(o.control_min, o.control_max) = read_range(m, "control_range");
    m.number_into("tolerance", o.tolerance, Bound::positive);
    m.number_into("match_tolerance", o.match_tolerance, Bound::positive);
    m.integer_into("control_points", o.control_points, 10, 1000);
    m.integer_into("fourier_iterations", o.fourier_iterations, 0, 1000);
    m.integer_into("max_iterations", o.max_iterations, 1, 1000);
    m.number_into("peak_factor", o.peak_factor, Bound::positive);
    io_detail::add_written_keys(m, {"band", "tolerance", "match_tolerance", "control_points",
                                    "control_range", "fourier_iterations", "max_iterations",
                                    "peak_factor"}, written);
  }
  if (top.has("baseline")) {
    const MapReader b = top.open("baseline", "the baseline section", {"degree", "remove_mean"});
    b.integer_into("degree", o.baseline.degree, 3, 10);
    b.boolean_into("remove_mean", o.baseline.remove_mean);
  }
  if (top.has("spectrum")) {
    const MapReader s = top.open("spectrum", "the spectrum section", {"points_per_period", "free_vibration_periods"});
    s.integer_into("points_per_period", o.spectrum.points_per_period, 8, 100000);
    s.number_into("free_vibration_periods", o.spectrum.free_vibration_periods, Bound::non_negative);
  }
  o.spectrum.damping = out.target.damping;
  if (std::string err; !o.IsValid(&err)) {
    ctx.fail(io_detail::locate_option(err, written, section), "invalid synthesis settings: " + err,
             "synthesis-option");
  }
  return out;
}

SynthesisFile load_synthesis_file(const std::string& path) {
  return parse_synthesis_file(io_detail::read_file_bytes(path, "synthesis target file"), path);
}

}  // namespace railquake
