#include "railquake/io/vehicle_file.h"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "railquake/contact/contact_geometry.h"
#include "yaml_schema.h"

namespace railquake {

using io_detail::Bound;
using io_detail::KeyLocations;
using io_detail::MapReader;
using io_detail::SchemaContext;

namespace {

// One number of the schema: its key (the struct field's name) and the reader's bound,
// which is the one VehicleParameters::IsValid / WheelRailParameters::IsValid apply, so that
// a single bad value is reported at its own line by the reader itself.
template <class Struct>
struct NumberField {
  const char* key;
  double Struct::*member;
  Bound bound;
};

using VP = VehicleParameters;
using WP = WheelRailParameters;

const std::vector<NumberField<VP>>& vehicle_numbers() {
  static const std::vector<NumberField<VP>> fields = {
      {"body_mass", &VP::body_mass, Bound::positive},
      {"body_roll_inertia", &VP::body_roll_inertia, Bound::positive},
      {"body_pitch_inertia", &VP::body_pitch_inertia, Bound::positive},
      {"body_yaw_inertia", &VP::body_yaw_inertia, Bound::positive},
      {"truck_mass", &VP::truck_mass, Bound::positive},
      {"truck_roll_inertia", &VP::truck_roll_inertia, Bound::positive},
      {"truck_pitch_inertia", &VP::truck_pitch_inertia, Bound::positive},
      {"truck_yaw_inertia", &VP::truck_yaw_inertia, Bound::positive},
      {"wheelset_mass", &VP::wheelset_mass, Bound::positive},
      {"wheelset_roll_inertia", &VP::wheelset_roll_inertia, Bound::positive},
      {"wheelset_yaw_inertia", &VP::wheelset_yaw_inertia, Bound::positive},
      {"wheelset_spin_inertia", &VP::wheelset_spin_inertia, Bound::non_negative},
      {"car_length", &VP::car_length, Bound::positive},
      {"truck_half_distance", &VP::truck_half_distance, Bound::positive},
      {"half_wheelbase", &VP::half_wheelbase, Bound::positive},
      {"primary_half_span", &VP::primary_half_span, Bound::positive},
      {"air_spring_half_span", &VP::air_spring_half_span, Bound::positive},
      {"yaw_damper_half_span", &VP::yaw_damper_half_span, Bound::positive},
      {"body_cg_height", &VP::body_cg_height, Bound::positive},
      {"truck_cg_height", &VP::truck_cg_height, Bound::positive},
      {"air_spring_height", &VP::air_spring_height, Bound::non_negative},
      {"lateral_damper_height", &VP::lateral_damper_height, Bound::non_negative},
      {"stopper_height", &VP::stopper_height, Bound::non_negative},
      {"yaw_damper_height", &VP::yaw_damper_height, Bound::non_negative},
      {"air_spring_vertical", &VP::air_spring_vertical, Bound::positive},
      {"air_spring_lateral", &VP::air_spring_lateral, Bound::non_negative},
      {"air_spring_longitudinal", &VP::air_spring_longitudinal, Bound::non_negative},
      {"air_spring_vertical_damping", &VP::air_spring_vertical_damping, Bound::non_negative},
      {"lateral_damping", &VP::lateral_damping, Bound::non_negative},
      {"yaw_damping_low", &VP::yaw_damping_low, Bound::positive},
      {"yaw_damping_knee", &VP::yaw_damping_knee, Bound::positive},
      {"yaw_damping_high", &VP::yaw_damping_high, Bound::non_negative},
      {"yaw_damper_series_stiffness", &VP::yaw_damper_series_stiffness, Bound::positive},
      {"stopper_gap", &VP::stopper_gap, Bound::non_negative},
      {"air_spring_bump_gap", &VP::air_spring_bump_gap, Bound::non_negative},
      {"air_spring_rebound_gap", &VP::air_spring_rebound_gap, Bound::non_negative},
      {"anti_roll_bar_stiffness", &VP::anti_roll_bar_stiffness, Bound::non_negative},
      {"anti_roll_bar_damping", &VP::anti_roll_bar_damping, Bound::non_negative},
      {"axle_spring_vertical", &VP::axle_spring_vertical, Bound::positive},
      {"axle_damping_vertical", &VP::axle_damping_vertical, Bound::non_negative},
      {"axle_box_longitudinal", &VP::axle_box_longitudinal, Bound::non_negative},
      {"axle_box_lateral", &VP::axle_box_lateral, Bound::non_negative},
      {"coupler_height", &VP::coupler_height, Bound::non_negative},
      {"coupler_lateral", &VP::coupler_lateral, Bound::non_negative},
      {"coupler_vertical", &VP::coupler_vertical, Bound::non_negative},
      {"intercar_yaw_damping", &VP::intercar_yaw_damping, Bound::non_negative},
      {"intercar_damper_half_span", &VP::intercar_damper_half_span, Bound::non_negative},
  };
  return fields;
}

const std::vector<NumberField<WP>>& contact_numbers() {
  static const std::vector<NumberField<WP>> fields = {
      {"nominal_radius", &WP::nominal_radius, Bound::positive},
      {"contact_half_distance", &WP::contact_half_distance, Bound::positive},
      {"hertz_G", &WP::hertz_G, Bound::positive},
      {"reference_load", &WP::reference_load, Bound::positive},
      {"f11", &WP::f11, Bound::non_negative},
      {"f22", &WP::f22, Bound::non_negative},
      {"f23", &WP::f23, Bound::non_negative},
      {"friction", &WP::friction, Bound::non_negative},
      {"creep_speed_floor", &WP::creep_speed_floor, Bound::positive},
      {"flange_clearance", &WP::flange_clearance, Bound::non_negative},
      {"flange_height", &WP::flange_height, Bound::positive},
      {"rail_lateral_stiffness", &WP::rail_lateral_stiffness, Bound::positive},
      {"max_compression", &WP::max_compression, Bound::positive},
      {"flange_slip_speed", &WP::flange_slip_speed, Bound::positive},
      {"flange_tip_rounding", &WP::flange_tip_rounding, Bound::positive},
      {"flange_creep_fade", &WP::flange_creep_fade, Bound::positive},
      {"rail_head_width", &WP::rail_head_width, Bound::positive},
  };
  return fields;
}

constexpr double kDegree = std::numbers::pi / 180.0;
// make_tabulated_geometry's limit on |contact angle| [rad].
constexpr double kMaxTableAngle = 1.5;

template <class Struct>
std::vector<std::string> keys_of(const std::vector<NumberField<Struct>>& fields) {
  std::vector<std::string> keys;
  for (const auto& f : fields) keys.emplace_back(f.key);
  return keys;
}

std::string number_text(const YAML::Node& n) { return n.IsScalar() ? n.Scalar() : "?"; }

std::shared_ptr<const ContactGeometry> read_tread(const MapReader& contact) {
  const SchemaContext& ctx = contact.context();
  const std::string what = "'tread' in " + contact.what();
  const MapReader t = contact.open("tread", what, {"conical", "table"});
  if (t.has("conical") == t.has("table")) {
    ctx.fail(t.location(), what + " must have exactly one of conical, table", "tread");
  }
  if (t.has("conical")) {
    const double gamma = t.number("conical", Bound::non_negative);
    if (!(gamma < 1.0)) {
      t.fail("conical", t.field("conical") + " (the tread gradient) must be < 1, got " +
                            number_text(t.value("conical")),
             "range");
    }
    return make_conical_tread(gamma);
  }
  const MapReader table =
      t.open("table", "the tread table", {"eta", "radius_change", "angle_deg"});
  table.value("eta");  // all three required
  table.value("radius_change");
  table.value("angle_deg");
  const std::vector<double> eta = table.number_list("eta");
  const std::vector<double> radius_change = table.number_list("radius_change");
  std::vector<double> angle = table.number_list("angle_deg");
  if (eta.size() < 2) table.fail("eta", "'eta' in the tread table needs at least 2 points", "table");
  for (const char* key : {"radius_change", "angle_deg"}) {
    const std::size_t n = table.sequence(key).size();
    if (n != eta.size()) {
      table.fail(key, std::string("'") + key + "' in the tread table has " + std::to_string(n) +
                          " items but 'eta' has " + std::to_string(eta.size()),
                 "table");
    }
  }
  const auto eta_items = table.sequence("eta");
  for (std::size_t i = 1; i < eta.size(); ++i) {
    if (!(eta[i] > eta[i - 1])) {
      ctx.fail(table.item_location("eta", eta_items[i]),
               "'eta' in the tread table must be strictly increasing: eta[" + std::to_string(i) +
                   "] = " + eta_items[i].Scalar() + " after " + eta_items[i - 1].Scalar(),
               "table");
    }
  }
  const auto angle_items = table.sequence("angle_deg");
  for (std::size_t i = 0; i < angle.size(); ++i) {
    angle[i] *= kDegree;
    if (!(std::abs(angle[i]) < kMaxTableAngle)) {
      ctx.fail(table.item_location("angle_deg", angle_items[i]),
               "'angle_deg[" + std::to_string(i) +
                   "]' in the tread table must be within +-85.9 degrees (1.5 rad), got " +
                   angle_items[i].Scalar(),
               "range");
    }
  }
  try {
    return make_tabulated_geometry(eta, radius_change, angle);
  } catch (const std::invalid_argument& e) {
    ctx.fail(table.location(), std::string("the tread table: ") + e.what(), "table");
  }
}

void read_contact(const MapReader& vehicle, WheelRailParameters& p, KeyLocations& written) {
  std::vector<std::string> keys = keys_of(contact_numbers());
  keys.emplace_back("flange_angle_deg");
  keys.emplace_back("tread");
  const MapReader c = vehicle.open("contact", "the contact section", keys);
  for (const auto& f : contact_numbers()) c.number_into(f.key, p.*f.member, f.bound);
  if (c.has("flange_angle_deg")) {
    const double degrees = c.number("flange_angle_deg", Bound::positive);
    if (!(degrees < 90.0)) {
      c.fail("flange_angle_deg", c.field("flange_angle_deg") + " must be < 90, got " +
                                     number_text(c.value("flange_angle_deg")),
             "range");
    }
    p.flange_angle = degrees * kDegree;
    written.emplace_back("flange_angle", c.value_location("flange_angle_deg"));
  }
  if (c.has("tread")) {
    p.geometry = read_tread(c);
    written.emplace_back("geometry", c.value_location("tread"));
  }
  io_detail::add_written_keys(c, keys_of(contact_numbers()), written);
}

void read_stopper_table(const MapReader& m, VehicleParameters& p) {
  const SchemaContext& ctx = m.context();
  if (m.has("stopper_displacement")) {
    p.stopper_displacement = m.number_list("stopper_displacement", Bound::positive);
  }
  if (m.has("stopper_force")) p.stopper_force = m.number_list("stopper_force", Bound::non_negative);
  const char* named = m.has("stopper_force") && !m.has("stopper_displacement")
                          ? "stopper_force"
                          : "stopper_displacement";
  if (p.stopper_displacement.empty()) {
    m.fail(named, "'stopper_displacement' in " + m.what() + " needs at least 1 point", "table");
  }
  if (p.stopper_displacement.size() != p.stopper_force.size()) {
    m.fail(named,
           "'stopper_force' in " + m.what() + " has " + std::to_string(p.stopper_force.size()) +
               " items but 'stopper_displacement' has " +
               std::to_string(p.stopper_displacement.size()) +
               (m.has("stopper_force") && m.has("stopper_displacement")
                    ? ""
                    : " (the other list is the default's: give both)"),
           "table");
  }
  // Per point, when the file wrote the displacements (the default table is valid with the
  // default gap; a changed gap alone is left to IsValid, which names stopper_gap).
  if (!m.has("stopper_displacement")) return;
  const auto items = m.sequence("stopper_displacement");
  for (std::size_t i = 0; i < items.size(); ++i) {
    const SourceLocation at = m.item_location("stopper_displacement", items[i]);
    const std::string item = "stopper_displacement[" + std::to_string(i) + "] = " + items[i].Scalar();
    if (i > 0 && !(p.stopper_displacement[i] > p.stopper_displacement[i - 1])) {
      ctx.fail(at, "'stopper_displacement' in " + m.what() + " must be strictly increasing: " +
                       item + " after " + items[i - 1].Scalar(),
               "table");
    }
    if (!(p.stopper_displacement[i] > p.stopper_gap)) {
      char gap[32];
      std::snprintf(gap, sizeof gap, "%.6g", p.stopper_gap);
      ctx.fail(at, "'stopper_displacement' in " + m.what() + " must exceed stopper_gap (" +
                       gap + "): " + item,
               "table");
    }
  }
}

// One side of the air-spring stroke stops: `<side>_stroke` and `<side>_force` lists
// (side "air_spring_bump" or "air_spring_rebound"), checked point by point where the file
// wrote them, so that a bad point is reported at its own line; what the file left out is
// the default's, and the cross-field rules it then breaks are IsValid's.
void read_stroke_stop_table(const MapReader& m, const std::string& side, double gap,
                            std::vector<double>& strokes, std::vector<double>& forces) {
  const SchemaContext& ctx = m.context();
  const std::string stroke_key = side + "_stroke", force_key = side + "_force";
  if (m.has(stroke_key)) strokes = m.number_list(stroke_key, Bound::positive);
  if (m.has(force_key)) forces = m.number_list(force_key, Bound::positive);
  if (!m.has(stroke_key) && !m.has(force_key)) return;
  const std::string named = m.has(stroke_key) ? stroke_key : force_key;
  if (strokes.empty()) {
    m.fail(named, "'" + stroke_key + "' in " + m.what() + " needs at least 1 point", "table");
  }
  if (strokes.size() != forces.size()) {
    m.fail(named,
           "'" + force_key + "' in " + m.what() + " has " + std::to_string(forces.size()) +
               " items but '" + stroke_key + "' has " + std::to_string(strokes.size()) +
               (m.has(stroke_key) && m.has(force_key) ? ""
                                                      : " (the other list is the default's: give both)"),
           "table");
  }
  if (m.has(stroke_key)) {
    const auto items = m.sequence(stroke_key);
    for (std::size_t i = 0; i < items.size(); ++i) {
      const SourceLocation at = m.item_location(stroke_key, items[i]);
      const std::string item = stroke_key + "[" + std::to_string(i) + "] = " + items[i].Scalar();
      if (i > 0 && !(strokes[i] > strokes[i - 1])) {
        ctx.fail(at, "'" + stroke_key + "' in " + m.what() + " must be strictly increasing: " + item +
                         " after " + items[i - 1].Scalar(),
                 "table");
      }
      if (!(strokes[i] > gap)) {
        char g[32];
        std::snprintf(g, sizeof g, "%.6g", gap);
        ctx.fail(at, "'" + stroke_key + "' in " + m.what() + " must exceed " + side + "_gap (" + g +
                         "): " + item,
                 "table");
      }
    }
  }
  if (m.has(force_key)) {
    const auto items = m.sequence(force_key);
    for (std::size_t i = 1; i < items.size(); ++i) {
      if (!(forces[i] > forces[i - 1])) {
        ctx.fail(m.item_location(force_key, items[i]),
                 "'" + force_key + "' in " + m.what() + " must be strictly increasing: " + force_key +
                     "[" + std::to_string(i) + "] = " + items[i].Scalar() + " after " +
                     items[i - 1].Scalar(),
                 "table");
      }
    }
  }
}

const std::vector<std::string>& stroke_stop_lists() {
  static const std::vector<std::string> keys = {"air_spring_bump_stroke", "air_spring_bump_force",
                                                "air_spring_rebound_stroke", "air_spring_rebound_force"};
  return keys;
}

}  // namespace

namespace io_detail {

VehicleParameters read_vehicle(const SchemaContext& ctx, const YAML::Node& node,
                               SourceLocation at) {
  std::vector<std::string> keys = {"name", "description"};
  for (const auto& k : keys_of(vehicle_numbers())) keys.push_back(k);
  for (const char* k : {"stopper_displacement", "stopper_force", "air_spring_stops", "finite_rotations"})
    keys.emplace_back(k);
  for (const auto& k : stroke_stop_lists()) keys.push_back(k);
  keys.emplace_back("contact");
  const MapReader m(ctx, node, "the vehicle", keys, at);

  VehicleParameters p;
  m.string_or("name", "");  // informational; checked for type only
  m.string_or("description", "");
  for (const auto& f : vehicle_numbers()) m.number_into(f.key, p.*f.member, f.bound);
  read_stopper_table(m, p);
  m.boolean_into("air_spring_stops", p.air_spring_stops);
  m.boolean_into("finite_rotations", p.finite_rotations);
  read_stroke_stop_table(m, "air_spring_bump", p.air_spring_bump_gap, p.air_spring_bump_stroke,
                         p.air_spring_bump_force);
  read_stroke_stop_table(m, "air_spring_rebound", p.air_spring_rebound_gap,
                         p.air_spring_rebound_stroke, p.air_spring_rebound_force);
  KeyLocations written;
  if (m.has("contact")) read_contact(m, p.contact, written);
  add_written_keys(m, keys_of(vehicle_numbers()), written);
  add_written_keys(m, {"stopper_displacement", "stopper_force", "air_spring_stops", "finite_rotations"}, written);
  add_written_keys(m, stroke_stop_lists(), written);

  // Cross-field rules (wheelbase within the car...) are IsValid's: point at the key its
  // message names first, else at the vehicle map.
  std::string error;
  if (!p.IsValid(&error)) {
    ctx.fail(locate_option(error, written, m.location()), "invalid vehicle parameters: " + error,
             "vehicle-parameter");
  }
  return p;
}

}  // namespace io_detail

VehicleParameters parse_vehicle(const std::string& text, const std::string& file_name_for_messages) {
  const SchemaContext ctx(file_name_for_messages);
  const YAML::Node root = io_detail::load_single_document(ctx, text, "vehicle file");
  try {
    return io_detail::read_vehicle(ctx, root, {});
  } catch (const YAML::Exception& e) {
    ctx.fail(SourceLocation{e.mark.line + 1, e.mark.column + 1}, "YAML: " + e.msg, "yaml");
  }
}

VehicleParameters load_vehicle(const std::string& path) {
  return parse_vehicle(io_detail::read_file_bytes(path, "vehicle file"), path);
}

}  // namespace railquake
