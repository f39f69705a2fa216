// The run of a model file (`railquake run`), in the library so that tests and benchmarks
// reach it as the command does: the static start (KINSOL, or the train's static solve), the
// results writer and, with a train, a DerailmentMonitor on every wheel, observing the chosen
// integrator (integrators/integrator_choice.h); then history.csv and summary.json.
#pragma once

#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "railquake/integrators/run_summary.h"
#include "railquake/io/model_file.h"

namespace railquake {

struct ModelRun {
  enum class Outcome {
    completed,             // the integrator reached its end (or a monitor stopped it)
    output_not_created,    // the output directory or history.csv could not be made: bad input
    static_failed,         // the static start did not converge: nothing was run or written
    integrator_failed,     // the integrator failed; what it reached is written
    output_not_written,    // the results could not be written whole
  };
  Outcome outcome = Outcome::completed;
  std::optional<RunSummary> static_summary;
  RunSummary summary;
  std::string error;  // for every outcome but completed: one line, what and why
  bool ok() const { return outcome == Outcome::completed; }
};

class Assembler;

// The model's static start (the train's static solve when it has a train: from zero its Hertz
// springs carry nothing and KINSOL would not start; else KINSOL), from (y, yp) into them.
RunSummary model_static_start(Model& model, Assembler& assembler, std::vector<double>& y, std::vector<double>& yp);

// Runs `model` and writes its results to out_dir. The lines `railquake run` prints (the
// model, the static and run reports, the monitor's report, the files written) go to `log`.
ModelRun run_model(Model& model, const std::string& out_dir, std::ostream& log);

}  // namespace railquake
