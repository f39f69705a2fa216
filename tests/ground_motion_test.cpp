// GroundMotion's integrals and time functions against closed forms: for a piecewise-linear
// acceleration the velocity (quadratic) and displacement (cubic) are exact, so a linear or
// constant record integrates to its polynomial to round-off.
#include <gtest/gtest.h>

#include <cmath>

#include "railquake/seismic/ground_motion.h"
#include "railquake/seismic/time_function.h"

namespace railquake {
namespace {

GroundMotion linear_record(double a0, double slope, double dt, std::size_t n) {
  GroundMotion g;
  g.name = "linear";
  g.dt = dt;
  for (std::size_t i = 0; i < n; ++i) g.acceleration.push_back(a0 + slope * dt * static_cast<double>(i));
  return g;
}

// a = a0 + s t -> v = a0 t + s t^2 / 2, u = a0 t^2 / 2 + s t^3 / 6 (from rest). The recurrence
// is exact for this input; what remains is round-off of ~n additions (1e-13 relative).
TEST(GroundMotion, IntegralsAreExactForALinearAcceleration) {
  const double a0 = 0.7, s = -0.3, dt = 0.01;
  const GroundMotion g = linear_record(a0, s, dt, 1001);
  const MotionIntegrals in = integrate(g);
  for (std::size_t i = 0; i < g.size(); i += 50) {
    const double t = g.time(i);
    EXPECT_NEAR(in.velocity[i], a0 * t + s * t * t / 2, 1e-13);
    EXPECT_NEAR(in.displacement[i], a0 * t * t / 2 + s * t * t * t / 6, 1e-13);
  }
}

// Between samples the time functions follow the same polynomials, and rate() is the exact
// derivative of value() (checked by a central difference, error h^2 u''' / 6 ~ 1e-12 here).
TEST(GroundMotion, TimeFunctionsAreTheExactPolynomialsBetweenSamples) {
  GroundMotion g;
  g.name = "zigzag";
  g.dt = 0.02;
  g.acceleration = {0.0, 1.0, -0.5, 2.0, 0.25, -1.0, 0.0};
  const auto a = make_motion_function(g, MotionQuantity::acceleration);
  const auto v = make_motion_function(g, MotionQuantity::velocity);
  const auto u = make_motion_function(g, MotionQuantity::displacement, 2.0);
  const MotionIntegrals in = integrate(g);
  for (std::size_t i = 0; i < g.size(); ++i) {
    EXPECT_NEAR(a->value(g.time(i)), g.acceleration[i], 1e-15);
    EXPECT_NEAR(v->value(g.time(i)), in.velocity[i], 1e-15);
    EXPECT_NEAR(u->value(g.time(i)), 2.0 * in.displacement[i], 1e-15);
  }
  const double h = 1e-6;
  for (double t = 0.003; t < g.duration(); t += 0.0071) {
    EXPECT_NEAR(u->rate(t), (u->value(t + h) - u->value(t - h)) / (2 * h), 1e-8) << t;
    EXPECT_NEAR(v->rate(t), (v->value(t + h) - v->value(t - h)) / (2 * h), 1e-8) << t;
    EXPECT_NEAR(a->value(t), v->rate(t), 1e-14);
    EXPECT_NEAR(2.0 * v->value(t), u->rate(t), 1e-14);
  }
  // Midpoint of the second interval: a linear, v by the trapezoid of the half interval.
  const double tm = 0.03;
  EXPECT_NEAR(a->value(tm), 0.25, 1e-15);
  EXPECT_NEAR(v->value(tm), in.velocity[1] + 0.01 * (1.0 + 0.25) / 2, 1e-15);
}

TEST(GroundMotion, BeforeTheStartAndAfterTheEnd) {
  const GroundMotion g = linear_record(1.0, 0.0, 0.1, 11);  // 1 m/s^2 for 1 s
  const auto a = make_motion_function(g, MotionQuantity::acceleration);
  const auto v = make_motion_function(g, MotionQuantity::velocity);
  const auto u = make_motion_function(g, MotionQuantity::displacement);
  EXPECT_EQ(a->value(-1.0), 0.0);
  EXPECT_EQ(u->value(-1.0), 0.0);
  EXPECT_EQ(a->value(2.0), 0.0);
  EXPECT_NEAR(v->value(3.0), 1.0, 1e-14);          // holds its end velocity
  EXPECT_NEAR(u->value(3.0), 0.5 + 2.0, 1e-13);    // and drifts with it
  EXPECT_NEAR(u->rate(3.0), 1.0, 1e-14);
}

TEST(GroundMotion, CheckRefusesBadMotions) {
  GroundMotion g;
  g.name = "bad";
  g.dt = 0.0;
  g.acceleration = {0.0, 1.0};
  EXPECT_THROW(g.check(), std::invalid_argument);
  g.dt = 0.01;
  g.acceleration = {0.0};
  EXPECT_THROW(g.check(), std::invalid_argument);
  g.acceleration = {0.0, std::nan("")};
  EXPECT_THROW(integrate(g), std::invalid_argument);
  g.acceleration = {0.0, 1.0};
  EXPECT_NO_THROW(g.check());
  EXPECT_EQ(g.duration(), 0.01);
}

}  // namespace
}  // namespace railquake
