// The model-file reader: a good model builds the expected system; each kind of bad input
// gives exactly one ModelError whose text (file:line:col, message, rule) is pinned here, so
// a change to a message is a deliberate, reviewed change (style.md: Drake's YAML loader).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "railquake/io/model_file.h"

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
                           "  ida: {max_order: 3, event_location: true}\n"
                           "  newmark: {step: 1.0e-3, hht_alpha: -0.1, linear_solver: dense}\n"
                           "static_start: true\n"
                           "static_options: {max_iterations: 50}\n"
                           "outputs: {dofs: [m], interval: 0.02}\n";
  const Model m = parse_model(text, "test.yaml");
  EXPECT_EQ(m.integrator, "newmark");
  // Both differ from the defaults (order 2, events off), so they prove the write is kept.
  EXPECT_EQ(m.ida.max_order, 3);
  EXPECT_TRUE(m.ida.event_location);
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
            "moving_spring, got 'pointmass' (did you mean 'point_mass'?) [enum]");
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

}  // namespace
}  // namespace railquake
