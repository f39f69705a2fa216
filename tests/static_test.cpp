// KINSOL static equilibrium: a beam on two pins with a sprung mass and a point load against
// the closed form of the simply supported beam, and a mass
// resting on a Hertz spring under gravity against the closed form d = G (m g)^(2/3).
#include <gtest/gtest.h>

#include <cmath>

#include "railquake/contact/hertz_spring.h"
#include "railquake/elements/external_force.h"
#include "railquake/elements/point_mass.h"
#include "railquake/elements/spring_damper.h"
#include "railquake/integrators/static_equilibrium.h"
#include "railquake/track/beam_line.h"
#include "test_support.h"

namespace railquake {
namespace {

TEST(Static, LinearSystemEqualsKInverseF) {
  for (LinearSolverKind kind : {LinearSolverKind::klu, LinearSolverKind::dense}) {
    System s;
    BeamLine beam(s, "b", 0.0, 0.5, 10, BeamSection{1e6, 50.0}, {{0, 10}, {}});
    const DofId m = s.add_dof("m");
    s.add<PointMass>(m, 100.0, 9.81);
    s.add<SpringDamper>(EndPoint::at(m), EndPoint::at(beam.deflection_dof(4)), 2e5, 0.0);
    s.add<ExternalForce>(beam.deflection_dof(7), make_constant(-3e3));
    Assembler a(s);
    testing::State st(a);
    StaticOptions o;
    o.linear_solver = kind;
    // Round-off of the residual is about eps * max|K_ij q_j| ~ 1e-16 * 1e5 N; 1e-7 N on
    // 3 kN loads is 1e-11 relative and well above it.
    o.function_tolerance = 1e-7;
    const RunSummary sum = solve_static_equilibrium(a, o, st.y, st.yp);
    ASSERT_EQ(sum.reason, TerminationReason::completed) << sum.report();

    // Independent: the closed form of a simply supported Euler-Bernoulli beam (L = 5 m,
    // EI = 1e6 N m2) under point loads, which cubic Hermite elements reproduce exactly at
    // the nodes. In equilibrium the spring passes the mass's whole weight to node 4
    // (x = 2 m): loads m g = 981 N there and 3 kN at node 7 (x = 3.5 m). Downward deflection
    // under a downward P at a (b = L - a): P b x (L^2 - b^2 - x^2) / (6 L EI) for x <= a,
    // P a (L - x)(2 L x - x^2 - a^2) / (6 L EI) beyond. The mass sits m g / k below node 4.
    const double L = 5.0, EI = 1e6, mg = 100.0 * 9.81;
    auto down = [&](double P, double at, double x) {
      const double b = L - at;
      return x <= at ? P * b * x * (L * L - b * b - x * x) / (6.0 * L * EI)
                     : P * at * (L - x) * (2.0 * L * x - x * x - at * at) / (6.0 * L * EI);
    };
    auto w = [&](double x) { return -(down(mg, 2.0, x) + down(3e3, 3.5, x)); };
    double scale = 0.0;
    for (int i = 1; i < 10; ++i) scale = std::max(scale, std::abs(w(0.5 * i)));
    ASSERT_GT(scale, 1e-4);  // millimetres: the check is not on zeros
    // Newton on a linear problem: exact to the linear solve's round-off; cond(K) ~ 1e6,
    // so 1e-9 relative.
    for (int i = 1; i < 10; ++i)
      EXPECT_NEAR(st.y[a.q_index(beam.deflection_dof(i))], w(0.5 * i), 1e-9 * scale) << "node " << i;
    EXPECT_NEAR(st.y[a.q_index(m)], w(2.0) - mg / 2e5, 1e-9 * scale);
    EXPECT_LE(sum.nonlinear_iterations, 3);
  }
}

TEST(Static, HertzPreloadMatchesClosedForm) {
  const double G = 4.42e-8, mass = 5750.0, g = 9.80665;  // one wheel's share of a car
  System s;
  const DofId w = s.add_dof("wheel", -1e-6);  // start slightly in contact: H'(0) = 0
  s.add<PointMass>(w, mass, g);
  s.add<HertzSpring>(EndPoint::at(w), EndPoint::fixed(), G);
  Assembler a(s);
  testing::State st(a);
  StaticOptions o;
  o.function_tolerance = 1e-9;  // N, on a 56 kN load
  const RunSummary sum = solve_static_equilibrium(a, o, st.y, st.yp);
  ASSERT_EQ(sum.reason, TerminationReason::completed) << sum.report();
  const double expected = G * std::pow(mass * g, 2.0 / 3.0);  // 0.0647 mm
  // Force residual 1e-9 N with tangent stiffness 1.3e9 N/m: displacement error < 1e-15 m;
  // bound 1e-10 relative.
  EXPECT_NEAR(-st.y[a.q_index(w)], expected, 1e-10 * expected);
}

TEST(Static, ReportsFailureOnASingularSystem) {
  System s;
  const DofId x = s.add_dof("free");
  s.add<PointMass>(x, 1.0, 9.81);  // nothing holds it: no equilibrium
  Assembler a(s);
  testing::State st(a);
  const RunSummary sum = solve_static_equilibrium(a, StaticOptions{}, st.y, st.yp);
  EXPECT_EQ(sum.reason, TerminationReason::solver_failure);
  EXPECT_FALSE(sum.message.empty());
}

}  // namespace
}  // namespace railquake
