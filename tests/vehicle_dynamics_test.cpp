// Short dynamic runs of one car: symmetry of the response to a symmetric input, and the
// derailment monitor's bookkeeping.
#include <gtest/gtest.h>

#include <cmath>

#include "railquake/integrators/ida.h"
#include "vehicle_support.h"

namespace railquake {
namespace {

TEST(VehicleDynamics, VerticalShakingKeepsTheCarSymmetric) {
  // Both rails moved up and down together (2 Hz, 5 mm): the car is left-right symmetric, so
  // lateral, roll and yaw stay zero up to round-off amplified by the solver (1e-12 m).
  PrescribedRailsSpec spec;
  spec.vertical = make_ramped_harmonic(0.005, 2.0, 2.0, 0.5);  // from rest
  testing::TrainOnRails t(spec, 75.0);
  IdaOptions o;
  o.t_end = 0.5;
  o.rtol = 1e-6;
  o.atol = 1e-9;
  const RunSummary s = IdaIntegrator(o).run(*t.assembler, t.y, t.yp);
  ASSERT_TRUE(s.ok()) << s.report();
  double vertical = 0.0;
  for (DofId d = 0; d < t.system.num_dofs(); ++d) {
    const std::string& n = t.system.dof_name(d);
    const double q = t.y[t.assembler->q_index(d)];
    if (n.ends_with(".y") || n.ends_with(".roll") || n.ends_with(".yaw")) EXPECT_NEAR(q, 0.0, 1e-12) << n;
    if (n == "car1.body.z") vertical = q;
  }
  EXPECT_GT(std::abs(vertical), 1e-4);  // the input did move the car
}

TEST(VehicleDynamics, LateralShakingIsMirroredBySignOfTheInput) {
  // +A and -A lateral shaking give mirrored responses: y, roll, yaw change sign; z does not.
  // Mirror symmetry of the car and the laws; the two runs take different floating-point
  // paths, so 1e-6 of the response (IDA at rtol 1e-8).
  auto run = [](double amplitude) {
    PrescribedRailsSpec spec;
    spec.lateral = make_ramped_harmonic(amplitude, 1.5, 2.0, 0.5);  // from rest
    auto t = std::make_unique<testing::TrainOnRails>(spec, 75.0);
    IdaOptions o;
    o.t_end = 0.4;
    o.rtol = 1e-8;
    o.atol = 1e-11;
    EXPECT_TRUE(IdaIntegrator(o).run(*t->assembler, t->y, t->yp).ok());
    return t;
  };
  auto plus = run(0.02), minus = run(-0.02);
  const DofId by = *plus->system.find_dof("car1.body.y"), bz = *plus->system.find_dof("car1.body.z");
  const double yp = plus->y[plus->assembler->q_index(by)], ym = minus->y[minus->assembler->q_index(by)];
  EXPECT_GT(std::abs(yp), 1e-4);
  EXPECT_NEAR(yp, -ym, 1e-6 * std::abs(yp) + 1e-12);
  EXPECT_NEAR(plus->y[plus->assembler->q_index(bz)], minus->y[minus->assembler->q_index(bz)], 1e-9);
}

TEST(VehicleDynamics, MonitorRecordsFlangeContactAndNoDerailmentAtSmallInput) {
  PrescribedRailsSpec spec;
  spec.lateral = make_ramped_harmonic(0.05, 1.0, 2.0, 0.25);  // from rest
  testing::TrainOnRails t(spec, 0.0);
  DerailmentMonitor m = t.monitor();
  IdaOptions o;
  o.t_end = 1.0;
  o.rtol = 1e-4;
  o.atol = 1e-7;
  o.event_location = true;  // (off by default for trains: see IdaOptions)
  const RunSummary s = IdaIntegrator(o).run(*t.assembler, t.y, t.yp, &m);
  ASSERT_TRUE(s.ok()) << s.report();
  EXPECT_FALSE(m.first_derailment().derailed);
  double flange = 0.0, lateral = 0.0;
  for (const auto& w : m.wheel_maxima()) {
    flange = std::max(flange, w.flange_force);
    lateral = std::max(lateral, w.lateral_displacement);
  }
  // 50 mm at 1 Hz pushes the wheels past the 6 mm flange clearance but nowhere near 70 mm.
  EXPECT_GT(lateral, t.vehicle.contact.flange_clearance);
  EXPECT_LT(lateral, 0.070);
  EXPECT_GT(flange, 0.0);
  EXPECT_GT(s.root_stops, 0);  // flange contact on/off located as events
}

}  // namespace
}  // namespace railquake
