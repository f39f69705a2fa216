#include "structure_command.h"

#include "cli_support.h"
#include "command_registry.h"
#include "cli_validators.h"

#include <memory>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>

#include <CLI/CLI.hpp>

#include "railquake/io/line_file.h"
#include "railquake/study/line_response.h"
#include "railquake/study/line_response_kind.h"
#include "study_command.h"
#include "railquake/study/section_analysis.h"
#include "railquake/version.h"

namespace railquake::cli {
namespace {


int generate(const StructureArguments& a) {
  LineGeneratorOptions o;
  o.seed = a.seed;
  o.length = a.length;
  o.river_bridges = a.river_bridges;
  o.over_bridges = a.over_bridges;
  if (std::string e; !o.IsValid(&e)) {
    std::cerr << "railquake: error: " << e << "\n";
    return kExitBadInput;
  }
  const Line line = generate_line(o);
  const std::filesystem::path out(a.out_file);
  if (!out.parent_path().empty()) std::filesystem::create_directories(out.parent_path());
  // Exactly what models/line_6300.csv holds for seed 1 (its comments say how it was made).
  const std::string text = generated_line_csv(o);
  if (!write_text(out, text)) return kExitFailure;
  std::cout << "line '" << line.name << "': " << line.blocks.size() << " blocks, " << line.x_start() << "-"
            << line.x_end() << " m -> " << out.string() << "\n";
  return kExitOk;
}

// The three files written whole and as a set, the table on stdout, the figure. 1 when a
// motion is missing from the store or its run failed.
int report_line_response(const LineResponseKind& kind, const CaseStore& store, const std::filesystem::path& out, bool plot) {
  if (!make_directory(out)) return kExitBadInput;
  const ComposedLineResponse c = compose_line_response(kind, store);
  const auto& results = c.results;
  const auto blocks = out / "line_response_blocks.csv", joints = out / "line_response_joints.csv",
             json = out / "line_response.json";
  if (!write_texts({{blocks, line_response_blocks_csv(results)},
                    {joints, line_response_joints_csv(results)},
                    {json, line_response_json(kind.study(), results)}}))
    return kExitFailure;
  int failures = 0;
  std::cout << "motion  PGA_gal  PGV_m_s  max_disp_mm  max_ductility  max_joint_angle_mrad  steps  wall_s  status\n";
  for (const auto& r : results) {
    double d = 0, mu = 0, th = 0;
    for (const auto& b : r.blocks) { d = std::max(d, b.max_displacement); mu = std::max(mu, b.ductility); }
    for (const auto& j : r.joints) th = std::max(th, j.max_angle);
    if (!r.summary.ok()) ++failures;
    std::printf("%s  %.0f  %.3f  %.1f  %.2f  %.3f  %ld  %.1f  %s%s\n", r.motion.c_str(), 100 * r.pga, r.pgv, 1e3 * d, mu,
                1e3 * th, static_cast<long>(r.summary.steps), r.summary.wall_seconds, to_string(r.summary.reason),
                r.summary.ok() ? "" : (" (" + r.summary.message + ")").c_str());
  }
  print_missing(c.missing, "motion(s)");
  std::cout << "results: " << blocks.string() << ", " << joints.string() << ", " << json.string() << "\n";
  if (plot && run_figure_script("plot_line_response.py", {blocks.string(), joints.string(), (out / "line_response").string()}))
    std::cout << "figure: " << (out / "line_response").string() << ".png, .svg\n";
  return failures == 0 && c.missing.empty() ? kExitOk : kExitFailure;
}

int section(const StructureArguments& a) {
  const Line line = load_line(a.line_file);
  SectionAnalysisOptions o;
  o.seismic_coefficient = a.seismic_coefficient;
  o.track = a.track;
  const SectionReport r = analyse_section(line, a.x_from, a.x_to, o);
  std::printf("section [%.1f, %.1f] m of '%s': %zu rows (%.1f-%.1f m with pre- and post-run), %d DOFs%s\n", a.x_from,
              a.x_to, line.name.c_str(), r.section.blocks.size(), r.section.x_start(), r.section.x_end(), r.dofs,
              a.track ? " with the track" : "");
  std::printf("statics (KINSOL) under c = %.3g: %s, %ld iterations\n", a.seismic_coefficient, to_string(r.statics.reason),
              static_cast<long>(r.statics.nonlinear_iterations));
  if (!r.modal_message.empty()) std::printf("modes: %s\n", r.modal_message.c_str());
  std::printf("%-6s %-13s %9s %5s %6s %9s %11s %11s %11s\n", "id", "type", "x_m", "kh", "Teq_s", "T_init_s",
              "static_mm", "skeleton_mm", "mass_t");
  for (const auto& b : r.blocks)
    std::printf("%-6s %-13s %9.1f %5.2f %6.3f %9.3f %11.2f %11.2f %11.1f\n", b.id.c_str(), to_string(b.type), b.x_centre,
                b.kh, b.teq, b.period, 1e3 * b.static_displacement, 1e3 * b.skeleton_displacement, 1e-3 * b.mass);
  return r.statics.ok() && r.modal_message.empty() ? kExitOk : kExitFailure;
}

}  // namespace

void register_structure_commands(CommandRegistry& r) {
  auto args = std::make_shared<StructureArguments>();
  StructureArguments& a = *args;
  auto run = [args] { return run_structure_command(*args); };
  CLI::App* line = r.add("line", "Line databases", run);
  line->require_subcommand(1);
  CLI::App* gen = line->add_subcommand("generate", "Generate a model line (models/line_6300.csv is seed 1)");
  gen->add_option("--seed", a.seed, "Seed")->check(seed_value())->capture_default_str();
  gen->add_option("--length", a.length, "Length between pre- and post-run, m")->capture_default_str();
  gen->add_option("--river-bridges", a.river_bridges, "River bridges")->check(CLI::Range(0, 100))->capture_default_str();
  gen->add_option("--over-bridges", a.over_bridges, "Over bridges")->check(CLI::Range(0, 100))->capture_default_str();
  gen->add_option("--out", a.out_file, "CSV file to write")->required();
  gen->callback([&] { a.command = "generate"; });

  CLI::App* sec = r.add("section", "Extract a section; statics under a seismic coefficient; block periods", run);
  sec->add_option("--line", a.line_file, "Line CSV (e.g. models/line_6300.csv)")->required();
  sec->add_option("--from", a.x_from, "Section start x, m")->required();
  sec->add_option("--to", a.x_to, "Section end x, m")->required();
  // |c| <= 10: ten times the weight sideways is past any design coefficient (1e200 ran KINSOL without end).
  sec->add_option("--seismic-coefficient", a.seismic_coefficient, "Static lateral load c m g")
      ->check(finite_in(-10.0, 10.0))
      ->capture_default_str();
  sec->add_flag("--track", a.track, "Include the two rails on fasteners");
  sec->callback([&] { a.command = "section"; });

  auto study = std::make_shared<StudyArguments>();
  study->command = "run";
  study->out_dir = "results";
  CLI::App* lr = r.add("line-response", "Run a line-response study (structure alone; the same as `railquake study run`)",
                       [study] { return run_study_command(*study); });
  lr->add_option("STUDY", study->study, "Study file (YAML, e.g. studies/line_response.yaml)")->required();
  lr->add_option("--out", study->out_dir, "Output directory with the store study.sqlite (created)")->capture_default_str();
  lr->add_option("--jobs", study->jobs, "Threads (default: all cores)")->check(CLI::Range(1, 1024));
  lr->add_flag("--retry-failed", study->retry_failed, "Run failed motions again");
  lr->add_flag("!--no-plot", study->plot, "Do not make the figure");
}

int run_structure_command(const StructureArguments& a) {
  return run_guarded([&] {
    if (a.command == "generate") return generate(a);
    return section(a);
  });
}

CliStudy load_line_response_cli_study(const StudyArguments& a) {
  return simple_cli_study<LineResponseKind>(a, "line-response", load_line_response_study(a.study), report_line_response);
}

}  // namespace railquake::cli
