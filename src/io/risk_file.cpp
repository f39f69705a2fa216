// The risk study's files (io/risk_file.h): the hazard CSV, a fragility study's units CSV,
// and the risk YAML with the fragility JSON it points at.
#include "railquake/io/risk_file.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>
#include <string_view>
#include <utility>

#include "railquake/base/error.h"
#include "text_fields.h"
#include "yaml_schema.h"

namespace railquake {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kGal = 0.01;  // m/s^2 per gal

}  // namespace

// ---- CSV ----------------------------------------------------------------------------------

namespace {

using io_detail::Field;
using io_detail::parse_int;
using io_detail::parse_number;
using io_detail::split_fields;
using io_detail::trim;

std::string quoted(std::string_view s) { return "'" + std::string(s) + "'"; }

struct CsvLine {
  int number = 0;
  std::string_view text;
  std::vector<Field> fields;
};

// The lines that are neither blank nor '#' comments, with their fields; `last` = the
// number of the file's last line (1 for an empty file).
std::vector<CsvLine> data_lines(const std::string& text, int* last) {
  std::vector<CsvLine> out;
  *last = 1;
  for (const io_detail::TextLine& line : io_detail::split_lines(text)) {
    *last = line.number;
    const std::string_view content = trim(line.text);
    if (content.empty() || content.front() == '#') continue;
    out.push_back({line.number, line.text, split_fields(line.text)});
  }
  return out;
}

std::string joined(const std::vector<std::string_view>& names) {
  std::string s;
  for (std::string_view n : names) s += (s.empty() ? "" : ",") + std::string(n);
  return s;
}

// The header must be `names` exactly, in order.
template <typename Fail>
void check_header(const CsvLine& line, const std::vector<std::string_view>& names, Fail fail) {
  const std::string expected = "the header must be '" + joined(names) + "'";
  const std::vector<Field>& f = line.fields;
  for (std::size_t k = 0; k < std::max(f.size(), names.size()); ++k) {
    if (k >= f.size()) {
      fail(line.number, static_cast<int>(line.text.size()) + 1, expected + ": missing column " + quoted(names[k]),
           "header");
    }
    if (k >= names.size()) fail(line.number, f[k].column, expected + ": extra column " + quoted(f[k].text), "header");
    if (f[k].text != names[k]) {
      fail(line.number, f[k].column, expected + ": column " + std::to_string(k + 1) + " is " + quoted(f[k].text) +
           ", expected " + quoted(names[k]), "header");
    }
  }
}

}  // namespace

HazardCurve parse_hazard_curve(const std::string& text, const std::string& file) {
  auto fail = [&](int line, int column, const std::string& message, const std::string& rule) {
    throw ModelError(file, line, column, message, rule);
  };
  int last = 1;
  const std::vector<CsvLine> lines = data_lines(text, &last);
  if (lines.empty()) fail(last, 1, "no header line 'pga_gal,annual_frequency'", "header");
  check_header(lines.front(), {"pga_gal", "annual_frequency"}, fail);
  HazardCurve h;
  for (std::size_t r = 1; r < lines.size(); ++r) {
    const CsvLine& l = lines[r];
    const std::vector<Field>& f = l.fields;
    if (f.size() != 2) {
      const int col = f.size() > 2 ? f[2].column : static_cast<int>(l.text.size()) + 1;
      fail(l.number, col, "a row must have 2 fields (pga_gal,annual_frequency), got " + std::to_string(f.size()),
           "format");
    }
    const std::optional<double> pga = parse_number(f[0].text);
    if (!pga) fail(l.number, f[0].column, "pga_gal must be a finite number, got " + quoted(f[0].text), "number");
    const std::optional<double> freq = parse_number(f[1].text);
    if (!freq) {
      fail(l.number, f[1].column, "annual_frequency must be a finite number, got " + quoted(f[1].text), "number");
    }
    if (!(*pga > 0.0)) fail(l.number, f[0].column, "pga_gal must be > 0, got " + std::string(f[0].text), "range");
    if (!h.pga.empty() && !(*pga * kGal > h.pga.back())) {
      fail(l.number, f[0].column, "pga_gal must be strictly increasing, got " + std::string(f[0].text) +
           " after the previous row's value", "range");
    }
    if (!(*freq > 0.0)) {
      fail(l.number, f[1].column, "annual_frequency must be > 0, got " + std::string(f[1].text), "range");
    }
    // An exceedance frequency above 1000 per year (about 3 a day) is no seismic hazard
    // curve; 1e300 overflowed the integration into nan cars per year.
    if (*freq > 1000.0) {
      fail(l.number, f[1].column, "annual_frequency must be at most 1000 per year, got " + std::string(f[1].text),
           "range");
    }
    if (!(*pga <= 1.0e5)) {
      fail(l.number, f[0].column, "pga_gal must be at most 100000 (100 g), got " + std::string(f[0].text), "range");
    }
    if (!h.annual_frequency.empty() && !(*freq < h.annual_frequency.back())) {
      fail(l.number, f[1].column, "annual_frequency must be strictly decreasing (an exceedance frequency), got " +
           std::string(f[1].text) + " after the previous row's value", "range");
    }
    h.pga.push_back(*pga * kGal);
    h.annual_frequency.push_back(*freq);
  }
  if (h.pga.size() < 2) {
    fail(last, 1, "a hazard curve needs at least 2 rows after the header, got " + std::to_string(h.pga.size()),
         "format");
  }
  return h;
}

HazardCurve load_hazard_curve(const std::string& path) {
  return parse_hazard_curve(io_detail::read_file_bytes(path, "hazard file"), path);
}

std::vector<UnitLimitRow> parse_unit_limits(const std::string& text, const std::string& file) {
  auto fail = [&](int line, int column, const std::string& message, const std::string& rule) {
    throw ModelError(file, line, column, message, rule);
  };
  std::vector<std::string_view> names = {"motion", "unit", "x_centre_m", "pga_l_derailment_gal",
                                         "pga_l_deviation_gal", "safe_derailment_gal", "mode",
                                         "max_surface_force_kn", "failed"};
  int last = 1;
  const std::vector<CsvLine> lines = data_lines(text, &last);
  if (lines.empty()) fail(last, 1, "no header line '" + joined(names) + "'", "header");
  const bool with_variant = !lines.front().fields.empty() && lines.front().fields.front().text == "variant";
  if (with_variant) names.insert(names.begin(), "variant");
  check_header(lines.front(), names, fail);
  const std::size_t o = with_variant ? 1 : 0;  // offset of the motion column
  std::vector<UnitLimitRow> rows;
  for (std::size_t r = 1; r < lines.size(); ++r) {
    const CsvLine& l = lines[r];
    const std::vector<Field>& f = l.fields;
    if (f.size() != names.size()) {
      const int col = f.size() > names.size() ? f[names.size()].column : static_cast<int>(l.text.size()) + 1;
      fail(l.number, col, "a row must have " + std::to_string(names.size()) + " fields (" + joined(names) +
           "), got " + std::to_string(f.size()), "format");
    }
    auto number = [&](std::size_t k) {
      const std::optional<double> x = parse_number(f[k].text);
      if (!x) fail(l.number, f[k].column, std::string(names[k]) + " must be a finite number, got " + quoted(f[k].text), "number");
      return *x;
    };
    // An empty limit is none (infinity); a limit is in gal, > 0.
    auto limit = [&](std::size_t k) {
      if (f[k].text.empty()) return kInf;
      const double x = number(k);
      if (!(x > 0.0)) fail(l.number, f[k].column, std::string(names[k]) + " must be > 0 (or empty: none), got " + std::string(f[k].text), "range");
      return x * kGal;
    };
    UnitLimitRow row;
    if (with_variant) row.variant = std::string(f[0].text);
    row.motion = std::string(f[o].text);
    if (row.motion.empty()) fail(l.number, f[o].column, "motion must not be empty", "empty");
    const std::optional<int> unit = parse_int(f[o + 1].text);
    if (!unit) fail(l.number, f[o + 1].column, "unit must be an integer, got " + quoted(f[o + 1].text), "number");
    if (*unit < 0) fail(l.number, f[o + 1].column, "unit must be >= 0, got " + std::to_string(*unit), "range");
    row.limits.unit = *unit;
    row.limits.x = number(o + 2);
    for (std::size_t k : {o + 5, o + 7}) {  // not used here, but a malformed number is refused
      if (!f[k].text.empty()) number(k);
    }
    const std::optional<int> failed = parse_int(f[o + 8].text);
    if (!failed) fail(l.number, f[o + 8].column, "failed must be 0, 1 or 2, got " + quoted(f[o + 8].text), "number");
    if (*failed < 0 || *failed > 2) {
      fail(l.number, f[o + 8].column, "failed must be 0, 1 or 2, got " + std::to_string(*failed), "range");
    }
    // 1: no result; 2: a derailment limit without a deviation one, which the event tree needs.
    row.failed = *failed != 0;
    if (!row.failed) {
      row.limits.pga_derailment = limit(o + 3);
      row.limits.pga_deviation = limit(o + 4);
      if (row.limits.pga_deviation < row.limits.pga_derailment) {
        fail(l.number, f[o + 4].column, "pga_l_deviation_gal " + std::string(f[o + 4].text) +
             " is below pga_l_derailment_gal " + std::string(f[o + 3].text) + " (a deviated car has derailed)",
             "range");
      }
    }
    rows.push_back(std::move(row));
  }
  if (rows.empty()) fail(last, 1, "no data rows after the header", "format");
  return rows;
}

std::vector<UnitLimitRow> load_unit_limits(const std::string& path) {
  return parse_unit_limits(io_detail::read_file_bytes(path, "units file"), path);
}

// ---- The risk file ------------------------------------------------------------------------

namespace {

using io_detail::Bound;
using io_detail::location_of;
using io_detail::MapReader;
using io_detail::SchemaContext;

std::string resolve(const SchemaContext& ctx, const std::string& path) {
  std::filesystem::path p(path);
  if (p.is_relative()) p = std::filesystem::path(ctx.file()).parent_path() / p;
  return p.lexically_normal().string();
}

std::string motion_label(const std::string& variant, const std::string& motion) {
  return "motion '" + motion + "'" + (variant.empty() ? std::string() : " of variant '" + variant + "'");
}

// A fragility study's JSON, read without a fixed key list (it holds far more than is used
// here, and grows); the keys used are required and typed.
class ResultsReader {
 public:
  explicit ResultsReader(const std::string& path) : ctx_(path) {}
  const SchemaContext& context() const { return ctx_; }

  // The value of `key` in the object `map` (`what` names it); required.
  YAML::Node member(const YAML::Node& map, const std::string& key, const std::string& what) const {
    const auto kv = io_detail::peek_key(map, key);
    if (!kv) ctx_.fail(map, "missing key '" + key + "' in " + what, "required");
    return kv->second;
  }
  std::optional<YAML::Node> optional_member(const YAML::Node& map, const std::string& key) const {
    const auto kv = io_detail::peek_key(map, key);
    if (!kv) return std::nullopt;
    return kv->second;
  }
  void require_map(const YAML::Node& node, const std::string& what) const {
    if (!node.IsMap()) ctx_.fail(node, what + " must be a JSON object, got " + io_detail::describe_node(node), "type");
  }
  std::string text(const YAML::Node& node, const std::string& field) const {
    if (!node.IsScalar()) ctx_.fail(node, field + " must be a string, got " + io_detail::describe_node(node), "type");
    return node.Scalar();
  }
  // {"median" (gal), "zeta"} as m/s^2.
  LognormalFragility fit(const YAML::Node& node, const std::string& what) const {
    require_map(node, what);
    LognormalFragility f;
    const YAML::Node median = member(node, "median", what), zeta = member(node, "zeta", what);
    f.theta = io_detail::read_number(ctx_, median, "'median' in " + what, Bound::positive, location_of(median)) * kGal;
    f.beta = io_detail::read_number(ctx_, zeta, "'zeta' in " + what, Bound::positive, location_of(zeta));
    return f;
  }

 private:
  SchemaContext ctx_;
};

struct StateFits {
  bool fitted = false;
  std::string message;
  LognormalFragility mle;
  std::optional<LognormalFragility> joint;
  YAML::Node node;
};

StateFits read_state(const ResultsReader& rr, const YAML::Node& motion, const std::string& key,
                     const std::string& what) {
  StateFits s;
  const std::optional<YAML::Node> node = rr.optional_member(motion, key);
  if (!node) {
    s.message = "no " + key + " curve in the file";
    s.node = motion;
    return s;
  }
  s.node = *node;
  const std::string here = "the " + key + " of " + what;
  rr.require_map(*node, here);
  const YAML::Node fitted = rr.member(*node, "fitted", here);
  s.fitted = io_detail::read_bool(rr.context(), fitted, "'fitted' in " + here, location_of(fitted));
  if (const auto m = rr.optional_member(*node, "message")) s.message = rr.text(*m, "'message' in " + here);
  if (!s.fitted) return s;
  s.mle = rr.fit(rr.member(*node, "mle_gal", here), "'mle_gal' in " + here);
  if (const auto j = rr.optional_member(*node, "joint_gal")) s.joint = rr.fit(*j, "'joint_gal' in " + here);
  return s;
}

std::vector<RiskCurves> read_fragility_results(const std::string& path, const SchemaContext& parent, SourceLocation at) {
  const std::string bytes = io_detail::read_file_bytes(path, "fragility results file '" + path + "'", &parent, at);
  const ResultsReader rr(path);
  const SchemaContext& ctx = rr.context();
  const YAML::Node doc = io_detail::load_single_document(ctx, bytes, "fragility results file");
  rr.require_map(doc, "the fragility results file");
  std::string top_variant;
  if (const auto v = rr.optional_member(doc, "variant")) top_variant = rr.text(*v, "'variant'");
  const YAML::Node motions = rr.member(doc, "motions", "the fragility results file");
  if (!motions.IsSequence()) {
    ctx.fail(motions, "'motions' must be a list, got " + io_detail::describe_node(motions), "type");
  }
  if (motions.size() == 0) ctx.fail(motions, "'motions' is empty: no curves to use", "empty-list");
  std::vector<RiskCurves> out;
  for (std::size_t i = 0; i < motions.size(); ++i) {
    const YAML::Node m = motions[i];
    const std::string what = "motions[" + std::to_string(i) + "]";
    rr.require_map(m, what);
    const YAML::Node name = rr.member(m, "name", what);
    RiskCurves c;
    c.motion = io_detail::read_string(ctx, name, "'name' in " + what, location_of(name));
    c.variant = top_variant;
    if (const auto v = rr.optional_member(m, "variant")) c.variant = rr.text(*v, "'variant' in " + what);
    for (const RiskCurves& o : out) {
      if (o.variant == c.variant && o.motion == c.motion) {
        ctx.fail(name, motion_label(c.variant, c.motion) + " appears twice", "duplicate");
      }
    }
    const std::string label = what + " (" + motion_label(c.variant, c.motion) + ")";
    const StateFits d1 = read_state(rr, m, "derailment", label);
    const StateFits d2 = read_state(rr, m, "deviation", label);
    c.derailment_fitted = d1.fitted;
    const bool joint = d1.fitted && d2.fitted && d1.joint && d2.joint;
    c.fit = joint ? "joint" : "mle";
    if (d1.fitted) c.derailment = joint ? *d1.joint : d1.mle;
    if (d2.fitted) c.deviation = joint ? *d2.joint : d2.mle;
    if (!d1.fitted) c.message = "derailment not fitted" + (d1.message.empty() ? "" : ": " + d1.message);
    else if (!d2.fitted) c.message = "deviation not fitted" + (d2.message.empty() ? "" : ": " + d2.message);
    if (d1.fitted && c.deviation && c.deviation->theta < c.derailment.theta) {
      ctx.fail(d2.node, label + ": the deviation median " + std::to_string(c.deviation->theta / kGal) +
               " gal is below the derailment median " + std::to_string(c.derailment.theta / kGal) + " gal (" +
               c.fit + " fits)", "order");
    }
    out.push_back(std::move(c));
  }
  return out;
}

LognormalFragility read_given_curve(const MapReader& item, const std::string& key, const std::string& what) {
  const MapReader m = item.open(key, "the " + key + " curve of " + what, {"median_gal", "zeta"});
  LognormalFragility f;
  f.theta = m.number("median_gal", Bound::positive) * kGal;
  f.beta = m.number("zeta", Bound::positive);
  return f;
}

std::vector<RiskCurves> read_given_curves(const MapReader& top) {
  const SchemaContext& ctx = top.context();
  const std::vector<YAML::Node> items = top.sequence("curves");
  if (items.empty()) top.fail("curves", "'curves' in the risk file must not be empty", "empty-list");
  std::vector<RiskCurves> out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const std::string what = "curves[" + std::to_string(i) + "]";
    const MapReader m(ctx, items[i], what, {"name", "variant", "derailment", "deviation"},
                      top.item_location("curves", items[i]));
    RiskCurves c;
    c.motion = m.string("name");
    c.variant = m.string_or("variant", "");
    for (const RiskCurves& o : out) {
      if (o.variant == c.variant && o.motion == c.motion) {
        m.fail("name", motion_label(c.variant, c.motion) + " appears twice in 'curves'", "duplicate");
      }
    }
    c.fit = "given";
    c.derailment = read_given_curve(m, "derailment", what);
    if (m.has("deviation")) {
      c.deviation = read_given_curve(m, "deviation", what);
      if (c.deviation->theta < c.derailment.theta) {
        const MapReader d = m.open("deviation", "the deviation curve of " + what, {"median_gal", "zeta"});
        d.fail("median_gal", "the deviation median_gal of " + what + " is below its derailment median_gal " +
               "(deviation is the more severe state)", "order");
      }
    } else {
      c.message = "no deviation curve given";
    }
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace

RiskStudy parse_risk_study(const std::string& text, const std::string& file) {
  const SchemaContext ctx(file);
  const YAML::Node doc = io_detail::load_single_document(ctx, text, "risk file");
  const MapReader top(ctx, doc, "the risk file",
                      {"risk", "description", "hazard", "fragility", "curves", "expected_running_cars",
                       "existing_probability", "units", "costs", "extrapolate"});
  top.choice("risk", {"line"});
  RiskStudy st;
  st.file = file;
  st.description = top.string_or("description", "");

  st.hazard_file = resolve(ctx, top.string("hazard"));
  st.hazard = parse_hazard_curve(io_detail::read_file_bytes(st.hazard_file, "hazard file '" + st.hazard_file + "'",
                                                            &ctx, top.value_location("hazard")),
                                 st.hazard_file);

  if (top.has("fragility") && top.has("curves")) {
    top.fail("curves", "the risk file must have exactly one of fragility, curves (both given; fragility at line " +
             std::to_string(top.key_location("fragility").line) + ")", "conflict");
  }
  if (!top.has("fragility") && !top.has("curves")) {
    ctx.fail(top.location(), "missing required key 'fragility' or 'curves' in the risk file", "required");
  }
  if (top.has("fragility")) {
    st.fragility_file = resolve(ctx, top.string("fragility"));
    st.curves = read_fragility_results(st.fragility_file, ctx, top.value_location("fragility"));
  } else {
    st.curves = read_given_curves(top);
  }

  RiskOptions& o = st.options;
  io_detail::KeyLocations keys;
  top.number_into("expected_running_cars", o.expected_running_cars, Bound::non_negative);
  top.number_into("existing_probability", o.existing_probability, Bound::non_negative);
  top.boolean_into("extrapolate", o.extrapolate);
  io_detail::add_written_keys(top, {"expected_running_cars", "existing_probability"}, keys);
  if (top.has("costs")) {
    const MapReader c = top.open("costs", "the costs section", {"safe", "derailment", "deviation"});
    c.number_into("safe", o.costs.safe, Bound::non_negative);
    c.number_into("derailment", o.costs.derailment, Bound::non_negative);
    c.number_into("deviation", o.costs.deviation, Bound::non_negative);
  }
  if (std::string why; !o.IsValid(&why)) {
    ctx.fail(io_detail::locate_option(why, keys, top.location()), "invalid risk options: " + why, "risk-option");
  }

  if (top.has("units")) {
    st.units_file = resolve(ctx, top.string("units"));
    st.units = parse_unit_limits(io_detail::read_file_bytes(st.units_file, "units file '" + st.units_file + "'",
                                                            &ctx, top.value_location("units")),
                                 st.units_file);
  }
  return st;
}

RiskStudy load_risk_study(const std::string& path) {
  return parse_risk_study(io_detail::read_file_bytes(path, "risk file"), path);
}

}  // namespace railquake
