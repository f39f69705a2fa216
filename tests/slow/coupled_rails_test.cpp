// The rail beams in the coupled run: a train at speed over a still viaduct on discrete
// fasteners (no spurious excitation at element boundaries); the rails in a window that moves
// with the train against the rails over the whole section. How far the cheaper rails that
// follow the deck (the study default) are from the beams under an earthquake is measured in
// benchmarks/bench_coupled.cpp (Coupled/deck/ida_short against Coupled/beam/ida_short): a
// Debug run of that comparison takes too long for a CI test.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "railquake/seismic/motion_processing.h"
#include "railquake/study/coupled_run.h"
#include "../structure_support.h"

namespace railquake {
namespace {

using testing::burst;

// The train's front at 150 m at the dominance time t_d: a 1 s run from t_d - 0.5 s (options).
CoupledCase front_at_150m(const Line& line, const GroundMotion& ground, double t_d) {
  CoupledCase c;
  c.line = &line;
  c.ground = &ground;
  c.dominance_time = t_d;
  c.x_front_at_dominance = 150.0;
  return c;
}

CoupledRunOptions options(RailModel rails) {
  CoupledRunOptions o;
  o.lead_time = 0.5;
  o.tail_time = 0.5;
  o.cars = 2;
  o.section_margin = 10.0;
  o.run_length = 50.0;
  o.rails = rails;
  o.post_derailment = false;
  return o;
}

TEST(CoupledRails, TrainAtSpeedOnRailBeamsStaysInEquilibrium) {
  // 75 m/s over JIS 60 rail beams on discrete fasteners (120 Hz passing), the rails and
  // wheels starting from the static equilibrium on the track: the wheel load varies with the
  // rail's deflection under a moving load (physical), but the wheels never unload below
  // 70 % of their static compression (a kick at element boundaries would lift them), and
  // the only lateral motion is the rails' outward deflection under the tread's lateral
  // component (gauge spreading, micrometres): bound 0.1 mm, 0.15 % of the 70 mm criterion.
  const Line line = testing::uniform_line(10, true);
  const GroundMotion still = burst(0.0, 1.0, 1.0, 1.0, 4.0);
  const double d0 = WheelRailParameters{}.hertz_G * std::pow(VehicleParameters{}.static_wheel_load(), 2.0 / 3.0);
  const CoupledCase c = front_at_150m(line, still, 1.0);
  CoupledRunOptions o = options(RailModel::beam);
  const CoupledRunResult r = run_coupled(c, o);
  ASSERT_TRUE(r.summary.ok()) << r.summary.report();
  for (const CarVerdict& v : r.cars) {
    std::printf("rail beams: max lateral %.3g m, max rise %.4f mm (static -%.4f mm), %ld steps, %d DOFs\n",
                v.max_lateral_displacement, 1e3 * v.max_rise, 1e3 * d0, static_cast<long>(r.summary.steps), r.dofs);
    EXPECT_LT(v.max_lateral_displacement, 1e-4);
    EXPECT_LT(v.max_rise, -0.7 * d0);
  }
}


TEST(CoupledRails, AMovingRailWindowGivesTheWholeRailsResult) {
  // The 2-car train on rail beams under a 3 m/s2, 1.5 Hz burst (lateral motion of
  // centimetres), the rails once over the whole section and once in a window that moves
  // with the train (15 m of rail beyond the end wheels, 10 m steps: CoupledRunOptions::
  // rail_window_margin / rail_window_block). What the window leaves out: the rail beyond
  // its ends (its own motion, and its mass and fastener forces on the structure there).
  const Line line = testing::uniform_line(10, true);
  const GroundMotion g = burst(3.0, 1.5, 4.0, 0.2, 4.0);
  const CoupledCase c = front_at_150m(line, g, 1.5);
  CoupledRunOptions o = options(RailModel::beam);
  o.vehicle.air_spring_stops = false;  // the cars move freely: no stop engages on the way
  const CoupledRunResult whole = run_coupled(c, o);
  o.rail_window_margin = 15.0;
  o.rail_window_block = 10.0;
  const CoupledRunResult win = run_coupled(c, o);
  ASSERT_TRUE(whole.summary.ok()) << whole.summary.report();
  ASSERT_TRUE(win.summary.ok()) << win.summary.report();
  std::printf("whole rails %d DOFs, %ld steps; window %d DOFs, %ld steps, %ld restarts\n", whole.dofs,
              static_cast<long>(whole.summary.steps), win.dofs, static_cast<long>(win.summary.steps),
              static_cast<long>(win.summary.restarts));
  EXPECT_LT(win.dofs, whole.dofs / 2);
  EXPECT_EQ(win.summary.restarts, 0);  // 75 m of travel in 10 m window steps, none a restart
  for (std::size_t k = 0; k < whole.cars.size(); ++k) {
    const CarVerdict &a = whole.cars[k], &b = win.cars[k];
    std::printf("car %zu: max lateral %.4f / %.4f mm, max rise %.4f / %.4f mm\n", k + 1,
                1e3 * a.max_lateral_displacement, 1e3 * b.max_lateral_displacement, 1e3 * a.max_rise,
                1e3 * b.max_rise);
    // Measured (Debug, the rail DOFs out of the error test, the default): max lateral
    // 12.052 / 12.061 mm and 13.699 / 13.667 mm, max rise 3.108 / 2.926 mm and 0.480 / 0.451
    // mm (1 224 and 1 293 steps; with the rails in the test, 6 516 and 8 952 steps gave
    // 12.021 / 12.036, 13.731 / 13.738, 3.173 / 3.017 and 0.486 / 0.443 mm). Bounds: lateral 0.1 mm (0.15 % of the 70 mm
    // criterion; the study's IDA tolerance moves it by about that much), rise 0.25 mm (the
    // wheel's hop, the most sensitive output: under 1 % of the 30 mm flange height it is
    // judged against).
    EXPECT_GT(a.max_lateral_displacement, 2e-3);  // the burst moved the wheels on their rails
    EXPECT_NEAR(b.max_lateral_displacement, a.max_lateral_displacement, 0.1e-3);
    EXPECT_NEAR(b.max_rise, a.max_rise, 0.25e-3);
  }
}

}  // namespace
}  // namespace railquake
