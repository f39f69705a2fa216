// Coupled train-structure runs (study/coupled_run.h): a train at speed over a still viaduct stays in
// equilibrium (deck rails exactly, rail beams on discrete fasteners within a stated bound),
// and the verdicts do not depend on how early the coupled run starts. IDA against Newmark on
// one car on one block: tests/slow/coupled_integrators_test.cpp.
#include <gtest/gtest.h>

#include <cmath>

#include "railquake/seismic/motion_processing.h"
#include "railquake/study/coupled_run.h"
#include "structure_support.h"

namespace railquake {
namespace {

// A tapered sine burst (cycles at f, Hann window), baseline-corrected: the ground.
using testing::burst;

// The car these cases were calibrated on: the default car without the air-spring stroke
// stops and the anti-roll bar of issue 15. With both, the default car's roll is stiffer and
// limited: the 800 gal, 2 Hz burst below no longer derails it (28 mm at most; at 900 gal it
// derails at 2.225 s, the guide holds at 216 mm with 1664 kN on it, and without the guide it
// deviates; at 950 gal it is thrown over the guide), and on the 300 gal, 1.5 Hz burst the stops
// engage, so that the maxima depend on the start beyond 1.5 mm (car 1: 9.9 / 18.5 / 19.1 /
// 18.8 mm for leads 2 / 3 / 4 / 4.5 s; car 2: 12.3 / 14.1 / 11.5 / 11.4 mm). These tests are
// about the coupled run's mechanics (the post-derailment switch, the start), so they keep
// the car they were measured on.
VehicleParameters limit_free_car() {
  VehicleParameters p;
  p.air_spring_stops = false;
  p.anti_roll_bar_stiffness = 0.0;
  p.anti_roll_bar_damping = 0.0;
  return p;
}

CoupledRunOptions small_options(int cars) {
  CoupledRunOptions o;
  o.cars = cars;
  o.section_margin = 10.0;
  o.run_length = 50.0;
  o.lead_time = 1.0;
  o.tail_time = 3.0;
  return o;
}

TEST(CoupledRun, TrainAtSpeedOnAStillViaductStaysInEquilibrium) {
  // No earthquake, no irregularity: a 2-car train at 75 m/s over blocks and girders (every
  // 32 m a joint, each crossing a change of the contacts' structure DOFs). On deck rails
  // nothing may move laterally (1e-9 m: round-off) and the wheels stay at their static
  // compression (rise = -d0 within 0.1 %, the static solve's accuracy). The same on rail
  // beams (discrete fasteners, element boundaries every 0.625 m):
  // tests/slow/coupled_rails_test.cpp.
  const Line line = testing::uniform_line(10, true);
  const GroundMotion still = burst(0.0, 1.0, 1.0);
  const double d0 = WheelRailParameters{}.hertz_G * std::pow(VehicleParameters{}.static_wheel_load(), 2.0 / 3.0);
  CoupledCase c;
  c.line = &line;
  c.ground = &still;
  c.dominance_time = 1.0;
  c.x_front_at_dominance = 150.0;
  CoupledRunOptions o = small_options(2);
  o.lead_time = 0.5;
  o.tail_time = 0.5;
  const CoupledRunResult r = run_coupled(c, o);
  ASSERT_TRUE(r.summary.ok()) << r.summary.report();
  EXPECT_GE(r.summary.pattern_rebuilds, 2);  // the wheels did cross joints
  for (const CarVerdict& v : r.cars) {
    EXPECT_LT(v.max_lateral_displacement, 1e-9);
    EXPECT_FALSE(v.derailed);
    EXPECT_NEAR(v.max_rise, -d0, 1e-3 * d0);
  }
}

// A standing car on a stiff 3-block viaduct under a 2 Hz, 800 gal burst of 6 cycles (the
// case of the next two tests). Holds the line and the ground that the case points to.
struct BurstDerailment {
  Line line = testing::uniform_line(3, false, 1.5, 0.3);
  GroundMotion ground = burst(8.0, 2.0, 6.0, 0.5, 8.0);
  CoupledCase c;
  CoupledRunOptions o = small_options(1);
  BurstDerailment() {
    c.line = &line;
    c.ground = &ground;
    c.dominance_time = 2.0;
    c.x_front_at_dominance = line.blocks[1].x_centre();
    o.speed = 0.0;
    o.lead_time = 1.5;
    o.tail_time = 3.0;
    o.vehicle = limit_free_car();
  }
  BurstDerailment(const BurstDerailment&) = delete;
  BurstDerailment& operator=(const BurstDerailment&) = delete;
};

TEST(CoupledRun, ADerailedWheelSwitchesAndTheGuideDecidesDeviation) {
  // A strong 2 Hz burst on a stiff viaduct derails a standing car (the shake-table limit at
  // 2 Hz is near 580 gal; here 800 gal, 6 cycles). Its wheels switch to the post-derailment
  // model (an accepted-step switch with an integrator restart); with the external guide
  // (235 mm) no wheel passes it, without a guide one does (deviation). Measured (Debug, this
  // machine): derailment at 2.236 s; with the guide 229 mm at most, wheel-surface impact
  // 762 kN, wheel-guide 1427 kN; without it deviation at 2.346 s. (At 1200 gal the car
  // is thrown over the guide: the guide holds only up to some severity, as in the paper.)
  CoupledRunResult r[2];
  for (int k = 0; k < 2; ++k) {
    BurstDerailment b;
    b.o.post.guide = k == 0 ? GuideDevice::external : GuideDevice::none;
    r[k] = run_coupled(b.c, b.o);
    ASSERT_TRUE(r[k].summary.ok()) << r[k].summary.report();
    const CarVerdict& v = r[k].cars[0];
    std::printf("guide %s: derailed %d at %.3f s, switched %d, deviated %d at %.3f s, max lateral %.0f mm, "
                "surface %.0f kN, guide %.0f kN, rail %.0f kN, restarts %ld\n",
                k == 0 ? "external" : "none", v.derailed, v.derailed_at, v.switched, v.deviated, v.deviated_at,
                1e3 * v.max_lateral_displacement, 1e-3 * v.max_surface_force, 1e-3 * v.max_guide_force,
                1e-3 * v.max_rail_force, static_cast<long>(r[k].summary.restarts));
    EXPECT_TRUE(v.derailed);
    EXPECT_TRUE(v.switched);
    EXPECT_GT(r[k].summary.restarts, 0);
  }
  EXPECT_FALSE(r[0].cars[0].deviated);
  EXPECT_GT(r[0].cars[0].max_guide_force, 0.0);
  EXPECT_TRUE(r[1].cars[0].deviated);
}

TEST(CoupledRun, AWatchedCarStopsTheRunOnceWhatItIsWatchedForIsSettled) {
  // The case above with the guide (derailment at 2.24 s, no deviation): with
  // stop_when_settled, a car watched for its derailment only ends the run right after it
  // derails; watched for deviation too, the run must go on to the end (it never deviates).
  CoupledRunResult r[2];
  for (int k = 0; k < 2; ++k) {
    BurstDerailment b;
    b.c.stop_when_settled = true;
    b.c.watch = {true};
    b.c.watch_deviation = true;
    b.c.watch_deviation_cars = {k == 1};
    r[k] = run_coupled(b.c, b.o);
    ASSERT_TRUE(r[k].summary.ok()) << r[k].summary.report();
    ASSERT_TRUE(r[k].cars[0].derailed);
    EXPECT_FALSE(r[k].cars[0].deviated);
  }
  EXPECT_TRUE(r[0].stopped_early);
  // It stops at the first step after the derailment (one IDA step: well under 10 ms).
  EXPECT_LT(r[0].summary.t_final, r[0].cars[0].derailed_at + 0.01) << r[0].summary.report();
  EXPECT_FALSE(r[1].stopped_early);
  EXPECT_NEAR(r[1].summary.t_final, r[1].t_end, 1e-9);
  // The same derailment in both (the runs are the same up to the stop).
  EXPECT_EQ(r[0].cars[0].derailed_at, r[1].cars[0].derailed_at);

  BurstDerailment b;
  b.c.watch_deviation_cars = {true, false};  // two entries for one car
  EXPECT_THROW(run_coupled(b.c, b.o), std::invalid_argument);
}

TEST(CoupledRun, StartingEarlierDoesNotChangeTheVerdicts) {
  // The coupled run starts from the structure's state at t_d - lead with the train in its
  // static equilibrium moved with the deck: a transient. Starting 2 s and 4 s before the
  // dominance time (the burst's strongest second), a 2-car train at 75 m/s: the maxima of
  // wheel lateral displacement differ by less than 1.5 mm (2 % of the 70 mm criterion:
  // the tolerance a PGA_L at 50 gal steps can bear) and the verdicts are equal.
  const Line line = testing::uniform_line(24, true);
  const GroundMotion g = burst(3.0, 1.5, 8.0, 2.0, 14.0);
  CoupledRunResult r[2];
  for (int k = 0; k < 2; ++k) {
    CoupledCase c;
    c.line = &line;
    c.ground = &g;
    c.dominance_time = 4.7;
    c.x_front_at_dominance = 400.0;
    CoupledRunOptions o = small_options(2);
    o.lead_time = k == 0 ? 2.0 : 4.0;
    o.tail_time = 1.5;
    o.vehicle = limit_free_car();
    r[k] = run_coupled(c, o);
    ASSERT_TRUE(r[k].summary.ok()) << r[k].summary.report();
  }
  for (std::size_t car = 0; car < 2; ++car) {
    const CarVerdict &a = r[0].cars[car], &b = r[1].cars[car];
    std::printf("car %zu: lead 2 s %.2f mm, lead 4 s %.2f mm\n", car + 1, 1e3 * a.max_lateral_displacement,
                1e3 * b.max_lateral_displacement);
    EXPECT_NEAR(a.max_lateral_displacement, b.max_lateral_displacement, 1.5e-3);
    EXPECT_EQ(a.derailed, b.derailed);
  }
}

TEST(CoupledRun, RejectsBadOptionsAndCases) {
  CoupledRunOptions o;
  std::string why;
  o.cars = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("cars"), std::string::npos);
  o = CoupledRunOptions{};
  o.rails = RailModel::beam;
  o.post_derailment = true;
  EXPECT_FALSE(o.IsValid(&why));
  o = CoupledRunOptions{};
  o.rail_window_margin = 20.0;  // a window of deck rails
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("rail_window_margin"), std::string::npos);
  o.rails = RailModel::beam;
  o.post_derailment = false;
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.rail_window_block = 0.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("rail_window_block"), std::string::npos);
  const Line line = testing::uniform_line(3, false);
  const GroundMotion g = burst(1.0, 1.0, 2.0);
  CoupledCase c;
  c.line = &line;
  c.ground = &g;
  c.dominance_time = 2.0;
  c.x_front_at_dominance = 36.0;
  o = small_options(1);
  o.speed = 75.0;  // runs off the 72 m line within the run
  EXPECT_THROW(run_coupled(c, o), std::invalid_argument);
  c.watch = {true, true};
  o.speed = 0.0;
  EXPECT_THROW(run_coupled(c, o), std::invalid_argument);
}

}  // namespace
}  // namespace railquake
