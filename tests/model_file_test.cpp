// The model-file reader: a good model builds the expected system; each kind of bad input
// gives exactly one ModelError whose text (file:line:col, message, rule) is pinned here, so
// a change to a message is a deliberate, reviewed change (style.md: Drake's YAML loader).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include "railquake/contact/ground_point_contact.h"
#include "railquake/elements/body.h"
#include "railquake/elements/rigid_body.h"
#include "railquake/integrators/ida.h"
#include "railquake/io/model_file.h"
#include "railquake/structure/block_support.h"
#include "railquake/system/assembler.h"
#include "railquake/system/constants.h"
#include "test_support.h"

namespace railquake {
namespace {

// A small valid model; tests below edit one line of it. Line numbers matter: see the
// pinned messages.
const char* const kGood =
    "name: sdof\n"                               // 1
    "dofs:\n"                                    // 2
    "  - {name: m, displacement: 0.01}\n"        // 3
    "components:\n"                              // 4
    "  - type: point_mass\n"                     // 5
    "    dof: m\n"                               // 6
    "    mass: 2.0\n"                            // 7
    "  - type: spring_damper\n"                  // 8
    "    a: m\n"                                 // 9
    "    b: ground\n"                            // 10
    "    stiffness: 800\n"                       // 11
    "integrator:\n"                              // 12
    "  t_end: 0.1\n"                             // 13
    "  output_interval: 0.01\n";                 // 14

// `base` (default kGood) with line `line` (1-based) replaced by `text` (no newline; ""
// removes the line).
std::string with_line(int line, const std::string& text, const std::string& base = kGood) {
  std::istringstream in(base);
  std::string out, l;
  for (int i = 1; std::getline(in, l); ++i) {
    if (i == line) {
      if (!text.empty()) out += text + "\n";
    } else {
      out += l + "\n";
    }
  }
  return out;
}

// The what() of the one ModelError that parsing `text` throws ("" if none: a test failure).
std::string error_of(const std::string& text) {
  try {
    parse_model(text, "test.yaml");
  } catch (const ModelError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ModelError for:\n" << text;
  return "";
}

std::string source_dir() { return RAILQUAKE_SOURCE_DIR; }

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(ModelFile, GoodModelBuildsTheSystem) {
  const Model m = parse_model(kGood, "test.yaml");
  EXPECT_EQ(m.name, "sdof");
  EXPECT_EQ(m.file, "test.yaml");
  EXPECT_EQ(m.system.num_dofs(), 1);
  EXPECT_EQ(m.system.components().size(), 2u);
  EXPECT_DOUBLE_EQ(m.system.initial_displacement(0), 0.01);
  EXPECT_DOUBLE_EQ(m.system.initial_velocity(0), 0.0);
  EXPECT_EQ(m.integrator, "ida");
  EXPECT_DOUBLE_EQ(m.ida.t_end, 0.1);
  EXPECT_DOUBLE_EQ(m.newmark.t_end, 0.1);
  EXPECT_DOUBLE_EQ(m.ida.output_interval, 0.01);
  EXPECT_FALSE(m.static_start);
  // Outputs default to the DOFs of `dofs:`, at the integrator's output interval.
  EXPECT_EQ(m.outputs.dofs, std::vector<std::string>{"m"});
  EXPECT_DOUBLE_EQ(m.outputs.interval, 0.01);
  EXPECT_EQ(m.integrator_location.line, 12);
  EXPECT_EQ(m.source_hash, fnv1a64(kGood));
}

TEST(ModelFile, ShippedVerificationModelLoads) {
  const std::string path = source_dir() + "/models/verification.yaml";
  const Model m = load_model(path);
  EXPECT_EQ(m.name, "verification");
  // rail: 33 nodes, deflection held at nodes 0 and 32 -> 31 w + 33 r; plus rider and drop.
  EXPECT_EQ(m.system.num_dofs(), 31 + 33 + 2);
  // 32 beam elements + wheelset mass + moving spring + drop mass + stopper.
  EXPECT_EQ(m.system.components().size(), 36u);
  ASSERT_EQ(m.beam_lines.size(), 1u);
  EXPECT_EQ(m.beam_lines[0].num_elements(), 32);
  EXPECT_DOUBLE_EQ(m.beam_lines[0].x_end(), 20.0);
  EXPECT_EQ(m.beam_lines[0].deflection_dof(0), -1);
  EXPECT_TRUE(m.system.find_dof("rail.w16").has_value());
  EXPECT_FALSE(m.system.find_dof("rail.w0").has_value());
  EXPECT_EQ(m.integrator, "ida");
  EXPECT_DOUBLE_EQ(m.ida.rtol, 1e-6);
  EXPECT_EQ(m.ida.error_test, ErrorTestScope::displacements_only);
  EXPECT_EQ(m.ida.linear_solver, LinearSolverKind::klu);
  EXPECT_DOUBLE_EQ(m.newmark.step, 1e-4);
  EXPECT_EQ(m.outputs.dofs, (std::vector<std::string>{"rider", "rail.w16", "rail.r0", "drop"}));
  EXPECT_EQ(m.source_hash, fnv1a64(read_file(path)));
  // Names given in the file reach the components.
  int named = 0;
  for (const auto& c : m.system.components()) {
    named += c->name() == "wheelset" || c->name() == "contact" || c->name() == "stopper";
  }
  EXPECT_EQ(named, 3);
}

TEST(ModelFile, WrittenOptionsAreKeptAndOmittedOnesDefault) {
  const std::string text = std::string(kGood) +
                           "  method: newmark\n"
                           "  ida: {max_order: 3, event_location: true, stall_steps: 500, stall_advance: 1.0e-4}\n"
                           "  newmark: {step: 1.0e-3, hht_alpha: -0.1, linear_solver: dense}\n"
                           "static_start: true\n"
                           "static_options: {max_iterations: 50}\n"
                           "outputs: {dofs: [m], interval: 0.02}\n";
  const Model m = parse_model(text, "test.yaml");
  EXPECT_EQ(m.integrator, "newmark");
  // Both differ from the defaults (order 2, events off), so they prove the write is kept.
  EXPECT_EQ(m.ida.max_order, 3);
  EXPECT_TRUE(m.ida.event_location);
  EXPECT_EQ(m.ida.stall_steps, 500);
  EXPECT_DOUBLE_EQ(m.ida.stall_advance, 1e-4);
  EXPECT_DOUBLE_EQ(m.ida.rtol, IdaOptions{}.rtol);
  EXPECT_DOUBLE_EQ(m.newmark.hht_alpha, -0.1);
  EXPECT_EQ(m.newmark.linear_solver, LinearSolverKind::dense);
  EXPECT_FALSE(m.newmark.beta.has_value());
  EXPECT_TRUE(m.static_start);
  EXPECT_EQ(m.static_options.max_iterations, 50);
  EXPECT_DOUBLE_EQ(m.outputs.interval, 0.02);
}

TEST(ModelFile, Fnv1a64KnownVectors) {
  EXPECT_EQ(fnv1a64(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(fnv1a64("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(fnv1a64("foobar"), 0x85944171f73967e8ULL);
}

// ---- bad input: one pinned message per kind ---------------------------------------------

TEST(ModelFileError, UnknownKeyListsTheAllowedOnes) {
  EXPECT_EQ(error_of(with_line(11, "    stiffnes: 800")),
            "test.yaml:11:5: error: unknown key 'stiffnes' in spring_damper (components[1]); "
            "allowed: type, name, a, b, stiffness, damping, rest_length [unknown-key]");
  EXPECT_EQ(error_of(std::string(kGood) + "solver: ida\n"),
            "test.yaml:15:1: error: unknown key 'solver' in the model; allowed: name, "
            "description, train, dofs, components, integrator, static_start, static_options, "
            "outputs "
            "[unknown-key]");
}

TEST(ModelFileError, MissingRequiredField) {
  EXPECT_EQ(error_of(with_line(11, "")),
            "test.yaml:8:5: error: missing required key 'stiffness' in spring_damper "
            "(components[1]) [required]");
  EXPECT_EQ(error_of(with_line(1, "")),
            "test.yaml:1:1: error: missing required key 'name' in the model [required]");
  EXPECT_EQ(error_of(with_line(5, "  - dof: m")),
            "test.yaml:5:5: error: missing required key 'type' in components[0] [required]");
}

TEST(ModelFileError, WrongType) {
  EXPECT_EQ(error_of(with_line(7, "    mass: heavy")),
            "test.yaml:7:11: error: 'mass' in point_mass (components[0]) must be a number, got "
            "'heavy' [type]");
  // A quoted number is a string: the reader does not guess.
  EXPECT_EQ(error_of(with_line(7, "    mass: \"2.0\"")),
            "test.yaml:7:11: error: 'mass' in point_mass (components[0]) must be a number, got "
            "the quoted string \"2.0\" [type]");
  // An empty value points at its key.
  EXPECT_EQ(error_of(with_line(7, "    mass:")),
            "test.yaml:7:5: error: 'mass' in point_mass (components[0]) must be a number, got "
            "nothing (an empty value) [type]");
  EXPECT_EQ(error_of(with_line(7, "    mass: [2.0]")),
            "test.yaml:7:11: error: 'mass' in point_mass (components[0]) must be a number, got "
            "a list [type]");
  EXPECT_EQ(error_of(with_line(2, "dofs: {name: m}", with_line(3, ""))),
            "test.yaml:2:7: error: 'dofs' in the model must be a list, got a map [type]");
}

TEST(ModelFileError, NonPhysicalValues) {
  EXPECT_EQ(error_of(with_line(7, "    mass: -2")),
            "test.yaml:7:11: error: 'mass' in point_mass (components[0]) must be > 0, got -2 "
            "[positive]");
  EXPECT_EQ(error_of(with_line(7, "    mass: 0")),
            "test.yaml:7:11: error: 'mass' in point_mass (components[0]) must be > 0, got 0 "
            "[positive]");
  EXPECT_EQ(error_of(with_line(11, "    stiffness: -800")),
            "test.yaml:11:16: error: 'stiffness' in spring_damper (components[1]) must be >= 0, "
            "got -800 [non-negative]");
}

TEST(ModelFileError, NotFinite) {
  EXPECT_EQ(error_of(with_line(11, "    stiffness: .nan")),
            "test.yaml:11:16: error: 'stiffness' in spring_damper (components[1]) must be a "
            "finite number, got .nan [finite]");
  EXPECT_EQ(error_of(with_line(11, "    stiffness: .inf")),
            "test.yaml:11:16: error: 'stiffness' in spring_damper (components[1]) must be a "
            "finite number, got .inf [finite]");
  EXPECT_EQ(error_of(with_line(11, "    stiffness: 1e999")),
            "test.yaml:11:16: error: 'stiffness' in spring_damper (components[1]) must be a "
            "finite number, got 1e999 [finite]");
}

// A beam_line model for the beam rules; line 5 onwards is the beam.
std::string beam_model(const std::string& beam_extra, const std::string& tail = "") {
  return "name: beam\n"                   // 1
         "components:\n"                  // 2
         "  - type: beam_line\n"          // 3
         "    name: rail\n"               // 4
         "    element_length: 0.625\n"    // 5
         "    elements: 4\n"              // 6
         "    EI: 6.3654e6\n"             // 7
         "    mass_per_length: 60.8\n"    // 8
         "    pinned_nodes: [0, 4]\n" +   // 9
         beam_extra + tail +
         "integrator: {t_end: 0.01}\n";
}

TEST(ModelFileError, ZeroLengthAndElementCount) {
  EXPECT_EQ(parse_model(beam_model(""), "test.yaml").system.num_dofs(), 3 + 5);
  std::string text = beam_model("");
  text.replace(text.find("element_length: 0.625"), 21, "element_length: 0");
  EXPECT_EQ(error_of(text),
            "test.yaml:5:21: error: 'element_length' in beam_line 'rail' must be > 0, got 0 "
            "[positive]");
  text = beam_model("");
  text.replace(text.find("elements: 4"), 11, "elements: 0");
  EXPECT_EQ(error_of(text),
            "test.yaml:6:15: error: 'elements' in beam_line 'rail' must be >= 1, got 0 [range]");
  text = beam_model("");
  text.replace(text.find("elements: 4"), 11, "elements: 2.5");
  EXPECT_EQ(error_of(text),
            "test.yaml:6:15: error: 'elements' in beam_line 'rail' must be a whole number, got "
            "'2.5' [type]");
  EXPECT_EQ(error_of(beam_model("    clamped_nodes: [5]\n")),
            "test.yaml:10:21: error: 'clamped_nodes[0]' in beam_line 'rail' must be <= 4, got 5 "
            "[range]");
  EXPECT_EQ(error_of(beam_model("    clamped_nodes: [4]\n")),
            "test.yaml:10:21: error: node 4 of beam_line 'rail' is already in 'pinned_nodes' "
            "[support-conflict]");
}

TEST(ModelFileError, UnknownDofAndBeamReferences) {
  EXPECT_EQ(error_of(with_line(9, "    a: mm")),
            "test.yaml:9:8: error: 'a' in spring_damper (components[1]) names an unknown DOF "
            "'mm' (did you mean 'm'?) [unknown-dof]");
  EXPECT_EQ(error_of(with_line(6, "    dof: wheel")),
            "test.yaml:6:10: error: 'dof' in point_mass (components[0]) names an unknown DOF "
            "'wheel' [unknown-dof]");
  // Beam DOFs can be named, and a beam can be referenced before or after its definition.
  const std::string load =
      "  - {type: moving_force, beam: rail, x0: 0, speed: 75, force: -1000}\n";
  EXPECT_NO_THROW(parse_model(beam_model("", load), "test.yaml"));
  EXPECT_EQ(error_of(beam_model(
                "", "  - {type: moving_force, beam: rial, x0: 0, speed: 75, force: -1000}\n")),
            "test.yaml:10:32: error: 'beam' in moving_force (components[1]) names an unknown "
            "beam_line 'rial' (did you mean 'rail'?) [unknown-beam]");
  EXPECT_EQ(error_of(beam_model("", "outputs: {dofs: [rail.w2, rail.W2]}\n")),
            "test.yaml:10:27: error: 'dofs[1]' in the outputs section names an unknown DOF "
            "'rail.W2' (did you mean 'rail.w2'?) [unknown-dof]");
  // A DOF that a support holds is not a DOF: said so, rather than "unknown".
  EXPECT_EQ(error_of(beam_model("", "outputs: {dofs: [rail.w2, rail.w0]}\n")),
            "test.yaml:10:27: error: 'dofs[1]' in the outputs section names 'rail.w0', which is "
            "held at zero by a support of beam_line 'rail' (node 0 is in pinned_nodes or "
            "clamped_nodes): not a DOF [unknown-dof]");
}

TEST(ModelFileError, DuplicateNames) {
  EXPECT_EQ(error_of(with_line(3, "  - {name: m}\n  - {name: m}")),
            "test.yaml:4:12: error: duplicate DOF name 'm' (first defined at line 3) "
            "[duplicate-dof]");
  // A beam would make a DOF that already exists.
  EXPECT_EQ(error_of("name: x\n"
                     "dofs: [{name: rail.w1}]\n"
                     "components:\n"
                     "  - {type: point_mass, dof: rail.w1, mass: 1}\n"
                     "  - {type: beam_line, name: rail, element_length: 1, elements: 2, EI: 1, "
                     "mass_per_length: 1}\n"
                     "integrator: {t_end: 1}\n"),
            "test.yaml:5:29: error: beam_line 'rail' makes DOF 'rail.w1', already defined at "
            "line 2 [duplicate-dof]");
  EXPECT_EQ(error_of(with_line(7, "    mass: 2.0\n    mass: 3.0")),
            "test.yaml:8:5: error: duplicate key 'mass' in point_mass (components[0]) (first at "
            "line 7) [duplicate-key]");
  EXPECT_EQ(error_of("name: x\n"
                     "dofs: [{name: m}]\n"
                     "components:\n"
                     "  - {type: point_mass, name: k, dof: m, mass: 1}\n"
                     "  - {type: spring_damper, name: k, a: m, b: ground, stiffness: 1}\n"
                     "integrator: {t_end: 1}\n"),
            "test.yaml:5:33: error: duplicate component name 'k' (first used at line 4) "
            "[duplicate-name]");
}

TEST(ModelFileError, EmptyFile) {
  EXPECT_EQ(error_of(""), "test.yaml:1:1: error: the model file is empty (no YAML document) "
                          "[empty-file]");
  EXPECT_EQ(error_of("# only a comment\n\n"),
            "test.yaml:1:1: error: the model file is empty (no YAML document) [empty-file]");
  EXPECT_EQ(error_of("- a\n- b\n"),
            "test.yaml:1:1: error: the model must be a map (key: value lines), got a list "
            "[type]");
}

TEST(ModelFileError, TruncatedOrMalformedYaml) {
  // Cut inside a flow map: yaml-cpp points at the line of the unclosed map.
  EXPECT_EQ(error_of("name: sdof\ndofs:\n  - {name: m, displacement: 0.0"),
            "test.yaml:3:1: error: YAML syntax: end of map flow not found [yaml-syntax]");
  EXPECT_EQ(error_of("name: sdof\n  dofs: []\n"),
            "test.yaml:2:7: error: YAML syntax: illegal map value [yaml-syntax]");
  EXPECT_EQ(error_of(std::string(kGood) + "---\nname: second\n"),
            "test.yaml:16:1: error: the model file holds 2 YAML documents; one is expected "
            "[multiple-documents]");
}

TEST(ModelFileError, BadEnumValue) {
  EXPECT_EQ(error_of(std::string(kGood) + "  method: rk4\n"),
            "test.yaml:15:11: error: 'method' in the integrator section must be one of ida, "
            "newmark, got 'rk4' [enum]");
  EXPECT_EQ(error_of(with_line(5, "  - type: pointmass")),
            "test.yaml:5:11: error: 'type' in components[0] must be one of point_mass, "
            "spring_damper, gap_spring, hertz_spring, external_force, beam_line, moving_force, "
            "moving_spring, block_support, rocking_block, got 'pointmass' (did you mean "
            "'point_mass'?) [enum]");
  EXPECT_EQ(error_of(std::string(kGood) + "  ida: {linear_solver: superlu}\n"),
            "test.yaml:15:24: error: 'linear_solver' in the ida section must be one of klu, "
            "dense, got 'superlu' [enum]");
  EXPECT_EQ(error_of(std::string(kGood) + "static_start: yes\n"),
            "test.yaml:15:15: error: 'static_start' in the model must be true or false, got "
            "'yes' [type]");
}

TEST(ModelFileError, InvalidIntegratorOptionFromTheCoreValidator) {
  // The range of hht_alpha is the core's rule (NewmarkOptions::IsValid); the reader points
  // at the option the message names.
  EXPECT_EQ(error_of(std::string(kGood) + "  method: newmark\n  newmark: {hht_alpha: 0.5}\n"),
            "test.yaml:16:24: error: invalid newmark options: hht_alpha (0.500000) must be in "
            "[-1/3, 0] (Hughes' sign convention) [integrator-option]");
  EXPECT_EQ(error_of(std::string(kGood) + "  ida: {rtol: 2}\n"),
            "test.yaml:15:15: error: invalid ida options: rtol (2.000000) must be in (0, 1) "
            "[integrator-option]");
  // The stall check needs both (IdaOptions::IsValid); the message points at the one written.
  EXPECT_EQ(error_of(std::string(kGood) + "  ida: {stall_steps: 100}\n"),
            "test.yaml:15:22: error: invalid ida options: stall_advance must be > 0 when stall_steps (100) is set "
            "[integrator-option]");
  // A rule only the core holds (the reader accepts any count >= 0); checked even when the
  // method is not the one chosen, because the file configures it.
  EXPECT_EQ(error_of(std::string(kGood) + "  newmark: {max_halvings: 31}\n"),
            "test.yaml:15:27: error: invalid newmark options: max_halvings (31) must be in 0..30 "
            "[integrator-option]");
}

TEST(ModelFileError, OtherRules) {
  // A DOF without inertia.
  EXPECT_EQ(error_of(with_line(3, "  - {name: m, displacement: 0.01}\n  - {name: n}")),
            "test.yaml:4:12: error: DOF 'n' has no point_mass: every DOF of 'dofs' needs "
            "inertia (the mass matrix would be singular) [massless-dof]");
  EXPECT_EQ(error_of(with_line(10, "    b: m")),
            "test.yaml:8:5: error: spring_damper (components[1]) has both ends on DOF 'm' "
            "[same-ends]");
  EXPECT_EQ(error_of(with_line(3, "  - {name: ground}")),
            "test.yaml:3:12: error: 'ground' is reserved for the fixed end of an element; pick "
            "another DOF name [reserved-name]");
  EXPECT_EQ(error_of(std::string(kGood) + "outputs: {interval: 0.015}\n"),
            "test.yaml:15:21: error: 'interval' in the outputs section must be a whole multiple "
            "of the integrator's output_interval (0.01) [output-interval]");
  EXPECT_EQ(error_of("name: x\ncomponents: []\nintegrator: {t_end: 1}\n"),
            "test.yaml:2:13: error: the model must have at least one component in "
            "'components' [required]");
  // Time functions.
  const std::string force_line = "  - {type: external_force, dof: m, force: ";
  EXPECT_EQ(error_of(std::string(kGood).insert(std::string(kGood).find("integrator:"),
                                               force_line + "{table: {times: [0, 1, 1], "
                                                            "values: [0, 1, 2]}}}\n")),
            "test.yaml:12:66: error: 'times' in table of 'force' in external_force "
            "(components[2]) must be strictly increasing: times[2] = 1 after 1 [table]");
  EXPECT_EQ(error_of(std::string(kGood).insert(std::string(kGood).find("integrator:"),
                                               force_line + "{harmonic: {amplitude: 1}}}\n")),
            "test.yaml:12:54: error: missing required key 'frequency_hz' in harmonic of 'force' "
            "in external_force (components[2]) [required]");
  EXPECT_EQ(error_of(std::string(kGood).insert(std::string(kGood).find("integrator:"),
                                               force_line + "{sine: 1}}\n")),
            "test.yaml:12:44: error: unknown key 'sine' in 'force' in external_force "
            "(components[2]); allowed: harmonic, ramped_harmonic, table, motion [unknown-key]");
}

TEST(ModelFileError, MissingFileIsAModelErrorToo) {
  try {
    load_model("/nonexistent/model.yaml");
    FAIL() << "no error";
  } catch (const ModelError& e) {
    EXPECT_STREQ(e.what(),
                 "/nonexistent/model.yaml: error: cannot read the model file: no such file "
                 "[file-not-readable]");
    EXPECT_EQ(e.rule, "file-not-readable");
    EXPECT_EQ(e.line, 0);
  }
}

TEST(ModelFileError, ErrorCarriesItsParts) {
  try {
    parse_model(with_line(7, "    mass: -2"), "test.yaml");
    FAIL() << "no error";
  } catch (const ModelError& e) {
    EXPECT_EQ(e.file, "test.yaml");
    EXPECT_EQ(e.line, 7);
    EXPECT_EQ(e.column, 11);
    EXPECT_EQ(e.rule, "positive");
    EXPECT_EQ(e.message, "'mass' in point_mass (components[0]) must be > 0, got -2");
  }
}

TEST(ModelFileError, CommandLineOverridesAreChecked) {
  Model m = parse_model(kGood, "test.yaml");
  EXPECT_THROW(override_integrator(m, std::string("rk4"), std::nullopt), ModelError);
  try {
    override_integrator(m, std::nullopt, -1.0);
    FAIL() << "no error";
  } catch (const ModelError& e) {
    EXPECT_STREQ(e.what(), "test.yaml:12:1: error: --t-end must be a finite number > 0 [positive]");
  }
  override_integrator(m, std::string("newmark"), 0.5);
  EXPECT_EQ(m.integrator, "newmark");
  EXPECT_DOUBLE_EQ(m.newmark.t_end, 0.5);
  EXPECT_DOUBLE_EQ(m.ida.t_end, 0.5);
}

// Never a crash, never another exception: every prefix of the shipped model either parses
// or gives one ModelError (truncated files are the commonest bad input).
TEST(ModelFileError, EveryTruncationOfTheShippedModelIsHandled) {
  const std::string text = read_file(source_dir() + "/models/verification.yaml");
  ASSERT_GT(text.size(), 1000u);
  int errors = 0;
  for (std::size_t n = 0; n <= text.size(); ++n) {
    try {
      parse_model(text.substr(0, n), "cut.yaml");
    } catch (const ModelError& e) {
      ++errors;
      EXPECT_EQ(std::string(e.what()).rfind("cut.yaml:", 0), 0u) << e.what();
      EXPECT_FALSE(e.rule.empty());
    } catch (const std::exception& e) {
      ADD_FAILURE() << "prefix " << n << ": not a ModelError: " << e.what();
    }
  }
  EXPECT_GT(errors, 0);
  // And every single-line deletion.
  std::vector<std::string> lines;
  {
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);) lines.push_back(l);
  }
  for (std::size_t skip = 0; skip < lines.size(); ++skip) {
    std::string cut;
    for (std::size_t i = 0; i < lines.size(); ++i) {
      if (i != skip) cut += lines[i] + "\n";
    }
    try {
      parse_model(cut, "cut.yaml");
    } catch (const ModelError&) {
    } catch (const std::exception& e) {
      ADD_FAILURE() << "without line " << skip + 1 << ": not a ModelError: " << e.what();
    }
  }
}

// ---- block_support and rocking_block ----------------------------------------------------

// The bench_integrators block (500 t, kh 0.6, Teq 0.7 s) on its support; line 5 onwards
// is the support. `support_extra` is appended to the support's keys.
std::string block_model(const std::string& support_extra = "",
                        const std::string& ground = "{harmonic: {amplitude: 0.002, "
                                                    "frequency_hz: 1.5}}",
                        const std::string& point_mass = "500000") {
  return "name: block\n"                                                      // 1
         "dofs: [{name: block}]\n"                                            // 2
         "components:\n"                                                      // 3
         "  - {type: point_mass, dof: block, mass: " + point_mass + "}\n" +   // 4
         "  - type: block_support\n"                                          // 5
         "    name: support\n"                                                // 6
         "    dof: block\n"                                                   // 7
         "    mass: 500000\n"                                                 // 8
         "    seismic_coefficient: 0.6\n"                                     // 9
         "    period: 0.7\n"                                                  // 10
         "    ground: " + ground + "\n" +                                     // 11
         support_extra +
         "integrator: {t_end: 2.0, output_interval: 0.005, ida: {rtol: 1.0e-8, atol: 1.0e-11}}\n";
}

const BlockSupport* find_block_support(const Model& m) {
  for (const auto& c : m.system.components()) {
    if (const auto* b = dynamic_cast<const BlockSupport*>(c.get())) return b;
  }
  return nullptr;
}

TEST(ModelFileBlockSupport, BuildsTheSkeletonOfTheBlock) {
  const Model m = parse_model(block_model(), "test.yaml");
  ASSERT_EQ(m.system.num_dofs(), 1);
  ASSERT_EQ(m.system.components().size(), 2u);
  const BlockSupport* support = find_block_support(m);
  ASSERT_NE(support, nullptr);
  EXPECT_EQ(support->name(), "support");
  EXPECT_EQ(support->dofs(), std::vector<DofId>{0});  // lateral only
  const BlockSupportParameters& p = support->parameters();
  // parameters.md "Structure": Ky = m (2 pi / Teq)^2 = 4 pi^2 m / Teq^2 (the secant at
  // yield), K1 = Ky / 0.38, Fy = kh m g; 5 % damping at K1.
  const double mass = 500e3, kh = 0.6, teq = 0.7;
  const double ky = 4.0 * std::numbers::pi * std::numbers::pi * mass / (teq * teq);
  EXPECT_NEAR(p.skeleton.secant_yield_stiffness(), ky, 1e-12 * ky);
  EXPECT_NEAR(p.initial_stiffness(), ky / 0.38, 1e-12 * ky);
  EXPECT_NEAR(p.skeleton.yield_force, kh * mass * kStandardGravity, 1e-6);
  EXPECT_NEAR(p.skeleton.crack_force, 0.33 * kh * mass * kStandardGravity, 1e-6);
  EXPECT_DOUBLE_EQ(p.mass, mass);
  EXPECT_EQ(p.law, SupportLaw::trilinear);
  EXPECT_DOUBLE_EQ(p.damping_ratio, BlockSupportParameters{}.damping_ratio);
  EXPECT_DOUBLE_EQ(p.unloading_exponent, BlockSupportParameters{}.unloading_exponent);
  EXPECT_DOUBLE_EQ(p.yaw_radius, 0.0);
  EXPECT_NEAR(support->lateral_damping(), 2.0 * 0.05 * std::sqrt(ky / 0.38 * mass), 1e-6);

  // The linear law and the optional keys.
  const Model lin = parse_model(
      block_model("    law: linear\n    damping_ratio: 0.02\n    unloading_exponent: 0.5\n"),
      "test.yaml");
  const BlockSupportParameters& q = find_block_support(lin)->parameters();
  EXPECT_EQ(q.law, SupportLaw::linear);
  EXPECT_NEAR(q.initial_stiffness(), ky, 1e-12 * ky);  // Ky for the linear law
  EXPECT_DOUBLE_EQ(q.damping_ratio, 0.02);
  EXPECT_DOUBLE_EQ(q.unloading_exponent, 0.5);
}

TEST(ModelFileBlockSupport, UnderSmallGroundMotionItIsTheLinearSpringDamperAtK1) {
  // Beside the block, a twin DOF of the same mass on a spring_damper of K1 and
  // c = 2 zeta sqrt(K1 m) (computed here from the closed form, not from the library) to the
  // same ground. 2 mm at 1.5 Hz keeps the relative displacement far below the crack
  // displacement dc = 0.33 0.38 kh g (Teq / 2 pi)^2 = 9.2 mm, where the tri-linear law is
  // K1 both ways (rule R1): the two DOFs then obey one equation in one run, and differ by
  // round-off only (measured: bit-identical; bound 1e-9 m against a response of ~3e-3 m,
  // where K1 off by 1.3 % gives 1.3e-4 m; the integrator's own error at rtol 1e-8 is not in
  // the difference).
  const double mass = 500e3, teq = 0.7;
  const double k1 = 4.0 * std::numbers::pi * std::numbers::pi * mass / (teq * teq) / 0.38;
  const double c = 2.0 * 0.05 * std::sqrt(k1 * mass);
  char twin[400];
  std::snprintf(twin, sizeof twin,
                "  - {type: point_mass, dof: twin, mass: 500000}\n"
                "  - {type: spring_damper, a: twin, b: {ground: {harmonic: {amplitude: 0.002, "
                "frequency_hz: 1.5}}}, stiffness: %.17g, damping: %.17g}\n",
                k1, c);
  std::string text = block_model(twin);
  text.replace(text.find("dofs: [{name: block}]"), 21, "dofs: [{name: block}, {name: twin}]");
  Model m = parse_model(text, "test.yaml");
  Assembler a(m.system);
  testing::State st(a);
  testing::Recorder rec({a.q_index(*m.system.find_dof("block")), a.q_index(*m.system.find_dof("twin"))});
  const RunSummary sum = IdaIntegrator(m.ida).run(a, st.y, st.yp, &rec);
  ASSERT_TRUE(sum.ok()) << sum.report();
  double worst = 0.0, peak = 0.0;
  for (const auto& row : rec.values) {
    worst = std::max(worst, std::abs(row[0] - row[1]));
    peak = std::max(peak, std::abs(row[0]));
  }
  const BlockSupport* support = find_block_support(m);
  char measured[120];
  std::snprintf(measured, sizeof measured, "%.3e", worst);
  RecordProperty("worst_twin_difference_m", measured);
  std::snprintf(measured, sizeof measured, "%.3e", support->max_relative_displacement());
  RecordProperty("max_relative_displacement_m", measured);
  EXPECT_GT(peak, 1e-3);  // the run moved the block (a test that cannot fail is a defect)
  EXPECT_FALSE(support->lateral_law().cracked());
  EXPECT_LT(support->max_relative_displacement(), 0.5 * support->parameters().skeleton.crack_displacement());
  EXPECT_LT(worst, 1e-9);
}

TEST(ModelFileBlockSupport, BadValuesAreLocated) {
  std::string text = block_model();
  text.replace(text.find("period: 0.7"), 11, "period: -0.7");
  EXPECT_EQ(error_of(text),
            "test.yaml:10:13: error: 'period' in block_support 'support' must be > 0, got -0.7 "
            "[positive]");
  EXPECT_EQ(error_of(block_model("    yaw_radius: 9\n")),
            "test.yaml:12:5: error: unknown key 'yaw_radius' in block_support 'support'; "
            "allowed: type, name, dof, mass, seismic_coefficient, period, law, damping_ratio, "
            "unloading_exponent, ground [unknown-key]");
  EXPECT_EQ(error_of(block_model("    law: bilinear\n")),
            "test.yaml:12:10: error: 'law' in block_support 'support' must be one of "
            "trilinear, linear, got 'bilinear' [enum]");
  EXPECT_EQ(error_of(block_model("    damping_ratio: 1.0\n")),
            "test.yaml:12:20: error: 'damping_ratio' in block_support 'support' must be < 1 "
            "(a fraction of critical damping), got 1.0 [range]");
  EXPECT_EQ(error_of(block_model("    unloading_exponent: .nan\n")),
            "test.yaml:12:25: error: 'unloading_exponent' in block_support 'support' must be a "
            "finite number, got .nan [finite]");
  EXPECT_EQ(error_of(block_model("", "{harmonic: {amplitude: 0.002}}")),
            "test.yaml:11:24: error: missing required key 'frequency_hz' in harmonic of "
            "'ground' in block_support 'support' [required]");
  // The support's mass and the inertia of its DOF must agree.
  EXPECT_EQ(error_of(block_model("", "0", "50000")),
            "test.yaml:8:11: error: block_support 'support': 'mass' (500000 kg) must equal the "
            "point_mass on its DOF 'block' (50000 kg): the support's stiffness and damping "
            "come from 'mass', the block's inertia from the point_mass [mass-mismatch]");
  // A motion is a displacement unless it says otherwise; the support needs the displacement.
  const std::string record = source_dir() + "/tests/data/records/kobe_jma_1995_ns_rsn1106.AT2";
  EXPECT_EQ(error_of(block_model("", "{motion: {record: " + record + ", quantity: acceleration}}")),
            "test.yaml:11:" + std::to_string(43 + record.size()) +
                ": error: 'motion' of 'ground' in block_support 'support' must have quantity: "
                "displacement, got acceleration [quantity]");
}

// The block of tests/rocking_block_test.cpp: 1.0 m wide, 3.0 m tall, 3 t.
constexpr double kBlockB = 0.5, kBlockH = 1.5, kBlockMass = 3000.0;

std::string rocking_model(const std::string& tilt_line = "    initial_tilt: 0.1\n",
                          const std::string& extra = "", double t_end = 0.6) {
  return "name: rocking\n"              // 1
         "components:\n"                // 2
         "  - type: rocking_block\n"    // 3
         "    name: block\n"            // 4
         "    width: 1.0\n"             // 5
         "    height: 3.0\n"            // 6
         "    mass: 3000\n"             // 7
         "    hertz_G: 1.0e-10\n"       // 8
         "    friction: 0.8\n"          // 9
         "    slip_speed: 1.0e-4\n" +   // 10
         tilt_line + extra +            // 11
         "integrator: {t_end: " + std::to_string(t_end) +
         ", output_interval: 0.005, ida: {rtol: 1.0e-7, atol: 1.0e-10, error_test: all}}\n";
}

BodyDofs block_dofs(const Model& m) {
  BodyDofs b;
  b.dof[body_y] = *m.system.find_dof("block.y");
  b.dof[body_z] = *m.system.find_dof("block.z");
  b.dof[body_roll] = *m.system.find_dof("block.roll");
  return b;
}

TEST(ModelFileRockingBlock, BuildsTheBodyTheCornersAndThePivotedStart) {
  const Model m = parse_model(rocking_model(), "test.yaml");
  ASSERT_EQ(m.system.num_dofs(), 3);
  const BodyDofs b = block_dofs(m);
  ASSERT_EQ(m.system.components().size(), 3u);
  int bodies = 0, contacts = 0;
  for (const auto& c : m.system.components()) {
    EXPECT_EQ(c->name(), "block");
    if (const auto* r = dynamic_cast<const RigidBody*>(c.get())) {
      ++bodies;
      EXPECT_DOUBLE_EQ(r->properties().mass, kBlockMass);
      EXPECT_DOUBLE_EQ(r->properties().roll_inertia, kBlockMass * (1.0 + 9.0) / 12.0);
      EXPECT_DOUBLE_EQ(r->properties().gravity, kStandardGravity);
    }
    contacts += c->type_name() == "ground_point_contact";
  }
  EXPECT_EQ(bodies, 1);
  EXPECT_EQ(contacts, 2);
  // Default outputs: the block's three DOFs.
  EXPECT_EQ(m.outputs.dofs, (std::vector<std::string>{"block.y", "block.z", "block.roll"}));
  // The start: at rest, roll 0.1, the -y corner on the ground at its static Hertz sink under
  // the whole weight, G W^(2/3); the +y corner lifted by 2 b sin(theta).
  std::array<double, kBodyAxes> q{};
  for (int axis : {body_y, body_z, body_roll}) {
    q[static_cast<std::size_t>(axis)] = m.system.initial_displacement(b.dof[static_cast<std::size_t>(axis)]);
    EXPECT_EQ(m.system.initial_velocity(b.dof[static_cast<std::size_t>(axis)]), 0.0);
  }
  EXPECT_DOUBLE_EQ(q[body_roll], 0.1);
  const double sink = 1e-10 * std::pow(kBlockMass * kStandardGravity, 2.0 / 3.0);
  const Eigen::Vector3d pivot =
      point_displacement(BodyPoint::on(b, Eigen::Vector3d(0, -kBlockB, -kBlockH)), q);
  const Eigen::Vector3d lifted =
      point_displacement(BodyPoint::on(b, Eigen::Vector3d(0, kBlockB, -kBlockH)), q);
  EXPECT_NEAR(pivot.y(), 0.0, 1e-15);
  EXPECT_NEAR(pivot.z(), -sink, 1e-15);
  EXPECT_NEAR(lifted.z(), 2.0 * kBlockB * std::sin(0.1) - sink, 1e-14);
  // A negative tilt pivots on the +y corner; upright, both corners share the weight.
  const Model neg = parse_model(rocking_model("    initial_tilt: -0.1\n"), "test.yaml");
  for (int axis : {body_y, body_z, body_roll})
    q[static_cast<std::size_t>(axis)] = neg.system.initial_displacement(block_dofs(neg).dof[static_cast<std::size_t>(axis)]);
  const Eigen::Vector3d right =
      point_displacement(BodyPoint::on(block_dofs(neg), Eigen::Vector3d(0, kBlockB, -kBlockH)), q);
  EXPECT_NEAR(right.y(), 0.0, 1e-15);
  EXPECT_NEAR(right.z(), -sink, 1e-15);
  const Model up = parse_model(rocking_model(""), "test.yaml");
  EXPECT_EQ(up.system.initial_displacement(*up.system.find_dof("block.y")), 0.0);
  EXPECT_EQ(up.system.initial_displacement(*up.system.find_dof("block.roll")), 0.0);
  EXPECT_NEAR(up.system.initial_displacement(*up.system.find_dof("block.z")),
              -1e-10 * std::pow(kBlockMass * kStandardGravity / 2.0, 2.0 / 3.0), 1e-18);
  // Defaults of the contact, and a ground acceleration as one more component.
  const Model dflt = parse_model(
      "name: r\ncomponents:\n  - {type: rocking_block, name: block, width: 1, height: 3, mass: 3000,"
      " ground_acceleration: {harmonic: {amplitude: 1.0, frequency_hz: 2}}}\n"
      "integrator: {t_end: 1}\n",
      "test.yaml");
  ASSERT_EQ(dflt.system.components().size(), 4u);
  EXPECT_EQ(dflt.system.components()[3]->type_name(), "external_force");
  EXPECT_EQ(dflt.system.components()[3]->dofs(), std::vector<DofId>{*dflt.system.find_dof("block.y")});
  EXPECT_NEAR(dflt.system.initial_displacement(*dflt.system.find_dof("block.z")),
              -GroundPointContactParameters{}.hertz_G *
                  std::pow(kBlockMass * kStandardGravity / 2.0, 2.0 / 3.0),
              1e-18);
}

// Housner's exact large-angle rocking equation theta'' = -p^2 sin(alpha - theta),
// p^2 = 3 g / (4 R), by classical RK4 at 1e-5 s from rest at theta0: the time of the first
// impact (theta = 0), linear in the last step (as tests/rocking_block_test.cpp).
double housner_first_impact(double theta0) {
  const double radius = std::hypot(kBlockB, kBlockH), alpha = std::atan(kBlockB / kBlockH);
  const double p2 = 3.0 * kStandardGravity / (4.0 * radius);
  auto f = [&](double th) { return -p2 * std::sin(alpha - th); };
  double th = theta0, w = 0.0, t = 0.0;
  const double dt = 1e-5;
  while (t < 10.0) {
    const double k1t = w, k1w = f(th);
    const double k2t = w + 0.5 * dt * k1w, k2w = f(th + 0.5 * dt * k1t);
    const double k3t = w + 0.5 * dt * k2w, k3w = f(th + 0.5 * dt * k2t);
    const double k4t = w + dt * k3w, k4w = f(th + dt * k3t);
    const double th_new = th + dt / 6 * (k1t + 2 * k2t + 2 * k3t + k4t);
    w += dt / 6 * (k1w + 2 * k2w + 2 * k3w + k4w);
    if (th_new <= 0.0) return t + dt * th / (th - th_new);
    th = th_new;
    t += dt;
  }
  return -1.0;
}

TEST(ModelFileRockingBlock, FreeRockingFromTheFileReachesHousnersFirstImpact) {
  Model m = parse_model(rocking_model(), "test.yaml");
  Assembler a(m.system);
  testing::State st(a);
  testing::Recorder rec({a.q_index(*m.system.find_dof("block.roll"))});
  const RunSummary sum = IdaIntegrator(m.ida).run(a, st.y, st.yp, &rec);
  ASSERT_TRUE(sum.ok()) << sum.report();
  double impact = -1.0;
  for (std::size_t i = 1; i < rec.times.size() && impact < 0.0; ++i) {
    const double th0 = rec.values[i - 1][0], th1 = rec.values[i][0];
    if (th0 > 0.0 && th1 <= 0.0)
      impact = rec.times[i - 1] + (rec.times[i] - rec.times[i - 1]) * th0 / (th0 - th1);
  }
  const double ref = housner_first_impact(0.1);
  // The linearised closed form, theta = alpha - (alpha - theta0) cosh(p t), as a sanity
  // check of the reference: impacts at acosh(alpha / (alpha - theta0)) / p, a little
  // earlier than the exact equation (its restoring moment p^2 (alpha - theta) is larger than
  // p^2 sin(alpha - theta)).
  const double alpha = std::atan(kBlockB / kBlockH);
  const double p = std::sqrt(3.0 * kStandardGravity / (4.0 * std::hypot(kBlockB, kBlockH)));
  const double linearised = std::acosh(alpha / (alpha - 0.1)) / p;
  RecordProperty("housner_impact_s", std::to_string(ref));
  RecordProperty("linearised_impact_s", std::to_string(linearised));
  RecordProperty("model_impact_s", std::to_string(impact));
  ASSERT_GT(ref, 0.0);
  EXPECT_LT(linearised, ref);
  EXPECT_GT(linearised, ref - 0.01);
  // As in tests/rocking_block_test.cpp (same block, contacts and tolerances): the Hertz
  // corner (0.1 um of sink under the weight) and the friction's creep below slip_speed make
  // the pivot slightly compliant, so the impact comes a fraction of a ms late; bound 2 ms
  // (0.5 % of the 0.427 s; measured 0.4277 s against 0.4273 s), far below the 5 ms the output grid and a wrong geometry (a pivot
  // on the wrong corner never impacts; a wrong inertia by 10 % moves it by 20 ms) give.
  ASSERT_GT(impact, 0.0) << "no impact in " << m.ida.t_end << " s";
  EXPECT_NEAR(impact, ref, 2e-3);
}

TEST(ModelFileRockingBlock, GroundAccelerationTipsItPastTanAlphaOnly) {
  // A ground acceleration ramped over 0.5 s (slow against the corners' kHz contact modes,
  // so without dynamic overshoot) and then held: the block stays on both corners below
  // a / g = b / h = 1/3 and tips about its -y corner above it (the inertial force -m a
  // pushes the CG towards -y: the roll grows positive).
  auto max_roll = [](double a_over_g) {
    char line[200];
    std::snprintf(line, sizeof line,
                  "    ground_acceleration: {table: {times: [0, 0.5], values: [0, %.17g]}}\n",
                  a_over_g * kStandardGravity);
    Model m = parse_model(rocking_model("", line, 1.5), "test.yaml");
    Assembler a(m.system);
    testing::State st(a);
    testing::Recorder rec({a.q_index(*m.system.find_dof("block.roll"))});
    const RunSummary sum = IdaIntegrator(m.ida).run(a, st.y, st.yp, &rec);
    EXPECT_TRUE(sum.ok()) << sum.report();
    double worst = 0.0;
    for (const auto& row : rec.values) worst = std::max(worst, row[0]);
    return worst;
  };
  const double below = max_roll(0.25), above = max_roll(0.45);
  char measured[60];
  std::snprintf(measured, sizeof measured, "%.3e", below);
  RecordProperty("max_roll_at_0.25g_rad", measured);
  std::snprintf(measured, sizeof measured, "%.3e", above);
  RecordProperty("max_roll_at_0.45g_rad", measured);
  // Below: the Hertz corners' compliance tilts it by (difference of sinks) / (2 b): with
  // corner loads W (1 +- 3 a / g) / 2, 6.3e-8 rad at 0.25 g (measured 6.34e-8); bound 1e-6.
  EXPECT_LT(below, 1e-6);
  // Above: once a corner lifts, the tilt grows (1 s at 0.45 g tips it well past 0.05 rad).
  EXPECT_GT(above, 0.05);
}

TEST(ModelFileRockingBlock, BadValuesAreLocated) {
  EXPECT_EQ(error_of(rocking_model("    initial_tilt: .nan\n")),
            "test.yaml:11:19: error: 'initial_tilt' in rocking_block 'block' must be a finite "
            "number, got .nan [finite]");
  EXPECT_EQ(error_of(rocking_model("    initial_tilt: -0.33\n")),
            "test.yaml:11:19: error: 'initial_tilt' in rocking_block 'block' must be within "
            "+-atan(width / height) = +-0.321751 rad (beyond it the block topples at once), got "
            "-0.33 [range]");
  EXPECT_EQ(error_of(rocking_model("    initial_tilt: 0.1\n    damping: 1\n")),
            "test.yaml:12:5: error: unknown key 'damping' in rocking_block 'block'; allowed: "
            "type, name, width, height, mass, hertz_G, friction, slip_speed, initial_tilt, "
            "ground_acceleration [unknown-key]");
  std::string text = rocking_model();
  text.replace(text.find("height: 3.0"), 11, "height: 0");
  EXPECT_EQ(error_of(text),
            "test.yaml:6:13: error: 'height' in rocking_block 'block' must be > 0, got 0 "
            "[positive]");
  text = rocking_model();
  text.replace(text.find("friction: 0.8"), 13, "friction: -1");
  EXPECT_EQ(error_of(text),
            "test.yaml:9:15: error: 'friction' in rocking_block 'block' must be >= 0, got -1 "
            "[non-negative]");
  text = rocking_model();
  text.replace(text.find("    name: block\n"), 16, "");
  EXPECT_EQ(error_of(text),
            "test.yaml:3:5: error: missing required key 'name' in rocking_block (components[0]) "
            "[required]");
  // Its DOF names must be free.
  EXPECT_EQ(error_of("name: r\n"
                     "dofs: [{name: block.z}]\n"
                     "components:\n"
                     "  - {type: point_mass, dof: block.z, mass: 1}\n"
                     "  - {type: rocking_block, name: block, width: 1, height: 3, mass: 3000}\n"
                     "integrator: {t_end: 1}\n"),
            "test.yaml:5:33: error: rocking_block 'block' makes DOF 'block.z', already defined "
            "at line 2 [duplicate-dof]");
  // The ground acceleration from a motion must say it is the acceleration.
  const std::string record = source_dir() + "/tests/data/records/kobe_jma_1995_ns_rsn1106.AT2";
  EXPECT_EQ(error_of(rocking_model("", "    ground_acceleration: {motion: {record: " + record + "}}\n")),
            "test.yaml:11:35: error: 'motion' of 'ground_acceleration' in rocking_block 'block' "
            "must have quantity: acceleration (a motion gives its displacement unless it says "
            "otherwise) [quantity]");
  // Its DOFs can be named by a component before it in the file.
  EXPECT_NO_THROW(parse_model(
      "name: r\n"
      "components:\n"
      "  - {type: spring_damper, a: block.y, b: ground, stiffness: 10}\n"
      "  - {type: rocking_block, name: block, width: 1, height: 3, mass: 3000}\n"
      "integrator: {t_end: 1}\n",
      "test.yaml"));
}

// Every prefix of the two catalogue problems parses or gives one ModelError. Past the
// yielding block's record line each parse reads and processes the whole record, so there
// only the prefixes that end a line (the cuts inside the motion map come before it).
TEST(ModelFileError, EveryTruncationOfTheCatalogueProblemsIsHandled) {
  for (const char* problem : {"rocking_block", "yielding_block"}) {
    const std::string path = source_dir() + "/benchmarks/problems/" + problem + "/model.yaml";
    const std::string text = read_file(path);
    ASSERT_GT(text.size(), 1000u) << path;
    const std::size_t record = text.find("record:");
    const std::size_t every_character_until =
        record == std::string::npos ? text.size() : text.find('\n', record);
    for (std::size_t n = 0; n <= text.size(); ++n) {
      if (n > every_character_until && text[n - 1] != '\n' && n != text.size()) continue;
      try {
        parse_model(text.substr(0, n), path);  // the record path is relative to the file
      } catch (const ModelError& e) {
        EXPECT_FALSE(e.rule.empty());
      } catch (const std::exception& e) {
        ADD_FAILURE() << problem << " prefix " << n << ": not a ModelError: " << e.what();
      }
    }
  }
}

TEST(ModelFile, CatalogueProblemsLoad) {
  const Model rocking = load_model(source_dir() + "/benchmarks/problems/rocking_block/model.yaml");
  EXPECT_EQ(rocking.system.num_dofs(), 3);
  EXPECT_EQ(rocking.outputs.dofs, (std::vector<std::string>{"block.y", "block.z", "block.roll"}));
  EXPECT_DOUBLE_EQ(rocking.ida.rtol, 1e-6);
  const Model block = load_model(source_dir() + "/benchmarks/problems/yielding_block/model.yaml");
  ASSERT_NE(find_block_support(block), nullptr);
  EXPECT_DOUBLE_EQ(find_block_support(block)->parameters().mass, 500e3);
  EXPECT_DOUBLE_EQ(block.ida.t_end, 149.98);  // the record's 7500 samples at 0.02 s
  EXPECT_DOUBLE_EQ(block.ida.rtol, 1e-6);
}

}  // namespace
}  // namespace railquake
