// railquake shake-table STUDY.yaml: sweep and bisection per (speed, frequency) on a thread
// pool, progress on stderr, CSV + JSON, and the figure (studies/plot_shake_table.py).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "cli_support.h"
#include "command_registry.h"
#include "railquake/study/shake_table_file.h"
#include "railquake/version.h"

namespace railquake::cli {

namespace {

struct ShakeTableArguments {
  std::string study_path, out_dir = "results";
  int jobs = 0;
  bool plot = true;
};

// railquake shake-table STUDY.yaml: sweep and bisection per (speed, frequency) on a thread pool,
// progress on stderr, CSV + JSON, and the figure (studies/plot_shake_table.py, matplotlib).
int run_shake_table_command(const ShakeTableArguments& args) {
  ShakeTableStudy study;
  try {
    study = load_shake_table_study(args.study_path);
  } catch (const ModelError& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  }
  std::error_code ec;
  std::filesystem::create_directories(args.out_dir, ec);
  if (ec) {
    std::cerr << "railquake: error: cannot create output directory '" << args.out_dir
              << "': " << ec.message() << "\n";
    return kExitBadInput;
  }
  const int jobs = args.jobs > 0 ? args.jobs : std::max(1u, std::thread::hardware_concurrency());
  std::cout << "railquake " << kVersion << ": shake-table study '" << study.name << "' ("
            << study.file << "), " << study.speeds_kmh.size() * study.frequencies_hz.size()
            << " (speed, frequency) searches on " << jobs << " thread(s)\n";
  const auto t0 = std::chrono::steady_clock::now();
  auto progress = [&](const ShakeTableProgress& p) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double eta = p.done > 0 ? elapsed / p.done * (p.total - p.done) : 0.0;
    std::fprintf(stderr, "\r  %d/%d done, %d failed, %.0f s elapsed, ~%.0f s left   ", p.done,
                 p.total, p.failures, elapsed, eta);
    if (p.done == p.total) std::fprintf(stderr, "\n");
  };
  const std::vector<ShakeTableLimit> limits = run_shake_table(study, jobs, progress);
  const std::filesystem::path out(args.out_dir);
  const std::string csv = (out / "shake_table.csv").string(), json = (out / "shake_table.json").string(),
                    runs_csv = (out / "shake_table_runs.csv").string();
  // The three files written whole and as a set (all temp files, then the renames).
  if (!write_texts({{csv, shake_table_csv(limits)},
                                    {runs_csv, shake_table_runs_csv(limits)},
                                    {json, shake_table_json(study, limits)}}))
    return kExitFailure;
  int failures = 0;
  std::cout << "speed_kmh  frequency_hz  limit_mm  acceleration_gal  criterion  mechanism  mode  status\n";
  for (const auto& l : limits) {
    if (l.status == ShakeTableLimit::Status::solver_failure) ++failures;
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
  std::cout << "results: " << csv << ", " << runs_csv << ", " << json << "\n";
  if (args.plot && run_figure_script("plot_shake_table.py", {csv, (out / "shake_table").string()}))
    std::cout << "figure: " << (out / "shake_table").string() << ".png, .svg\n";
  return failures == 0 ? kExitOk : kExitFailure;
}

}  // namespace

void register_shake_table_command(CommandRegistry& r) {
  auto args = std::make_shared<ShakeTableArguments>();
  ShakeTableArguments& shake = *args;
  CLI::App* cmd = r.add("shake-table", "Run a shake-table study file", [args] { return run_shake_table_command(*args); });
  cmd->add_option("STUDY", shake.study_path, "Study file (YAML, see studies/shake_table.yaml)")->required();
  cmd->add_option("--out", shake.out_dir, "Output directory (created)")->capture_default_str();
  cmd->add_option("--jobs", shake.jobs, "Threads (default: all cores)")->check(CLI::Range(1, 1024));
  cmd->add_flag("!--no-plot", shake.plot, "Do not make the figure");
}

}  // namespace railquake::cli
