// Options validate themselves and say which option, which value and which rule; a run
// with invalid options ends with TerminationReason::invalid_options, nothing computed.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "railquake/elements/point_mass.h"
#include "railquake/elements/spring_damper.h"
#include "railquake/integrators/ida.h"
#include "railquake/integrators/newmark.h"
#include "railquake/integrators/static_equilibrium.h"
#include "test_support.h"

namespace railquake {
namespace {

TEST(Options, IdaRejectsEachBadValueByName) {
  std::string why;
  EXPECT_TRUE(IdaOptions{}.IsValid(&why)) << why;
  auto bad = [&](auto mutate, const std::string& expected) {
    IdaOptions o;
    mutate(o);
    EXPECT_FALSE(o.IsValid(&why));
    EXPECT_EQ(why, expected);
  };
  bad([](IdaOptions& o) { o.rtol = 0.0; }, "rtol (0.000000) must be in (0, 1)");
  bad([](IdaOptions& o) { o.max_order = 6; }, "max_order (6) must be in 1..5");
  bad([](IdaOptions& o) { o.t_end = -1.0; }, "t_end (-1.000000) must be > t_start (0.000000)");
  bad([](IdaOptions& o) { o.max_step = -1.0; }, "max_step (-1.000000) must be >= 0 (0 = no limit)");
  bad([](IdaOptions& o) { o.output_interval = 0.0; }, "output_interval (0.000000) must be > 0");
}

TEST(Options, NewmarkRejectsEachBadValueByName) {
  std::string why;
  EXPECT_TRUE(NewmarkOptions{}.IsValid(&why)) << why;
  NewmarkOptions o;
  o.hht_alpha = 0.1;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "hht_alpha (0.100000) must be in [-1/3, 0] (Hughes' sign convention)");
  o = NewmarkOptions{};
  o.gamma = 0.4;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "gamma (0.400000) must be in [1/2, 1]");
  o = NewmarkOptions{};
  o.step = 0.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "step (0.000000) must be > 0");
  // HHT defaults: beta = (1 - alpha)^2 / 4, gamma = 1/2 - alpha.
  o = NewmarkOptions{};
  o.hht_alpha = -0.1;
  EXPECT_DOUBLE_EQ(o.beta_value(), 0.3025);
  EXPECT_DOUBLE_EQ(o.gamma_value(), 0.6);
}

TEST(Options, InvalidOptionsEndTheRunBeforeAnyWork) {
  System s;
  const DofId x = s.add_dof("x", 0.1);
  s.add<PointMass>(x, 1.0);
  s.add<SpringDamper>(EndPoint::at(x), EndPoint::fixed(), 1.0, 0.0);
  Assembler a(s);
  testing::State st(a);
  IdaOptions o;
  o.max_order = 0;
  const RunSummary sum = IdaIntegrator(o).run(a, st.y, st.yp);
  EXPECT_EQ(sum.reason, TerminationReason::invalid_options);
  EXPECT_EQ(sum.steps, 0);
  EXPECT_EQ(sum.residual_evaluations, 0);
  EXPECT_EQ(st.y[a.q_index(x)], 0.1);
}

}  // namespace
}  // namespace railquake

namespace railquake {
namespace {

TEST(TimeFunction, RampedHarmonicRateIsTheDerivative) {
  // Central differences of value() against rate() at points in the ramps and the hold:
  // h = 1e-6 s gives truncation ~ h^2 f''' ~ 1e-9 of the amplitude.
  const auto f = make_ramped_harmonic(0.05, 1.5, 8.0, 2.0);
  for (double t : {0.1, 0.7, 1.4, 2.0, 3.3, 4.6, 5.2}) {
    const double h = 1e-6;
    EXPECT_NEAR(f->rate(t), (f->value(t + h) - f->value(t - h)) / (2 * h), 1e-7) << t;
  }
  EXPECT_EQ(f->value(-1.0), 0.0);
  EXPECT_EQ(f->value(6.0), 0.0);                        // after 8 cycles of 1.5 Hz = 5.33 s
  EXPECT_NEAR(f->value(2.5), 0.05 * std::sin(2 * std::numbers::pi * 1.5 * 2.5), 1e-15);  // hold
  EXPECT_THROW(make_ramped_harmonic(0.05, 1.5, 4.0, 2.0), std::invalid_argument);
}

}  // namespace
}  // namespace railquake
