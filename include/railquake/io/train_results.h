// What a run with a train records beyond the DOFs: the DerailmentMonitor of every wheel of
// every car (model.md section 7), the per-wheel history columns that `outputs.wheels`
// asks for, and the "train" object of summary.json; plus ObserverChain, which lets the
// integrator feed the ResultsWriter and the monitor together.
//
// summary.json "train": {"vehicle_file": <path or null when inline>, "vehicle_hash":
//   "fnv1a64:..." or null, "cars", "speed" [m/s], "direction": "forward" | "reverse",
//   "monitor": {lateral_limit, rise_limit, mode_window, quotient_min_load,
//   stop_at_derailment},
//   "wheels": [{label, max_lateral_displacement, max_rise, max_Q_over_P, max_flange_force,
//               max_normal_force, derailed_at, rise_exceeded_at, climbed_over_at,
//               time_above_rise_limit, min_vertical_force}, ...]   (times null: never),
//   "derailment": {derailed, time, wheel, car, mode, correlation}  (time, wheel, car null
//   when it did not derail; mode "none" then; wheel and car are labels; the train's first
//   verdict),
//   "car_verdicts": [{car, derailed, time, criterion, mode, mechanism, wheel,
//                     stability_angle, max_body_roll, max_wheelset_roll}, ...]}
//   (criterion: none | lateral | climb_over | overturning; mode the phase, mechanism the
//   kind: vehicle/derailment_monitor.h).
// Lengths in m, forces in N, times in s; max_rise is null when no step was checked.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "railquake/vehicle/derailment_monitor.h"
#include "railquake/integrators/observer.h"
#include "railquake/io/model_file.h"
#include "railquake/io/results_writer.h"
#include "railquake/system/assembler.h"
#include "railquake/vehicle/car.h"

namespace railquake {

// Calls every observer in order (all of them, each time); the run goes on while all agree.
class ObserverChain final : public Observer {
 public:
  explicit ObserverChain(std::vector<Observer*> observers) : observers_(std::move(observers)) {}
  bool on_output(double t, std::span<const double> y, std::span<const double> yp) override;
  bool on_step(double t, std::span<const double> y) override;

 private:
  std::vector<Observer*> observers_;
};


// History columns "<wheel>.lateral" (lateral displacement relative to the rail [m]) and
// "<wheel>.rise" (wheel rise [m], negative while in contact) for every wheel.
std::shared_ptr<HistoryColumns> make_wheel_history_columns(Assembler& assembler,
                                                           const TrainHandles& train);

// The summary.json "train" object (one JSON value).
std::string train_summary_json(const ModelTrain& train, const DerailmentMonitor& monitor);

}  // namespace railquake
