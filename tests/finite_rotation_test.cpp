// Finite rotations of the vehicle's bodies (elements/body.h, rigid_body.h, connector.h),
// each against something independent:
// - the Bryant rotation against Eigen's AngleAxis product Rx Ry Rz;
// - the point's Jacobian and Hessian against central differences of its displacement;
// - the body-frame angular velocity K q' against R^T dR/dt by differences;
// - the rigid body's rotation rows against Lagrange's equations d/dt dT/dq' - dT/dq
//   evaluated by nested differences of the kinetic energy T = 1/2 w.Iw + w.h;
// - the connector's generalised forces at a rotated state against the moments of its end
//   loads about the rotated lever arms, (R K)^T ((R r) x F);
// - finite-difference Jacobians of body and connector at large angles;
// - the small-rotation kinematics as the finite ones' first-order limit.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include <Eigen/Geometry>

#include "railquake/system/jacobian_check.h"
#include "railquake/elements/body.h"
#include "railquake/vehicle/connector.h"
#include "railquake/vehicle/connector_law.h"
#include "railquake/elements/rigid_body.h"

#include "test_support.h"

namespace railquake {
namespace {

using testing::local_state;

TEST(FiniteRotation, BryantRotationIsRxRyRz) {
  const double roll = 0.83, pitch = -0.21, yaw = 0.37;
  const Eigen::Matrix3d eigen = (Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()) *
                                 Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()))
                                    .toRotationMatrix();
  // Products of unit-size trigonometric values: round-off 1e-16; bound 1e-14.
  EXPECT_LT((bryant_rotation(roll, pitch, yaw) - eigen).norm(), 1e-14);
  // A quarter turn in roll takes +y to +z (positive roll lifts the left side).
  EXPECT_LT((bryant_rotation(M_PI / 2, 0, 0) * Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitZ()).norm(), 1e-15);
}

// The connector's projection (project_point_kinematics) is e . point_kinematics: the same
// rotation matrices of the body's cache, projected as e . (M r), where point_kinematics
// builds the vectors (u_cg + M r - r) and then the test projects them, so equal up to the
// order of the sums. On bodies with every axis, with some axes missing, with
// small rotations, for a ground point, with and without the Hessian, at many states (and
// with the body's rotation cache hit: the same state twice). Bound: products of unit matrix
// entries with |e| = 1 and |r| < 9 m summed in two orders differ by a few ulp of |r|
// ~ 1e-15 m; 1e-14 is a few times that, where the compared entries are of order |r|
// (a wrong matrix or a swapped axis is off by that order, not by round-off).
TEST(FiniteRotation, TheConnectorsProjectionIsThePointKinematics) {
  System s;
  const BodyDofs full = add_body_dofs(s, "full", "x y z roll pitch yaw");
  const BodyDofs some = add_body_dofs(s, "some", "y z roll yaw");
  const BodyDofs small = add_body_dofs(s, "small", "x y z roll pitch yaw", RotationKinematics::small);
  const BodyPoint points[] = {BodyPoint::on(full, Eigen::Vector3d(8.75, -1.23, -0.62)),
                              BodyPoint::on(some, Eigen::Vector3d(-1.25, 1.0, 0.43)),
                              BodyPoint::on(small, Eigen::Vector3d(2.0, 0.5, -1.1)),
                              BodyPoint::fixed()};
  const Eigen::Vector3d e = Eigen::Vector3d(0.3, -0.8, 0.52).normalized();
  constexpr double kBound = 1e-14;
  int compared = 0;
  for (int k = 0; k < 40; ++k) {
    const double x = 0.37 * k;
    const std::array<double, 6> q = {0.01 * std::sin(x), -0.02 * std::cos(x), 0.003 * x, 0.61 * std::sin(1.3 * x),
                                     -0.17 * std::cos(0.7 * x), 0.29 * std::sin(2.1 * x)};
    for (const BodyPoint& p : points) {
      for (int twice = 0; twice < 2; ++twice) {
        for (bool hessian : {false, true}) {
          const PointKinematics want = point_kinematics(p, q, hessian);
          PointProjection got;
          project_point_kinematics(p, q, e, hessian, got);
          ASSERT_NEAR(got.d, e.dot(want.displacement), kBound) << k;
          for (int a = 0; a < 6; ++a)
            if (p.body.has(a))
              ASSERT_NEAR(got.g[static_cast<std::size_t>(a)], e.dot(want.jacobian.col(a)), kBound) << k << " " << a;
          if (hessian)
            for (int a = 3; a < 6; ++a)
              for (int b = 3; b < 6; ++b)
                if (p.body.has(a) && p.body.has(b)) {
                  const auto h = static_cast<std::size_t>(3 * (a - 3) + (b - 3));
                  ASSERT_NEAR(got.h[h], e.dot(want.hessian[h]), kBound) << k << " " << a << b;
                }
          ++compared;
        }
      }
    }
  }
  EXPECT_EQ(compared, 40 * 4 * 2 * 2);
}

TEST(FiniteRotation, PointJacobianAndHessianAgainstDifferences) {
  System s;
  const BodyDofs b = add_body_dofs(s, "b", "x y z roll pitch yaw");
  const BodyPoint p = BodyPoint::on(b, Eigen::Vector3d(8.75, -1.23, -0.62));
  const std::array<double, 6> q = {0.01, -0.02, -0.39, 0.61, -0.17, 0.29};
  const PointKinematics k = point_kinematics(p, q);
  // Displacement against the rotation matrix itself.
  const Eigen::Vector3d u = Eigen::Vector3d(q[0], q[1], q[2]) + (bryant_rotation(q[3], q[4], q[5]) - Eigen::Matrix3d::Identity()) * p.offset;
  EXPECT_LT((k.displacement - u).norm(), 1e-14);
  // Central differences on |r| ~ 9 m. First derivatives, step 1e-5: truncation
  // h^2 |r| / 6 ~ 1.5e-10, round-off 1e-16 * 9 / 1e-5 ~ 1e-10; bound 1e-8. Second
  // derivatives (differences of the analytic first), step 1e-4: truncation ~ 1.5e-8,
  // round-off ~ 1e-11; bound 1e-6.
  for (int a = 0; a < 6; ++a) {
    std::array<double, 6> qp = q, qm = q;
    const double h = 1e-5;
    qp[a] += h;
    qm[a] -= h;
    const Eigen::Vector3d fd = (point_kinematics(p, qp).displacement - point_kinematics(p, qm).displacement) / (2 * h);
    EXPECT_LT((fd - k.jacobian.col(a)).norm(), 1e-8) << "axis " << a;
  }
  for (int a = 3; a < 6; ++a)
    for (int c = 3; c < 6; ++c) {
      std::array<double, 6> qp = q, qm = q;
      const double h = 1e-4;
      qp[c] += h;
      qm[c] -= h;
      const Eigen::Vector3d fd = (point_kinematics(p, qp).jacobian.col(a) - point_kinematics(p, qm).jacobian.col(a)) / (2 * h);
      EXPECT_LT((fd - k.hessian[static_cast<std::size_t>(3 * (a - 3) + (c - 3))]).norm(), 1e-6) << a << "," << c;
    }
}

TEST(FiniteRotation, BodyRateMatrixIsRTransposeRdot) {
  const double q[3] = {0.7, -0.3, 0.45}, w[3] = {0.9, -1.3, 0.4};
  const double h = 1e-6;
  auto R = [&](double t) { return bryant_rotation(q[0] + w[0] * t, q[1] + w[1] * t, q[2] + w[2] * t); };
  const Eigen::Matrix3d Rdot = (R(h) - R(-h)) / (2 * h);
  const Eigen::Matrix3d W = R(0).transpose() * Rdot;  // skew(omega_body)
  const Eigen::Vector3d omega_fd(W(2, 1), W(0, 2), W(1, 0));
  const Eigen::Vector3d omega = bryant_body_rate_matrix(q[0], q[1], q[2]) * Eigen::Vector3d(w[0], w[1], w[2]);
  // Central difference, step 1e-6 on unit rates: truncation 1e-12, round-off 1e-10; bound 1e-8.
  EXPECT_LT((omega - omega_fd).norm(), 1e-8);
  EXPECT_LT(std::abs(W(0, 1) + W(1, 0)) + std::abs(W(0, 2) + W(2, 0)) + std::abs(W(1, 2) + W(2, 1)), 1e-8);  // skew
}

// T = 1/2 w_b . I w_b + w_b . h e_y with w_b = K(q) q'.
double kinetic_energy(const Eigen::Vector3d& q, const Eigen::Vector3d& qd, const Eigen::Vector3d& inertia, double h) {
  const Eigen::Vector3d w = bryant_body_rate_matrix(q[0], q[1], q[2]) * qd;
  return 0.5 * w.dot(inertia.cwiseProduct(w)) + h * w[1];
}

TEST(FiniteRotation, RigidBodyRowsAreLagrangesEquations) {
  System s;
  const BodyDofs b = add_body_dofs(s, "b", "roll pitch yaw");
  RigidBodyProperties p;
  p.mass = 32e3;
  p.roll_inertia = 7e4;
  p.pitch_inertia = 1.5e6;
  p.yaw_inertia = 1.3e6;
  p.spin_inertia = 133;
  p.spin_rate = 174.0;
  const RigidBody body(b, p);
  const Eigen::Vector3d I(p.roll_inertia, p.pitch_inertia, p.yaw_inertia);
  const double hs = p.spin_inertia * p.spin_rate;
  const Eigen::Vector3d q(0.9, -0.25, 0.4), qd(0.8, -0.6, 1.1), qdd(-2.0, 1.5, 0.7);
  Eigen::VectorXd y(6), yp(6);
  y << q, qd;
  yp << qd, qdd;
  Eigen::VectorXd r(3);
  ASSERT_EQ(body.residual(local_state(body, 0.0, y, yp), r), EvalStatus::ok);
  // Lagrange: Q_j = d/dt dT/dqd_j - dT/dq_j along q(t) = q + qd t + qdd t^2 / 2, by central
  // differences (steps 1e-5 in qd, 1e-4 in t, 1e-6 in q).
  auto dT_dqd = [&](const Eigen::Vector3d& qq, const Eigen::Vector3d& vv, int j) {
    Eigen::Vector3d vp = vv, vm = vv;
    vp[j] += 1e-5;
    vm[j] -= 1e-5;
    return (kinetic_energy(qq, vp, I, hs) - kinetic_energy(qq, vm, I, hs)) / 2e-5;
  };
  const double dt = 1e-4;
  double scale = 0.0;
  Eigen::Vector3d lagrange;
  for (int j = 0; j < 3; ++j) {
    const double ddt = (dT_dqd(q + qd * dt + 0.5 * qdd * dt * dt, qd + qdd * dt, j) -
                        dT_dqd(q - qd * dt + 0.5 * qdd * dt * dt, qd - qdd * dt, j)) / (2 * dt);
    Eigen::Vector3d qp = q, qm = q;
    qp[j] += 1e-6;
    qm[j] -= 1e-6;
    const double dTdq = (kinetic_energy(qp, qd, I, hs) - kinetic_energy(qm, qd, I, hs)) / 2e-6;
    lagrange[j] = ddt - dTdq;
    scale = std::max(scale, std::abs(lagrange[j]));
  }
  // Nested differences of T ~ 1e6 J: the inner step's round-off 1e-16 * 1e6 / 1e-5 = 1e-5,
  // divided again by dt in the outer: ~0.1 N m on rows of ~3e6 N m; bound 1e-6 relative.
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(r[j], lagrange[j], 1e-6 * scale) << "row " << j;
}

TEST(FiniteRotation, RigidBodyJacobianAtLargeAngles) {
  System s;
  const BodyDofs b = add_body_dofs(s, "b", "y z roll pitch yaw");
  RigidBodyProperties p;
  p.mass = 3e3;
  p.roll_inertia = 2260;
  p.pitch_inertia = 2710;
  p.yaw_inertia = 3160;
  p.spin_inertia = 133;
  p.spin_rate = -170.0;
  const RigidBody body(b, p);
  Eigen::VectorXd y(10), yp(10);
  y << 0.02, -0.4, 1.1, -0.3, 0.6, 0.3, -0.2, 1.5, -0.7, 0.9;
  yp << 0.3, -0.2, 1.5, -0.7, 0.9, 2.0, -1.0, 3.0, 0.5, -2.5;
  const auto r = check_component_jacobian(body, 0.0, y, yp, 300.0);
  EXPECT_TRUE(r.ok) << r.report();
  // A wheelset (no pitch): the held angle stays out of the rows.
  const BodyDofs w = add_body_dofs(s, "w", "y z roll yaw");
  const RigidBody ws(w, p);
  Eigen::VectorXd yw(8), ypw(8);
  yw << 0.01, -0.001, 0.5, -0.4, 0.2, 0.1, 2.0, -1.5;
  ypw << 0.2, 0.1, 2.0, -1.5, 1.0, 0.5, -3.0, 2.0;
  const auto rw = check_component_jacobian(ws, 0.0, yw, ypw, 300.0);
  EXPECT_TRUE(rw.ok) << rw.report();
}

TEST(FiniteRotation, SmallRotationRowsAreTheLimit) {
  // At 1e-4 rad and 1e-3 rad/s the finite rows differ from the small-rotation rows by
  // second-order terms: |Q_finite - Q_small| / |Q| ~ theta = 1e-4; bound 1e-3.
  System s;
  const BodyDofs bf = add_body_dofs(s, "f", "roll pitch yaw");
  const BodyDofs bs = add_body_dofs(s, "s", "roll pitch yaw", RotationKinematics::small);
  RigidBodyProperties p;
  p.mass = 1.0;
  p.roll_inertia = 7e4;
  p.pitch_inertia = 1.5e6;
  p.yaw_inertia = 1.3e6;
  const RigidBody f(bf, p), sm(bs, p);
  Eigen::VectorXd y(6), yp(6);
  y << 1e-4, -0.7e-4, 0.5e-4, 1e-3, -0.8e-3, 0.6e-3;
  yp << 1e-3, -0.8e-3, 0.6e-3, 0.5, 0.3, -0.2;
  Eigen::VectorXd rf(3), rs(3);
  f.residual(local_state(f, 0.0, y, yp), rf);
  sm.residual(local_state(sm, 0.0, y, yp), rs);
  EXPECT_LT((rf - rs).norm(), 1e-3 * rs.norm());
}

struct Pair {
  System system;
  BodyDofs body = add_body_dofs(system, "body", "y z roll pitch yaw");
  BodyDofs truck = add_body_dofs(system, "truck", "y z roll pitch yaw");
};

TEST(FiniteRotation, ConnectorForcesAreMomentsAboutTheRotatedArms) {
  Pair pr;
  const Eigen::Vector3d ra(8.75, 1.23, -0.62), rb(0.0, 1.23, 0.39);
  const Eigen::Vector3d e = Eigen::Vector3d(0.1, 0.2, 1.0).normalized();
  const Connector c(BodyPoint::on(pr.body, ra), BodyPoint::on(pr.truck, rb), e,
                    std::make_shared<LinearSpringDamperLaw>(2.0e5, 2.5e4, -7.8e4));
  ASSERT_TRUE(c.finite_rotations());
  ASSERT_EQ(c.num_dofs(), 10);
  // Body rolled 0.35 rad (20 deg), the truck 0.05: large relative rotation.
  Eigen::VectorXd y(20), yp = Eigen::VectorXd::Zero(20);
  y << 0.05, -0.39, 0.35, 0.02, -0.03, 0.01, -0.001, 0.05, -0.01, 0.02,  //
      0.1, -0.2, 0.3, 0.05, -0.02, 0.05, 0.01, 0.1, 0.02, -0.03;
  const LocalState st = local_state(c, 0.0, y, yp);
  Eigen::VectorXd r(10);
  c.residual(st, r);
  const double f = c.force(st);
  auto expected_rows = [&](const Eigen::VectorXd& q5, const Eigen::Vector3d& arm, const Eigen::Vector3d& F,
                           double* rows) {
    const Eigen::Matrix3d R = bryant_rotation(q5[2], q5[3], q5[4]);
    const Eigen::Matrix3d K_line = R * bryant_body_rate_matrix(q5[2], q5[3], q5[4]);
    const Eigen::Vector3d M = (R * arm).cross(F);
    const Eigen::Vector3d Qr = K_line.transpose() * M;
    rows[0] = -F.y();
    rows[1] = -F.z();
    rows[2] = -Qr[0];
    rows[3] = -Qr[1];
    rows[4] = -Qr[2];
  };
  double want[10];
  expected_rows(y.segment(0, 5), ra, -f * e, want);
  expected_rows(y.segment(5, 5), rb, f * e, want + 5);
  // Lever arms ~ 9 m times f ~ 1e5 N: round-off 1e-10 of |f|; bound 1e-11 |f| * 10.
  for (int k = 0; k < 10; ++k) EXPECT_NEAR(r[k], want[k], 1e-10 * std::abs(f)) << "row " << k;
  // The elongation is the exact point displacement along e.
  std::array<double, 6> qa{}, qb{};
  for (int k = 0; k < 5; ++k) {
    qa[static_cast<std::size_t>(k + 1)] = y[k];
    qb[static_cast<std::size_t>(k + 1)] = y[5 + k];
  }
  const double d = (point_displacement(BodyPoint::on(pr.body, ra), qa) - point_displacement(BodyPoint::on(pr.truck, rb), qb)).dot(e);
  EXPECT_NEAR(c.relative_displacement(st), d, 1e-15);
}

TEST(FiniteRotation, ConnectorJacobianAtLargeAnglesWithGeometricStiffness) {
  Pair pr;
  auto check = [&](std::shared_ptr<const ConnectorLaw> law, const Eigen::Vector3d& e, const char* what) {
    const Connector c(BodyPoint::on(pr.body, {8.75, -1.23, -0.62}), BodyPoint::on(pr.truck, {0.0, -1.23, 0.39}), e, law);
    const int n = c.num_cols();
    Eigen::VectorXd y = Eigen::VectorXd::Zero(n), yp = Eigen::VectorXd::Zero(n);
    const double q[10] = {0.05, -0.39, 0.45, 0.02, -0.03, 0.01, -0.001, 0.05, -0.01, 0.02};
    for (int k = 0; k < c.num_dofs(); ++k) {
      y[k] = q[k % 10];
      y[c.num_dofs() + k] = 0.3 * std::cos(k);
    }
    for (int k = 0; k < c.num_internal(); ++k) y[2 * c.num_dofs() + k] = 0.01;
    for (int k = 0; k < n; ++k) yp[k] = 0.2 * std::sin(k + 1);
    const auto r = check_component_jacobian(c, 0.0, y, yp, 250.0);
    EXPECT_TRUE(r.ok) << what << ": " << r.report();
  };
  check(std::make_shared<LinearSpringDamperLaw>(2.0e5, 2.5e4, -7.8e4), Eigen::Vector3d::UnitZ(), "air spring z");
  check(std::make_shared<LinearSpringDamperLaw>(2.0e5, 0.0), Eigen::Vector3d::UnitY(), "air spring y");
  check(std::make_shared<MaxwellLaw>(8.8e6, PiecewiseLinearCurve::bilinear(2.45e6, 0.004, 5e4)),
        Eigen::Vector3d::UnitX(), "yaw damper");
}

TEST(FiniteRotation, SmallRotationConnectorIsTheLimit) {
  // The same connector on small-rotation bodies: residuals agree to first order.
  Pair fin;
  System s2;
  const BodyDofs b2 = add_body_dofs(s2, "body", "y z roll pitch yaw", RotationKinematics::small);
  const BodyDofs t2 = add_body_dofs(s2, "truck", "y z roll pitch yaw", RotationKinematics::small);
  const Eigen::Vector3d ra(8.75, -1.23, -0.62), rb(0.0, -1.23, 0.39);
  auto law = std::make_shared<LinearSpringDamperLaw>(2.0e5, 2.5e4);
  const Connector cf(BodyPoint::on(fin.body, ra), BodyPoint::on(fin.truck, rb), Eigen::Vector3d::UnitZ(), law);
  const Connector cs(BodyPoint::on(b2, ra), BodyPoint::on(t2, rb), Eigen::Vector3d::UnitZ(), law);
  // A vertical spring: small rotations keep the DOFs with a non-zero row (body z, roll,
  // pitch; truck z, roll: 5), finite ones every rotation of both bodies as well (8).
  EXPECT_EQ(cs.num_dofs(), 5);
  EXPECT_EQ(cf.num_dofs(), 8);
  // Both systems numbered their DOFs alike (y z roll pitch yaw per body): one global state.
  const double q[10] = {0.5, -0.3, 0.7, 0.2, -0.4, -0.2, 0.4, -0.6, 0.3, 0.1};
  for (double scale : {1e-3, 1e-4}) {
    auto residual_by_dof = [&](const Connector& c) {
      const int nd = c.num_dofs();
      Eigen::VectorXd y = Eigen::VectorXd::Zero(2 * nd), yp = Eigen::VectorXd::Zero(2 * nd);
      for (int k = 0; k < nd; ++k) y[k] = scale * q[c.dofs()[static_cast<std::size_t>(k)]];
      Eigen::VectorXd r(nd);
      c.residual(local_state(c, 0.0, y, yp), r);
      std::array<double, 10> by_dof{};
      for (int k = 0; k < nd; ++k) by_dof[static_cast<std::size_t>(c.dofs()[static_cast<std::size_t>(k)])] = r[k];
      return by_dof;
    };
    const auto rf = residual_by_dof(cf), rs = residual_by_dof(cs);
    double diff = 0.0, size = 0.0;
    for (int k = 0; k < 10; ++k) {
      diff = std::max(diff, std::abs(rf[static_cast<std::size_t>(k)] - rs[static_cast<std::size_t>(k)]));
      size = std::max(size, std::abs(rs[static_cast<std::size_t>(k)]));
    }
    // Second-order remainder: relative ~ theta |r| / |d| with |r| / |d| ~ 10; bound 20 theta.
    EXPECT_LT(diff, 20.0 * scale * size) << "scale " << scale;
    EXPECT_GT(size, 0.0);
  }
}

}  // namespace
}  // namespace railquake
