// A mass hitting a gap spring (a stopper): with no free stiffness and no gravity, contact
// lasts half a period of the contact oscillator, pi sqrt(m / k), and the mass rebounds
// with the speed it came in with (elastic, undamped). Run by IDA with and without event
// location, and by Newmark.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "railquake/elements/gap_spring.h"
#include "railquake/elements/point_mass.h"
#include "railquake/integrators/ida.h"
#include "railquake/integrators/newmark.h"
#include "test_support.h"

namespace railquake {
namespace {

constexpr double kMass = 1.0, kStiffness = 1.0e4, kGap = 0.01, kSpeed = 1.0;

struct Impact {
  double contact_start = NAN, contact_end = NAN, rebound_speed = NAN;
  RunSummary summary;
};

// Contact times from the fine output grid, by linear interpolation of d + gap = 0.
class ContactWatch final : public Observer {
 public:
  bool on_output(double t, std::span<const double> y, std::span<const double>) override {
    const double g = y[0] + kGap;  // < 0 in contact
    if (have_ && g_prev_ >= 0.0 && g < 0.0) start = t_prev_ + (t - t_prev_) * g_prev_ / (g_prev_ - g);
    if (have_ && g_prev_ < 0.0 && g >= 0.0) end = t_prev_ + (t - t_prev_) * g_prev_ / (g_prev_ - g);
    t_prev_ = t;
    g_prev_ = g;
    have_ = true;
    last_velocity = y[1];
    return true;
  }
  double start = NAN, end = NAN, last_velocity = NAN;

 private:
  bool have_ = false;
  double t_prev_ = 0.0, g_prev_ = 0.0;
};

template <class Integrator, class Options>
Impact run(const Options& o) {
  System s;
  const DofId x = s.add_dof("x", 0.0, -kSpeed);
  s.add<PointMass>(x, kMass);
  s.add<GapSpring>(EndPoint::at(x), EndPoint::fixed(), kGap, 0.0, kStiffness, GapSide::negative);
  Assembler a(s);
  testing::State st(a);
  ContactWatch w;
  Impact r;
  r.summary = Integrator(o).run(a, st.y, st.yp, &w);
  r.contact_start = w.start;
  r.contact_end = w.end;
  r.rebound_speed = w.last_velocity;
  return r;
}

const double kDuration = std::numbers::pi * std::sqrt(kMass / kStiffness);  // 31.4 ms

IdaOptions ida_options(bool events) {
  IdaOptions o;
  o.t_end = 0.08;
  o.output_interval = 1e-6;  // contact times interpolated on a 1 us grid
  o.rtol = 1e-9;
  o.atol = 1e-12;
  o.event_location = events;
  o.max_order = 5;  // one smooth mode between events: full order, full error test
  o.error_test = ErrorTestScope::all;
  return o;
}

TEST(Impact, IdaWithEventLocation) {
  const Impact r = run<IdaIntegrator>(ida_options(true));
  ASSERT_TRUE(r.summary.ok()) << r.summary.report();
  EXPECT_EQ(r.summary.root_stops, 2) << r.summary.report();  // closing and opening
  // Measured: duration off by 1e-10 s, rebound speed by 9e-9 (rtol 1e-9). Bounds 10x above:
  // the 1 us output grid is interpolated linearly, exact for the straight free flight.
  EXPECT_NEAR(r.contact_start, kGap / kSpeed, 1e-8);
  EXPECT_NEAR(r.contact_end - r.contact_start, kDuration, 1e-8);
  EXPECT_NEAR(r.rebound_speed, kSpeed, 1e-7);
}

TEST(Impact, IdaWithoutEventLocationStepsThroughTheKink) {
  const Impact r = run<IdaIntegrator>(ida_options(false));
  ASSERT_TRUE(r.summary.ok()) << r.summary.report();
  EXPECT_EQ(r.summary.root_stops, 0);
  // The error test alone resolves the kink at rtol 1e-9 too, at the price of rejected
  // steps (next test). Measured 1e-10 s and 5e-9; bounds 1e-7 s and 1e-6.
  EXPECT_NEAR(r.contact_end - r.contact_start, kDuration, 1e-7);
  EXPECT_NEAR(r.rebound_speed, kSpeed, 1e-6);
}

TEST(Impact, EventLocationSavesWork) {
  const Impact with = run<IdaIntegrator>(ida_options(true));
  const Impact without = run<IdaIntegrator>(ida_options(false));
  ASSERT_TRUE(with.summary.ok() && without.summary.ok());
  EXPECT_LT(with.summary.error_test_failures + with.summary.nonlinear_failures,
            without.summary.error_test_failures + without.summary.nonlinear_failures)
      << "with events:\n" << with.summary.report() << "without:\n" << without.summary.report();
}

TEST(Impact, NewmarkFixedStep) {
  NewmarkOptions o;
  o.t_end = 0.08;
  o.step = 1e-5;
  o.output_interval = 1e-5;
  o.force_tolerance = 1e-8;
  const Impact r = run<NewmarkIntegrator>(o);
  ASSERT_TRUE(r.summary.ok()) << r.summary.report();
  // h = 1e-5 s is 1/3000 of the contact period: measured duration error 2.7e-9 s and
  // rebound speed error 1.2e-7 (the energy error of the two kink-crossing steps).
  // Bounds 1e-7 s and 1e-6.
  EXPECT_NEAR(r.contact_end - r.contact_start, kDuration, 1e-7);
  EXPECT_NEAR(r.rebound_speed, kSpeed, 1e-6);
}

}  // namespace
}  // namespace railquake
