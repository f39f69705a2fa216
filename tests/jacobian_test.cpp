// Every component type's analytic Jacobian against central finite differences, in each of
// its regimes. Tolerance 1e-6 on the row-scaled error: central differences with step
// h = 1e-6 |x| (floor 1e-8) have truncation error O(h^2 f''') and round-off O(eps |F| / h),
// both below 1e-7 relative for these smooth-within-regime laws; a wrong entry or sign shows
// at O(1).
#include <gtest/gtest.h>

#include <random>

#include "railquake/contact/hertz_spring.h"
#include "railquake/elements/external_force.h"
#include "railquake/elements/gap_spring.h"
#include "railquake/elements/point_mass.h"
#include "railquake/elements/spring_damper.h"
#include "railquake/system/jacobian_check.h"
#include "railquake/track/beam_line.h"
#include "railquake/track/moving_load.h"
#include "test_support.h"

namespace railquake {
namespace {

using testing::random_vector;

void expect_ok(const Component& c, const Eigen::VectorXd& y, const Eigen::VectorXd& yp,
               double t = 0.3, double cj = 250.0) {
  const auto r = check_component_jacobian(c, t, y, yp, cj);
  EXPECT_TRUE(r.ok) << c.type_name() << ": " << r.report();
}

TEST(Jacobian, PointMass) {
  System s;
  s.add_dof("x");
  PointMass m(0, 12.5, 9.80665);
  expect_ok(m, random_vector(2, 0.1, 1), random_vector(2, 1.0, 2));
}

TEST(Jacobian, SpringDamperBetweenDofsAndToMovingGround) {
  SpringDamper between(EndPoint::at(0), EndPoint::at(1), 3.0e5, 1.2e3, 0.01);
  expect_ok(between, random_vector(4, 0.01, 3), random_vector(4, 0.1, 4));
  SpringDamper to_ground(EndPoint::at(0), EndPoint::moving(make_harmonic(0.02, 1.5)), 3.0e5, 1.2e3);
  expect_ok(to_ground, random_vector(2, 0.01, 5), random_vector(2, 0.1, 6));
}

TEST(Jacobian, GapSpringInEveryRegime) {
  GapSpring g(EndPoint::at(0), EndPoint::at(1), 0.02, 1.0e3, 5.0e6, GapSide::both, 2.0e3);
  Eigen::VectorXd yp = random_vector(4, 0.1, 7);
  for (double d : {0.0, 0.015, 0.03, -0.03, -0.015}) {  // free, free, +contact, -contact
    Eigen::VectorXd y(4);
    y << d + 0.001, 0.001, 0.2, -0.1;
    expect_ok(g, y, yp);
  }
}

TEST(Jacobian, HertzSpringInContactAndLiftedOff) {
  HertzSpring h(EndPoint::at(0), EndPoint::at(1), 4.42e-8, 0.0);
  Eigen::VectorXd yp = Eigen::VectorXd::Zero(4);
  Eigen::VectorXd y(4);
  y << -1e-4, 0.0, 0.0, 0.0;  // compressed 0.1 mm
  expect_ok(h, y, yp);
  y << 1e-4, 0.0, 0.0, 0.0;   // lifted off
  expect_ok(h, y, yp);
}

TEST(Jacobian, ExternalForceHasNoStateDependence) {
  ExternalForce f(0, make_harmonic(100.0, 2.0));
  expect_ok(f, random_vector(2, 1.0, 8), random_vector(2, 1.0, 9));
}

TEST(Jacobian, BeamElementFreeAndWithHeldDofs) {
  BeamSection sec{6.4e6, 60.8, 0.5, 1e-4};
  BeamElement free({0, 1, 2, 3}, 0.625, sec);
  expect_ok(free, random_vector(8, 1e-3, 10), random_vector(8, 1e-2, 11));
  BeamElement pinned({-1, 0, 1, 2}, 0.625, sec);
  expect_ok(pinned, random_vector(6, 1e-3, 12), random_vector(6, 1e-2, 13));
}

TEST(Jacobian, MovingSpringAtSeveralPositions) {
  System s;
  BeamLine line(s, "rail", 0.0, 0.625, 8, BeamSection{6.4e6, 60.8}, {{0, 8}, {}});
  const DofId rider = s.add_dof("wheel");
  for (double t : {0.001, 0.013, 0.031}) {
    MovingSpring m(line, MovingLoadPath{0.3, 75.0, 3}, rider, 1.3e9, 1.0e4);
    m.reset_to_time(t);
    const int n = m.num_cols();
    expect_ok(m, random_vector(n, 1e-3, 14), random_vector(n, 1e-2, 15), t, 1e3);
  }
}

TEST(Jacobian, CheckerFlagsAWrongJacobian) {
  // A component whose Jacobian has the wrong sign must be caught (the check can fail).
  class Wrong final : public Component {
   public:
    Wrong() : Component({0}, 0) {}
    std::string_view type_name() const override { return "wrong"; }
   protected:
    EvalStatus DoResidual(const LocalState& s, LocalVector r) const override {
      r[0] = 5.0 * s.q[0] * s.q[0];
      return EvalStatus::ok;
    }
    EvalStatus DoJacobian(const LocalState& s, double, LocalMatrix J) const override {
      J(0, 0) = -10.0 * s.q[0];
      return EvalStatus::ok;
    }
  } wrong;
  Eigen::VectorXd y(2), yp = Eigen::VectorXd::Zero(2);
  y << 0.7, 0.0;
  EXPECT_FALSE(check_component_jacobian(wrong, 0.0, y, yp, 1.0).ok);
}

TEST(Jacobian, WholeAssembledSystem) {
  System s;
  BeamLine line(s, "rail", 0.0, 0.625, 6, BeamSection{6.4e6, 60.8, 0.0, 1e-4}, {{0, 6}, {}});
  const DofId wheel = s.add_dof("wheel", -1e-4);
  const DofId body = s.add_dof("body");
  s.add<PointMass>(wheel, 1000.0, 9.80665);
  s.add<PointMass>(body, 8000.0, 9.80665);
  s.add<SpringDamper>(EndPoint::at(body), EndPoint::at(wheel), 1.2e6, 4.0e4);
  s.add<GapSpring>(EndPoint::at(body), EndPoint::at(wheel), 0.01, 0.0, 1e8);
  s.add<MovingSpring>(line, MovingLoadPath{0.5, 20.0, 3}, wheel, 1.3e9, 0.0);
  Assembler a(s);
  const int n = static_cast<int>(a.size());
  const auto r = check_system_jacobian(a, 0.01, random_vector(n, 1e-3, 16),
                                       random_vector(n, 1e-2, 17), 500.0);
  EXPECT_TRUE(r.ok) << r.report();
}

}  // namespace
}  // namespace railquake
