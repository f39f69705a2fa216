#include "railquake/io/model_file.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <unordered_map>
#include <utility>

#include "railquake/contact/ground_point_contact.h"
#include "railquake/contact/hertz_spring.h"
#include "railquake/elements/body.h"
#include "railquake/elements/end_point.h"
#include "railquake/elements/external_force.h"
#include "railquake/elements/gap_spring.h"
#include "railquake/elements/point_mass.h"
#include "railquake/elements/rigid_body.h"
#include "railquake/elements/spring_damper.h"
#include "railquake/structure/block_support.h"
#include "railquake/structure/trilinear.h"
#include "railquake/system/constants.h"
#include "railquake/integrators/linear_solver.h"
#include "railquake/seismic/time_function.h"
#include "railquake/io/vehicle_file.h"
#include "railquake/track/moving_load.h"
#include "integrator_section.h"
#include "yaml_schema.h"

namespace railquake {

using io_detail::Bound;
using io_detail::MapReader;
using io_detail::SchemaContext;
using io_detail::KeyLocations;
using io_detail::add_written_keys;
using io_detail::locate_option;
using io_detail::location_of;

namespace {

const std::vector<std::string> kLinearSolvers = {"klu", "dense"};
constexpr long long kMaxCount = 100'000'000;  // a sanity cap for counts (elements, steps)

LinearSolverKind linear_solver_of(const std::string& s) {
  LinearSolverKind k = LinearSolverKind::klu;
  parse_linear_solver(s, k);  // s is one of kLinearSolvers, checked by choice()
  return k;
}

// factor * f(t), with its rate: a ground acceleration as the inertial force -m a(t).
class ScaledTimeFunction final : public TimeFunction {
 public:
  ScaledTimeFunction(double factor, std::shared_ptr<const TimeFunction> f)
      : factor_(factor), f_(std::move(f)) {}
  double value(double t) const override { return factor_ * f_->value(t); }
  double rate(double t) const override { return factor_ * f_->rate(t); }
  std::string describe() const override {
    std::ostringstream s;
    s.precision(17);
    s << factor_ << " x " << f_->describe();
    return s.str();
  }

 private:
  double factor_;
  std::shared_ptr<const TimeFunction> f_;
};

// The two columns of a table map ({x: [...], value: [...]} or {times, values}): both
// required, at least 2 points, equal lengths, the first strictly increasing; each failure
// located at the offending item.
std::pair<std::vector<double>, std::vector<double>> read_table_columns(
    const MapReader& t, const std::string& field, const std::string& x_key,
    const std::string& y_key) {
  t.value(x_key);
  t.value(y_key);
  std::vector<double> x = t.number_list(x_key);
  std::vector<double> y = t.number_list(y_key);
  if (x.size() < 2) {
    t.fail(x_key, "'" + x_key + "' in table of " + field + " needs at least 2 points", "table");
  }
  if (y.size() != x.size()) {
    t.fail(y_key,
           "'" + y_key + "' in table of " + field + " has " + std::to_string(y.size()) +
               " items but '" + x_key + "' has " + std::to_string(x.size()),
           "table");
  }
  const auto items = t.sequence(x_key);
  for (std::size_t i = 1; i < x.size(); ++i) {
    if (!(x[i] > x[i - 1])) {
      t.context().fail(t.item_location(x_key, items[i]),
                       "'" + x_key + "' in table of " + field + " must be strictly increasing: " +
                           x_key + "[" + std::to_string(i) + "] = " + items[i].Scalar() +
                           " after " + items[i - 1].Scalar(),
                       "table");
    }
  }
  return {std::move(x), std::move(y)};
}

class ModelBuilder {
 public:
  ModelBuilder(const SchemaContext& ctx, Model& model) : ctx_(ctx), model_(model) {}
  void build(const YAML::Node& root);

 private:
  using BuildFn = void (ModelBuilder::*)(const MapReader&);
  struct ComponentKind {
    std::string type;
    std::vector<std::string> keys;  // besides `type` and `name`
    BuildFn build;
    // Makes DOFs of its own: built in the first pass, so that any component (whatever its
    // place in the file) can name them.
    bool makes_dofs = false;
  };
  static const std::vector<ComponentKind>& component_kinds();
  static std::vector<std::string> component_type_names();

  void read_train(const MapReader& top);
  void read_vehicle_into(const MapReader& train, ModelTrain& out) const;
  std::shared_ptr<const RailInput> read_rails(const MapReader& train) const;
  std::shared_ptr<const LineFunction> line_function(const MapReader& m,
                                                    const std::string& key) const;
  void read_dofs(const MapReader& top);
  void read_components(const MapReader& top);
  void read_integrator(const MapReader& top);
  void read_static(const MapReader& top);
  void read_outputs(const MapReader& top);
  void default_output_dofs();
  void check_inertia() const;
  void check_block_masses() const;

  void build_point_mass(const MapReader& m);
  void build_spring_damper(const MapReader& m);
  void build_gap_spring(const MapReader& m);
  void build_hertz_spring(const MapReader& m);
  void build_external_force(const MapReader& m);
  void build_beam_line(const MapReader& m);
  void build_moving_force(const MapReader& m);
  void build_moving_spring(const MapReader& m);
  void build_block_support(const MapReader& m);
  void build_rocking_block(const MapReader& m);

  DofId dof_ref(const MapReader& m, const std::string& key) const;
  DofId dof_by_name(const std::string& name, const std::string& field, SourceLocation at) const;
  EndPoint end_ref(const MapReader& m, const std::string& key) const;
  void check_two_ends(const MapReader& m, const EndPoint& a, const EndPoint& b) const;
  // `quantity`: when the value is a {motion: ...}, the quantity it must give (rule
  // "quantity" otherwise): a support's ground displacement, a block's ground acceleration.
  std::shared_ptr<const TimeFunction> time_function(
      const MapReader& m, const std::string& key,
      std::optional<MotionQuantity> quantity = std::nullopt) const;
  const BeamLine& beam_ref(const MapReader& m, const std::string& key) const;
  MovingLoadPath load_path(const MapReader& m) const;

  // Adds a component built by `make`; a rule the core enforces beyond the reader's own
  // (any exception from its constructor) becomes a ModelError at the component.
  template <class Make>
  void add_component(const MapReader& m, Make make);
  void register_dof(const std::string& name, SourceLocation at);
  // The DOF `dof` that a component will make must be free (rule "duplicate-dof" at `key`'s
  // value otherwise).
  void check_free_dof(const MapReader& m, const std::string& key, const std::string& dof) const;

  const SchemaContext& ctx_;
  Model& model_;
  std::unordered_map<std::string, SourceLocation> dof_origin_;
  std::vector<std::pair<DofId, SourceLocation>> declared_dofs_;  // from `dofs:`
  std::vector<DofId> inertia_dofs_;                              // carry a point_mass
  std::unordered_map<DofId, double> point_mass_total_;           // kg of point_mass per DOF
  struct BlockMassCheck {
    DofId dof;
    double mass;
    std::string what;
    SourceLocation at;  // the support's `mass` value
  };
  std::vector<BlockMassCheck> block_masses_;                     // from block_support
  std::vector<DofId> body_output_dofs_;                          // rocking blocks' DOFs
  std::unordered_map<std::string, std::size_t> beam_index_;
  std::unordered_map<std::string, SourceLocation> component_names_;
  std::unordered_map<std::string, std::string> component_what_;  // name -> what
  std::string current_name_;  // name of the component being built ("" = none)
  SourceLocation integrator_section_;
  double output_interval_ = 1e-3;
};

const std::vector<ModelBuilder::ComponentKind>& ModelBuilder::component_kinds() {
  static const std::vector<ComponentKind> kinds = {
      {"point_mass", {"dof", "mass", "gravity"}, &ModelBuilder::build_point_mass},
      {"spring_damper", {"a", "b", "stiffness", "damping", "rest_length"},
       &ModelBuilder::build_spring_damper},
      {"gap_spring", {"a", "b", "gap", "k_free", "k_contact", "side", "c_contact"},
       &ModelBuilder::build_gap_spring},
      {"hertz_spring", {"a", "b", "G", "offset", "max_compression"},
       &ModelBuilder::build_hertz_spring},
      {"external_force", {"dof", "force"}, &ModelBuilder::build_external_force},
      {"beam_line",
       {"x_start", "element_length", "elements", "EI", "mass_per_length", "alpha_m", "beta_k",
        "pinned_nodes", "clamped_nodes"},
       &ModelBuilder::build_beam_line, true},
      {"moving_force", {"beam", "x0", "speed", "force", "window_elements"},
       &ModelBuilder::build_moving_force},
      {"moving_spring",
       {"beam", "rider", "x0", "speed", "stiffness", "damping", "window_elements"},
       &ModelBuilder::build_moving_spring},
      {"block_support",
       {"dof", "mass", "seismic_coefficient", "period", "law", "damping_ratio",
        "unloading_exponent", "ground"},
       &ModelBuilder::build_block_support},
      {"rocking_block",
       {"width", "height", "mass", "hertz_G", "friction", "slip_speed", "initial_tilt",
        "ground_acceleration"},
       &ModelBuilder::build_rocking_block, true},
  };
  return kinds;
}

std::vector<std::string> ModelBuilder::component_type_names() {
  std::vector<std::string> names;
  for (const auto& k : component_kinds()) names.push_back(k.type);
  return names;
}

void ModelBuilder::build(const YAML::Node& root) {
  const MapReader top(ctx_, root, "the model",
                      {"name", "description", "train", "dofs", "components", "integrator",
                       "static_start", "static_options", "outputs"});
  model_.name = top.string("name");
  model_.description = top.string_or("description", "");
  // The train first: its DOFs can then be named by `components` and `outputs`, and a
  // `dofs` entry that takes one of its names is reported at that entry.
  read_train(top);
  read_dofs(top);
  read_components(top);
  check_inertia();
  check_block_masses();
  read_integrator(top);
  read_static(top);
  read_outputs(top);
}

void ModelBuilder::read_vehicle_into(const MapReader& t, ModelTrain& out) const {
  if (!t.has("vehicle")) return;  // the default car
  const YAML::Node& v = t.value("vehicle");
  const SourceLocation at = t.value_location("vehicle");
  if (v.IsMap()) {
    out.vehicle = io_detail::read_vehicle(ctx_, v, at);
    return;
  }
  if (!v.IsScalar() || v.Scalar().empty()) {
    t.fail("vehicle",
           t.field("vehicle") + " must be a vehicle file (a path) or a map of vehicle "
                                "parameters, got " + io_detail::describe_node(v),
           "type");
  }
  // Relative to the model file, so that a model and its vehicle move together.
  std::filesystem::path path(v.Scalar());
  if (path.is_relative()) path = std::filesystem::path(ctx_.file()).parent_path() / path;
  const std::string resolved = path.lexically_normal().string();
  const std::string bytes =
      io_detail::read_file_bytes(resolved, "vehicle file '" + resolved + "'", &ctx_, at);
  out.vehicle = parse_vehicle(bytes, resolved);  // its errors are located in that file
  out.vehicle_file = resolved;
  out.vehicle_hash = fnv1a64(bytes);
}

std::shared_ptr<const LineFunction> ModelBuilder::line_function(const MapReader& m,
                                                                const std::string& key) const {
  const std::string field = m.field(key);
  const YAML::Node& v = m.value(key);
  if (!v.IsMap()) {
    m.fail(key,
           field + " must be a line function {sine: {...}} or {table: {...}}, got " +
               io_detail::describe_node(v),
           "type");
  }
  const MapReader f = m.open(key, field, {"sine", "table"});
  if (f.has("sine") == f.has("table")) {
    ctx_.fail(f.location(), field + " must have exactly one of sine, table", "line-function");
  }
  if (f.has("sine")) {
    const MapReader s = f.open("sine", "sine of " + field, {"amplitude", "wavelength", "phase"});
    return make_sine_irregularity(s.number("amplitude"), s.number("wavelength", Bound::positive),
                                  s.number_or("phase", 0.0));
  }
  const MapReader t = f.open("table", "table of " + field, {"x", "value"});
  const auto [x, value] = read_table_columns(t, field, "x", "value");
  try {
    return make_table_irregularity(x, value);
  } catch (const std::invalid_argument& e) {
    ctx_.fail(t.location(), "table of " + field + ": " + e.what(), "table");
  }
}

std::shared_ptr<const RailInput> ModelBuilder::read_rails(const MapReader& t) const {
  PrescribedRailsSpec spec;
  if (t.has("rails")) {
    const MapReader r = t.open("rails", "the rails section",
                               {"lateral", "vertical", "alignment", "alignment_left",
                                "alignment_right", "level", "level_left", "level_right"});
    if (r.has("lateral")) spec.lateral = time_function(r, "lateral");
    if (r.has("vertical")) spec.vertical = time_function(r, "vertical");
    // `alignment` / `level` set both rails; the per-rail keys set one. Not both.
    const struct {
      const char* both;
      const char* left;
      const char* right;
      std::shared_ptr<const LineFunction>* out_left;
      std::shared_ptr<const LineFunction>* out_right;
    } irregularities[] = {
        {"alignment", "alignment_left", "alignment_right", &spec.alignment_left,
         &spec.alignment_right},
        {"level", "level_left", "level_right", &spec.level_left, &spec.level_right},
    };
    for (const auto& irr : irregularities) {
      if (r.has(irr.both)) {
        for (const char* one : {irr.left, irr.right}) {
          if (r.has(one)) {
            r.fail(one,
                   r.field(one) + " conflicts with '" + irr.both + "' (line " +
                       std::to_string(r.key_location(irr.both).line) +
                       "), which sets both rails",
                   "conflict");
          }
        }
        *irr.out_left = *irr.out_right = line_function(r, irr.both);
      }
      if (r.has(irr.left)) *irr.out_left = line_function(r, irr.left);
      if (r.has(irr.right)) *irr.out_right = line_function(r, irr.right);
    }
  }
  return std::make_shared<PrescribedRails>(std::move(spec));
}

void ModelBuilder::read_train(const MapReader& top) {
  if (!top.has("train")) return;
  const SourceLocation section = top.key_location("train");
  const MapReader t = top.open("train", "the train section",
                               {"vehicle", "cars", "speed_kmh", "speed", "direction", "x_front",
                                "rails", "monitor"});
  ModelTrain train;
  read_vehicle_into(t, train);

  train.spec.cars = static_cast<int>(t.integer_or("cars", 1, 1, 16));
  if (t.has("speed_kmh") && t.has("speed")) {
    t.fail("speed", "the train section must have exactly one of speed_kmh, speed (both given; "
                    "speed_kmh at line " + std::to_string(t.key_location("speed_kmh").line) + ")",
           "speed");
  }
  if (!t.has("speed_kmh") && !t.has("speed")) {
    ctx_.fail(t.location(),
              "missing required key 'speed_kmh' or 'speed' in the train section", "required");
  }
  train.spec.speed = t.has("speed") ? t.number("speed", Bound::non_negative)
                                    : t.number("speed_kmh", Bound::non_negative) / 3.6;
  if (train.spec.speed > kMaxTrainSpeed)
    t.fail(t.has("speed") ? "speed" : "speed_kmh", "the train speed must be at most 1000 km/h (277.8 m/s)", "range");
  train.spec.heading =
      t.choice_or("direction", "forward", {"forward", "reverse"}) == "forward" ? 1 : -1;
  train.spec.x_front = t.number_or("x_front", 0.0);
  train.rails = read_rails(t);

  if (t.has("monitor")) {
    const std::vector<std::string> keys = {"lateral_limit", "rise_limit", "mode_window",
                                           "quotient_min_load", "stop_at_derailment"};
    const MapReader o = t.open("monitor", "the monitor section", keys);
    DerailmentMonitorOptions& mo = train.monitor;
    o.number_into("lateral_limit", mo.lateral_limit, Bound::positive);
    o.number_into("rise_limit", mo.rise_limit, Bound::positive);
    o.number_into("mode_window", mo.mode_window, Bound::positive);
    o.number_into("quotient_min_load", mo.quotient_min_load, Bound::non_negative);
    o.boolean_into("stop_at_derailment", mo.stop_at_derailment);
    std::string error;
    if (!mo.IsValid(&error)) {
      KeyLocations written;
      add_written_keys(o, keys, written);
      ctx_.fail(locate_option(error, written, t.key_location("monitor")),
                "invalid monitor options: " + error, "monitor-option");
    }
  }

  std::string error;
  if (!train.spec.IsValid(&error)) {
    ctx_.fail(section, "invalid train: " + error, "train");  // the reader's bounds come first
  }
  const DofId first = model_.system.num_dofs();
  try {
    train.handles = build_train(model_.system, train.vehicle, train.spec, train.rails);
  } catch (const std::exception& e) {
    ctx_.fail(section, std::string("the train section: ") + e.what(), "component");
  }
  for (DofId d = first; d < model_.system.num_dofs(); ++d) {
    register_dof(model_.system.dof_name(d), section);
  }
  model_.train = std::move(train);
}

void ModelBuilder::register_dof(const std::string& name, SourceLocation at) {
  dof_origin_.emplace(name, at);
}

void ModelBuilder::read_dofs(const MapReader& top) {
  const auto items = top.sequence("dofs");
  for (std::size_t i = 0; i < items.size(); ++i) {
    // Name the DOF in messages when its name is readable, else its place in the list.
    std::string what = "dofs[" + std::to_string(i) + "]";
    if (const auto n = io_detail::peek_key(items[i], "name");
        n && n->second.IsScalar() && !n->second.Scalar().empty()) {
      what = "DOF '" + n->second.Scalar() + "'";
    }
    const MapReader d(ctx_, items[i], what, {"name", "displacement", "velocity"},
                      top.item_location("dofs", items[i]));
    const std::string name = d.string("name");
    const SourceLocation at = d.value_location("name");
    if (name == "ground") {
      d.fail("name", "'ground' is reserved for the fixed end of an element; pick another DOF name",
             "reserved-name");
    }
    if (auto it = dof_origin_.find(name); it != dof_origin_.end()) {
      d.fail("name",
             "duplicate DOF name '" + name + "' (first defined at line " +
                 std::to_string(it->second.line) + ")",
             "duplicate-dof");
    }
    const double q0 = d.number_or("displacement", 0.0);
    const double v0 = d.number_or("velocity", 0.0);
    const DofId id = model_.system.add_dof(name, q0, v0);
    register_dof(name, at);
    declared_dofs_.emplace_back(id, at);
  }
}

void ModelBuilder::read_components(const MapReader& top) {
  const auto items = top.sequence("components");
  if (items.empty() && model_.train) return;  // a model may be only a train
  if (items.empty()) {
    top.fail("components", "the model must have at least one component in 'components'",
             "required");
  }
  const auto types = component_type_names();

  // Pass 1: every item's type and name, and the beam lines, whose DOFs the other components
  // may name whatever their order in the file.
  struct Item {
    const ComponentKind* kind;
    std::string what;
    std::string name;
  };
  std::vector<Item> parsed;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const YAML::Node& node = items[i];
    const std::string where = "components[" + std::to_string(i) + "]";
    const SourceLocation item_at = top.item_location("components", node);
    if (!node.IsMap()) {
      ctx_.fail(item_at,
                where + " must be a map with a 'type', got " + io_detail::describe_node(node),
                "type");
    }
    const auto type = io_detail::peek_key(node, "type");
    if (!type) ctx_.fail(item_at, "missing required key 'type' in " + where, "required");
    const YAML::Node& type_node = type->second;
    const SourceLocation type_at =
        type_node.IsNull() ? location_of(type->first) : location_of(type_node);
    if (!type_node.IsScalar()) {
      ctx_.fail(type_at,
                "'type' in " + where + " must be one of " + io_detail::join(types) + ", got " +
                    io_detail::describe_node(type_node),
                "type");
    }
    const ComponentKind* kind = nullptr;
    for (const auto& k : component_kinds()) {
      if (k.type == type_node.Scalar()) kind = &k;
    }
    if (kind == nullptr) {
      std::string hint = io_detail::closest_match(type_node.Scalar(), types);
      ctx_.fail(type_at,
                "'type' in " + where + " must be one of " + io_detail::join(types) + ", got '" +
                    type_node.Scalar() + "'" + (hint.empty() ? "" : " (did you mean '" + hint + "'?)"),
                "enum");
    }
    std::string name;
    std::string what = kind->type + " (" + where + ")";
    if (const auto n = io_detail::peek_key(node, "name")) {
      const SourceLocation name_at =
          n->second.IsNull() ? location_of(n->first) : location_of(n->second);
      name = io_detail::read_string(ctx_, n->second, "'name' in " + what, name_at);
      if (auto it = component_names_.find(name); it != component_names_.end()) {
        ctx_.fail(name_at,
                  "duplicate component name '" + name + "' (first used at line " +
                      std::to_string(it->second.line) + ")",
                  "duplicate-name");
      }
      component_names_.emplace(name, name_at);
      what = kind->type + " '" + name + "'";
    }
    parsed.push_back({kind, what, name});
    if (kind->makes_dofs) {
      std::vector<std::string> keys = {"type", "name"};
      keys.insert(keys.end(), kind->keys.begin(), kind->keys.end());
      const MapReader m(ctx_, node, what, keys, item_at);
      current_name_ = name;
      (this->*kind->build)(m);
    }
  }

  // Pass 2: everything else, in file order.
  for (std::size_t i = 0; i < items.size(); ++i) {
    const Item& item = parsed[i];
    if (item.kind->makes_dofs) continue;
    std::vector<std::string> keys = {"type", "name"};
    keys.insert(keys.end(), item.kind->keys.begin(), item.kind->keys.end());
    const MapReader m(ctx_, items[i], item.what, keys, top.item_location("components", items[i]));
    current_name_ = item.name;
    (this->*item.kind->build)(m);
  }
  current_name_.clear();
}

template <class Make>
void ModelBuilder::add_component(const MapReader& m, Make make) {
  std::unique_ptr<Component> c;
  try {
    c = make();
    if (!current_name_.empty()) c->set_name(current_name_);
    model_.system.add_component(std::move(c));
  } catch (const std::exception& e) {
    ctx_.fail(m.location(), m.what() + ": " + e.what(), "component");
  }
}

DofId ModelBuilder::dof_by_name(const std::string& name, const std::string& field,
                                SourceLocation at) const {
  if (const auto d = model_.system.find_dof(name)) return *d;
  // "<beam>.w<i>" / "<beam>.r<i>" of a node held by a support is not a DOF: say so.
  for (const auto& [beam, index] : beam_index_) {
    const std::string prefix = beam + ".";
    if (name.size() < prefix.size() + 2 || name.compare(0, prefix.size(), prefix) != 0) continue;
    const char kind = name[prefix.size()];
    const std::string digits = name.substr(prefix.size() + 1);
    if ((kind != 'w' && kind != 'r') || digits.empty() || digits.size() > 9 ||
        digits.find_first_not_of("0123456789") != std::string::npos) {
      continue;
    }
    const int node = std::stoi(digits);
    const BeamLine& line = model_.beam_lines[index];
    if (node < line.num_nodes()) {
      ctx_.fail(at,
                field + " names '" + name + "', which is held at zero by a support of beam_line '" +
                    beam + "' (node " + digits + " is in pinned_nodes or clamped_nodes): not a DOF",
                "unknown-dof");
    }
  }
  std::vector<std::string> names;
  names.reserve(static_cast<std::size_t>(model_.system.num_dofs()));
  for (DofId d = 0; d < model_.system.num_dofs(); ++d) names.push_back(model_.system.dof_name(d));
  const std::string hint = io_detail::closest_match(name, names);
  ctx_.fail(at,
            field + " names an unknown DOF '" + name + "'" +
                (hint.empty() ? "" : " (did you mean '" + hint + "'?)"),
            "unknown-dof");
}

DofId ModelBuilder::dof_ref(const MapReader& m, const std::string& key) const {
  return dof_by_name(m.string(key), m.field(key), m.value_location(key));
}

EndPoint ModelBuilder::end_ref(const MapReader& m, const std::string& key) const {
  const YAML::Node& v = m.value(key);
  if (v.IsScalar()) {
    if (v.Scalar() == "ground") return EndPoint::fixed();
    return EndPoint::at(dof_ref(m, key));
  }
  if (v.IsMap()) {
    const MapReader g = m.open(key, m.field(key), {"ground"});
    return EndPoint::moving(time_function(g, "ground"));
  }
  m.fail(key,
         m.field(key) + " must be a DOF name, 'ground' or {ground: <time function>}, got " +
             io_detail::describe_node(v),
         "type");
}

void ModelBuilder::check_two_ends(const MapReader& m, const EndPoint& a,
                                  const EndPoint& b) const {
  if (!a.is_dof() && !b.is_dof()) {
    ctx_.fail(m.location(), m.what() + " has both ends on the ground: it would act on no DOF",
              "same-ends");
  }
  if (a.is_dof() && b.is_dof() && a.dof == b.dof) {
    ctx_.fail(m.location(),
              m.what() + " has both ends on DOF '" + model_.system.dof_name(a.dof) + "'",
              "same-ends");
  }
}

std::shared_ptr<const TimeFunction> ModelBuilder::time_function(
    const MapReader& m, const std::string& key, std::optional<MotionQuantity> quantity) const {
  const YAML::Node& v = m.value(key);
  const std::string field = m.field(key);
  if (v.IsScalar()) {
    return make_constant(io_detail::read_number(ctx_, v, field, Bound::any, m.value_location(key)));
  }
  if (!v.IsMap()) {
    m.fail(key,
           field + " must be a number or a time function {harmonic: {...}}, {table: {...}} or {motion: {...}}, got " +
               io_detail::describe_node(v),
           "type");
  }
  const MapReader f = m.open(key, field, {"harmonic", "ramped_harmonic", "table", "motion"});
  if (int(f.has("harmonic")) + int(f.has("ramped_harmonic")) + int(f.has("table")) +
          int(f.has("motion")) != 1) {
    ctx_.fail(f.location(),
              field + " must have exactly one of harmonic, ramped_harmonic, table, motion",
              "time-function");
  }
  if (f.has("motion")) {
    const MotionSpec spec = io_detail::read_motion_spec(f, "motion");
    if (quantity && spec.quantity != *quantity) {
      // A motion is a displacement unless it says otherwise: where another quantity is
      // meant, the file must say so (no silent change of the motion schema's default).
      const auto written = io_detail::peek_key(f.value("motion"), "quantity");
      const SourceLocation at = written ? location_of(written->second) : f.value_location("motion");
      ctx_.fail(at,
                "'motion' of " + field + " must have quantity: " + to_string(*quantity) +
                    (written ? ", got " + std::string(to_string(spec.quantity))
                             : " (a motion gives its displacement unless it says otherwise)"),
                "quantity");
    }
    try {
      return motion_time_function(spec, load_motion(spec));
    } catch (const std::invalid_argument& e) {
      ctx_.fail(f.value_location("motion"), field + ": " + e.what(), "motion");
    }
  }
  if (f.has("harmonic")) {
    const MapReader h = f.open("harmonic", "harmonic of " + field,
                               {"amplitude", "frequency_hz", "phase", "start"});
    return make_harmonic(h.number("amplitude"), h.number("frequency_hz", Bound::positive),
                         h.number_or("phase", 0.0), h.number_or("start", 0.0));
  }
  if (f.has("ramped_harmonic")) {
    const MapReader h = f.open("ramped_harmonic", "ramped_harmonic of " + field,
                               {"amplitude", "frequency_hz", "cycles", "ramp_cycles"});
    const double amplitude = h.number("amplitude");
    const double frequency = h.number("frequency_hz", Bound::positive);
    const double cycles = h.number("cycles", Bound::positive);
    const double ramp = h.number("ramp_cycles", Bound::non_negative);
    if (!(2.0 * ramp < cycles)) {
      h.fail("ramp_cycles", h.field("ramp_cycles") + " must be less than cycles / 2 (ramp up "
                                "and down fit in the burst), got " +
                                h.value("ramp_cycles").Scalar() + " with cycles " +
                                h.value("cycles").Scalar(),
             "range");
    }
    return make_ramped_harmonic(amplitude, frequency, cycles, ramp);
  }
  const MapReader t = f.open("table", "table of " + field, {"times", "values"});
  const auto [times, values] = read_table_columns(t, field, "times", "values");
  try {
    return make_table(times, values);
  } catch (const std::invalid_argument& e) {
    ctx_.fail(t.location(), "table of " + field + ": " + e.what(), "table");
  }
}

const BeamLine& ModelBuilder::beam_ref(const MapReader& m, const std::string& key) const {
  const std::string name = m.string(key);
  if (auto it = beam_index_.find(name); it != beam_index_.end()) {
    return model_.beam_lines[it->second];
  }
  std::vector<std::string> names;
  for (const auto& [n, i] : beam_index_) names.push_back(n);
  const std::string hint = io_detail::closest_match(name, names);
  m.fail(key,
         m.field(key) + " names an unknown beam_line '" + name + "'" +
             (hint.empty() ? "" : " (did you mean '" + hint + "'?)"),
         "unknown-beam");
}

MovingLoadPath ModelBuilder::load_path(const MapReader& m) const {
  MovingLoadPath p;
  p.x0 = m.number("x0");
  p.speed = m.number("speed");
  p.window_elements = static_cast<int>(m.integer_or("window_elements", 2, 2, kMaxCount));
  return p;
}

void ModelBuilder::build_point_mass(const MapReader& m) {
  const DofId dof = dof_ref(m, "dof");
  const double mass = m.number("mass", Bound::positive);
  const double gravity = m.number_or("gravity", 0.0);
  // |g| <= 1000 m/s2 (about 100 g): 1e300 overflowed the statics, which then never ended.
  if (!(std::abs(gravity) <= 1000.0)) m.fail("gravity", "gravity must be in [-1000, 1000] m/s2", "range");
  add_component(m, [&] { return std::make_unique<PointMass>(dof, mass, gravity); });
  inertia_dofs_.push_back(dof);
  point_mass_total_[dof] += mass;
}

void ModelBuilder::build_spring_damper(const MapReader& m) {
  const EndPoint a = end_ref(m, "a");
  const EndPoint b = end_ref(m, "b");
  check_two_ends(m, a, b);
  const double k = m.number("stiffness", Bound::non_negative);
  const double c = m.number_or("damping", 0.0, Bound::non_negative);
  const double rest = m.number_or("rest_length", 0.0);
  add_component(m, [&] { return std::make_unique<SpringDamper>(a, b, k, c, rest); });
}

void ModelBuilder::build_gap_spring(const MapReader& m) {
  const EndPoint a = end_ref(m, "a");
  const EndPoint b = end_ref(m, "b");
  check_two_ends(m, a, b);
  const double gap = m.number("gap", Bound::non_negative);
  const double k_free = m.number_or("k_free", 0.0, Bound::non_negative);
  const double k_contact = m.number("k_contact", Bound::positive);
  const std::string side_name = m.choice_or("side", "both", {"both", "positive", "negative"});
  const GapSide side = side_name == "positive"   ? GapSide::positive
                       : side_name == "negative" ? GapSide::negative
                                                 : GapSide::both;
  const double c_contact = m.number_or("c_contact", 0.0, Bound::non_negative);
  add_component(m, [&] {
    return std::make_unique<GapSpring>(a, b, gap, k_free, k_contact, side, c_contact);
  });
}

void ModelBuilder::build_hertz_spring(const MapReader& m) {
  const EndPoint a = end_ref(m, "a");
  const EndPoint b = end_ref(m, "b");
  check_two_ends(m, a, b);
  const double G = m.number("G", Bound::positive);
  const double offset = m.number_or("offset", 0.0);
  const double max_compression = m.number_or("max_compression", 0.01, Bound::positive);
  add_component(m, [&] { return std::make_unique<HertzSpring>(a, b, G, offset, max_compression); });
}

void ModelBuilder::build_external_force(const MapReader& m) {
  const DofId dof = dof_ref(m, "dof");
  auto force = time_function(m, "force");
  add_component(m, [&] { return std::make_unique<ExternalForce>(dof, force); });
}

void ModelBuilder::build_beam_line(const MapReader& m) {
  const std::string name = m.string("name");
  const double x_start = m.number_or("x_start", 0.0);
  const double element_length = m.number("element_length", Bound::positive);
  const int elements = static_cast<int>(m.integer("elements", 1, kMaxCount));
  BeamSection section;
  section.EI = m.number("EI", Bound::positive);
  section.mass_per_length = m.number("mass_per_length", Bound::positive);
  section.alpha_m = m.number_or("alpha_m", 0.0, Bound::non_negative);
  section.beta_k = m.number_or("beta_k", 0.0, Bound::non_negative);

  BeamSupports supports;
  std::unordered_map<long long, std::string> held;  // node -> which list holds it
  for (const char* list : {"pinned_nodes", "clamped_nodes"}) {
    const auto nodes = m.integer_list(list, 0, elements);
    const auto items = m.sequence(list);
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      if (auto it = held.find(nodes[i]); it != held.end()) {
        ctx_.fail(m.item_location(list, items[i]),
                  "node " + std::to_string(nodes[i]) + " of " + m.what() + " is already in '" +
                      it->second + "'",
                  "support-conflict");
      }
      held.emplace(nodes[i], list);
      (std::string(list) == "pinned_nodes" ? supports.pinned_nodes : supports.clamped_nodes)
          .push_back(static_cast<int>(nodes[i]));
    }
  }

  // The names BeamLine will make must be free (it would throw on a clash, without a line).
  const SourceLocation at = m.value_location("name");
  for (int i = 0; i <= elements; ++i) {
    for (const char* kind : {".w", ".r"}) {
      const std::string dof = name + kind + std::to_string(i);
      if (auto it = dof_origin_.find(dof); it != dof_origin_.end()) {
        m.fail("name",
               m.what() + " makes DOF '" + dof + "', already defined at line " +
                   std::to_string(it->second.line),
               "duplicate-dof");
      }
    }
  }
  try {
    model_.beam_lines.emplace_back(model_.system, name, x_start, element_length, elements,
                                   section, supports);
  } catch (const std::exception& e) {
    ctx_.fail(m.location(), m.what() + ": " + e.what(), "component");
  }
  beam_index_.emplace(name, model_.beam_lines.size() - 1);
  const BeamLine& line = model_.beam_lines.back();
  for (int i = 0; i < line.num_nodes(); ++i) {
    for (DofId d : {line.deflection_dof(i), line.rotation_dof(i)}) {
      if (d >= 0) register_dof(model_.system.dof_name(d), at);
    }
  }
}

void ModelBuilder::build_moving_force(const MapReader& m) {
  const BeamLine& line = beam_ref(m, "beam");
  const MovingLoadPath path = load_path(m);
  auto force = time_function(m, "force");
  add_component(m, [&] { return std::make_unique<MovingForce>(line, path, force); });
}

void ModelBuilder::build_moving_spring(const MapReader& m) {
  const BeamLine& line = beam_ref(m, "beam");
  const DofId rider = dof_ref(m, "rider");
  const MovingLoadPath path = load_path(m);
  const double k = m.number("stiffness", Bound::positive);
  const double c = m.number_or("damping", 0.0, Bound::non_negative);
  add_component(m, [&] { return std::make_unique<MovingSpring>(line, path, rider, k, c); });
}

// A viaduct block on its yielding foundation (structure/block_support.h), lateral only: the
// skeleton from kh, Teq and the mass as a line block's (skeleton_from_block). The support is
// only the spring and damper to the ground: the block's inertia is the point_mass of its
// DOF, whose mass must be `mass` (check_block_masses), since the stiffness and the damping
// are computed from `mass`.
void ModelBuilder::build_block_support(const MapReader& m) {
  const DofId dof = dof_ref(m, "dof");
  BlockSupportParameters p;
  p.mass = m.number("mass", Bound::positive);
  const double kh = m.number("seismic_coefficient", Bound::positive);
  const double teq = m.number("period", Bound::positive);
  p.law = m.choice_or("law", "trilinear", {"trilinear", "linear"}) == "linear"
              ? SupportLaw::linear
              : SupportLaw::trilinear;
  m.number_into("damping_ratio", p.damping_ratio, Bound::non_negative);
  if (!(p.damping_ratio < 1.0)) {
    m.fail("damping_ratio",
           m.field("damping_ratio") + " must be < 1 (a fraction of critical damping), got " +
               m.value("damping_ratio").Scalar(),
           "range");
  }
  m.number_into("unloading_exponent", p.unloading_exponent, Bound::non_negative);
  if (!(p.unloading_exponent <= 1.0)) {
    m.fail("unloading_exponent",
           m.field("unloading_exponent") + " must be <= 1 (Takeda's alpha is in [0, 1]), got " +
               m.value("unloading_exponent").Scalar(),
           "range");
  }
  const auto ground = time_function(m, "ground", MotionQuantity::displacement);
  p.yaw_inertia = 0.0;  // lateral only: no yaw DOF, no yaw spring
  p.yaw_radius = 0.0;
  try {
    p.skeleton = skeleton_from_block(p.mass, kh, teq);
  } catch (const std::invalid_argument& e) {
    ctx_.fail(m.location(), m.what() + ": " + e.what(), "component");  // e.g. an overflow
  }
  add_component(m, [&] { return std::make_unique<BlockSupport>(dof, -1, p, ground); });
  block_masses_.push_back({dof, p.mass, m.what(), m.value_location("mass")});
}

// A rigid rectangular block (width along y, height along z, CG at its centre) with DOFs
// "<name>.y", "<name>.z", "<name>.roll" (finite rotation), its weight along -z (RigidBody),
// standing on two Hertz corner contacts with regularised Coulomb friction
// (contact/ground_point_contact.h). Positive roll turns +y towards +z (elements/body.h): a
// positive initial_tilt lifts the +y corner and pivots on the -y corner. The block starts at
// rest with its pivot corner (both corners when upright) at the static Hertz sink under the
// weight it carries, so that an upright block starts in equilibrium and the pivot contact
// starts closed (not at a root of its contact function).
void ModelBuilder::build_rocking_block(const MapReader& m) {
  const std::string name = m.string("name");
  const double width = m.number("width", Bound::positive);
  const double height = m.number("height", Bound::positive);
  const double mass = m.number("mass", Bound::positive);
  GroundPointContactParameters contact;
  m.number_into("hertz_G", contact.hertz_G, Bound::positive);
  m.number_into("friction", contact.friction, Bound::non_negative);
  m.number_into("slip_speed", contact.slip_speed, Bound::positive);
  const double tilt = m.number_or("initial_tilt", 0.0);
  // Released at rest beyond alpha = atan(b / h) = atan(width / height), the weight acts
  // outside the pivot corner: the block topples at once (Housner 1963), not a rocking run.
  const double alpha = std::atan(width / height);
  if (!(std::abs(tilt) < alpha)) {
    std::ostringstream limit;
    limit.precision(6);
    limit << alpha;
    // (Absent, the tilt is 0: it fails only when atan(width / height) underflows to 0.)
    const bool written = m.has("initial_tilt");
    ctx_.fail(written ? m.value_location("initial_tilt") : m.location(),
              m.field("initial_tilt") + " must be within +-atan(width / height) = +-" +
                  limit.str() + " rad (beyond it the block topples at once), got " +
                  (written ? m.value("initial_tilt").Scalar() : std::string("0")),
              "range");
  }
  const double b = 0.5 * width, h = 0.5 * height;
  RigidBodyProperties body_properties;
  body_properties.mass = mass;
  body_properties.roll_inertia = mass * (width * width + height * height) / 12.0;  // about the CG
  if (!std::isfinite(body_properties.roll_inertia)) {
    ctx_.fail(m.location(), m.what() + ": the roll inertia m (width^2 + height^2) / 12 overflows",
              "range");
  }
  for (const char* axis : {".y", ".z", ".roll"}) check_free_dof(m, "name", name + axis);

  BodyDofs body;
  try {
    body = add_body_dofs(model_.system, name, "y z roll");
  } catch (const std::exception& e) {
    ctx_.fail(m.location(), m.what() + ": " + e.what(), "component");
  }
  const SourceLocation at = m.value_location("name");
  for (int axis : {body_y, body_z, body_roll}) {
    const DofId d = body.dof[static_cast<std::size_t>(axis)];
    register_dof(model_.system.dof_name(d), at);
    body_output_dofs_.push_back(d);
  }
  add_component(m, [&] { return std::make_unique<RigidBody>(body, body_properties); });
  for (double side : {-1.0, 1.0}) {
    add_component(m, [&] {
      return std::make_unique<GroundPointContact>(
          BodyPoint::on(body, Eigen::Vector3d(0.0, side * b, -h)), contact);
    });
  }
  if (m.has("ground_acceleration")) {
    // The block in the ground's frame: the ground's acceleration a(t) acts as the inertial
    // force -m a(t) at the CG (the frame is not rotating, so nothing else changes).
    const auto a = time_function(m, "ground_acceleration", MotionQuantity::acceleration);
    auto force = std::make_shared<ScaledTimeFunction>(-mass, a);
    add_component(m, [&] { return std::make_unique<ExternalForce>(body.dof[body_y], force); });
  }

  // Initial state: the pivot corner r = (s, -h) (s = -b for a positive tilt) kept at its
  // reference position, u_cg = r - R r, then sunk by the static Hertz compression
  // G (W / n)^(2/3) of the n corners carrying the weight W.
  const double s = tilt > 0.0 ? -b : b;
  const double c = std::cos(tilt), sn = std::sin(tilt);
  const int corners = tilt == 0.0 ? 2 : 1;
  const double sink =
      contact.hertz_G * std::pow(mass * body_properties.gravity / corners, 2.0 / 3.0);
  model_.system.set_initial(body.dof[body_y], s - (s * c + h * sn), 0.0);
  model_.system.set_initial(body.dof[body_z], -h - (s * sn - h * c) - sink, 0.0);
  model_.system.set_initial(body.dof[body_roll], tilt, 0.0);
}

void ModelBuilder::check_free_dof(const MapReader& m, const std::string& key,
                                  const std::string& dof) const {
  if (auto it = dof_origin_.find(dof); it != dof_origin_.end()) {
    m.fail(key,
           m.what() + " makes DOF '" + dof + "', already defined at line " +
               std::to_string(it->second.line),
           "duplicate-dof");
  }
}

void ModelBuilder::check_block_masses() const {
  for (const BlockMassCheck& c : block_masses_) {
    const auto it = point_mass_total_.find(c.dof);
    const double carried = it == point_mass_total_.end() ? 0.0 : it->second;
    if (!(std::abs(carried - c.mass) <= 1e-9 * c.mass)) {
      std::ostringstream s;
      s.precision(10);
      s << c.what << ": 'mass' (" << c.mass << " kg) must equal the point_mass on its DOF '"
        << model_.system.dof_name(c.dof) << "' (";
      if (it == point_mass_total_.end()) {
        s << "none";
      } else {
        s << carried << " kg";
      }
      s << "): the support's stiffness and damping come from 'mass', the block's inertia "
           "from the point_mass";
      ctx_.fail(c.at, s.str(), "mass-mismatch");
    }
  }
}

void ModelBuilder::check_inertia() const {
  for (const auto& [dof, at] : declared_dofs_) {
    bool found = false;
    for (DofId d : inertia_dofs_) found = found || d == dof;
    if (!found) {
      ctx_.fail(at,
                "DOF '" + model_.system.dof_name(dof) +
                    "' has no point_mass: every DOF of 'dofs' needs inertia (the mass matrix "
                    "would be singular)",
                "massless-dof");
    }
  }
}

void ModelBuilder::read_integrator(const MapReader& top) {
  const MapReader s = top.open("integrator", "the integrator section",
                               {"method", "t_end", "output_interval", "ida", "newmark"});
  integrator_section_ = top.key_location("integrator");
  model_.integrator_location = integrator_section_;
  parse_integrator_method(s.choice_or("method", to_string(model_.integrator), integrator_names()), &model_.integrator);
  const double t_end = s.number("t_end", Bound::positive);
  output_interval_ = s.number_or("output_interval", model_.ida.output_interval, Bound::positive);
  model_.ida.t_end = model_.newmark.t_end = t_end;
  model_.ida.output_interval = model_.newmark.output_interval = output_interval_;

  KeyLocations shared;
  add_written_keys(s, {"t_end", "output_interval"}, shared);

  KeyLocations ida_keys = shared, newmark_keys = shared;
  const SourceLocation ida_at = s.has("ida") ? s.key_location("ida") : integrator_section_;
  const SourceLocation newmark_at = s.has("newmark") ? s.key_location("newmark") : integrator_section_;
  io_detail::read_ida_section(s, model_.ida, &ida_keys);
  io_detail::read_newmark_section(s, model_.newmark, &newmark_keys);

  // The core's validators hold the cross-field rules (HHT range, step vs interval...).
  // The chosen method is always checked; the other when the file configures it.
  std::string error;
  if ((model_.integrator == IntegratorMethod::ida || s.has("ida")) && !model_.ida.IsValid(&error)) {
    ctx_.fail(locate_option(error, ida_keys, ida_at), "invalid ida options: " + error,
              "integrator-option");
  }
  if ((model_.integrator == IntegratorMethod::newmark || s.has("newmark")) && !model_.newmark.IsValid(&error)) {
    ctx_.fail(locate_option(error, newmark_keys, newmark_at), "invalid newmark options: " + error,
              "integrator-option");
  }
}

void ModelBuilder::read_static(const MapReader& top) {
  // A train starts from its static equilibrium unless told otherwise: from zero its Hertz
  // springs carry nothing and the car would fall onto the rails.
  model_.static_start = top.boolean_or("static_start", model_.train.has_value());
  // A car at rest has no lateral creep stiffness: its lateral position is undetermined in
  // statics (StaticOptions::jacobian_shift); 1 N/m regularises the Newton direction only.
  if (model_.train) model_.static_options = train_static_options();
  if (!top.has("static_options")) return;
  const std::vector<std::string> keys = {"function_tolerance", "step_tolerance",
                                         "max_iterations", "line_search", "linear_solver",
                                         "jacobian_shift"};
  const MapReader o = top.open("static_options", "the static_options section", keys);
  StaticOptions& st = model_.static_options;
  o.number_into("function_tolerance", st.function_tolerance, Bound::positive);
  o.number_into("step_tolerance", st.step_tolerance, Bound::positive);
  o.integer_into("max_iterations", st.max_iterations, 1, kMaxCount);
  o.boolean_into("line_search", st.line_search);
  o.number_into("jacobian_shift", st.jacobian_shift, Bound::non_negative);
  if (o.has("linear_solver")) {
    st.linear_solver = linear_solver_of(o.choice("linear_solver", kLinearSolvers));
  }
  std::string error;
  if (!st.IsValid(&error)) {
    KeyLocations written;
    add_written_keys(o, keys, written);
    ctx_.fail(locate_option(error, written, top.key_location("static_options")),
              "invalid static_options: " + error, "static-option");
  }
}

void ModelBuilder::default_output_dofs() {
  for (const auto& [dof, at] : declared_dofs_) {
    model_.outputs.dofs.push_back(model_.system.dof_name(dof));
  }
  // The rocking blocks' y, z and roll.
  for (DofId d : body_output_dofs_) model_.outputs.dofs.push_back(model_.system.dof_name(d));
  // With a train: each car body's lateral displacement and roll (the derailment mode's
  // two signals).
  if (model_.train) {
    for (const CarHandles& car : model_.train->handles.cars) {
      for (int axis : {body_y, body_roll}) {
        model_.outputs.dofs.push_back(model_.system.dof_name(car.body.dof[axis]));
      }
    }
  }
}

void ModelBuilder::read_outputs(const MapReader& top) {
  model_.outputs.interval = output_interval_;
  if (!top.has("outputs")) {
    default_output_dofs();
    return;
  }
  const MapReader o = top.open("outputs", "the outputs section", {"dofs", "interval", "wheels"});
  if (o.has("dofs")) {
    const auto items = o.sequence("dofs");
    std::unordered_map<std::string, SourceLocation> seen;
    for (std::size_t i = 0; i < items.size(); ++i) {
      const std::string field = "'dofs[" + std::to_string(i) + "]' in the outputs section";
      const SourceLocation at = o.item_location("dofs", items[i]);
      const std::string name = io_detail::read_string(ctx_, items[i], field, at);
      dof_by_name(name, field, at);
      if (auto it = seen.find(name); it != seen.end()) {
        ctx_.fail(at,
                  "DOF '" + name + "' is already recorded (line " +
                      std::to_string(it->second.line) + ")",
                  "duplicate-output");
      }
      seen.emplace(name, at);
      model_.outputs.dofs.push_back(name);
    }
  } else {
    default_output_dofs();
  }
  model_.outputs.wheels = o.boolean_or("wheels", false);
  if (model_.outputs.wheels && !model_.train) {
    o.fail("wheels", "'wheels' in the outputs section needs a 'train' section", "no-train");
  }
  if (o.has("interval")) {
    const double interval = o.number("interval", Bound::positive);
    // Recording decimates the integrator's output grid: it must fall on grid points.
    const double ratio = interval / output_interval_;
    const double whole = std::round(ratio);
    if (whole < 1.0 || std::abs(ratio - whole) > 1e-9 * ratio) {
      std::ostringstream grid;
      grid.precision(17);
      grid << output_interval_;
      o.fail("interval",
             "'interval' in the outputs section must be a whole multiple of the integrator's "
             "output_interval (" + grid.str() + ")",
             "output-interval");
    }
    model_.outputs.interval = interval;
  }
}

}  // namespace

Model parse_model(const std::string& text, const std::string& file_name_for_messages) {
  const SchemaContext ctx(file_name_for_messages);
  Model model;
  model.file = file_name_for_messages;
  model.source_hash = fnv1a64(text);
  const YAML::Node root = io_detail::load_single_document(ctx, text, "model file");
  try {
    ModelBuilder(ctx, model).build(root);
  } catch (const YAML::Exception& e) {
    // The reader avoids yaml-cpp's throwing accessors; this is a safety net.
    ctx.fail(SourceLocation{e.mark.line + 1, e.mark.column + 1}, "YAML: " + e.msg, "yaml");
  }
  return model;
}

Model load_model(const std::string& path) {
  return parse_model(io_detail::read_file_bytes(path, "model file"), path);
}

void override_integrator(Model& model, const std::optional<std::string>& method,
                         const std::optional<double>& t_end) {
  const SourceLocation at = model.integrator_location;
  if (method) {
    if (!parse_integrator_method(*method, &model.integrator)) {
      throw ModelError(model.file, at.line, at.column,
                       "--integrator must be one of ida, newmark, got '" + *method + "'", "enum");
    }
  }
  if (t_end) {
    if (!std::isfinite(*t_end) || !(*t_end > 0.0)) {
      throw ModelError(model.file, at.line, at.column,
                       "--t-end must be a finite number > 0", "positive");
    }
    model.ida.t_end = model.newmark.t_end = *t_end;
  }
  std::string error;
  const bool valid = model.integrator == IntegratorMethod::ida ? model.ida.IsValid(&error)
                                                               : model.newmark.IsValid(&error);
  if (!valid) {
    throw ModelError(model.file, at.line, at.column,
                     "invalid " + std::string(to_string(model.integrator)) + " options (with the command-line overrides): " +
                         error,
                     "integrator-option");
  }
}

}  // namespace railquake
