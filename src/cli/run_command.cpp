// railquake run MODEL.yaml [--integrator ida|newmark] [--out DIR] [--t-end T]: the model run
// of the library (study/model_run.h), its report on stdout. Exit 0 (a derailment is a
// result), 1 the static start, the integrator or the writing failed, 2 bad input.
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "cli_validators.h"
#include "command_registry.h"
#include "railquake/integrators/integrator_choice.h"
#include "railquake/io/model_file.h"
#include "railquake/study/model_run.h"

namespace railquake::cli {

namespace {

struct RunArguments {
  std::string model_path;
  std::string out_dir = "results";
  std::string integrator;
  double t_end = 0.0;
  CLI::Option* integrator_option = nullptr;  // set: --integrator was given
  CLI::Option* t_end_option = nullptr;
};

int run_model_command(const RunArguments& args) {
  Model model;
  try {
    model = load_model(args.model_path);
    override_integrator(model,
                        args.integrator_option->count() > 0 ? std::optional<std::string>(args.integrator) : std::nullopt,
                        args.t_end_option->count() > 0 ? std::optional<double>(args.t_end) : std::nullopt);
  } catch (const ModelError& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  }
  const ModelRun run = run_model(model, args.out_dir, std::cout);
  if (run.ok()) return kExitOk;
  std::cerr << "railquake: error: " << run.error << "\n";
  return run.outcome == ModelRun::Outcome::output_not_created ? kExitBadInput : kExitFailure;
}

}  // namespace

void register_run_command(CommandRegistry& r) {
  auto args = std::make_shared<RunArguments>();
  CLI::App* run = r.add("run", "Run a model file and write its results", [args] { return run_model_command(*args); });
  run->add_option("MODEL", args->model_path, "Model file (YAML, see models/README.md)")->required();
  args->integrator_option = run->add_option("--integrator", args->integrator, "Override the model's integrator")
                                ->check(CLI::IsMember(integrator_names()));
  run->add_option("--out", args->out_dir, "Output directory (created)")->capture_default_str();
  args->t_end_option = run->add_option("--t-end", args->t_end, "Override the end time [s]")->check(finite_positive("seconds"));
}

}  // namespace railquake::cli
