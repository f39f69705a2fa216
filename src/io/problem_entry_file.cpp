#include "railquake/io/problem_entry_file.h"

#include <filesystem>

#include "integrator_section.h"
#include "yaml_schema.h"

namespace railquake {

using io_detail::Bound;
using io_detail::MapReader;
using io_detail::SchemaContext;

std::string read_problem_file(const std::string& path) { return io_detail::read_file_bytes(path, "problem file"); }

bool is_problem_entry_text(const std::string& text) {
  try {
    const YAML::Node root = YAML::Load(text);
    return root.IsMap() && root["problem"].IsDefined();
  } catch (const YAML::Exception&) {
    return false;  // the model reader then reports the syntax error with its location
  }
}

ProblemEntry parse_problem_entry(const std::string& text, const std::string& file,
                                 const IdaOptions& ida_defaults, const NewmarkOptions& newmark_defaults) {
  const SchemaContext ctx(file);
  const YAML::Node root = io_detail::load_single_document(ctx, text, "catalogue entry file");
  const MapReader top(ctx, root, "the catalogue entry",
                      {"problem", "name", "description", "line", "motion", "sub_case", "cars",
                       "speed_kmh", "lead_time", "tail_time", "integrator"});
  ProblemEntry e;
  e.file = file;
  e.kind = top.choice("problem", {"coupled_sub_case"});
  e.name = top.string("name");
  e.description = top.string_or("description", "");
  std::filesystem::path line(top.string("line"));
  if (line.is_relative()) line = std::filesystem::path(file).parent_path() / line;
  e.line = line.lexically_normal().string();
  io_detail::read_file_bytes(e.line, "line file", &ctx, top.value_location("line"));
  e.motion = io_detail::read_motion_spec(top, "motion");
  e.motion.quantity = MotionQuantity::acceleration;
  e.sub_case = static_cast<int>(top.integer("sub_case", 0, 1'000'000));
  e.cars = static_cast<int>(top.integer_or("cars", e.cars, 1, 16));
  e.speed = top.number_or("speed_kmh", e.speed * 3.6, Bound::non_negative) / 3.6;
  e.lead_time = top.number_or("lead_time", e.lead_time, Bound::non_negative);
  e.tail_time = top.number_or("tail_time", e.tail_time, Bound::non_negative);
  if (!(e.lead_time + e.tail_time > 0.0))
    ctx.fail(top.location(), "lead_time + tail_time must be > 0", "range");
  e.ida = ida_defaults;
  e.newmark = newmark_defaults;
  if (top.has("integrator")) {
    const MapReader s = top.open("integrator", "the integrator section", {"method", "output_interval", "ida", "newmark"});
    parse_integrator_method(s.choice_or("method", to_string(e.method), integrator_names()), &e.method);
    e.output_interval = s.number_or("output_interval", e.output_interval, Bound::positive);
    io_detail::KeyLocations ida_keys, newmark_keys;
    io_detail::add_written_keys(s, {"output_interval"}, ida_keys);
    newmark_keys = ida_keys;
    io_detail::read_ida_section(s, e.ida, &ida_keys);
    io_detail::read_newmark_section(s, e.newmark, &newmark_keys);
    e.ida.output_interval = e.newmark.output_interval = e.output_interval;
    IdaOptions i = e.ida;
    i.t_start = 0.0;
    i.t_end = e.lead_time + e.tail_time;
    NewmarkOptions n = e.newmark;
    n.t_start = 0.0;
    n.t_end = i.t_end;
    std::string why;
    const SourceLocation at = top.key_location("integrator");
    if (!i.IsValid(&why))
      ctx.fail(io_detail::locate_option(why, ida_keys, at), "invalid ida options: " + why, "integrator-option");
    if (!n.IsValid(&why))
      ctx.fail(io_detail::locate_option(why, newmark_keys, at), "invalid newmark options: " + why,
               "integrator-option");
  }
  e.ida.output_interval = e.newmark.output_interval = e.output_interval;
  return e;
}

}  // namespace railquake
