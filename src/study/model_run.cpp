#include "railquake/study/model_run.h"

#include <memory>
#include <vector>

#include "railquake/integrators/integrator_choice.h"
#include "railquake/integrators/static_equilibrium.h"
#include "railquake/io/results_writer.h"
#include "railquake/io/train_results.h"
#include "railquake/system/assembler.h"
#include "railquake/vehicle/derailment_monitor.h"
#include "railquake/version.h"

namespace railquake {

namespace {

void print_header(const Model& model, std::ostream& log) {
  log << "railquake " << kVersion << ": model '" << model.name << "' (" << model.file << "), "
      << model.system.num_dofs() << " DOFs, " << model.system.components().size()
      << " components, integrator " << to_string(model.integrator) << "\n";
  if (model.train) {
    const ModelTrain& t = *model.train;
    log << "train: " << t.spec.cars << " car(s) at " << t.spec.speed << " m/s (" << t.spec.speed * 3.6
        << " km/h), " << (t.spec.heading > 0 ? "forward" : "reverse") << ", vehicle "
        << (t.vehicle_file.empty() ? std::string("inline") : t.vehicle_file) << "\n";
  }
}

}  // namespace

RunSummary model_static_start(Model& model, Assembler& assembler, std::vector<double>& y, std::vector<double>& yp) {
  return model.train ? solve_train_static(assembler, model.train->vehicle, model.train->handles, y, yp,
                                          model.static_options)
                     : solve_static_equilibrium(assembler, model.static_options, y, yp);
}

ModelRun run_model(Model& model, const std::string& out_dir, std::ostream& log) {
  ModelRun run;
  Assembler assembler(model.system);
  std::shared_ptr<HistoryColumns> wheel_columns;
  if (model.train && model.outputs.wheels) {
    wheel_columns = make_wheel_history_columns(assembler, model.train->handles);
  }
  std::optional<ResultsWriter> writer;
  try {
    writer.emplace(model, out_dir, wheel_columns);
  } catch (const ResultsError& e) {
    run.outcome = ModelRun::Outcome::output_not_created;
    run.error = e.what();
    return run;
  }
  std::optional<DerailmentMonitor> monitor;
  if (model.train) {
    monitor.emplace(assembler, monitored_wheels(model.train->handles),
                    monitored_cars(model.train->handles, model.train->vehicle), model.train->monitor);
  }
  print_header(model, log);

  std::vector<double> y(static_cast<std::size_t>(assembler.size())), yp(y.size());
  assembler.initial_state(y, yp);
  if (model.static_start) {
    run.static_summary = model_static_start(model, assembler, y, yp);
    log << run.static_summary->report() << "\n";
    if (!run.static_summary->ok()) {
      // Nothing was run, so nothing is written: the writer's partial files go with it (a
      // header-only history.csv was left behind).
      run.outcome = ModelRun::Outcome::static_failed;
      run.error = "static equilibrium failed, the run was not started: " + run.static_summary->message;
      return run;
    }
  }

  std::vector<Observer*> observers = {&*writer};
  if (monitor) observers.push_back(&*monitor);
  ObserverChain observer(observers);
  run.summary = run_integrator(choose_integrator(model.integrator, model.ida, model.newmark), assembler, y, yp,
                               &observer);
  log << run.summary.report() << "\n";
  if (monitor) log << monitor->report();

  try {
    if (monitor) writer->add_summary_section("train", train_summary_json(*model.train, *monitor));
    writer->finish(run.summary, run.static_summary ? &*run.static_summary : nullptr);
  } catch (const ResultsError& e) {
    run.outcome = ModelRun::Outcome::output_not_written;
    run.error = e.what();
    return run;
  }
  log << "results: " << writer->history_path().string() << " (" << writer->rows() << " rows), "
      << writer->summary_path().string() << "\n";
  if (!run.summary.ok()) {
    run.outcome = ModelRun::Outcome::integrator_failed;
    run.error = std::string(to_string(model.integrator)) + " run failed (" + to_string(run.summary.reason) +
                "): " + run.summary.message;
  }
  return run;
}

}  // namespace railquake
