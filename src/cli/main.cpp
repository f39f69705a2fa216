// railquake command line.
//   railquake --version
//   railquake run MODEL.yaml [--integrator ida|newmark] [--out DIR] [--t-end T]
//   railquake shake-table STUDY.yaml [--out DIR] [--jobs N] [--no-plot]
//   railquake motion info|spectrum FILE [...], railquake motion synth TARGET --seed N --out FILE
//   railquake line generate --seed N --out FILE, railquake line-response STUDY [--out] [--jobs]
//   railquake section --line F --from A --to B [--track], railquake fit COUNTS.csv [--bootstrap N]
//   railquake study plan|run|status|report STUDY [--out DIR] [--jobs N], railquake fragility STUDY
//   railquake coupled STUDY --motion M --sub-case K [--pga-gal X] [--car C]
//   railquake risk RISK.yaml [--out DIR]
// Exit status: 0 success; 1 the solver (or writing the results) failed; 2 bad input (model
// file, command line, output directory), with "file:line:col: error: ..." on stderr.
// A derailment is a result, not an error: a run that derails (and possibly stops there,
// monitor.stop_at_derailment) exits 0.
// With a train the run also has a DerailmentMonitor on every wheel (chained with the
// results writer), its report on stdout and a "train" object in summary.json.
// Every exception is caught here: bad input never crashes the program.
#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>

#include "cli_support.h"
#include "fit_command.h"
#include "motion_command.h"
#include "fragility_command.h"
#include "risk_command.h"
#include "study_command.h"
#include "structure_command.h"
#include "railquake/study/shake_table_file.h"

#include "railquake/integrators/ida.h"
#include "railquake/integrators/newmark.h"
#include "railquake/integrators/static_equilibrium.h"
#include "railquake/io/model_file.h"
#include "railquake/io/results_writer.h"
#include "railquake/io/train_results.h"
#include "railquake/system/assembler.h"
#include "railquake/integrators/sundials_library.h"
#include "railquake/version.h"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitSolverFailure = 1;
constexpr int kExitBadInput = 2;

std::string version_text() {
  // The SUNDIALS actually loaded (path, version, and whether scripts/build-sundials
  // built it), not what CMake found at configure time.
  return std::string("railquake ") + railquake::kVersion + "\nSUNDIALS " +
         railquake::linked_sundials().label();
}

struct RunArguments {
  std::string model_path;
  std::string out_dir = "results";
  std::optional<std::string> integrator;  // unset = the model file's
  std::optional<double> t_end;            // unset = the model file's
};

// CLI11's PositiveNumber prints its range as a 300-digit number: say it plainly instead.
const CLI::Validator kPositiveTime(
    [](std::string& input) -> std::string {
      std::size_t used = 0;
      double x = 0.0;
      try {
        x = std::stod(input, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != input.size() || !std::isfinite(x) || !(x > 0.0)) {
        return "must be a finite number > 0 (seconds), got '" + input + "'";
      }
      return "";
    },
    "T>0");

int run_model(const RunArguments& args) {
  using namespace railquake;
  Model model;
  try {
    model = load_model(args.model_path);
    override_integrator(model, args.integrator, args.t_end);
  } catch (const ModelError& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  }

  Assembler assembler(model.system);
  std::shared_ptr<HistoryColumns> wheel_columns;
  if (model.train && model.outputs.wheels) {
    wheel_columns = make_wheel_history_columns(assembler, model.train->handles);
  }
  std::optional<ResultsWriter> writer;
  try {
    writer.emplace(model, args.out_dir, wheel_columns);
  } catch (const ResultsError& e) {
    std::cerr << "railquake: error: " << e.what() << "\n";
    return kExitBadInput;
  }
  std::optional<DerailmentMonitor> monitor;
  if (model.train) {
    monitor.emplace(assembler, monitored_wheels(model.train->handles),
                    monitored_cars(model.train->handles, model.train->vehicle), model.train->monitor);
  }

  std::cout << "railquake " << kVersion << ": model '" << model.name << "' (" << model.file
            << "), " << model.system.num_dofs() << " DOFs, "
            << model.system.components().size() << " components, integrator "
            << model.integrator << "\n";
  if (model.train) {
    const ModelTrain& t = *model.train;
    std::cout << "train: " << t.spec.cars << " car(s) at " << t.spec.speed << " m/s ("
              << t.spec.speed * 3.6 << " km/h), "
              << (t.spec.heading > 0 ? "forward" : "reverse") << ", vehicle "
              << (t.vehicle_file.empty() ? std::string("inline") : t.vehicle_file) << "\n";
  }

  std::vector<double> y(static_cast<std::size_t>(assembler.size()));
  std::vector<double> yp(y.size());
  assembler.initial_state(y, yp);

  std::optional<RunSummary> static_summary;
  if (model.static_start) {
    // From zero the Hertz springs carry nothing (KINSOL would not start): the wheels at
    // their static compression, the suspension at its static deflection.
    static_summary = model.train ? solve_train_static(assembler, model.train->vehicle,
                                                      model.train->handles, y, yp, model.static_options)
                                 : solve_static_equilibrium(assembler, model.static_options, y, yp);
    std::cout << static_summary->report() << "\n";
    if (!static_summary->ok()) {
      // Nothing was run, so nothing is written: the writer's partial files go with it (a
      // header-only history.csv was left behind). The report above and this line say why.
      std::cerr << "railquake: error: static equilibrium failed, the run was not started: "
                << static_summary->message << "\n";
      return kExitSolverFailure;
    }
  }

  std::vector<Observer*> observers = {&*writer};
  if (monitor) observers.push_back(&*monitor);
  ObserverChain observer(observers);
  RunSummary summary;
  if (model.integrator == "newmark") {
    summary = NewmarkIntegrator(model.newmark).run(assembler, y, yp, &observer);
  } else {
    summary = IdaIntegrator(model.ida).run(assembler, y, yp, &observer);
  }
  std::cout << summary.report() << "\n";
  if (monitor) std::cout << monitor->report();

  try {
    if (monitor) writer->add_summary_section("train", train_summary_json(*model.train, *monitor));
    writer->finish(summary, static_summary ? &*static_summary : nullptr);
  } catch (const ResultsError& e) {
    std::cerr << "railquake: error: " << e.what() << "\n";
    return kExitSolverFailure;
  }
  std::cout << "results: " << writer->history_path().string() << " (" << writer->rows()
            << " rows), " << writer->summary_path().string() << "\n";
  if (!summary.ok()) {
    std::cerr << "railquake: error: " << model.integrator << " run failed ("
              << to_string(summary.reason) << "): " << summary.message << "\n";
    return kExitSolverFailure;
  }
  return kExitOk;
}

struct ShakeTableArguments {
  std::string study_path, out_dir = "results";
  int jobs = 0;
  bool plot = true;
};

// railquake shake-table STUDY.yaml: sweep and bisection per (speed, frequency) on a thread pool,
// progress on stderr, CSV + JSON, and the figure (studies/plot_shake_table.py, matplotlib).
int run_shake_table_command(const ShakeTableArguments& args) {
  using namespace railquake;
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
  if (!railquake::cli::write_texts({{csv, shake_table_csv(limits)},
                                    {runs_csv, shake_table_runs_csv(limits)},
                                    {json, shake_table_json(study, limits)}}))
    return kExitSolverFailure;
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
  if (args.plot && railquake::cli::run_figure_script("plot_shake_table.py", {csv, (out / "shake_table").string()}))
    std::cout << "figure: " << (out / "shake_table").string() << ".png, .svg\n";
  return failures == 0 ? kExitOk : kExitSolverFailure;
}

int run_cli(int argc, char** argv) {
  CLI::App app{"railquake: train-structure seismic derailment simulation", "railquake"};
  app.set_version_flag("--version", version_text(), "Print the version and SUNDIALS build");

  RunArguments args;
  CLI::App* run = app.add_subcommand("run", "Run a model file and write its results");
  run->add_option("MODEL", args.model_path, "Model file (YAML, see models/README.md)")
      ->required();
  std::string integrator;
  double t_end = 0.0;
  CLI::Option* integrator_option =
      run->add_option("--integrator", integrator, "Override the model's integrator")
          ->check(CLI::IsMember({"ida", "newmark"}));
  run->add_option("--out", args.out_dir, "Output directory (created)")->capture_default_str();
  CLI::Option* t_end_option =
      run->add_option("--t-end", t_end, "Override the end time [s]")->check(kPositiveTime);

  ShakeTableArguments shake;
  CLI::App* shake_cmd = app.add_subcommand("shake-table", "Run a shake-table study file");
  shake_cmd->add_option("STUDY", shake.study_path, "Study file (YAML, see studies/shake_table.yaml)")->required();
  shake_cmd->add_option("--out", shake.out_dir, "Output directory (created)")->capture_default_str();
  shake_cmd->add_option("--jobs", shake.jobs, "Threads (default: all cores)")->check(CLI::Range(1, 1024));
  shake_cmd->add_flag("!--no-plot", shake.plot, "Do not make the figure");

  railquake::cli::MotionArguments motion;
  CLI::App* motion_cmd = railquake::cli::add_motion_command(app, motion);
  railquake::cli::StructureArguments structure;
  railquake::cli::add_structure_commands(app, structure);
  railquake::cli::FitArguments fit;
  railquake::cli::add_fit_command(app, fit);
  railquake::cli::FragilityArguments fragility;
  railquake::cli::add_fragility_commands(app, fragility);
  railquake::cli::StudyArguments study;
  railquake::cli::add_study_commands(app, study);
  railquake::cli::RiskArguments risk;
  railquake::cli::add_risk_command(app, risk);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints help/version to stdout, errors to stderr
    return code == 0 ? kExitOk : kExitBadInput;
  }
  if (integrator_option->count() > 0) args.integrator = integrator;
  if (t_end_option->count() > 0) args.t_end = t_end;
  if (run->parsed()) return run_model(args);
  if (shake_cmd->parsed()) return run_shake_table_command(shake);
  if (motion_cmd->parsed()) return railquake::cli::run_motion_command(motion);
  if (!structure.command.empty()) return railquake::cli::run_structure_command(structure);
  if (fit.parsed) return railquake::cli::run_fit_command(fit);
  if (!fragility.command.empty()) return railquake::cli::run_fragility_command(fragility);
  if (!study.command.empty()) return railquake::cli::run_study_command(study);
  if (risk.parsed) return railquake::cli::run_risk_command(risk);
  std::cerr << app.help() << "railquake: error: a command is required (run, shake-table, motion, line, line-response, section, fit, study, fragility, coupled, risk)\n";
  return kExitBadInput;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run_cli(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "railquake: internal error: " << e.what() << "\n";
  } catch (...) {
    std::cerr << "railquake: internal error: unknown exception\n";
  }
  return kExitSolverFailure;
}
