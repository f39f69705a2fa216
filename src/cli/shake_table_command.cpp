// The shake-table study kind on the command line: `railquake study run|plan|status|report`
// of a `study: shake_table` file (load_shake_table_cli_study), and `railquake shake-table
// STUDY.yaml`, its alias (= study run, default --out results). Per (speed, frequency) the
// sweep and bisection of study/shake_table.h, one case each in the store; the report writes
// shake_table.csv, shake_table_runs.csv, shake_table.json and the figure
// (studies/plot_shake_table.py).
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "cli_support.h"
#include "command_registry.h"
#include "study_command.h"
#include "railquake/study/shake_table_file.h"
#include "railquake/study/shake_table_kind.h"

namespace railquake::cli {

namespace {

void print_limits(const std::vector<ShakeTableLimit>& limits) {
  std::cout << "speed_kmh  frequency_hz  limit_mm  acceleration_gal  criterion  mechanism  mode  status\n";
  for (const auto& l : limits) {
    std::string note = l.message;
    if (l.non_monotonic) {
      std::string list;
      for (double a : l.non_monotonic_amplitudes) {
        char mm[32];
        std::snprintf(mm, sizeof mm, "%.1f", 1e3 * a);
        list += (list.empty() ? "" : ", ") + std::string(mm);
      }
      note = "non-monotonic: safe at " + list + " mm" + (note.empty() ? "" : "; " + note);
    }
    std::printf("%8.0f  %12.2f  %8.1f  %16.0f  %s  %s  %s  %s%s\n", l.speed_kmh, l.frequency_hz,
                1e3 * l.limit_amplitude, 100.0 * l.limit_acceleration(), to_string(l.criterion),
                to_string(l.mechanism), to_string(l.mode), to_string(l.status),
                note.empty() ? "" : (" (" + note + ")").c_str());
  }
}

// The three files written whole and as a set (all temp files, then the renames), the table
// on stdout, the figure. 1 when a case is missing from the store or a search failed.
int report_shake_table(const ShakeTableKind& kind, const CaseStore& store, const std::filesystem::path& out, bool plot) {
  if (!make_directory(out)) return kExitBadInput;
  const ComposedShakeTable c = compose_shake_table(kind, store);
  const std::string csv = (out / "shake_table.csv").string(), json = (out / "shake_table.json").string(),
                    runs_csv = (out / "shake_table_runs.csv").string();
  if (!write_texts({{csv, shake_table_csv(c.limits)},
                    {runs_csv, shake_table_runs_csv(c.limits)},
                    {json, shake_table_json(kind.study(), c.limits)}}))
    return kExitFailure;
  print_limits(c.limits);
  int failures = 0;
  for (const auto& l : c.limits) failures += l.status == ShakeTableLimit::Status::solver_failure ? 1 : 0;
  print_missing(c.missing, "case(s)");
  std::cout << "results: " << csv << ", " << runs_csv << ", " << json << "\n";
  if (plot && run_figure_script("plot_shake_table.py", {csv, (out / "shake_table").string()}))
    std::cout << "figure: " << (out / "shake_table").string() << ".png, .svg\n";
  return failures == 0 && c.missing.empty() ? kExitOk : kExitFailure;
}

}  // namespace

CliStudy load_shake_table_cli_study(const StudyArguments& a) {
  return simple_cli_study<ShakeTableKind>(a, "shake-table", load_shake_table_study(a.study), report_shake_table);
}

void register_shake_table_command(CommandRegistry& r) {
  auto args = std::make_shared<StudyArguments>();
  StudyArguments& shake = *args;
  shake.command = "run";
  shake.out_dir = "results";
  CLI::App* cmd = r.add("shake-table", "Run a shake-table study file (the same as `railquake study run`)",
                        [args] { return run_study_command(*args); });
  cmd->add_option("STUDY", shake.study, "Study file (YAML, see studies/shake_table.yaml)")->required();
  cmd->add_option("--out", shake.out_dir, "Output directory with the store study.sqlite (created)")->capture_default_str();
  cmd->add_option("--jobs", shake.jobs, "Threads (default: all cores)")->check(CLI::Range(1, 1024));
  cmd->add_flag("--retry-failed", shake.retry_failed, "Run failed cases again");
  cmd->add_flag("!--no-plot", shake.plot, "Do not make the figure");
}

}  // namespace railquake::cli
