// The derailment verdict (issue 15): each criterion fires at the step where its condition
// first holds, with the right criterion, wheel, car and mechanism. The monitor is fed
// synthetic wheel states (DerailmentMonitor::check_states) on a real car (its contacts and
// sides), so that every rule is met exactly at a known time: the expected times are the
// fed step times, compared exactly (the monitor only compares and stores them).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "railquake/vehicle/derailment_monitor.h"
#include "railquake/integrators/ida.h"
#include "railquake/io/train_results.h"
#include "vehicle_support.h"

namespace railquake {
namespace {

constexpr double kDt = 0.01;  // fed step [s]

// Feeds a car at rest and lets a test change the states before each step.
struct Feeder {
  testing::TrainOnRails train{PrescribedRailsSpec{}, 0.0};
  DerailmentMonitor monitor;
  std::vector<WheelRailState> states;
  std::vector<double> loads;
  std::vector<std::array<double, 2>> body{{0.0, 0.0}};
  std::vector<double> wheelset_roll{0.0};

  explicit Feeder(DerailmentMonitorOptions o = {}) : monitor(train.monitor(o)) {
    const double p = train.vehicle.static_wheel_load();
    states.resize(8);
    loads.assign(8, p);
    for (auto& s : states) {
      s.in_contact = true;
      s.normal_force = s.vertical_force = p;
      s.rise = -1e-4;
    }
  }
  // wheel k of the car: ws = k / 2, left when k is even (CarHandles::wheels order).
  static bool left(int k) { return k % 2 == 0; }
  void lift(int k) {
    states[k].in_contact = false;
    states[k].flange_contact = false;
    states[k].normal_force = states[k].vertical_force = 0.0;
    states[k].rise = 0.005;
    loads[k] = 0.0;
  }
  void land(int k) {
    const double p = train.vehicle.static_wheel_load();
    states[k].in_contact = true;
    states[k].normal_force = states[k].vertical_force = p;
    states[k].rise = -1e-4;
    loads[k] = p;
  }
  bool step(double t) { return monitor.check_states(t, states, loads, body, wheelset_roll); }
};

TEST(StabilityAngle, DefaultCarClosedForm) {
  // h_G = (32 t 1.52 m + 2 x 3 t 0.51 m + 4 x 2 t 0.43 m) / 46 t = 55.14 / 46 m, by hand.
  const VehicleParameters p;
  EXPECT_NEAR(combined_cg_height(p), 55140.0 / 46000.0, 1e-12);
  EXPECT_NEAR(static_stability_angle(p), std::atan(0.745 / (55140.0 / 46000.0)), 1e-12);
  EXPECT_NEAR(static_stability_angle(p) * 180.0 / std::numbers::pi, 31.86, 0.01);
  // A lower CG is more stable.
  VehicleParameters low = p;
  low.body_cg_height = 1.0;
  EXPECT_GT(static_stability_angle(low), static_stability_angle(p));
  const auto cars = monitored_cars(testing::TrainOnRails(PrescribedRailsSpec{}, 0.0).handles, p);
  ASSERT_EQ(cars.size(), 1u);
  EXPECT_EQ(cars[0].stability_angle, static_stability_angle(p));
  EXPECT_EQ(cars[0].wheelset_roll.size(), 4u);
}

TEST(DerailmentVerdict, LateralFiresAtTheFirstStepBeyond70mm) {
  Feeder f;
  // Wheel 2 (ws2 left) at 69.9 mm until step 7, 70.1 mm from step 8.
  for (int n = 0; n <= 10; ++n) {
    f.states[2].lateral_displacement = n < 8 ? 0.0699 : 0.0701;
    f.step(n * kDt);
  }
  const DerailmentEvent& e = f.monitor.first_derailment();
  ASSERT_TRUE(e.derailed);
  EXPECT_EQ(e.criterion, DerailmentCriterion::lateral);
  EXPECT_EQ(e.time, 8 * kDt);
  EXPECT_EQ(e.wheel, 2);
  EXPECT_EQ(e.car, 0);
  EXPECT_EQ(f.monitor.wheel_maxima()[2].verdict.time, 8 * kDt);
  EXPECT_FALSE(f.monitor.wheel_maxima()[3].verdict.derailed);
  EXPECT_TRUE(f.monitor.car_derailments()[0].derailed);
  // No rise, no flange, no lift: the phase mode (y = roll = 0: sum 0 -> upper).
  EXPECT_EQ(e.mechanism, e.mode);
}

TEST(DerailmentVerdict, RiseAloneIsRecordedWithItsTimeAboveTheFlangeHeight) {
  // Wheel 0 rises to 40 mm for steps 10..34 (25 samples) and falls back: no verdict, but the
  // rise and the time above the flange height (trapezoid on the indicator: 24 full steps
  // plus a half step at each edge = 25 dt) are in the output.
  Feeder f;
  for (int n = 0; n <= 60; ++n) {
    f.states[0].rise = (n >= 10 && n < 35) ? 0.040 : -1e-4;
    f.step(n * kDt);
  }
  EXPECT_FALSE(f.monitor.first_derailment().derailed);
  const WheelMaxima& m = f.monitor.wheel_maxima()[0];
  EXPECT_EQ(m.rise, 0.040);
  EXPECT_EQ(m.rise_exceeded_at, 10 * kDt);
  EXPECT_NEAR(m.time_above_rise_limit, 25 * kDt, 1e-12);
  EXPECT_EQ(f.monitor.wheel_maxima()[1].time_above_rise_limit, 0.0);
}

TEST(DerailmentVerdict, BodyRollPastTheStabilityAngleIsOverturning) {
  Feeder f;
  const double phi_c = static_stability_angle(f.train.vehicle);
  // Roll grows 0.01 rad per step from 0.5 rad: first above phi_c = 0.5561 at 0.56 (n = 6).
  for (int n = 0; n <= 10; ++n) {
    f.body[0][1] = 0.50 + 0.01 * n;
    f.step(n * kDt);
  }
  const DerailmentEvent& e = f.monitor.car_derailments()[0];
  ASSERT_TRUE(e.derailed);
  EXPECT_EQ(e.criterion, DerailmentCriterion::overturning);
  EXPECT_EQ(e.mechanism, DerailmentMode::overturning);
  EXPECT_EQ(e.time, 6 * kDt);
  EXPECT_GT(0.56, phi_c);
  EXPECT_LT(0.55, phi_c);
  EXPECT_TRUE(f.monitor.first_derailment().derailed);  // an overturned car is derailed
  EXPECT_NEAR(f.monitor.car_maxima()[0].body_roll, 0.60, 1e-12);
}

TEST(DerailmentVerdict, OneSideUnloadedWithGrowingRollIsOverturning) {
  // The left wheels carry nothing from step 0 and the roll lifts the left side, growing
  // 1 mrad per step: the episode starts at step 0 and lasts overturning_time (1 s) at step
  // 100. A second car state, rolling the other way, must not count.
  Feeder f;
  for (int k = 0; k < 8; k += 2) f.lift(k);
  for (int n = 0; n <= 120; ++n) {
    f.body[0][1] = 0.05 + 0.001 * n;
    f.step(n * kDt);
  }
  const DerailmentEvent& e = f.monitor.car_derailments()[0];
  ASSERT_TRUE(e.derailed);
  EXPECT_EQ(e.criterion, DerailmentCriterion::overturning);
  EXPECT_NEAR(e.time, 100 * kDt, 1e-12);  // n * dt against t - t_start >= 1.0: one rounding
  EXPECT_TRUE(Feeder::left(e.wheel));
  EXPECT_EQ(f.monitor.wheel_maxima()[0].min_vertical_force, 0.0);
}

TEST(DerailmentVerdict, RockingBackOrTheWrongSignIsNotOverturning) {
  // Left side unloaded for 3 s, but the roll rises and falls (0.4 s up, 0.4 s down, a rocking
  // car): every fall restarts the episode. Then the roll lifting the right side while the
  // left is unloaded (a contradiction the criterion must ignore).
  Feeder f;
  for (int k = 0; k < 8; k += 2) f.lift(k);
  for (int n = 0; n <= 300; ++n) {
    const double t = n * kDt;
    f.body[0][1] = 0.03 + 0.02 * std::abs(std::sin(std::numbers::pi * t / 0.8));
    f.step(t);
  }
  EXPECT_FALSE(f.monitor.first_derailment().derailed);
  for (int n = 301; n <= 500; ++n) {
    f.body[0][1] = -0.05 - 0.001 * (n - 300);
    f.step(n * kDt);
  }
  EXPECT_FALSE(f.monitor.first_derailment().derailed);
}

TEST(DerailmentVerdict, FlangeContactWithHighQuotientThenRiseIsFlangeClimb) {
  Feeder f;
  const double p = f.train.vehicle.static_wheel_load();
  int n = 0;
  // 0.2 s of flange contact at Q/P = 1.0 on wheel 4, then the rise and the lateral verdict.
  for (; n < 20; ++n) {
    f.states[4].flange_contact = true;
    f.states[4].lateral_force_outward = -1.0 * p;
    f.step(n * kDt);
  }
  for (; n < 40; ++n) {
    f.states[4].rise = 0.003 * (n - 20);  // above 30 mm from about n = 30
    f.states[4].lateral_displacement = n == 39 ? 0.075 : 0.03;
    f.step(n * kDt);
  }
  const DerailmentEvent& e = f.monitor.first_derailment();
  ASSERT_TRUE(e.derailed);
  EXPECT_EQ(e.wheel, 4);
  EXPECT_EQ(e.criterion, DerailmentCriterion::lateral);
  EXPECT_EQ(e.mechanism, DerailmentMode::flange_climb);
}

TEST(DerailmentVerdict, RiseWithoutFlangeContactIsJumpUp) {
  // Wheel 4 rises at step `rise_from` and goes out 70 mm at `rise_from` + 19; before that it
  // may press its flange for 0.2 s (steps flange_from..+19) at Q/P 0.5 (below 0.8).
  auto run = [](int flange_from, int rise_from) {
    Feeder f;
    const double p = f.train.vehicle.static_wheel_load();
    for (int n = 0; n < rise_from + 20; ++n) {
      const bool flange = flange_from >= 0 && n >= flange_from && n < flange_from + 20;
      f.states[4].flange_contact = flange;
      f.states[4].lateral_force_outward = flange ? -0.5 * p : 0.0;
      f.states[4].rise = n >= rise_from ? 0.035 : -1e-4;
      f.states[4].lateral_displacement = n == rise_from + 19 ? 0.075 : 0.0;
      f.step(n * kDt);
    }
    EXPECT_TRUE(f.monitor.first_derailment().derailed);
    return f.monitor.first_derailment();
  };
  EXPECT_EQ(run(-1, 20).mechanism, DerailmentMode::jump_up);    // no flange contact at all
  EXPECT_EQ(run(0, 250).mechanism, DerailmentMode::jump_up);    // flange 2.3 s before: outside the 1 s window
  const DerailmentEvent low = run(0, 20);                       // sustained, Q/P 0.5, just before
  EXPECT_NE(low.mechanism, DerailmentMode::jump_up);
  EXPECT_NE(low.mechanism, DerailmentMode::flange_climb);
  EXPECT_EQ(low.mechanism, low.mode);
}

TEST(DerailmentVerdict, AlternateWheelLiftInLowerCentreRollingIsRocking) {
  // The left wheels lift freely (no flange contact) at 0.2-0.4 s, the right ones at
  // 0.7-0.9 s, the body's y and roll in opposite phase (lower-centre rolling), then a wheel
  // goes out at 1.0 s: rocking, within the 2 s lift window. The same lifts too long ago for
  // the window, or with y and roll in phase (upper-centre rolling), are not rocking.
  auto run = [](double lift_window, double phase_sign) {
    DerailmentMonitorOptions o;
    o.lift_window = lift_window;
    Feeder f(o);
    for (int n = 0; n <= 100; ++n) {
      const double t = n * kDt;
      for (int k = 0; k < 8; ++k) {
        const bool up = Feeder::left(k) ? (n >= 20 && n < 40) : (n >= 70 && n < 90);
        if (up) f.lift(k); else f.land(k);
      }
      f.body[0] = {phase_sign * 0.05 * std::sin(2.0 * std::numbers::pi * t),
                   0.02 * std::sin(2.0 * std::numbers::pi * t)};
      f.states[1].lateral_displacement = n == 100 ? 0.08 : 0.0;
      f.step(t);
    }
    EXPECT_TRUE(f.monitor.first_derailment().derailed);
    EXPECT_EQ(f.monitor.first_derailment().time, 100 * kDt);
    return f.monitor.first_derailment();
  };
  const DerailmentEvent rocking = run(2.0, -1.0);
  EXPECT_EQ(rocking.mode, DerailmentMode::lower_centre_rolling);
  EXPECT_EQ(rocking.mechanism, DerailmentMode::rocking);
  EXPECT_NE(run(0.05, -1.0).mechanism, DerailmentMode::rocking);  // last lift 0.89 s < 1.0 - 0.05
  const DerailmentEvent upper = run(2.0, 1.0);
  EXPECT_EQ(upper.mode, DerailmentMode::upper_centre_rolling);
  EXPECT_EQ(upper.mechanism, DerailmentMode::upper_centre_rolling);  // no rise, no flange: the phase
}

TEST(DerailmentVerdict, ASwitchedContactIsAClimbOverAtItsSwitchTime) {
  // The running contact's own derail switch (WheelRailContact::accept_step) fired on wheel 0
  // at t = 0.25 s (flange tip over the gauge corner: rise 40 mm > 30 mm, eta 30 mm > the tip's
  // 20 mm); the monitor sees it at its next step, 0.26 s, and dates the verdict 0.25 s.
  Feeder f;
  for (int n = 0; n <= 25; ++n) f.step(n * kDt);
  auto* contact = const_cast<WheelRailContact*>(f.train.handles.cars[0].wheels[0]);
  WheelRailContact::DerailSwitch sw;
  sw.enabled = true;
  contact->set_derail_switch(sw);
  const std::array<double, 4> q{0.030, 0.040, 0.0, 0.0}, v{0.0, 0.0, 0.0, 0.0};
  LocalState s;
  s.t = 25 * kDt;
  s.q = q;
  s.v = v;
  contact->accept_step(s);
  ASSERT_TRUE(contact->derailed());
  EXPECT_FALSE(f.monitor.first_derailment().derailed);
  f.step(26 * kDt);
  const DerailmentEvent& e = f.monitor.first_derailment();
  ASSERT_TRUE(e.derailed);
  EXPECT_EQ(e.criterion, DerailmentCriterion::climb_over);
  EXPECT_EQ(e.time, 25 * kDt);
  EXPECT_EQ(e.wheel, 0);
  EXPECT_EQ(f.monitor.wheel_maxima()[0].climbed_over_at, 25 * kDt);
}

TEST(DerailmentVerdict, StopsTheRunAtTheFirstVerdictWhenAsked) {
  DerailmentMonitorOptions o;
  o.stop_at_derailment = true;
  Feeder f(o);
  EXPECT_TRUE(f.step(0.0));
  f.states[7].lateral_displacement = -0.071;  // inwards counts too (|y - y_R|)
  EXPECT_FALSE(f.step(kDt));
  EXPECT_EQ(f.monitor.first_derailment().wheel, 7);
}

// Records |body roll| at every accepted step of a real run.
class RollRecorder final : public Observer {
 public:
  RollRecorder(const Assembler& a, DofId roll) : a_(a), roll_(roll) {}
  bool on_output(double, std::span<const double>, std::span<const double>) override { return true; }
  bool on_step(double t, std::span<const double> y) override {
    samples.push_back({t, std::abs(y[a_.q_index(roll_)])});
    return true;
  }
  std::vector<std::array<double, 2>> samples;

 private:
  const Assembler& a_;
  DofId roll_;
};

TEST(DerailmentVerdict, InARealRunTheBodyRollIsReadAtEveryStep) {
  // A car shaken at 1.5 Hz, 50 mm rolls by a few mrad; with a stability angle of 2 mrad
  // the monitor (reading the body's roll DOF from the state) must call it overturning at
  // the first accepted step where the recorded |roll| exceeds 2 mrad: the same steps, so
  // the times are equal exactly.
  PrescribedRailsSpec spec;
  spec.lateral = make_ramped_harmonic(0.05, 1.5, 3.0, 0.5);
  testing::TrainOnRails t(spec, 0.0);
  auto cars = monitored_cars(t.handles, t.vehicle);
  cars[0].stability_angle = 0.002;
  DerailmentMonitor monitor(*t.assembler, monitored_wheels(t.handles), cars);
  RollRecorder roll(*t.assembler, cars[0].body_roll);
  ObserverChain chain({&monitor, &roll});
  IdaOptions o;
  o.t_end = 1.5;
  o.rtol = 1e-4;
  o.atol = 1e-7;
  const RunSummary s = IdaIntegrator(o).run(*t.assembler, t.y, t.yp, &chain);
  ASSERT_TRUE(s.ok()) << s.report();
  double first = -1.0, peak = 0.0;
  for (const auto& [time, value] : roll.samples) {
    if (first < 0.0 && value > 0.002) first = time;
    peak = std::max(peak, value);
  }
  ASSERT_GT(first, 0.0) << "the run never rolled past 2 mrad (peak " << peak << ")";
  std::printf("first |roll| > 2 mrad at %.4f s, peak %.4f rad\n", first, peak);
  const DerailmentEvent& e = monitor.car_derailments()[0];
  ASSERT_TRUE(e.derailed);
  EXPECT_EQ(e.criterion, DerailmentCriterion::overturning);
  EXPECT_EQ(e.time, first);
  EXPECT_EQ(monitor.car_maxima()[0].body_roll, peak);
  EXPECT_GT(monitor.car_maxima()[0].wheelset_roll, 0.0);
}

TEST(DerailmentMonitorOptions, NewOptionsAreValidated) {
  DerailmentMonitorOptions o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.overturning_time = 0.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("overturning_time"), std::string::npos);
  o = {};
  o.unloaded_load = -1.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("unloaded_load"), std::string::npos);
}

}  // namespace
}  // namespace railquake
