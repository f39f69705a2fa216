// Shared by the vehicle tests: one train on prescribed rails, at static equilibrium.
#pragma once

#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include <complex>

#include "railquake/vehicle/derailment_monitor.h"
#include "railquake/analysis/modal.h"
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

struct BodyMode {
  double frequency = 0.0, damping = 0.0, share = 0.0;
  bool lower = false;
};

// Oscillatory modes below 3 Hz with at least 80 % of their kinetic energy in body lateral
// + roll; lower-centre rolling when y and roll are in opposite phase (this code's signs: a
// centre below the CG moves the CG by y = -roll d), upper-centre when in phase.
// (The 80 %: between the two sway-roll modes, 0.98-1.00 in every variant measured, lies a
// body yaw-sway-roll mode near 1.05-1.07 Hz, 16 % body yaw and 0.67-0.74 y + roll, lightly
// damped (0.02-0.05), whose y-roll phase is set by its small y share and flips between the
// finite- and small-rotation cars with the bar: at the former 50 % it read as the upper-
// centre roll, 1.071 Hz, on the finite car.)
inline std::vector<BodyMode> body_rolling_modes(TrainOnRails& t) {
  ModalOptions o;
  o.max_frequency_hz = 3.0;
  const ModalResult r = modal_analysis(*t.assembler, 0.0, t.y, t.yp, o);
  EXPECT_TRUE(r.status == ModalStatus::completed) << r.message;
  const DofId y = *t.system.find_dof("car1.body.y"), roll = *t.system.find_dof("car1.body.roll");
  int iy = -1, ir = -1;
  for (std::size_t k = 0; k < r.dofs->ids.size(); ++k) {
    if (r.dofs->ids[k] == y) iy = static_cast<int>(k);
    if (r.dofs->ids[k] == roll) ir = static_cast<int>(k);
  }
  std::vector<BodyMode> out;
  for (const Mode& m : r.modes) {
    if (m.kind != ModeKind::oscillatory) continue;
    const double share = m.participation[iy] + m.participation[ir];
    if (share < 0.8) continue;
    out.push_back({m.frequency_hz, m.damping_ratio, share, std::real(m.shape[iy] * std::conj(m.shape[ir])) < 0.0});
  }
  return out;
}

}  // namespace railquake::testing
