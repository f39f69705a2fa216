#include "railquake/io/motion_spec.h"

#include <filesystem>

#include "railquake/io/synthesis_cache.h"
#include "railquake/io/synthesis_file.h"
#include "railquake/seismic/time_function.h"
#include "railquake/seismic/wave_passage.h"
#include "yaml_schema.h"
#include "railquake/structure/viaduct.h"

namespace railquake {

GroundMotion load_motion(const MotionSpec& spec) {
  GroundMotion g;
  if (!spec.record.empty()) {
    g = read_record(spec.record, spec.read);
  } else {
    // Through the wave cache (io/synthesis_cache.h): the same wave, read back to the bit.
    g = synthesise_cached(load_synthesis_file(spec.synthesis), spec.seed).motion;
  }
  if (spec.pga) g = scale_to_pga(g, *spec.pga);
  if (spec.baseline) g = baseline_correct(g, spec.baseline_options);
  if (spec.band_pass) g = band_pass(g, *spec.band_pass);
  return g;
}

std::shared_ptr<const TimeFunction> motion_time_function(const MotionSpec& spec,
                                                         const GroundMotion& motion) {
  auto f = make_motion_function(motion, spec.quantity);
  return spec.delay == 0.0 ? f : make_delayed(f, spec.delay);
}

double dominance_time_of(const MotionSpec& spec, const GroundMotion& motion) {
  if (spec.dominance_time) return *spec.dominance_time;
  return dominance_time(motion, spec.dominance).time;
}

namespace io_detail {

namespace {

std::string resolve(const SchemaContext& ctx, const std::string& path) {
  std::filesystem::path p(path);
  if (p.is_relative()) p = std::filesystem::path(ctx.file()).parent_path() / p;
  return p.lexically_normal().string();
}

std::pair<double, double> read_pair(const MapReader& m, const std::string& key) {
  const std::vector<double> r = m.number_list(key, Bound::non_negative);
  if (r.size() != 2) m.fail(key, m.field(key) + " must be [low, high]", "range");
  return {r[0], r[1]};
}

}  // namespace

MotionSpec read_motion_spec(const MapReader& parent, const std::string& key,
                            const std::vector<std::string>& also_allowed) {
  const SchemaContext& ctx = parent.context();
  std::vector<std::string> allowed = {"record", "synthesis", "seed", "format", "units", "pga_gal",
                                      "baseline", "baseline_degree", "band_pass_hz", "quantity",
                                      "delay", "dominance_time", "dominance"};
  allowed.insert(allowed.end(), also_allowed.begin(), also_allowed.end());
  const MapReader m = parent.open(key, "motion of " + parent.field(key), allowed);
  MotionSpec s;
  if (m.has("record") == m.has("synthesis")) {
    ctx.fail(m.location(), m.what() + " must have exactly one of record, synthesis", "motion");
  }
  if (m.has("record")) {
    s.record = resolve(ctx, m.string("record"));
    // Unreadable: reported here, at the key; a bad record is reported in its own file.
    read_file_bytes(s.record, "record '" + s.record + "'", &ctx, m.value_location("record"));
    s.read.format = *parse_record_format(m.choice_or("format", "auto", {"auto", "at2", "knet", "two-column"}));
    if (m.has("units")) s.read.unit = parse_acceleration_unit(m.choice("units", {"g", "gal", "m/s2"}));
    if (m.has("seed")) m.fail("seed", m.field("seed") + " is for a synthesis, not a record", "motion");
  } else {
    s.synthesis = resolve(ctx, m.string("synthesis"));
    read_file_bytes(s.synthesis, "synthesis target file '" + s.synthesis + "'", &ctx, m.value_location("synthesis"));
    s.seed = static_cast<std::uint64_t>(m.integer("seed", 0, (1LL << 62)));
    for (const char* k : {"format", "units"})
      if (m.has(k)) m.fail(k, m.field(k) + " is for a record, not a synthesis", "motion");
  }
  if (m.has("pga_gal")) s.pga = 0.01 * m.number("pga_gal", Bound::positive);
  m.boolean_into("baseline", s.baseline);
  m.integer_into("baseline_degree", s.baseline_options.degree, 3, 10);
  if (m.has("band_pass_hz")) {
    BandPassOptions b;
    std::tie(b.low_hz, b.high_hz) = read_pair(m, "band_pass_hz");
    if (std::string e; !b.IsValid(&e)) m.fail("band_pass_hz", m.field("band_pass_hz") + ": " + e, "range");
    s.band_pass = b;
  }
  const std::string q = m.choice_or("quantity", "displacement", {"acceleration", "velocity", "displacement"});
  s.quantity = q == "acceleration" ? MotionQuantity::acceleration
               : q == "velocity"   ? MotionQuantity::velocity
                                   : MotionQuantity::displacement;
  m.number_into("delay", s.delay, Bound::any);
  if (m.has("dominance_time")) s.dominance_time = m.number("dominance_time", Bound::non_negative);
  if (m.has("dominance")) {
    const MapReader d = m.open("dominance", "dominance of " + m.what(), {"band_hz", "window"});
    if (d.has("band_hz")) std::tie(s.dominance.low_hz, s.dominance.high_hz) = read_pair(d, "band_hz");
    d.number_into("window", s.dominance.window, Bound::positive);
    if (std::string e; !s.dominance.IsValid(&e)) ctx.fail(d.location(), "dominance: " + e, "range");
  }
  return s;
}


std::vector<std::pair<std::string, MotionSpec>> read_named_motions(const MapReader& top, const std::string& key) {
  const SchemaContext& ctx = top.context();
  const std::vector<YAML::Node> motions = top.sequence(key);
  if (motions.empty()) top.fail(key, key + " must not be empty", "empty-list");
  std::vector<std::pair<std::string, MotionSpec>> out;
  for (std::size_t i = 0; i < motions.size(); ++i) {
    const std::string what = key + "[" + std::to_string(i) + "]";
    // The item itself, not a clone: a clone loses the marks, and every message inside the
    // item was located at 1:1.
    const YAML::Node item = motions[i];
    if (!item.IsMap()) ctx.fail(top.item_location(key, motions[i]), what + " must be a map", "type");
    if (!item["name"]) ctx.fail(top.item_location(key, motions[i]), what + " needs a name", "required");
    // A name goes into CSV rows, file names and case keys: one word of letters, digits,
    // '_', '-' or '.' (a comma or a newline broke the CSVs; a list or an empty name was "").
    if (!item["name"].IsScalar() || item["name"].Scalar().empty())
      ctx.fail(top.item_location(key, motions[i]), what + ": 'name' must be a non-empty word", "name");
    const std::string name = item["name"].Scalar();
    if (name.size() > 64 || name.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_-.") != std::string::npos)
      ctx.fail(top.item_location(key, motions[i]),
               what + ": motion name '" + name + "' must be at most 64 letters, digits, '_', '-' or '.'", "name");
    for (const auto& other : out)
      if (other.first == name)
        ctx.fail(top.item_location(key, motions[i]), "motion name '" + name + "' is used twice", "duplicate");
    YAML::Node holder;
    holder["motion"] = item;
    const MapReader h(ctx, holder, what + " '" + name + "'", {"motion"}, top.item_location(key, motions[i]));
    out.emplace_back(name, read_motion_spec(h, "motion", {"name"}));
  }
  return out;
}

void read_structure_sections(const MapReader& top, ViaductOptions& o) {
  if (top.has("structure")) {
    const MapReader s = top.open("structure", "the structure section",
                                 {"law", "yaw", "unloading_exponent", "ultimate_ductility", "deck_width"});
    // Defaults are the current values, so that a study variant changes only what it names.
    o.law = s.choice_or("law", o.law == SupportLaw::linear ? "linear" : "trilinear", {"trilinear", "linear"}) == "linear"
                ? SupportLaw::linear : SupportLaw::trilinear;
    s.boolean_into("yaw", o.yaw);
    s.number_into("unloading_exponent", o.unloading_exponent, Bound::non_negative);
    s.number_into("ultimate_ductility", o.ultimate_ductility, Bound::positive);
    s.number_into("deck_width", o.deck_width, Bound::positive);
  }
  if (top.has("wave")) {
    const MapReader w = top.open("wave", "the wave section", {"vs", "incidence_deg", "direction"});
    w.number_into("vs", o.wave.vs, Bound::positive);
    w.number_into("incidence_deg", o.wave.incidence_deg, Bound::non_negative);
    const char* now = o.wave.direction == WaveDirection::none ? "none"
                      : o.wave.direction == WaveDirection::against_train ? "against_train" : "with_train";
    const std::string d = w.choice_or("direction", now, {"with_train", "against_train", "none"});
    o.wave.direction = d == "none" ? WaveDirection::none : d == "against_train" ? WaveDirection::against_train : WaveDirection::with_train;
  }
}

}  // namespace io_detail
}  // namespace railquake
