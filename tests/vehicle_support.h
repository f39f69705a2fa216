// Shared by the vehicle tests: one train on prescribed rails, at static equilibrium.
#pragma once

#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "railquake/analysis/derailment_monitor.h"
#include "railquake/integrators/static_equilibrium.h"
#include "railquake/vehicle/car.h"

namespace railquake::testing {

struct TrainOnRails {
  System system;
  VehicleParameters vehicle;
  TrainHandles handles;
  std::unique_ptr<Assembler> assembler;
  std::vector<double> y, yp;

  TrainOnRails(PrescribedRailsSpec rails, double speed, int cars = 1,
               VehicleParameters p = VehicleParameters{}) : vehicle(std::move(p)) {
    handles = build_train(system, vehicle, TrainSpec{cars, speed, 1, 0.0},
                          std::make_shared<PrescribedRails>(std::move(rails)));
    assembler = std::make_unique<Assembler>(system);
    y.assign(static_cast<std::size_t>(assembler->size()), 0.0);
    yp = y;
    assembler->initial_state(y, yp);
    StaticOptions o = train_static_options();
    o.function_tolerance = 1e-6;  // N; internal forces up to 1e5 N
    const RunSummary s = solve_train_static(*assembler, vehicle, handles, y, yp, o);
    EXPECT_EQ(s.reason, TerminationReason::completed) << s.report();
  }

  DerailmentMonitor monitor(DerailmentMonitorOptions o = {}) {
    return DerailmentMonitor(*assembler, monitored_wheels(handles), monitored_cars(handles, vehicle), o);
  }
};

}  // namespace railquake::testing
