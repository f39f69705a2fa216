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
//   components:                          # required, at least one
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
//     every component may have name? (unique among components; beam_line requires it).
//     An end a/b is a DOF name, the word `ground` (fixed), or {ground: <time function>}
//     (prescribed support motion).
//     A time function is a number (constant), {harmonic: {amplitude, frequency_hz (> 0),
//     phase? (0), start? (0)}} or {table: {times: [...strictly increasing], values: [...]}}.
//     A beam_line named B makes DOFs "B.w<i>" (deflection) and "B.r<i>" (rotation) for the
//     nodes i = 0..elements that are not held; they can be used wherever a DOF name can.
//   integrator:                          # required
//     method?: ida | newmark             # (ida) the command line may override it
//     t_end: <number>                    # required
//     output_interval?: 1e-3
//     ida?: {rtol, atol, max_order, max_step, initial_step, min_step, max_steps, event_location,
//            error_test: all | displacements_only, linear_solver: klu | dense}
//     newmark?: {step, beta, gamma, hht_alpha, force_tolerance, displacement_tolerance,
//                max_iterations, modified_newton, max_halvings, linear_solver: klu | dense}
//     (defaults and value rules: IdaOptions / NewmarkOptions, whose IsValid() is run)
//   static_start?: false                 # solve static equilibrium (KINSOL) before the run
//   static_options?: {function_tolerance, step_tolerance, max_iterations, line_search,
//                     linear_solver: klu | dense}   (StaticOptions)
//   outputs?:
//     dofs?: [<DOF name>, ...]           # (the DOFs of `dofs:`) recorded q and v
//     interval?: <number>                # (output_interval) a whole multiple of it
//
// Every DOF of `dofs:` must carry a point_mass (a DOF without inertia makes M singular).
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "railquake/integrators/ida.h"
#include "railquake/integrators/newmark.h"
#include "railquake/integrators/static_equilibrium.h"
#include "railquake/system/system.h"
#include "railquake/track/beam_line.h"

namespace railquake {

struct ModelOutputs {
  std::vector<std::string> dofs;  // DOF names recorded (q and v)
  double interval = 1e-3;         // recording interval [s], a multiple of the output grid
};

// 1-based line and column in the model file; 0 where there is none (e.g. unreadable file).
struct SourceLocation {
  int line = 0;
  int column = 0;
};

struct Model {
  std::string name;
  std::string file;  // the path as given
  std::string description;
  std::uint64_t source_hash = 0;  // FNV-1a 64 of the file bytes (reproducibility record)

  System system;
  std::vector<BeamLine> beam_lines;

  std::string integrator = "ida";  // "ida" or "newmark"
  IdaOptions ida;
  NewmarkOptions newmark;
  bool static_start = false;
  StaticOptions static_options;
  ModelOutputs outputs;

  // Where the integrator section starts, for messages about options set later (CLI).
  SourceLocation integrator_location;
};

// One bad input: what() = "file:line:col: error: <message> [rule]" (1-based line and
// column; "file: error: ..." when there is no position, e.g. an unreadable file).
class ModelError : public std::runtime_error {
 public:
  ModelError(std::string file, int line, int column, std::string message, std::string rule);

  std::string file;
  int line = 0;
  int column = 0;
  std::string message;  // without the location prefix and rule suffix
  std::string rule;     // e.g. "unknown-key", "required", "type", "positive"
};

// Reads and parses a model file; a missing or unreadable file is a ModelError too.
Model load_model(const std::string& path);
// Parses model text; file_name_for_messages names it in errors and in Model::file.
Model parse_model(const std::string& text, const std::string& file_name_for_messages);

// Command-line overrides of the integrator section, checked like the file's own values:
// ModelError (rule "enum" or "integrator-option") located at the integrator section.
void override_integrator(Model& model, const std::optional<std::string>& method,
                         const std::optional<double>& t_end);

// FNV-1a 64-bit hash (the model's source_hash).
std::uint64_t fnv1a64(const std::string& bytes);

}  // namespace railquake
