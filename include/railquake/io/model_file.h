// The model file: a strict-schema YAML description of a System (DOFs, components, beam
// lines), how to integrate it and what to record. Every input is checked at the door
// (style.md, habit 3): an unknown key, a missing field, a wrong type, a NaN, a non-physical
// value or a dangling reference gives ONE ModelError with file:line:column and the rule
// broken, never a crash and never a silent default for a value written wrongly.
// Full reference with examples: models/README.md.
//
// Schema (SI units; "?" = optional, with its default):
//
//   name: <string>                       # required
//   description?: <string>
//   dofs?:                               # mechanical DOFs of the model itself
//     - {name: <string>, displacement?: 0, velocity?: 0}
//   train?:                              # a train of cars on prescribed rails
//     vehicle?: <path> | <map>           # (defaults) a vehicle file, relative to the model
//                                        # file, or the same schema inline (vehicle_file.h)
//     cars?: 1                           # 1..16
//     speed_kmh | speed: <number>        # exactly one; >= 0 (km/h, or m/s)
//     direction?: forward | reverse      # (forward) runs in +x or -x
//     x_front?: 0                        # line position of the first car's centre at t = 0
//     rails?: {lateral?, vertical?: <time function>,     # the whole track moved (shake table)
//              alignment?, level?: <line function>,      # both rails, or per rail:
//              alignment_left?, alignment_right?, level_left?, level_right?}
//     monitor?: {lateral_limit? (0.070), rise_limit? (0.030), mode_window? (1.0),
//                quotient_min_load? (5.6e3), stop_at_derailment? (false)}
//     A line function is {sine: {amplitude, wavelength (> 0), phase? (0)}} or
//     {table: {x: [...strictly increasing], value: [...]}} (zero outside the table).
//     The train makes DOFs "car<k>.body.<y|z|roll|pitch|yaw>", "car<k>.truck<j>.<...>",
//     "car<k>.ws<i>.<y|z|roll|yaw>" (31 per car), usable wherever a DOF name can be.
//   components:                          # required, at least one, unless there is a train
//     - type: point_mass      dof, mass (> 0), gravity? (0; +9.80665 for a vertical-up DOF)
//     - type: spring_damper   a, b, stiffness (>= 0), damping? (0, >= 0), rest_length? (0)
//     - type: gap_spring      a, b, gap (>= 0), k_free? (0, >= 0), k_contact (> 0),
//                             side? (both | positive | negative), c_contact? (0, >= 0)
//     - type: hertz_spring    a, b, G (> 0), offset? (0), max_compression? (0.01, > 0)
//     - type: external_force  dof, force (time function)
//     - type: beam_line       name, x_start? (0), element_length (> 0), elements (>= 1),
//                             EI (> 0), mass_per_length (> 0), alpha_m? (0, >= 0),
//                             beta_k? (0, >= 0), pinned_nodes? ([]), clamped_nodes? ([])
//     - type: moving_force    beam, x0, speed, force (time function), window_elements? (2, >= 2)
//     - type: moving_spring   beam, rider (DOF), x0, speed, stiffness (> 0),
//                             damping? (0, >= 0), window_elements? (2, >= 2)
//     - type: block_support   dof, mass (> 0), seismic_coefficient (kh, > 0), period (Teq,
//                             > 0), law? (trilinear | linear), damping_ratio? (0.05, [0, 1)),
//                             unloading_exponent? (0.4, [0, 1]), ground (time function: the
//                             ground's lateral displacement; a motion must give quantity
//                             displacement)
//       A viaduct block's yielding foundation (structure/block_support.h, lateral only)
//       with the skeleton of skeleton_from_block(mass, kh, Teq). It adds only the support:
//       the DOF's inertia is its point_mass, whose mass (the sum, if several) must equal
//       `mass` (rule mass-mismatch).
//     - type: rocking_block   name, width (> 0), height (> 0), mass (> 0), hertz_G? (1e-8,
//                             > 0), friction? (0.7, >= 0), slip_speed? (1e-3, > 0),
//                             initial_tilt? (0, |tilt| < atan(width / height)),
//                             ground_acceleration? (time function; a motion must give
//                             quantity acceleration)
//       A rigid rectangular block (RigidBody with its weight, roll inertia
//       m (width^2 + height^2) / 12) on two GroundPointContact corners (defaults of
//       GroundPointContactParameters). Makes DOFs "<name>.y", "<name>.z", "<name>.roll"
//       (finite rotation; positive roll lifts the +y corner), usable wherever a DOF name can
//       be. It starts at rest on its pivot corner (the -y corner for a positive tilt, both
//       when upright) at the static Hertz sink under the weight that corner carries. The
//       ground acceleration a(t) acts as the inertial force -m a(t) on "<name>.y".
//     every component may have name? (unique among components; beam_line and rocking_block
//     require it).
//     An end a/b is a DOF name, the word `ground` (fixed), or {ground: <time function>}
//     (prescribed support motion).
//     A time function is a number (constant), {harmonic: {amplitude, frequency_hz (> 0),
//     phase? (0), start? (0)}}, {ramped_harmonic: {amplitude, frequency_hz (> 0),
//     cycles (> 0), ramp_cycles (>= 0, 2 ramp_cycles < cycles)}} (make_ramped_harmonic) or
//     {table: {times: [...strictly increasing], values: [...]}}.
//     A beam_line named B makes DOFs "B.w<i>" (deflection) and "B.r<i>" (rotation) for the
//     nodes i = 0..elements that are not held; they can be used wherever a DOF name can.
//   integrator:                          # required
//     method?: ida | newmark             # (ida) the command line may override it
//     t_end: <number>                    # required
//     output_interval?: 1e-3
//     ida?: {rtol, atol, max_order, max_step, initial_step, min_step, max_steps, stall_steps,
//            stall_advance, event_location, restart_at_events,
//            error_test: all | displacements_only, linear_solver: klu | dense,
//            reduced_newton_system?: true}
//     newmark?: {step, beta, gamma, hht_alpha, force_tolerance, displacement_tolerance,
//                max_iterations, modified_newton, max_halvings, linear_solver: klu | dense}
//     (defaults and value rules: IdaOptions / NewmarkOptions, whose IsValid() is run)
//   static_start?: false                 # solve static equilibrium (KINSOL) before the run
//                                        # (true when there is a train: the train's
//                                        # static_initial_guess, then KINSOL)
//   static_options?: {function_tolerance, step_tolerance, max_iterations, line_search,
//                     linear_solver: klu | dense, jacobian_shift (1 with a train, else 0)}
//                     (StaticOptions)
//   outputs?:
//     dofs?: [<DOF name>, ...]           # (the DOFs of `dofs:`, then each rocking block's
//                                        # y, z, roll, then each car's body y and roll)
//                                        # recorded q and v
//     interval?: <number>                # (output_interval) a whole multiple of it
//     wheels?: false                     # with a train: each wheel's lateral displacement
//                                        # relative to its rail and rise, in history.csv
//
// Every DOF of `dofs:` must carry a point_mass (a DOF without inertia makes M singular).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "railquake/base/error.h"
#include "railquake/base/hash.h"
#include "railquake/vehicle/derailment_monitor.h"
#include "railquake/integrators/ida.h"
#include "railquake/integrators/integrator_choice.h"
#include "railquake/integrators/newmark.h"
#include "railquake/integrators/static_equilibrium.h"
#include "railquake/system/system.h"
#include "railquake/track/beam_line.h"
#include "railquake/track/rail_input.h"
#include "railquake/vehicle/car.h"

namespace railquake {

struct ModelOutputs {
  std::vector<std::string> dofs;  // DOF names recorded (q and v)
  double interval = 1e-3;         // recording interval [s], a multiple of the output grid
  bool wheels = false;            // per-wheel lateral displacement and rise (with a train)
};

// The `train:` section as built into the model's system.
struct ModelTrain {
  VehicleParameters vehicle;
  std::string vehicle_file;         // the vehicle file as opened; "" when given inline
  std::uint64_t vehicle_hash = 0;   // FNV-1a 64 of the vehicle file's bytes; 0 when inline
  TrainSpec spec;
  std::shared_ptr<const RailInput> rails;  // the PrescribedRails the wheels run on
  DerailmentMonitorOptions monitor;
  TrainHandles handles;             // what build_train made (points into Model::system)
};

struct Model {
  std::string name;
  std::string file;  // the path as given
  std::string description;
  std::uint64_t source_hash = 0;  // FNV-1a 64 of the file bytes (reproducibility record)

  System system;
  std::vector<BeamLine> beam_lines;
  std::optional<ModelTrain> train;  // set when the file has a `train:` section

  IntegratorMethod integrator = IntegratorMethod::ida;
  IdaOptions ida;
  NewmarkOptions newmark;
  bool static_start = false;       // default true when there is a train
  StaticOptions static_options;
  ModelOutputs outputs;

  // Where the integrator section starts, for messages about options set later (CLI).
  SourceLocation integrator_location;
};

// Reads and parses a model file; a missing or unreadable file is a ModelError too.
Model load_model(const std::string& path);
// Parses model text; file_name_for_messages names it in errors and in Model::file.
Model parse_model(const std::string& text, const std::string& file_name_for_messages);

// Command-line overrides of the integrator section, checked like the file's own values:
// ModelError (rule "enum" or "integrator-option") located at the integrator section.
void override_integrator(Model& model, const std::optional<std::string>& method,
                         const std::optional<double>& t_end);

}  // namespace railquake
