// The solver boundary (issue 16): a NaN or an infinity in the residual, and an exception
// thrown by a component, end a run with solver_failure and a message under every
// integrator (IDA, Newmark, KINSOL). Never "completed" with NaN in the state, never an
// exception unwinding through SUNDIALS' C frames.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include "railquake/elements/external_force.h"
#include "railquake/elements/point_mass.h"
#include "railquake/elements/spring_damper.h"
#include "railquake/integrators/ida.h"
#include "railquake/integrators/newmark.h"
#include "railquake/integrators/static_equilibrium.h"
#include "test_support.h"

namespace railquake {
namespace {

// A force that is 1 N until t_bad, then NaN: a component whose law breaks down mid-run.
class NanAfter final : public TimeFunction {
 public:
  explicit NanAfter(double t_bad) : t_bad_(t_bad) {}
  double value(double t) const override {
    return t < t_bad_ ? 1.0 : std::numeric_limits<double>::quiet_NaN();
  }
  double rate(double) const override { return 0.0; }
  std::string describe() const override { return "nan after t_bad"; }

 private:
  double t_bad_;
};

// A spring whose residual or Jacobian throws once t passes t_bad (a programming error in a
// component, or a std::bad_alloc): the integrators must report it, not terminate.
class ThrowingSpring final : public Component {
 public:
  ThrowingSpring(DofId d, double t_bad, bool in_jacobian)
      : Component({d}, 0), t_bad_(t_bad), in_jacobian_(in_jacobian) {}
  std::string_view type_name() const override { return "throwing_spring"; }

 protected:
  EvalStatus DoResidual(const LocalState& s, LocalVector r) const override {
    if (!in_jacobian_ && s.t >= t_bad_) throw std::runtime_error("spring broke at t_bad");
    r[0] = 1000.0 * s.q[0];
    return EvalStatus::ok;
  }
  EvalStatus DoJacobian(const LocalState& s, double, LocalMatrix J) const override {
    if (in_jacobian_ && s.t >= t_bad_) throw std::runtime_error("Jacobian broke at t_bad");
    J(0, 0) = 1000.0;
    return EvalStatus::ok;
  }

 private:
  double t_bad_;
  bool in_jacobian_;
};

// The probe of issue 16: displacement 1e200 on a 1e200 N/m spring, whose force overflows.
System overflowing() {
  System s;
  const DofId d = s.add_dof("x", 1e200, 0.0);
  s.add<PointMass>(d, 1.0);
  s.add<SpringDamper>(EndPoint::at(d), EndPoint::fixed(), 1e200, 0.0);
  return s;
}

System nan_mid_run(double t_bad) {
  System s;
  const DofId d = s.add_dof("x", 0.0, 0.0);
  s.add<PointMass>(d, 1.0);
  s.add<SpringDamper>(EndPoint::at(d), EndPoint::fixed(), 100.0, 1.0);
  s.add<ExternalForce>(d, std::make_shared<NanAfter>(t_bad));
  return s;
}

System throwing(double t_bad, bool in_jacobian) {
  System s;
  const DofId d = s.add_dof("x", 1e-3, 0.0);
  s.add<PointMass>(d, 1.0);
  s.add<ThrowingSpring>(d, t_bad, in_jacobian);
  return s;
}

NewmarkOptions newmark(double t_end) {
  NewmarkOptions o;
  o.t_end = t_end;
  o.step = 1e-3;
  o.output_interval = 1e-3;
  o.max_halvings = 4;
  return o;
}

IdaOptions ida(double t_end) {
  IdaOptions o;
  o.t_end = t_end;
  o.output_interval = 1e-3;
  return o;
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

TEST(SolverBoundary, NewmarkReportsAnOverflowingResidualAsAFailure) {
  System s = overflowing();
  Assembler a(s);
  testing::State st(a);
  const RunSummary sum = NewmarkIntegrator(newmark(0.01)).run(a, st.y, st.yp);
  EXPECT_EQ(sum.reason, TerminationReason::solver_failure) << sum.report();
  EXPECT_TRUE(contains(sum.message, "not finite")) << sum.message;
}

TEST(SolverBoundary, NewmarkReportsANonFiniteInitialState) {
  System s = nan_mid_run(1.0);
  Assembler a(s);
  testing::State st(a);
  st.y[0] = std::numeric_limits<double>::infinity();
  const RunSummary sum = NewmarkIntegrator(newmark(0.01)).run(a, st.y, st.yp);
  EXPECT_EQ(sum.reason, TerminationReason::solver_failure) << sum.report();
  EXPECT_TRUE(contains(sum.message, "initial state is not finite")) << sum.message;
}

TEST(SolverBoundary, NewmarkStopsWhereTheResidualTurnsNaN) {
  // Steps of 1 ms; the force turns NaN at 5.5 ms: the step from 5 ms must fail (after its
  // halvings, which cannot help) and the run end there, with the last finite state.
  System s = nan_mid_run(5.5e-3);
  Assembler a(s);
  testing::State st(a);
  const RunSummary sum = NewmarkIntegrator(newmark(0.02)).run(a, st.y, st.yp);
  ASSERT_EQ(sum.reason, TerminationReason::solver_failure) << sum.report();
  EXPECT_TRUE(contains(sum.message, "not finite")) << sum.message;
  // Halvings down to 1/16 ms take it to within 1/16 ms of 5.5 ms, never past it.
  EXPECT_LE(sum.t_final, 5.5e-3);
  EXPECT_GE(sum.t_final, 5.0e-3);
  for (double v : st.y) EXPECT_TRUE(std::isfinite(v));
}

TEST(SolverBoundary, IdaStopsWhereTheResidualTurnsNaN) {
  System s = nan_mid_run(5.5e-3);
  Assembler a(s);
  testing::State st(a);
  const RunSummary sum = IdaIntegrator(ida(0.02)).run(a, st.y, st.yp);
  EXPECT_EQ(sum.reason, TerminationReason::solver_failure) << sum.report();
  EXPECT_LE(sum.t_final, 5.5e-3);
  for (double v : st.y) EXPECT_TRUE(std::isfinite(v));
}

TEST(SolverBoundary, IdaKeepsTheMessageOfAnExceptionInTheResidual) {
  System s = throwing(2e-3, false);
  Assembler a(s);
  testing::State st(a);
  const RunSummary sum = IdaIntegrator(ida(0.01)).run(a, st.y, st.yp);
  EXPECT_EQ(sum.reason, TerminationReason::solver_failure) << sum.report();
  EXPECT_TRUE(contains(sum.message, "spring broke at t_bad")) << sum.message;
  EXPECT_TRUE(contains(sum.message, "exception in the residual")) << sum.message;
  EXPECT_LT(sum.t_final, 2e-3);
}

TEST(SolverBoundary, IdaKeepsTheMessageOfAnExceptionInTheJacobian) {
  System s = throwing(2e-3, true);
  Assembler a(s);
  testing::State st(a);
  const RunSummary sum = IdaIntegrator(ida(0.01)).run(a, st.y, st.yp);
  EXPECT_EQ(sum.reason, TerminationReason::solver_failure) << sum.report();
  EXPECT_TRUE(contains(sum.message, "Jacobian broke at t_bad")) << sum.message;
}

TEST(SolverBoundary, KinsolKeepsTheMessageOfAnExceptionInTheResidual) {
  System s = throwing(0.0, false);  // throws at every call
  Assembler a(s);
  testing::State st(a);
  const RunSummary sum = solve_static_equilibrium(a, StaticOptions{}, st.y, st.yp);
  EXPECT_EQ(sum.reason, TerminationReason::solver_failure) << sum.report();
  EXPECT_TRUE(contains(sum.message, "spring broke at t_bad")) << sum.message;
}

TEST(SolverBoundary, KinsolKeepsTheMessageOfAnExceptionInTheJacobian) {
  System s = throwing(0.0, true);
  Assembler a(s);
  testing::State st(a);
  const RunSummary sum = solve_static_equilibrium(a, StaticOptions{}, st.y, st.yp);
  EXPECT_EQ(sum.reason, TerminationReason::solver_failure) << sum.report();
  EXPECT_TRUE(contains(sum.message, "Jacobian broke at t_bad")) << sum.message;
}

}  // namespace
}  // namespace railquake
