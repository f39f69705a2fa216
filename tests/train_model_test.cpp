// The train in model files: the vehicle file (every key optional, each mapped to its own
// field, the shipped file equal to the defaults), the `train:` section (rails, monitor,
// DOF count), pinned messages for bad inputs, the ramped harmonic, and the CLI running a
// train with its derailment monitor.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "railquake/io/model_file.h"
#include "railquake/io/vehicle_file.h"
#include "railquake/seismic/time_function.h"
#include "railquake/vehicle/car.h"

#include "cli_support.h"

namespace railquake {
namespace {

namespace fs = std::filesystem;

std::string source_dir() { return RAILQUAKE_SOURCE_DIR; }

std::string read_text(const fs::path& path) { return testing::read_file(path); }

// Every double of VehicleParameters and of its WheelRailParameters (but flange_angle,
// which the file gives in degrees), written out here by hand: independent of the reader's
// own key table, so a field the reader forgets or maps to the wrong key fails below.
#define RQ_VEHICLE_DOUBLES(X)                                                                 \
  X(body_mass) X(body_roll_inertia) X(body_pitch_inertia) X(body_yaw_inertia) X(truck_mass)  \
  X(truck_roll_inertia) X(truck_pitch_inertia) X(truck_yaw_inertia) X(wheelset_mass)         \
  X(wheelset_roll_inertia) X(wheelset_yaw_inertia) X(wheelset_spin_inertia) X(car_length)    \
  X(truck_half_distance) X(half_wheelbase) X(primary_half_span) X(air_spring_half_span)       \
  X(yaw_damper_half_span) X(body_cg_height) X(truck_cg_height) X(air_spring_height)           \
  X(lateral_damper_height) X(stopper_height) X(yaw_damper_height) X(air_spring_vertical)      \
  X(air_spring_lateral) X(air_spring_longitudinal) X(air_spring_vertical_damping)             \
  X(lateral_damping) X(yaw_damping_low) X(yaw_damping_knee) X(yaw_damping_high)               \
  X(yaw_damper_series_stiffness) X(stopper_gap) X(axle_spring_vertical)                       \
  X(axle_damping_vertical) X(axle_box_longitudinal) X(axle_box_lateral) X(coupler_height)     \
  X(coupler_lateral) X(coupler_vertical) X(intercar_yaw_damping) X(intercar_damper_half_span)    \
  X(air_spring_bump_gap) X(air_spring_rebound_gap) X(anti_roll_bar_stiffness) X(anti_roll_bar_damping)
#define RQ_CONTACT_DOUBLES(X)                                                                 \
  X(nominal_radius) X(contact_half_distance) X(hertz_G) X(reference_load) X(f11) X(f22)      \
  X(f23) X(friction) X(creep_speed_floor) X(flange_clearance) X(flange_height)               \
  X(rail_lateral_stiffness) X(max_compression) X(flange_slip_speed) X(flange_tip_rounding)      \
  X(rail_head_width)

// Field-by-field exact comparison; the tread geometry by its values on a grid of eta
// (both sides of the centre, into the flange region).
void expect_same_vehicle(const VehicleParameters& got, const VehicleParameters& want) {
#define RQ_EXPECT_FIELD(f) EXPECT_EQ(got.f, want.f) << #f;
#define RQ_EXPECT_CONTACT_FIELD(f) EXPECT_EQ(got.contact.f, want.contact.f) << "contact." #f;
  RQ_VEHICLE_DOUBLES(RQ_EXPECT_FIELD)
  RQ_CONTACT_DOUBLES(RQ_EXPECT_CONTACT_FIELD)
#undef RQ_EXPECT_FIELD
#undef RQ_EXPECT_CONTACT_FIELD
  EXPECT_EQ(got.contact.flange_angle, want.contact.flange_angle);
  EXPECT_EQ(got.stopper_displacement, want.stopper_displacement);
  EXPECT_EQ(got.stopper_force, want.stopper_force);
  EXPECT_EQ(got.air_spring_stops, want.air_spring_stops);
  EXPECT_EQ(got.air_spring_bump_stroke, want.air_spring_bump_stroke);
  EXPECT_EQ(got.air_spring_bump_force, want.air_spring_bump_force);
  EXPECT_EQ(got.air_spring_rebound_stroke, want.air_spring_rebound_stroke);
  EXPECT_EQ(got.air_spring_rebound_force, want.air_spring_rebound_force);
  ASSERT_TRUE(got.contact.geometry && want.contact.geometry);
  for (double eta = -0.02; eta <= 0.02; eta += 0.0025) {
    const ContactPoint a = got.contact.geometry->at(eta), b = want.contact.geometry->at(eta);
    EXPECT_EQ(a.radius_change, b.radius_change) << eta;
    EXPECT_EQ(a.radius_change_slope, b.radius_change_slope) << eta;
    EXPECT_EQ(a.angle, b.angle) << eta;
    EXPECT_EQ(a.angle_slope, b.angle_slope) << eta;
  }
}

std::string vehicle_error(const std::string& text) {
  try {
    parse_vehicle(text, "v.yaml");
  } catch (const ModelError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ModelError for:\n" << text;
  return "";
}

std::string model_error(const std::string& text, const std::string& file = "m.yaml") {
  try {
    parse_model(text, file);
  } catch (const ModelError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ModelError for:\n" << text;
  return "";
}

// A train model; line numbers matter for the pinned messages.
const char* const kTrain =
    "name: train\n"                                  // 1
    "train:\n"                                       // 2
    "  cars: 1\n"                                    // 3
    "  speed_kmh: 270\n"                             // 4
    "integrator: {t_end: 0.1, output_interval: 0.01}\n";  // 5

// kTrain with line `line` (1-based) replaced by `text` (several lines allowed).
std::string train_with(int line, const std::string& text) {
  std::istringstream in(kTrain);
  std::string out, l;
  for (int i = 1; std::getline(in, l); ++i) out += (i == line ? text : l) + "\n";
  return out;
}

// --- the vehicle file -------------------------------------------------------------------

TEST(TrainModelVehicle, ShippedFileIsExactlyTheDefaults) {
  const VehicleParameters v = load_vehicle(source_dir() + "/models/vehicle_shinkansen.yaml");
  expect_same_vehicle(v, VehicleParameters{});
}

TEST(TrainModelVehicle, EmptyMapIsTheDefaultCar) {
  expect_same_vehicle(parse_vehicle("{}\n", "v.yaml"), VehicleParameters{});
}

TEST(TrainModelVehicle, EveryKeyReachesItsOwnField) {
  // Each field set to a different multiple of its default (factors 1 + k/1000, all still
  // valid: wheelbase within the car, stopper points above the gap); written with 17
  // digits, so each must read back exactly.
  VehicleParameters want;
  std::string text;
  int k = 1;
  char buf[64];
  want.anti_roll_bar_damping = 1.0e4;  // default 0: a multiple of it would test nothing
#define RQ_SET(f)                                                              \
  want.f = std::strtod((std::snprintf(buf, sizeof buf, "%.17g",                \
                                      want.f * (1.0 + k++ * 1e-3)), buf), nullptr); \
  text += std::string(#f) + ": " + buf + "\n";
  RQ_VEHICLE_DOUBLES(RQ_SET)
  text += "contact:\n";
#undef RQ_SET
#define RQ_SET_CONTACT(f)                                                          \
  want.contact.f = std::strtod((std::snprintf(buf, sizeof buf, "%.17g",            \
                                              want.contact.f * (1.0 + k++ * 1e-3)), buf), \
                               nullptr);                                           \
  text += std::string("  ") + #f + ": " + buf + "\n";
  RQ_CONTACT_DOUBLES(RQ_SET_CONTACT)
#undef RQ_SET_CONTACT
  text += "  flange_angle_deg: 70\n  tread: {conical: 0.0625}\n";
  text += "stopper_displacement: [0.03, 0.05]\nstopper_force: [1000, 3000]\n";
  // The stroke-stop tables (anti_roll_bar_damping, whose default 0 no factor changes, got
  // a non-zero base above).
  text += "air_spring_bump_stroke: [0.046, 0.07]\nair_spring_bump_force: [1000, 4000]\n";
  text += "air_spring_rebound_stroke: [0.066, 0.08]\nair_spring_rebound_force: [3000, 9000]\n";
  want.air_spring_bump_stroke = {0.046, 0.07};
  want.air_spring_bump_force = {1000, 4000};
  want.air_spring_rebound_stroke = {0.066, 0.08};
  want.air_spring_rebound_force = {3000, 9000};
  want.contact.flange_angle = 70.0 * (std::numbers::pi / 180.0);  // the reader's conversion
  want.contact.geometry = make_conical_tread(0.0625);
  want.stopper_displacement = {0.03, 0.05};
  want.stopper_force = {1000, 3000};
  expect_same_vehicle(parse_vehicle(text, "v.yaml"), want);
}

TEST(TrainModelVehicle, TreadTableInDegrees) {
  const VehicleParameters v = parse_vehicle(
      "contact:\n"
      "  tread:\n"
      "    table: {eta: [-0.01, 0.0, 0.01], radius_change: [-0.0005, 0.0, 0.001],\n"
      "            angle_deg: [-2, 0, 30]}\n",
      "v.yaml");
  const ContactPoint p = v.contact.geometry->at(0.005);
  // Half-way along the second segment: linear interpolation, exact to round-off
  // (values ~1e-3 m, ~0.26 rad).
  EXPECT_NEAR(p.radius_change, 0.0005, 1e-15);
  EXPECT_NEAR(p.angle, 15.0 * std::numbers::pi / 180.0, 1e-15);
  EXPECT_NEAR(p.radius_change_slope, 0.1, 1e-12);
}

TEST(TrainModelVehicle, BadInputsArePinned) {
  // Unknown key (in the contact section: the list of allowed keys is short enough to pin).
  EXPECT_EQ(vehicle_error("contact:\n  frcition: 0.3\n"),
            "v.yaml:2:3: error: unknown key 'frcition' in the contact section; allowed: "
            "nominal_radius, contact_half_distance, hertz_G, reference_load, f11, f22, f23, "
            "friction, creep_speed_floor, flange_clearance, flange_height, "
            "rail_lateral_stiffness, max_compression, flange_slip_speed, flange_tip_rounding, "
            "flange_creep_fade, rail_head_width, "
            "flange_angle_deg, tread [unknown-key]");
  EXPECT_EQ(vehicle_error("body_mas: 32000\n").rfind(
                "v.yaml:1:1: error: unknown key 'body_mas' in the vehicle; allowed: name, "
                "description, body_mass, ",
                0),
            0u);
  // Negative mass, a quoted number, a NaN.
  EXPECT_EQ(vehicle_error("name: x\nbody_mass: -32000\n"),
            "v.yaml:2:12: error: 'body_mass' in the vehicle must be > 0, got -32000 [positive]");
  EXPECT_EQ(vehicle_error("truck_mass: \"3000\"\n"),
            "v.yaml:1:13: error: 'truck_mass' in the vehicle must be a number, got the quoted "
            "string \"3000\" [type]");
  EXPECT_EQ(vehicle_error("contact: {friction: .nan}\n"),
            "v.yaml:1:21: error: 'friction' in the contact section must be a finite number, got "
            ".nan [finite]");
  // A flange angle out of (0, 90) degrees.
  EXPECT_EQ(vehicle_error("contact:\n  flange_angle_deg: 95\n"),
            "v.yaml:2:21: error: 'flange_angle_deg' in the contact section must be < 90, got 95 "
            "[range]");
  // Bad tread tables: eta not increasing, rows of unequal length, both tread forms.
  EXPECT_EQ(vehicle_error("contact:\n"
                          "  tread:\n"
                          "    table: {eta: [0, 0.01, 0.005], radius_change: [0, 0, 0],\n"
                          "            angle_deg: [0, 0, 0]}\n"),
            "v.yaml:3:28: error: 'eta' in the tread table must be strictly increasing: eta[2] "
            "= 0.005 after 0.01 [table]");
  EXPECT_EQ(vehicle_error("contact:\n"
                          "  tread: {table: {eta: [0, 1], radius_change: [0], angle_deg: [0, 0]}}\n"),
            "v.yaml:2:47: error: 'radius_change' in the tread table has 1 items but 'eta' has 2 "
            "[table]");
  EXPECT_EQ(vehicle_error("contact:\n  tread: {conical: 0.025, table: {}}\n"),
            "v.yaml:2:10: error: 'tread' in the contact section must have exactly one of "
            "conical, table [tread]");
  EXPECT_EQ(vehicle_error("contact:\n  tread: {conical: 1.5}\n"),
            "v.yaml:2:20: error: 'conical' in 'tread' in the contact section (the tread "
            "gradient) must be < 1, got 1.5 [range]");
  // Stopper table: a point inside the free gap; lists of unequal length.
  EXPECT_EQ(vehicle_error("stopper_gap: 0.02\nstopper_displacement: [0.01, 0.03]\n"
                          "stopper_force: [1, 2]\n"),
            "v.yaml:2:24: error: 'stopper_displacement' in the vehicle must exceed stopper_gap "
            "(0.02): stopper_displacement[0] = 0.01 [table]");
  EXPECT_EQ(vehicle_error("stopper_force: [1, 2]\n"),
            "v.yaml:1:16: error: 'stopper_force' in the vehicle has 2 items but "
            "'stopper_displacement' has 5 (the other list is the default's: give both) [table]");
  // A cross-field rule of VehicleParameters::IsValid, at the key its message names.
  EXPECT_EQ(vehicle_error("name: x\nhalf_wheelbase: 9.0\n"),
            "v.yaml:2:17: error: invalid vehicle parameters: half_wheelbase must be < "
            "truck_half_distance [vehicle-parameter]");
  EXPECT_EQ(vehicle_error("name: x\nstopper_gap: 0.03\n"),
            "v.yaml:2:14: error: invalid vehicle parameters: stopper_displacement entries must "
            "exceed stopper_gap [vehicle-parameter]");
  // Not a map; an empty file.
  EXPECT_EQ(vehicle_error("- 1\n"),
            "v.yaml:1:1: error: the vehicle must be a map (key: value lines), got a list [type]");
  EXPECT_EQ(vehicle_error(""),
            "v.yaml:1:1: error: the vehicle file is empty (no YAML document) [empty-file]");
}

TEST(TrainModelVehicle, EveryTruncationOfTheShippedFilesIsHandled) {
  // Cut the vehicle file and the shake-table model (which names it) after every byte,
  // and drop each line in turn: each cut reads or gives one ModelError, never a crash or
  // another exception.
  const std::string models = source_dir() + "/models/";
  for (const char* name : {"vehicle_shinkansen.yaml", "shake_table_car.yaml"}) {
    const std::string text = read_text(models + name);
    const bool is_vehicle = std::string(name).starts_with("vehicle");
    const std::string cut_name = models + "cut.yaml";  // so the vehicle path still resolves
    auto parse = [&](const std::string& cut, const std::string& what) {
      try {
        if (is_vehicle) {
          parse_vehicle(cut, cut_name);
        } else {
          parse_model(cut, cut_name);
        }
      } catch (const ModelError& e) {
        EXPECT_FALSE(e.rule.empty()) << e.what();
        EXPECT_EQ(e.file, cut_name) << e.what();
      } catch (const std::exception& e) {
        ADD_FAILURE() << name << " " << what << ": not a ModelError: " << e.what();
      }
    };
    ASSERT_GT(text.size(), 1000u) << name;
    for (std::size_t n = 0; n <= text.size(); ++n) parse(text.substr(0, n), "prefix " + std::to_string(n));
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    for (std::size_t skip = 0; skip < lines.size(); ++skip) {
      std::string cut;
      for (std::size_t i = 0; i < lines.size(); ++i) {
        if (i != skip) cut += lines[i] + "\n";
      }
      parse(cut, "without line " + std::to_string(skip + 1));
    }
  }
}

// --- the train section ------------------------------------------------------------------

TEST(TrainModel, BuildsThirtyOneDofsPerCarAndStartsStatic) {
  for (int cars : {1, 3}) {
    const Model m = parse_model(train_with(3, "  cars: " + std::to_string(cars)), "m.yaml");
    ASSERT_TRUE(m.train);
    EXPECT_EQ(m.system.num_dofs(), 31 * cars);
    EXPECT_EQ(m.train->handles.cars.size(), static_cast<std::size_t>(cars));
    EXPECT_EQ(m.train->spec.cars, cars);
    EXPECT_TRUE(m.static_start);  // the default with a train
    // Default outputs: each car body's y and roll.
    ASSERT_EQ(m.outputs.dofs.size(), 2u * cars);
    EXPECT_EQ(m.outputs.dofs[0], "car1.body.y");
    EXPECT_EQ(m.outputs.dofs[1], "car1.body.roll");
    EXPECT_FALSE(m.outputs.wheels);
  }
  const Model m = parse_model(kTrain, "m.yaml");
  // 270 km/h = 75 m/s: one division by 3.6, exact to round-off.
  EXPECT_NEAR(m.train->spec.speed, 75.0, 1e-13);
  EXPECT_EQ(m.train->spec.heading, 1);
  expect_same_vehicle(m.train->vehicle, VehicleParameters{});
  EXPECT_EQ(m.train->vehicle_file, "");
  EXPECT_FALSE(parse_model(std::string(kTrain) + "static_start: false\n", "m.yaml").static_start);
}

TEST(TrainModel, TrainSitsBesideDofsAndComponents) {
  // A model DOF, components naming train DOFs, outputs naming both.
  const Model m = parse_model(
      std::string(kTrain) +
          "dofs: [{name: extra}]\n"
          "components:\n"
          "  - {type: point_mass, dof: extra, mass: 10}\n"
          "  - {type: spring_damper, a: extra, b: car1.body.z, stiffness: 1000}\n"
          "outputs: {dofs: [extra, car1.ws4.y], wheels: true}\n",
      "m.yaml");
  EXPECT_EQ(m.system.num_dofs(), 32);
  EXPECT_EQ(m.outputs.dofs, (std::vector<std::string>{"extra", "car1.ws4.y"}));
  EXPECT_TRUE(m.outputs.wheels);
  EXPECT_EQ(model_error(std::string(kTrain) + "dofs: [{name: car1.body.y}]\n"
                                              "components:\n"
                                              "  - {type: point_mass, dof: car1.body.y, mass: 1}\n"),
            "m.yaml:6:15: error: duplicate DOF name 'car1.body.y' (first defined at line 2) "
            "[duplicate-dof]");
}

TEST(TrainModel, VehicleFromAFileRelativeToTheModelOrInline) {
  const fs::path dir = fs::temp_directory_path() / ("railquake_train_" + std::to_string(::getpid()));
  fs::create_directories(dir / "cars");
  std::ofstream(dir / "cars" / "light.yaml") << "body_mass: 20000\ncontact: {friction: 0.25}\n";
  std::ofstream(dir / "cars" / "bad.yaml") << "name: bad\nwheelset_mass: 0\n";
  const std::string model_path = (dir / "model.yaml").string();
  Model m = parse_model(train_with(3, "  vehicle: cars/light.yaml"), model_path);
  EXPECT_EQ(m.train->vehicle.body_mass, 20000.0);
  EXPECT_EQ(m.train->vehicle.contact.friction, 0.25);
  EXPECT_EQ(m.train->vehicle.truck_mass, VehicleParameters{}.truck_mass);
  EXPECT_EQ(m.train->vehicle_file, (dir / "cars" / "light.yaml").string());
  EXPECT_EQ(m.train->vehicle_hash, fnv1a64(read_text(dir / "cars" / "light.yaml")));
  // An error in the vehicle file is located in that file.
  EXPECT_EQ(model_error(train_with(3, "  vehicle: cars/bad.yaml"), model_path),
            (dir / "cars" / "bad.yaml").string() +
                ":2:16: error: 'wheelset_mass' in the vehicle must be > 0, got 0 [positive]");
  // A missing one at the model's `vehicle` line.
  EXPECT_EQ(model_error(train_with(3, "  vehicle: cars/none.yaml"), model_path),
            model_path + ":3:12: error: cannot read the vehicle file '" +
                (dir / "cars" / "none.yaml").string() + "': no such file [file-not-readable]");
  fs::remove_all(dir);

  m = parse_model(train_with(3, "  vehicle: {body_mass: 30000, contact: {flange_height: 0.025}}"),
                  "m.yaml");
  EXPECT_EQ(m.train->vehicle.body_mass, 30000.0);
  EXPECT_EQ(m.train->vehicle.contact.flange_height, 0.025);
  EXPECT_EQ(model_error(train_with(3, "  vehicle: {body_mass: -1}")),
            "m.yaml:3:24: error: 'body_mass' in the vehicle must be > 0, got -1 [positive]");
}

TEST(TrainModel, BadTrainInputsArePinned) {
  EXPECT_EQ(model_error(train_with(3, "  cars: 0")),
            "m.yaml:3:9: error: 'cars' in the train section must be >= 1, got 0 [range]");
  EXPECT_EQ(model_error(train_with(3, "  cars: 17")),
            "m.yaml:3:9: error: 'cars' in the train section must be <= 16, got 17 [range]");
  EXPECT_EQ(model_error(train_with(3, "  speed: 75")),
            "m.yaml:3:10: error: the train section must have exactly one of speed_kmh, speed "
            "(both given; speed_kmh at line 4) [speed]");
  EXPECT_EQ(model_error(train_with(4, "  direction: forward")),
            "m.yaml:3:3: error: missing required key 'speed_kmh' or 'speed' in the train section "
            "[required]");
  EXPECT_EQ(model_error(train_with(3, "  direction: backwards")),
            "m.yaml:3:14: error: 'direction' in the train section must be one of forward, "
            "reverse, got 'backwards' [enum]");
  EXPECT_EQ(model_error(train_with(4, "  speed_kmh: -10")),
            "m.yaml:4:14: error: 'speed_kmh' in the train section must be >= 0, got -10 "
            "[non-negative]");
  EXPECT_EQ(model_error(train_with(3, "  wagons: 2")).rfind(
                "m.yaml:3:3: error: unknown key 'wagons' in the train section; allowed: vehicle, "
                "cars, speed_kmh, speed, direction, x_front, rails, monitor [unknown-key]",
                0),
            0u);
  EXPECT_EQ(model_error(train_with(3, "  vehicle: [1]")),
            "m.yaml:3:12: error: 'vehicle' in the train section must be a vehicle file (a path) "
            "or a map of vehicle parameters, got a list [type]");
  EXPECT_EQ(model_error(train_with(3, "  monitor: {lateral_limit: 0}")),
            "m.yaml:3:28: error: 'lateral_limit' in the monitor section must be > 0, got 0 "
            "[positive]");
  EXPECT_EQ(model_error(train_with(3, "  rails: {alignment: {sine: {amplitude: 0.001, "
                                      "wavelength: 20}}, alignment_left: {sine: {amplitude: "
                                      "0.001, wavelength: 10}}}")),
            "m.yaml:3:82: error: 'alignment_left' in the rails section conflicts with "
            "'alignment' (line 3), which sets both rails [conflict]");
  EXPECT_EQ(model_error(train_with(3, "  rails: {level_left: {table: {x: [0, 2, 1], value: "
                                      "[0, 1, 0]}}}")),
            "m.yaml:3:42: error: 'x' in table of 'level_left' in the rails section must be "
            "strictly increasing: x[2] = 1 after 2 [table]");
  EXPECT_EQ(model_error(train_with(3, "  rails: {lateral: {ramped_harmonic: {amplitude: 0.06, "
                                      "frequency_hz: 1, cycles: 3, ramp_cycles: 2}}}")),
            "m.yaml:3:97: error: 'ramp_cycles' in ramped_harmonic of 'lateral' in the rails "
            "section must be less than cycles / 2 (ramp up and down fit in the burst), got 2 "
            "with cycles 3 [range]");
  EXPECT_EQ(model_error(train_with(3, "  rails: {lateral: {}}")),
            "m.yaml:3:20: error: 'lateral' in the rails section must have exactly one of "
            "harmonic, ramped_harmonic, table, motion [time-function]");
  EXPECT_EQ(model_error(train_with(3, "  rails: {level: {sine: {amplitude: 0.001}}}")),
            "m.yaml:3:25: error: missing required key 'wavelength' in sine of 'level' in the "
            "rails section [required]");
  EXPECT_EQ(model_error(train_with(3, "  rails: {alignment: 0.001}")),
            "m.yaml:3:22: error: 'alignment' in the rails section must be a line function "
            "{sine: {...}} or {table: {...}}, got '0.001' [type]");
  // Without a train: components stay required, wheels are refused.
  EXPECT_EQ(model_error("name: x\nintegrator: {t_end: 1}\n"),
            "m.yaml:1:1: error: the model must have at least one component in 'components' "
            "[required]");
  EXPECT_EQ(model_error("name: x\ndofs: [{name: a}]\n"
                        "components: [{type: point_mass, dof: a, mass: 1}]\n"
                        "integrator: {t_end: 1}\noutputs: {wheels: true}\n"),
            "m.yaml:5:19: error: 'wheels' in the outputs section needs a 'train' section "
            "[no-train]");
}

TEST(TrainModel, RailsFollowTheirFunctions) {
  const Model m = parse_model(
      train_with(3,
                 "  rails:\n"
                 "    lateral: {ramped_harmonic: {amplitude: 0.06, frequency_hz: 1, cycles: 6, "
                 "ramp_cycles: 1}}\n"
                 "    vertical: 0.002\n"
                 "    alignment_left: {sine: {amplitude: 0.004, wavelength: 40}}\n"
                 "    level: {table: {x: [0, 10, 20], value: [0, 0.003, 0]}}"),
      "m.yaml");
  const RailInput& rails = *m.train->rails;
  // t = 2.25 s is in the hold (1 s .. 5 s) at a crest of sin(2 pi t): Y = 0.06 exactly up to
  // the rounding of sin (1e-16 relative). x = 10 is a quarter wavelength of the left
  // alignment (e_y = 0.004) and the top of the level table (e_z = 0.003).
  const RailPointMotion left = rails.motion(RailSide::left, 10.0, 2.25, 75.0);
  const RailPointMotion right = rails.motion(RailSide::right, 10.0, 2.25, 75.0);
  EXPECT_NEAR(left.y, 0.06 + 0.004, 1e-15);
  EXPECT_NEAR(right.y, 0.06, 1e-15);
  EXPECT_NEAR(left.z, 0.002 + 0.003, 1e-15);
  EXPECT_NEAR(right.z, 0.002 + 0.003, 1e-15);
}

// --- the ramped harmonic (the core's make_ramped_harmonic, built by the reader's form) ---

TEST(TrainModelRampedHarmonic, EnvelopeAndExactRate) {
  const auto f = make_ramped_harmonic(0.06, 1.0, 6.0, 1.0);
  EXPECT_EQ(f->value(-0.1), 0.0);
  EXPECT_EQ(f->value(6.1), 0.0);
  EXPECT_EQ(f->rate(6.1), 0.0);
  // Crest in the hold: the full amplitude (1e-16 relative: rounding of sin).
  EXPECT_NEAR(f->value(3.25), 0.06, 1e-16);
  // In the ramp: w(0.25) = (1 - cos(pi/4)) / 2.
  EXPECT_NEAR(f->value(0.25), 0.06 * 0.5 * (1.0 - std::cos(std::numbers::pi / 4)), 1e-16);
  // rate = d value / dt: central differences with h = 1e-6 s have a truncation error
  // h^2/6 |f'''| <= 1e-12/6 x 0.06 (2 pi)^3 x 3 ~ 1e-11 and round-off 1e-16/1e-6 ~ 1e-10
  // m/s, against rates up to 0.4 m/s: 1e-8 is safe and still far below any slip (a wrong
  // envelope derivative term would be ~0.1 m/s off in the ramps).
  const double h = 1e-6;
  for (double t = 0.013; t < 6.0; t += 0.0731) {
    const double fd = (f->value(t + h) - f->value(t - h)) / (2 * h);
    EXPECT_NEAR(f->rate(t), fd, 1e-8) << t;
  }
  // Continuous value and rate at the ends and the ramp joints (1 s and 5 s).
  for (double t : {0.0, 1.0, 5.0, 6.0}) {
    EXPECT_NEAR(f->value(t - 1e-9), f->value(t + 1e-9), 1e-9) << t;
    EXPECT_NEAR(f->rate(t - 1e-9), f->rate(t + 1e-9), 1e-7) << t;
  }
  EXPECT_NEAR(f->rate(0.0), 0.0, 1e-17);  // the ramp starts the rail at rest
  EXPECT_THROW(make_ramped_harmonic(0.06, 1.0, 3.0, 2.0), std::invalid_argument);
}

// --- the command line -------------------------------------------------------------------

using testing::CliResult;
class TrainModelCli : public testing::CliFixture {};


std::size_t count_of(const std::string& text, const std::string& word) {
  std::size_t n = 0;
  for (std::size_t p = text.find(word); p != std::string::npos; p = text.find(word, p + 1)) ++n;
  return n;
}

TEST_F(TrainModelCli, ShakeTableModelWritesTheTrainSummary) {
  const std::string model = source_dir() + "/models/shake_table_car.yaml";
  const fs::path out = dir_ / "out";
  const CliResult r = run("run '" + model + "' --t-end 0.5 --out '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("31 DOFs"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("kinsol: completed"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("no derailment"), std::string::npos) << r.out;
  const std::string summary = read_text(out / "summary.json");
  EXPECT_NE(summary.find("\"train\": {\"vehicle_file\": \"" + source_dir() +
                         "/models/vehicle_shinkansen.yaml\""),
            std::string::npos)
      << summary;
  EXPECT_NE(summary.find("\"cars\": 1, \"speed\": 75, \"direction\": \"forward\""),
            std::string::npos)
      << summary;
  EXPECT_EQ(count_of(summary, "{\"label\": \"car1.ws"), 8u) << summary;
  for (const char* key : {"max_lateral_displacement", "max_rise", "max_Q_over_P",
                          "max_flange_force", "derailed_at", "rise_exceeded_at"}) {
    EXPECT_EQ(count_of(summary, std::string("\"") + key + "\": "), 8u) << key;
  }
  EXPECT_NE(summary.find("\"derailment\": {\"derailed\": false, \"time\": null, \"wheel\": null, "
                         "\"car\": null, \"mode\": \"none\", \"correlation\": null}"),
            std::string::npos)
      << summary;
  // history.csv: t, body y and roll (q, v), then lateral and rise of the 8 wheels; rows at
  // 0, 0.01, ..., 0.5.
  std::ifstream history(out / "history.csv");
  std::string header, line;
  std::getline(history, header);
  EXPECT_EQ(header.rfind("t,car1.body.y.q,car1.body.y.v,car1.body.roll.q,car1.body.roll.v,"
                         "car1.ws1.left.lateral,car1.ws1.left.rise,car1.ws1.right.lateral,",
                         0),
            0u)
      << header;
  EXPECT_EQ(count_of(header, ","), 4u + 16u);
  int rows = 0;
  while (std::getline(history, line)) ++rows;
  EXPECT_EQ(rows, 51);
}

TEST_F(TrainModelCli, DerailmentIsAResultAndCanStopTheRun) {
  // A 2 mm "derailment" limit (the run reaches 2 mm wheel lateral displacement relative
  // to the rail at about 0.46 s) with stop_at_derailment: the run stops there, reports the
  // derailment, and exits 0.
  std::string text = read_text(source_dir() + "/models/shake_table_car.yaml");
  text.replace(text.find("lateral_limit: 0.070"), 20, "lateral_limit: 0.002");
  text.replace(text.find("stop_at_derailment: false"), 25, "stop_at_derailment: true");
  text.replace(text.find("vehicle: vehicle_shinkansen.yaml"), 32, "vehicle: {}");
  const fs::path model = dir_ / "derail.yaml";
  std::ofstream(model) << text;
  const fs::path out = dir_ / "out";
  const CliResult r = run("run '" + model.string() + "' --t-end 1.0 --out '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("derailment at t = "), std::string::npos) << r.out;
  const std::string summary = read_text(out / "summary.json");
  EXPECT_NE(summary.find("\"termination\":\"stopped_by_observer\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"derailment\": {\"derailed\": true, \"time\": "), std::string::npos)
      << summary;
  EXPECT_NE(summary.find("\"car\": \"car1\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"vehicle_file\": null"), std::string::npos) << summary;
  // At least the first derailed wheel has a time; wheels that never passed the limit, null.
  EXPECT_LT(count_of(summary, "\"derailed_at\": null"), 8u) << summary;
}

}  // namespace
}  // namespace railquake
