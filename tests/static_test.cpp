// KINSOL static equilibrium: a linear system against K^-1 f (Eigen dense LU), and a mass
// resting on a Hertz spring under gravity against the closed form d = G (m g)^(2/3).
#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Dense>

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

    // Independent: K and f from the element matrices by hand, dense solve.
    const int n = s.num_dofs();
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n, n);
    Eigen::VectorXd f = Eigen::VectorXd::Zero(n);
    const Eigen::Matrix4d Ke = BeamElement::stiffness_matrix(0.5, 1e6);
    for (int e = 0; e < 10; ++e) {
      const auto d = beam.element_dofs(e);
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
          if (d[i] >= 0 && d[j] >= 0) K(d[i], d[j]) += Ke(i, j);
    }
    const DofId w4 = beam.deflection_dof(4);
    K(m, m) += 2e5; K(w4, w4) += 2e5; K(m, w4) -= 2e5; K(w4, m) -= 2e5;
    f[m] = -100.0 * 9.81;
    f[beam.deflection_dof(7)] = -3e3;
    const Eigen::VectorXd q = K.fullPivLu().solve(f);
    // Newton on a linear problem: exact to the linear solve's round-off; cond(K) ~ 1e6,
    // so 1e-9 relative.
    for (int i = 0; i < n; ++i) EXPECT_NEAR(st.y[a.q_index(i)], q[i], 1e-9 * q.cwiseAbs().maxCoeff());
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
