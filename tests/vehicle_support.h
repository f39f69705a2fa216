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
    static_initial_guess(*assembler, vehicle, handles, y);
    StaticOptions o;
    o.function_tolerance = 1e-6;  // N; internal forces up to 1e5 N
    o.jacobian_shift = 1.0;       // N/m: a car at rest has no lateral creep stiffness
    const RunSummary s = solve_static_equilibrium(*assembler, o, y, yp);
    EXPECT_EQ(s.reason, TerminationReason::completed) << s.report();
  }

  DerailmentMonitor monitor(DerailmentMonitorOptions o = {}) {
    std::vector<MonitoredWheel> wheels;
    std::vector<MonitoredCar> cars;
    for (std::size_t c = 0; c < handles.cars.size(); ++c) {
      const CarHandles& car = handles.cars[c];
      cars.push_back({car.body.dof[body_y], car.body.dof[body_roll], car.name});
      for (const WheelRailContact* w : car.wheels) wheels.push_back({w, static_cast<int>(c), w->name()});
    }
    return DerailmentMonitor(*assembler, wheels, cars, o);
  }
};

}  // namespace railquake::testing
