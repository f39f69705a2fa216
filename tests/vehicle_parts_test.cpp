// The generic multibody parts of the vehicle (elements/body.h, rigid_body.h, connector.h,
// connector_law.h), each against something independent. The bodies here use the
// small-rotation kinematics (RotationKinematics::small), whose formulas these tests write
// out by hand; the finite rotations (the default) are tested in finite_rotation_test.cpp,
// which also checks that the small ones are their limit.
// - kinematics against theta x r expanded by hand and against the exact rotation matrix;
// - generalised forces against the moment r x F of the end loads written out by hand;
// - every analytic Jacobian against central finite differences, in every regime of every
//   law (jacobian_check.h);
// - a pitch-plane body on two springs: the static loads of the lever rule;
// - the gyroscope: a roll moment on a spinning wheelset makes it precess in yaw at
//   -M / (I_spin Omega) (closed form, with nutation);
// - a mass on a Maxwell element: the force obeys f'' + (k_s / c) f' + (k_s / m) f = 0 on
//   each branch of the damper (closed form, across the knee);
// - a mass bouncing between the two sides of the table stopper: energy conservation and
//   the maximum stroke from the energy balance.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

#include "railquake/elements/external_force.h"
#include "railquake/integrators/ida.h"
#include "railquake/integrators/static_equilibrium.h"
#include "railquake/system/jacobian_check.h"
#include "railquake/elements/body.h"
#include "railquake/vehicle/connector.h"
#include "railquake/vehicle/connector_law.h"
#include "railquake/elements/rigid_body.h"
#include "test_support.h"

namespace railquake {
namespace {

// Parameters of parameters.md (vehicle table).
constexpr double kYawDamperLow = 2.45e6, kYawDamperKnee = 0.004, kYawDamperHigh = 5.0e4;  // N s/m, m/s
constexpr double kYawDamperSeries = 8.8e6;                                                // N/m
const std::vector<double> kStopperDisplacements = {0.026, 0.032, 0.038, 0.044, 0.048};   // m
const std::vector<double> kStopperForces = {2.0e3, 5.0e3, 11.0e3, 25.5e3, 49.0e3};        // N
constexpr double kStopperGap = 0.020;                                                     // m

using testing::random_vector;

Eigen::Vector3d random_unit(unsigned seed) {
  const Eigen::VectorXd v = random_vector(3, 1.0, seed);
  return Eigen::Vector3d(v[0], v[1], v[2]).normalized();
}

using testing::local_state;

// Local vectors of component `index` gathered from the global y, yp of an assembler.
struct Gathered {
  Eigen::VectorXd y, yp;
  Gathered(const Assembler& a, int index, std::span<const double> Y, std::span<const double> YP) {
    const Component& c = *a.system().components()[static_cast<std::size_t>(index)];
    const int nd = c.num_dofs(), nz = c.num_internal();
    y.resize(c.num_cols());
    yp.resize(c.num_cols());
    for (int k = 0; k < nd; ++k) {
      const DofId d = c.dofs()[static_cast<std::size_t>(k)];
      y[k] = Y[static_cast<std::size_t>(a.q_index(d))];
      y[nd + k] = Y[static_cast<std::size_t>(a.v_index(d))];
      yp[k] = YP[static_cast<std::size_t>(a.q_index(d))];
      yp[nd + k] = YP[static_cast<std::size_t>(a.v_index(d))];
    }
    for (int k = 0; k < nz; ++k) {
      y[2 * nd + k] = Y[static_cast<std::size_t>(a.z_index(index, k))];
      yp[2 * nd + k] = YP[static_cast<std::size_t>(a.z_index(index, k))];
    }
  }
};

// Shifts the local q and v of the DOF with the largest coefficient so that the connector's
// elongation and rate take the target values.
void place(const Connector& c, double t, Eigen::VectorXd& y, const Eigen::VectorXd& yp, double d, double w) {
  const auto& g = c.coefficients();
  const auto k = static_cast<int>(std::max_element(g.begin(), g.end(), [](double p, double q) {
                                    return std::abs(p) < std::abs(q);
                                  }) - g.begin());
  const int nd = c.num_dofs();
  const LocalState s = local_state(c, t, y, yp);
  const double d_now = c.relative_displacement(s), w_now = c.relative_rate(s);
  y[k] += (d - d_now) / g[static_cast<std::size_t>(k)];
  y[nd + k] += (w - w_now) / g[static_cast<std::size_t>(k)];
}

// Tolerance 1e-6 on the row-scaled error, as in jacobian_test.cpp: the laws are linear
// within a regime, so central differences have no truncation error and only round-off,
// O(eps |F| / h) with h = 1e-8 on forces up to 1e5 N against row scales of k G^2 >= 1e5,
// i.e. about 1e-8; a wrong entry or sign shows at O(1).
void expect_jacobian_ok(const Component& c, const Eigen::VectorXd& y, const Eigen::VectorXd& yp,
                        const std::string& what, double t = 0.3, double cj = 250.0) {
  const auto r = check_component_jacobian(c, t, y, yp, cj);
  EXPECT_TRUE(r.ok) << what << ": " << r.report();
}

template <class F>
void expect_invalid(F&& make, const std::string& fragment) {
  try {
    make();
    ADD_FAILURE() << "no exception; expected one mentioning '" << fragment << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos)
        << "message '" << e.what() << "' lacks '" << fragment << "'";
  }
}

// A car body and a truck frame, five DOFs each (model.md section 1).
struct TwoBodies {
  System system;
  BodyDofs body = add_body_dofs(system, "body", "y z roll pitch yaw", RotationKinematics::small);
  BodyDofs truck = add_body_dofs(system, "truck1", "y z roll pitch yaw", RotationKinematics::small);
};

// --- kinematics ---------------------------------------------------------------------------

TEST(VehiclePartsBody, AddBodyDofsNamesInAxisOrder) {
  System s;
  const BodyDofs w = add_body_dofs(s, "wheelset1", "yaw, z y  roll", RotationKinematics::small);
  EXPECT_EQ(w.count(), 4);
  EXPECT_FALSE(w.has(body_x));
  EXPECT_FALSE(w.has(body_pitch));
  EXPECT_EQ(s.dof_name(w.dof[body_y]), "wheelset1.y");
  EXPECT_EQ(s.dof_name(w.dof[body_z]), "wheelset1.z");
  EXPECT_EQ(s.dof_name(w.dof[body_roll]), "wheelset1.roll");
  EXPECT_EQ(s.dof_name(w.dof[body_yaw]), "wheelset1.yaw");
  EXPECT_LT(w.dof[body_y], w.dof[body_yaw]);  // axis order, not mask order
  const BodyDofs b = add_body_dofs(s, "b", "x y z roll pitch yaw", RotationKinematics::small);
  EXPECT_EQ(b.count(), 6);
  EXPECT_EQ(s.dof_name(b.dof[body_x]), "b.x");
}

TEST(VehiclePartsBody, AddBodyDofsRejectsBadMasks) {
  System s;
  expect_invalid([&] { add_body_dofs(s, "b", "y z yawn", RotationKinematics::small); }, "unknown DOF 'yawn'");
  expect_invalid([&] { add_body_dofs(s, "b", "y z y", RotationKinematics::small); }, "'y' appears twice");
  expect_invalid([&] { add_body_dofs(s, "b", " , ", RotationKinematics::small); }, "empty DOF mask");
  expect_invalid([&] { add_body_dofs(s, "", "y", RotationKinematics::small); }, "needs a name");
  EXPECT_EQ(s.num_dofs(), 0);  // nothing added by a rejected mask
  add_body_dofs(s, "b", "y", RotationKinematics::small);
  expect_invalid([&] { add_body_dofs(s, "b", "y", RotationKinematics::small); }, "duplicate DOF name 'b.y'");
}

TEST(VehiclePartsBody, KinematicRowEqualsThetaCrossRByHand) {
  System s;
  const BodyDofs b = add_body_dofs(s, "b", "x y z roll pitch yaw", RotationKinematics::small);
  const std::array<double, 6> q = {0.011, -0.023, 0.005, 0.0031, -0.0017, 0.0042};  // x y z roll pitch yaw
  const auto [x, y, z, roll, pitch, yaw] = q;
  for (const Eigen::Vector3d& r : {Eigen::Vector3d(8.75, 1.23, -0.62), Eigen::Vector3d(-1.25, -1.0, 0.0),
                                   Eigen::Vector3d(0.0, 0.0, 1.52)}) {
    // theta x r written out: (pitch rz - yaw ry, yaw rx - roll rz, roll ry - pitch rx).
    const Eigen::Vector3d u_hand(x + pitch * r.z() - yaw * r.y(), y + yaw * r.x() - roll * r.z(),
                                 z + roll * r.y() - pitch * r.x());
    for (const Eigen::Vector3d& e : {Eigen::Vector3d::UnitX().eval(), Eigen::Vector3d::UnitY().eval(),
                                     Eigen::Vector3d::UnitZ().eval(), random_unit(1)}) {
      double u_row = 0.0;
      for (auto [dof, c] : kinematic_row(BodyPoint::on(b, r), e)) u_row += c * q[static_cast<std::size_t>(dof)];
      // Sums of six products of size <= 0.1: round-off near 1e-17; bound 1e-15.
      EXPECT_NEAR(u_row, u_hand.dot(e), 1e-15);
    }
    const Eigen::Vector3d u = point_displacement(BodyPoint::on(b, r), q);
    EXPECT_LT((u - u_hand).norm(), 1e-15);  // the same sums in another order: round-off only
  }
}

TEST(VehiclePartsBody, KinematicRowDropsAbsentDofsAndZeros) {
  System s;
  const BodyDofs w = add_body_dofs(s, "w", "y z roll yaw", RotationKinematics::small);
  const BodyPoint wheel = BodyPoint::on(w, Eigen::Vector3d(0.0, 0.745, -0.43));
  // Vertical at the wheel: z and roll (r x e_z = (ry, -rx, 0) = (0.745, 0, 0)).
  const auto vertical = kinematic_row(wheel, Eigen::Vector3d::UnitZ());
  ASSERT_EQ(vertical.size(), 2u);
  EXPECT_EQ(vertical[0], std::make_pair(w.dof[body_z], 1.0));
  EXPECT_EQ(vertical[1], std::make_pair(w.dof[body_roll], 0.745));
  // Longitudinal: no x DOF; r x e_x = (0, rz, -ry): pitch (absent) and yaw -0.745.
  const auto longitudinal = kinematic_row(wheel, Eigen::Vector3d::UnitX());
  ASSERT_EQ(longitudinal.size(), 1u);
  EXPECT_EQ(longitudinal[0], std::make_pair(w.dof[body_yaw], -0.745));
  // Lateral: y and roll (r x e_y = (-rz, 0, rx) = (0.43, 0, 0)).
  const auto lateral = kinematic_row(wheel, Eigen::Vector3d::UnitY());
  ASSERT_EQ(lateral.size(), 2u);
  EXPECT_EQ(lateral[1], std::make_pair(w.dof[body_roll], 0.43));
  EXPECT_TRUE(kinematic_row(BodyPoint::fixed(), Eigen::Vector3d::UnitZ()).empty());
}

TEST(VehiclePartsBody, SmallRotationIsTheFirstOrderOfTheExactRotation) {
  // The sign conventions of theta x r against Eigen's rotation matrices: R r - r for
  // R = Rz(yaw) Ry(pitch) Rx(roll) differs from theta x r by O(|theta|^2 |r|).
  System s;
  const BodyDofs b = add_body_dofs(s, "b", "roll pitch yaw", RotationKinematics::small);
  const Eigen::Vector3d r(8.75, -1.35, 0.9);
  for (double scale : {1e-3, 1e-4}) {
    const double roll = 0.7 * scale, pitch = -0.4 * scale, yaw = 0.9 * scale;
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
    const Eigen::Vector3d exact = R * r - r;
    const Eigen::Vector3d small = point_displacement(BodyPoint::on(b, r), {0, 0, 0, roll, pitch, yaw});
    // Second-order remainder: |theta|^2 |r| (1/2 from each quadratic term, summed, <= 1).
    const double theta = std::sqrt(roll * roll + pitch * pitch + yaw * yaw);
    EXPECT_LT((exact - small).norm(), theta * theta * r.norm()) << "scale " << scale;
    EXPECT_GT(small.norm(), 100.0 * (exact - small).norm());  // and the first order dominates
  }
}

TEST(VehiclePartsBody, GroundPointMotion) {
  const BodyPoint g = BodyPoint::moving({make_harmonic(0.01, 1.0), nullptr, make_constant(0.002)});
  EXPECT_TRUE(g.is_ground());
  EXPECT_TRUE(g.has_ground_motion());
  const double t = 0.1;
  EXPECT_DOUBLE_EQ(g.ground_displacement(t).x(), 0.01 * std::sin(2.0 * std::numbers::pi * t));
  EXPECT_EQ(g.ground_displacement(t).y(), 0.0);
  EXPECT_EQ(g.ground_displacement(t).z(), 0.002);
  EXPECT_DOUBLE_EQ(g.ground_velocity(t).x(), 0.01 * 2.0 * std::numbers::pi * std::cos(2.0 * std::numbers::pi * t));
  EXPECT_FALSE(BodyPoint::fixed().has_ground_motion());
}

// --- rigid body ---------------------------------------------------------------------------

RigidBodyProperties car_body() {
  RigidBodyProperties p;
  p.mass = 32.0e3;
  p.roll_inertia = 7.0e4;
  p.pitch_inertia = 1.5e6;
  p.yaw_inertia = 1.5e6;
  return p;
}

RigidBodyProperties wheelset(double speed) {
  RigidBodyProperties p;
  p.mass = 2.0e3;
  p.roll_inertia = 1045.0;
  p.yaw_inertia = 1045.0;
  p.spin_inertia = 133.0;
  p.spin_rate = wheelset_spin_rate(speed, 0.43);
  return p;
}

TEST(VehiclePartsRigidBody, ResidualRowsByHand) {
  System s;
  const BodyDofs b = add_body_dofs(s, "body", "y z roll pitch yaw", RotationKinematics::small);
  const RigidBody body(b, car_body());
  Eigen::VectorXd y = random_vector(10, 0.01, 2), yp = random_vector(10, 0.5, 3);
  Eigen::VectorXd r(5);
  ASSERT_EQ(body.residual(local_state(body, 0.0, y, yp), r), EvalStatus::ok);
  // The same products as the component (DOUBLE_EQ: 4 ulp).
  const double expected[5] = {32.0e3 * yp[5], 32.0e3 * (yp[6] + kStandardGravity), 7.0e4 * yp[7],
                              1.5e6 * yp[8], 1.5e6 * yp[9]};
  for (int k = 0; k < 5; ++k) EXPECT_DOUBLE_EQ(r[k], expected[k]) << "row " << k;
  const std::vector<double> inertia = {32.0e3, 32.0e3, 7.0e4, 1.5e6, 1.5e6};
  EXPECT_EQ(body.local_inertia(), inertia);
}

TEST(VehiclePartsRigidBody, JacobianWithAndWithoutSpin) {
  System s;
  const BodyDofs full = add_body_dofs(s, "full", "x y z roll pitch yaw", RotationKinematics::small);
  RigidBodyProperties p = car_body();
  RigidBody free_body(full, p);
  expect_jacobian_ok(free_body, random_vector(12, 0.01, 4), random_vector(12, 0.5, 5), "six-DOF body");
  p.spin_inertia = 50.0;
  p.spin_rate = -120.0;  // running in reverse
  RigidBody spinning_full(full, p);
  expect_jacobian_ok(spinning_full, random_vector(12, 0.01, 6), random_vector(12, 0.5, 7), "six-DOF spinning");
  const BodyDofs w = add_body_dofs(s, "wheelset1", "y z roll yaw", RotationKinematics::small);
  RigidBody ws(w, wheelset(75.0));
  expect_jacobian_ok(ws, random_vector(8, 0.01, 8), random_vector(8, 0.5, 9), "wheelset at 75 m/s");
  EXPECT_EQ(ws.jacobian_structure().size(), 6u);  // 4 inertias + 2 gyroscopic entries
}

TEST(VehiclePartsRigidBody, RejectsBadProperties) {
  System s;
  const BodyDofs b = add_body_dofs(s, "b", "y z roll", RotationKinematics::small);
  RigidBodyProperties p = car_body();
  auto make = [&] { const RigidBody body(b, p); };
  p.mass = 0.0;
  expect_invalid(make, "mass = 0");
  p.mass = std::nan("");
  expect_invalid(make, "mass = nan");
  p = car_body();
  p.roll_inertia = -1.0;
  expect_invalid(make, "roll_inertia (Ix) = -1");
  p = car_body();
  p.pitch_inertia = 0.0;  // no pitch DOF: not needed
  EXPECT_NO_THROW(make());
  p.gravity = -9.8;
  expect_invalid(make, "gravity");
  p = car_body();
  p.spin_inertia = -5.0;
  expect_invalid(make, "spin_inertia");
  expect_invalid([&] { RigidBody(BodyDofs{}, car_body()); }, "no DOF");
  BodyDofs shared = b;
  shared.dof[body_yaw] = b.dof[body_y];
  expect_invalid([&] { RigidBody(shared, car_body()); }, "share DOF");
  expect_invalid([&] { wheelset_spin_rate(75.0, 0.0); }, "wheel_radius");
}

TEST(VehiclePartsRigidBody, RollMomentMakesASpinningWheelsetPrecessInYaw) {
  // Gyroscope law: a moment M about x on angular momentum H = I_spin Omega e_y turns H
  // towards +x (dH = M dt), i.e. a negative yaw: steady precession rate -M / (I_spin Omega).
  // With Ix = Iz = I0 and the body at rest at t = 0 the exact solution adds the nutation at
  // w = I_spin Omega / I0:
  //   yaw(t) = -M / (I_spin Omega) (t - sin(w t) / w),  roll(t) = M / (I_spin Omega) (1 - cos(w t)) / w.
  System s;
  const BodyDofs w = add_body_dofs(s, "wheelset", "roll yaw", RotationKinematics::small);
  const RigidBodyProperties p = wheelset(75.0);
  s.add<RigidBody>(w, p);
  const double moment = 1.0e3;  // N m about +x
  s.add<ExternalForce>(w.dof[body_roll], make_constant(moment));
  Assembler a(s);
  testing::State st(a);
  IdaOptions o;
  o.t_end = 1.0;
  o.output_interval = 0.01;
  o.rtol = 1e-10;
  o.atol = 1e-13;
  o.max_order = 5;  // one smooth linear system: full order
  o.error_test = ErrorTestScope::all;
  testing::Recorder rec({a.q_index(w.dof[body_roll]), a.q_index(w.dof[body_yaw])});
  const RunSummary sum = IdaIntegrator(o).run(a, st.y, st.yp, &rec);
  ASSERT_TRUE(sum.ok()) << sum.report();
  const double h = p.spin_inertia * p.spin_rate, nutation = h / p.roll_inertia;
  double worst = 0.0;
  for (std::size_t i = 0; i < rec.times.size(); ++i) {
    const double t = rec.times[i];
    const double yaw = -moment / h * (t - std::sin(nutation * t) / nutation);
    const double roll = moment / h * (1.0 - std::cos(nutation * t)) / nutation;
    worst = std::max({worst, std::abs(rec.values[i][0] - roll), std::abs(rec.values[i][1] - yaw)});
  }
  // Yaw reaches 0.043 rad at 1 s; IDA at rtol 1e-10: measured error 2e-11 rad. Bound
  // 1e-9 rad: a sign error in either gyroscopic term reverses the precession (error
  // 0.09 rad), a missing one removes it.
  EXPECT_LT(worst, 1e-9) << sum.report();
  EXPECT_LT(rec.values.back()[1], -0.04);  // precessing towards negative yaw
}

// --- laws ---------------------------------------------------------------------------------

TEST(VehiclePartsLaw, CurvesByHand) {
  const auto yaw = PiecewiseLinearCurve::bilinear(kYawDamperLow, kYawDamperKnee, kYawDamperHigh);
  // Exact arithmetic on short decimals: bound 1e-9 N on forces of 1e4 N (1e-13 relative).
  EXPECT_NEAR(yaw.value(0.002), 4900.0, 1e-9);
  EXPECT_NEAR(yaw.value(-0.002), -4900.0, 1e-9);
  EXPECT_NEAR(yaw.value(0.010), 9800.0 + 5.0e4 * 0.006, 1e-9);
  EXPECT_NEAR(yaw.value(-0.010), -10100.0, 1e-9);
  EXPECT_EQ(yaw.slope(0.003), kYawDamperLow);
  EXPECT_EQ(yaw.slope(-0.02), kYawDamperHigh);
  EXPECT_TRUE(yaw.invertible());
  for (double v : {-0.05, -0.004, -0.001, 0.0, 0.0005, 0.004, 0.3}) {
    EXPECT_NEAR(yaw.inverse(yaw.value(v)), v, 1e-15) << v;  // round trip, round-off only
    // Nudged 1e-9 N outwards so that at a knot both sides pick the outer segment.
    EXPECT_DOUBLE_EQ(yaw.inverse_slope(yaw.value(v) + 1e-9 * (v >= 0 ? 1 : -1)), 1.0 / yaw.slope(v)) << v;
  }
  EXPECT_FALSE(PiecewiseLinearCurve::bilinear(1e4, 0.1, 0.0).invertible());
  EXPECT_THROW(PiecewiseLinearCurve::bilinear(1e4, 0.1, 0.0).inverse(1e5), std::logic_error);

  const StopperLaw stopper = StopperLaw::table(kStopperGap, kStopperDisplacements, kStopperForces);
  auto f = [&](double d) { return stopper.force(ConnectorMotion{0.0, d, 0.0, {}, {}}); };
  EXPECT_EQ(f(0.019), 0.0);
  EXPECT_EQ(f(-0.020), 0.0);
  for (std::size_t i = 0; i < kStopperForces.size(); ++i) {
    // The table points themselves, both sides; 1e-9 N on 49 kN.
    EXPECT_NEAR(f(kStopperDisplacements[i]), kStopperForces[i], 1e-9) << i;
    EXPECT_NEAR(f(-kStopperDisplacements[i]), -kStopperForces[i], 1e-9) << i;
  }
  EXPECT_NEAR(f(0.023), 1.0e3, 1e-9);                          // half way up the first segment
  EXPECT_NEAR(f(0.050), 49.0e3 + (23.5e3 / 0.004) * 0.002, 1e-9);  // last slope, extrapolated
  EXPECT_EQ(stopper.num_roots(), 12);  // gap + 5 knots, each side

  const StopperLaw one_side = StopperLaw::bilinear(0.01, 1e6, GapSide::negative, 1e3);
  auto g = [&](double d) { return one_side.force(ConnectorMotion{0.0, d, 0.0, {}, {}}); };
  // Round-off only (forces of 50 N and 2e4 N): bounds 1e-12 and 1e-9 N.
  EXPECT_NEAR(g(0.05), 1e3 * 0.05, 1e-12);                // free on the open side
  EXPECT_NEAR(g(-0.03), 1e3 * -0.03 + 1e6 * -0.02, 1e-9);  // k_free d - k (|d| - gap)
  EXPECT_EQ(one_side.num_roots(), 1);
}

TEST(VehiclePartsLaw, RootsAreSignedAtEveryKink) {
  const StopperLaw stopper = StopperLaw::table(kStopperGap, kStopperDisplacements, kStopperForces);
  std::array<double, 12> g{};
  stopper.roots(ConnectorMotion{0.0, 0.035, 0.0, {}, {}}, g);
  // Positive side: d - gap, d - 26 mm, d - 32 mm > 0 and d - 38 mm ... < 0 at 35 mm.
  EXPECT_GT(g[0], 0.0); EXPECT_GT(g[1], 0.0); EXPECT_GT(g[2], 0.0);
  EXPECT_LT(g[3], 0.0); EXPECT_LT(g[4], 0.0); EXPECT_LT(g[5], 0.0);
  for (int k = 6; k < 12; ++k) EXPECT_GT(g[static_cast<std::size_t>(k)], 0.0);  // d + gap, d + 26 mm, ...

  const PiecewiseDamperLaw damper(PiecewiseLinearCurve::bilinear(kYawDamperLow, kYawDamperKnee, kYawDamperHigh));
  std::array<double, 2> h{};
  damper.roots(ConnectorMotion{0.0, 0.0, 0.001, {}, {}}, h);
  EXPECT_LT(h[0], 0.0);
  EXPECT_GT(h[1], 0.0);
  damper.roots(ConnectorMotion{0.0, 0.0, 0.006, {}, {}}, h);
  EXPECT_GT(h[0], 0.0);

  const MaxwellLaw maxwell(kYawDamperSeries, PiecewiseLinearCurve::bilinear(kYawDamperLow, kYawDamperKnee, kYawDamperHigh));
  const double s = 0.0;
  maxwell.roots(ConnectorMotion{0.0, -0.002, 0.0, std::span<const double>(&s, 1), std::span<const double>(&s, 1)}, h);
  // f = -17.6 kN, below -F_knee = -9.8 kN.
  EXPECT_LT(h[0], 0.0);
  EXPECT_LT(h[1], 0.0);
}

TEST(VehiclePartsLaw, RejectBadParameters) {
  expect_invalid([] { LinearSpringDamperLaw(-1.0, 0.0); }, "stiffness = -1");
  expect_invalid([] { LinearSpringDamperLaw(1.0, std::nan("")); }, "damping = nan");
  expect_invalid([] { LinearSpringDamperLaw(0.0, 0.0); }, "both 0");
  expect_invalid([] { LinearSpringDamperLaw(1.0, 0.0, INFINITY); }, "preload = inf");
  expect_invalid([] { PiecewiseLinearCurve::bilinear(2.45e6, -0.004, 5e4); }, "knee = -0.004");
  expect_invalid([] { PiecewiseLinearCurve::bilinear(0.0, 0.004, 5e4); }, "slope1 = 0");
  expect_invalid([] { PiecewiseLinearCurve({0.1, 0.05}, {1.0, 2.0}, 1.0); }, "knot[1] = 0.05");
  expect_invalid([] { PiecewiseLinearCurve({0.1, 0.2}, {1.0, 0.5}, 1.0); }, "value[1] = 0.5");
  expect_invalid([] { PiecewiseLinearCurve({0.1}, {1.0, 2.0}, 1.0); }, "1 knots but 2 values");
  expect_invalid([] { PiecewiseLinearCurve({}, {}, -3.0); }, "tail_slope = -3");
  expect_invalid([] { PiecewiseDamperLaw(PiecewiseLinearCurve::linear(0.0)); }, "identically zero");
  expect_invalid([] { MaxwellLaw(8.8e6, PiecewiseLinearCurve::bilinear(2.45e6, 0.004, 0.0)); }, "flat segment");
  expect_invalid([] { MaxwellLaw(0.0, PiecewiseLinearCurve::linear(1e5)); }, "series_stiffness = 0");
  expect_invalid([] { StopperLaw::bilinear(-0.02, 1e6); }, "gap = -0.02");
  expect_invalid([] { StopperLaw::bilinear(0.02, 0.0); }, "contact_stiffness = 0");
  expect_invalid([] { StopperLaw::bilinear(0.02, 1e6, GapSide::both, -1.0); }, "free_stiffness = -1");
  expect_invalid([] { StopperLaw::table(0.02, {0.015, 0.03}, {1e3, 2e3}); }, "displacements[0] = 0.015");
  expect_invalid([] { StopperLaw::table(0.02, {0.026, 0.032}, {2e3, 2e3}); }, "forces[1] = 2000");
  expect_invalid([] { StopperLaw::table(0.02, {0.026}, {2e3, 5e3}); }, "as many forces");
}

// --- connector ----------------------------------------------------------------------------

TEST(VehiclePartsConnector, GeneralisedForcesAreTheMomentsOfTheEndLoads) {
  // Residual rows against the loads written out: +f e on b at r_b, -f e on a at r_a; the
  // generalised force on a translation is the load component, on a rotation the moment
  // r x F about the CG; F_v holds minus the generalised force.
  TwoBodies tb;
  const Eigen::Vector3d ra(8.75, 1.35, -0.62), rb(0.2, 1.35, 0.15), e = random_unit(11);
  const Connector c(BodyPoint::on(tb.body, ra), BodyPoint::on(tb.truck, rb), e,
                    std::make_shared<LinearSpringDamperLaw>(2.0e5, 2.5e4, 150.0));
  ASSERT_EQ(c.num_dofs(), 10);
  Eigen::VectorXd y = random_vector(20, 0.01, 12), yp = Eigen::VectorXd::Zero(20);
  const LocalState s = local_state(c, 0.0, y, yp);
  Eigen::VectorXd r(10);
  c.residual(s, r);
  const double f = c.force(s);
  EXPECT_NE(f, 0.0);
  const Eigen::Vector3d Fa = -f * e, Fb = f * e, Ma = ra.cross(Fa), Mb = rb.cross(Fb);
  // Local order: body y z roll pitch yaw, then truck likewise (dof ids increase).
  const double expected[10] = {-Fa.y(), -Fa.z(), -Ma.x(), -Ma.y(), -Ma.z(),
                               -Fb.y(), -Fb.z(), -Mb.x(), -Mb.y(), -Mb.z()};
  // Products of O(10) lever arms with f: round-off 1e-15 |f|; bound 1e-11 |f|.
  for (int k = 0; k < 10; ++k) EXPECT_NEAR(r[k], expected[k], 1e-11 * std::abs(f)) << "row " << k;
  // Elongation along e from the point displacements themselves.
  std::array<double, 6> qa{}, qb{};
  for (int k = 0; k < 5; ++k) {
    qa[static_cast<std::size_t>(k + 1)] = y[k];
    qb[static_cast<std::size_t>(k + 1)] = y[5 + k];
  }
  const double d = (point_displacement(BodyPoint::on(tb.body, ra), qa) -
                    point_displacement(BodyPoint::on(tb.truck, rb), qb)).dot(e);
  EXPECT_NEAR(c.relative_displacement(s), d, 1e-15);  // d ~ 0.1 m: round-off 1e-17 m
}

TEST(VehiclePartsConnector, JacobianLinearSpringDamper) {
  TwoBodies tb;
  const auto law = std::make_shared<LinearSpringDamperLaw>(2.0e5, 2.5e4, -1.2e3);
  const Connector between(BodyPoint::on(tb.body, {8.75, -1.23, -0.62}), BodyPoint::on(tb.truck, {0.0, -1.23, 0.39}),
                          random_unit(13), law);
  expect_jacobian_ok(between, random_vector(20, 0.01, 14), random_vector(20, 0.1, 15), "body-truck");
  // To a ground point moving in all three directions (an earthquake support).
  const BodyPoint ground = BodyPoint::moving(
      {make_harmonic(0.02, 1.5), make_harmonic(0.05, 0.8, 0.3), make_harmonic(0.01, 2.0)});
  const Connector to_ground(BodyPoint::on(tb.truck, {1.25, 1.0, -0.3}), ground, random_unit(16), law);
  ASSERT_EQ(to_ground.num_dofs(), 5);
  expect_jacobian_ok(to_ground, random_vector(10, 0.01, 17), random_vector(10, 0.1, 18), "truck-moving ground", 1.7);
  // The prescribed motion enters d and d' (and nothing else): elongation at rest equals
  // -e . u_ground(t) (the same three products: equal to round-off, bound 1e-16 m).
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(to_ground.num_cols());
  const double t = 1.7;
  const LocalState s = local_state(to_ground, t, zero, zero);
  EXPECT_NEAR(to_ground.relative_displacement(s), -to_ground.direction().dot(ground.ground_displacement(t)), 1e-16);
  EXPECT_NEAR(to_ground.relative_rate(s), -to_ground.direction().dot(ground.ground_velocity(t)), 1e-16);
}

TEST(VehiclePartsConnector, JacobianPiecewiseDamperBelowAndAboveTheKnee) {
  TwoBodies tb;
  // The yaw damper: longitudinal, at the lateral half-span b0 = 1.35 m.
  const Connector yaw_damper(BodyPoint::on(tb.body, {7.5, 1.35, -0.9}), BodyPoint::on(tb.truck, {0.0, 1.35, 0.1}),
                             Eigen::Vector3d::UnitX(),
                             std::make_shared<PiecewiseDamperLaw>(
                                 PiecewiseLinearCurve::bilinear(kYawDamperLow, kYawDamperKnee, kYawDamperHigh)));
  // Longitudinal at y = 1.35 m, z = -0.9 / +0.1 m: pitch and yaw of each body (4 DOFs).
  ASSERT_EQ(yaw_damper.num_dofs(), 4);
  const int n = yaw_damper.num_cols(), nd = yaw_damper.num_dofs();
  const Eigen::VectorXd yp = random_vector(n, 0.1, 19);
  for (double w : {0.002, -0.003, 0.01, -0.05}) {  // below the knee (0.004 m/s) on each side, then above
    Eigen::VectorXd y = random_vector(n, 0.01, 20);
    place(yaw_damper, 0.3, y, yp, 0.001, w);
    expect_jacobian_ok(yaw_damper, y, yp, "yaw damper at d' = " + std::to_string(w));
    const double slope = std::abs(w) < kYawDamperKnee ? kYawDamperLow : kYawDamperHigh;
    const auto r = check_component_jacobian(yaw_damper, 0.3, y, yp, 250.0);
    // The velocity block is G G^T c: its (largest-coefficient) diagonal entry shows which
    // branch was evaluated. Exact products; 1e-9 relative.
    const auto& g = yaw_damper.coefficients();
    const double gmax = *std::max_element(g.begin(), g.end(), [](double p, double q) { return std::abs(p) < std::abs(q); });
    EXPECT_NEAR(r.J_analytic.block(0, nd, nd, nd).cwiseAbs().maxCoeff(), slope * gmax * gmax, 1e-9 * slope * gmax * gmax);
  }
}

TEST(VehiclePartsConnector, JacobianMaxwellOnBothBranches) {
  TwoBodies tb;
  const auto law = std::make_shared<MaxwellLaw>(
      kYawDamperSeries, PiecewiseLinearCurve::bilinear(kYawDamperLow, kYawDamperKnee, kYawDamperHigh));
  const Connector c(BodyPoint::on(tb.body, {7.5, -1.35, -0.9}), BodyPoint::on(tb.truck, {0.0, -1.35, 0.1}),
                    Eigen::Vector3d::UnitX(), law);
  ASSERT_EQ(c.num_internal(), 1);
  const int n = c.num_cols(), nd = c.num_dofs();
  ASSERT_EQ(n, 2 * nd + 1);
  for (double f : {5.0e3, -4.0e3, 2.0e4, -3.0e4}) {  // knee force 9.8 kN
    Eigen::VectorXd y = random_vector(n, 0.01, 21), yp = random_vector(n, 0.1, 22);
    place(c, 0.3, y, yp, 0.002, 0.01);
    y[2 * nd] = 0.002 - f / kYawDamperSeries;  // stroke s from f = k_s (d - s)
    expect_jacobian_ok(c, y, yp, "maxwell at f = " + std::to_string(f), 0.3, 37.0);
    EXPECT_NEAR(c.force(local_state(c, 0.3, y, yp)), f, 1e-9 * std::abs(f));  // k (d - s): cancellation of 1e-2 m terms
  }
}

TEST(VehiclePartsConnector, JacobianStoppersFreeAndInContactOnEachSide) {
  TwoBodies tb;
  // The lateral stopper between body and truck, near the truck centre.
  const BodyPoint a = BodyPoint::on(tb.body, {8.75, 0.0, -0.7}), b = BodyPoint::on(tb.truck, {0.0, 0.0, 0.3});
  const Eigen::Vector3d lateral = Eigen::Vector3d::UnitY();
  const Connector table(a, b, lateral,
                        std::make_shared<StopperLaw>(StopperLaw::table(kStopperGap, kStopperDisplacements, kStopperForces,
                                                                       GapSide::both, 5.0e3)));
  const Connector stiff(a, b, random_unit(23), std::make_shared<StopperLaw>(StopperLaw::bilinear(0.025, 4.0e6)));
  const Connector one_side(a, b, lateral,
                           std::make_shared<StopperLaw>(StopperLaw::bilinear(0.02, 4.0e6, GapSide::positive)));
  // Lateral: y, roll, yaw of the body, y and roll of the truck (its yaw has r x e_y = 0).
  ASSERT_EQ(table.num_dofs(), 5);
  ASSERT_EQ(stiff.num_dofs(), 9);  // a generic direction sees all but the truck's yaw (r on its z axis)
  const Eigen::VectorXd yp = random_vector(table.num_cols(), 0.1, 24);
  // Free, then each table segment and the extrapolated tail, on both sides.
  for (double d : {0.0, 0.015, 0.023, 0.029, 0.035, 0.041, 0.046, 0.055, -0.012, -0.023, -0.035, -0.046, -0.06}) {
    Eigen::VectorXd y = random_vector(table.num_cols(), 0.01, 25);
    place(table, 0.3, y, yp, d, 0.05);
    expect_jacobian_ok(table, y, yp, "table stopper at d = " + std::to_string(d));
  }
  const Eigen::VectorXd yp_stiff = random_vector(stiff.num_cols(), 0.1, 27);
  for (double d : {0.01, 0.04, -0.04}) {
    Eigen::VectorXd y = random_vector(stiff.num_cols(), 0.01, 26);
    place(stiff, 0.3, y, yp_stiff, d, -0.05);
    expect_jacobian_ok(stiff, y, yp_stiff, "bilinear stopper at d = " + std::to_string(d));
    Eigen::VectorXd y1 = random_vector(one_side.num_cols(), 0.01, 28);
    place(one_side, 0.3, y1, yp, d, -0.05);
    expect_jacobian_ok(one_side, y1, yp, "one-sided stopper at d = " + std::to_string(d));
    // The one-sided stopper carries no force on its open side.
    const double f = one_side.force(local_state(one_side, 0.3, y1, yp));
    if (d < 0.0) EXPECT_EQ(f, 0.0);
    else if (d > 0.02) EXPECT_GT(f, 0.0);
  }
}

TEST(VehiclePartsConnector, RejectsBadGeometry) {
  TwoBodies tb;
  const auto law = std::make_shared<LinearSpringDamperLaw>(1e5, 0.0);
  const BodyPoint a = BodyPoint::on(tb.body, {1.0, 0.0, 0.0});
  expect_invalid([&] { Connector(a, BodyPoint::fixed(), {1.0, 1.0, 0.0}, law); }, "unit vector");
  expect_invalid([&] { Connector(a, BodyPoint::fixed(), {std::nan(""), 0.0, 0.0}, law); }, "unit vector");
  expect_invalid([&] { Connector(a, BodyPoint::fixed(), {1.0, 0.0, 0.0}, nullptr); }, "needs a law");
  expect_invalid([&] { Connector(BodyPoint::fixed(), BodyPoint::moving({make_constant(1.0), nullptr, nullptr}),
                                 Eigen::Vector3d::UnitX(), law); },
                 "moves no DOF");
  // The body has no x and the point lies on its axis: a longitudinal element there moves nothing.
  expect_invalid([&] { Connector(BodyPoint::on(tb.body, {5.0, 0.0, 0.0}), BodyPoint::fixed(), Eigen::Vector3d::UnitX(), law); },
                 "moves no DOF");
  BodyPoint on_body_moving = a;
  on_body_moving.ground_motion[0] = make_constant(0.1);
  expect_invalid([&] { Connector(on_body_moving, BodyPoint::fixed(), Eigen::Vector3d::UnitZ(), law); },
                 "prescribed ground motion");
  BodyPoint bad_offset = a;
  bad_offset.offset.y() = INFINITY;
  expect_invalid([&] { Connector(bad_offset, BodyPoint::fixed(), Eigen::Vector3d::UnitZ(), law); }, "non-finite offset");
  // Six typed digits of a direction cosine are accepted (and normalised).
  const Connector diagonal(a, BodyPoint::fixed(), {0.707107, 0.707107, 0.0}, law);
  EXPECT_NEAR(diagonal.direction().norm(), 1.0, 1e-15);
  // Two points of one body: translations cancel exactly, the rotations remain.
  const Connector same_body(a, BodyPoint::on(tb.body, {-1.0, 0.0, 0.0}), Eigen::Vector3d::UnitZ(), law);
  ASSERT_EQ(same_body.num_dofs(), 1);
  EXPECT_EQ(same_body.dofs()[0], tb.body.dof[body_pitch]);
  EXPECT_EQ(same_body.coefficients()[0], -2.0);  // (r_a - r_b) x e_z = (0, -2, 0)
}

TEST(VehiclePartsConnector, AssembledBodyTruckSystemJacobian) {
  // The parts assembled (pattern included): body and truck on springs, Maxwell yaw
  // dampers, a stopper in contact, a spinning wheelset on the primary springs.
  TwoBodies tb;
  System& s = tb.system;
  const BodyDofs ws = add_body_dofs(s, "wheelset1", "y z roll yaw", RotationKinematics::small);
  s.add<RigidBody>(tb.body, car_body());
  RigidBodyProperties truck;
  truck.mass = 3.0e3;
  truck.roll_inertia = 2260.0;
  truck.pitch_inertia = 2710.0;
  truck.yaw_inertia = 3160.0;
  s.add<RigidBody>(tb.truck, truck);
  s.add<RigidBody>(ws, wheelset(75.0));
  const auto air = std::make_shared<LinearSpringDamperLaw>(2.0e5, 2.5e4);
  const auto maxwell = std::make_shared<MaxwellLaw>(
      kYawDamperSeries, PiecewiseLinearCurve::bilinear(kYawDamperLow, kYawDamperKnee, kYawDamperHigh));
  for (double side : {-1.0, 1.0}) {
    for (const Eigen::Vector3d& e : {Eigen::Vector3d::UnitY().eval(), Eigen::Vector3d::UnitZ().eval()})
      s.add<Connector>(BodyPoint::on(tb.body, {8.75, side * 1.23, -0.62}), BodyPoint::on(tb.truck, {0.0, side * 1.23, 0.39}), e, air);
    s.add<Connector>(BodyPoint::on(tb.body, {8.75, side * 1.35, -0.9}), BodyPoint::on(tb.truck, {0.0, side * 1.35, 0.1}),
                     Eigen::Vector3d::UnitX(), maxwell);
    s.add<Connector>(BodyPoint::on(tb.truck, {1.25, side * 1.0, -0.1}), BodyPoint::on(ws, {0.0, side * 1.0, 0.0}),
                     Eigen::Vector3d::UnitZ(), std::make_shared<LinearSpringDamperLaw>(1.2e6, 4.0e4));
  }
  s.add<Connector>(BodyPoint::on(tb.body, {8.75, 0.0, -0.7}), BodyPoint::on(tb.truck, {0.0, 0.0, 0.3}),
                   Eigen::Vector3d::UnitY(),
                   std::make_shared<StopperLaw>(StopperLaw::table(kStopperGap, kStopperDisplacements, kStopperForces)));
  Assembler a(s);
  const int n = static_cast<int>(a.size());
  Eigen::VectorXd y = random_vector(n, 0.01, 27), yp = random_vector(n, 0.1, 28);
  {  // put the stopper (the last component, coefficient 1 on body y) in contact at d = 35 mm
    const int stopper = static_cast<int>(s.components().size()) - 1;
    const Gathered g(a, stopper, std::span<const double>(y.data(), static_cast<std::size_t>(n)),
                     std::span<const double>(yp.data(), static_cast<std::size_t>(n)));
    const auto& c = static_cast<const Connector&>(*s.components().back());
    y[a.q_index(tb.body.dof[body_y])] += 0.035 - c.relative_displacement(local_state(c, 0.1, g.y, g.yp));
  }
  // Same 1e-6 row-scaled bound as the component checks (every law linear in its regime).
  const auto r = check_system_jacobian(a, 0.1, y, yp, 300.0);
  EXPECT_TRUE(r.ok) << r.report();
}

// --- statics and dynamics -----------------------------------------------------------------

TEST(VehiclePartsStatic, PitchPlaneBodyOnTwoSpringsTakesTheLeverRuleLoads) {
  // Weight W at the CG, springs at x1 = -6 m and x2 = +10 m: P1 = W x2 / (x2 - x1),
  // P2 = -W x1 / (x2 - x1) whatever the stiffnesses (statically determinate), and the
  // deflections u_i = -P_i / k_i give z and pitch through u_i = z - pitch x_i.
  System s;
  const BodyDofs b = add_body_dofs(s, "body", "z pitch", RotationKinematics::small);
  RigidBodyProperties p = car_body();
  s.add<RigidBody>(b, p);
  const double x1 = -6.0, x2 = 10.0, k1 = 1.2e6, k2 = 0.8e6;
  s.add<Connector>(BodyPoint::on(b, {x1, 1.23, -0.6}), BodyPoint::fixed(), Eigen::Vector3d::UnitZ(),
                   std::make_shared<LinearSpringDamperLaw>(k1, 2.5e4));
  s.add<Connector>(BodyPoint::on(b, {x2, -1.23, -0.6}), BodyPoint::fixed(), Eigen::Vector3d::UnitZ(),
                   std::make_shared<LinearSpringDamperLaw>(k2, 2.5e4));
  Assembler a(s);
  testing::State st(a);
  StaticOptions o;
  // Residual round-off is about 1e-16 x 3e5 N; 1e-8 N is far above it and 3e-14 of W.
  o.function_tolerance = 1e-8;
  const RunSummary sum = solve_static_equilibrium(a, o, st.y, st.yp);
  ASSERT_EQ(sum.reason, TerminationReason::completed) << sum.report();
  const double W = p.mass * p.gravity, P1 = W * x2 / (x2 - x1), P2 = -W * x1 / (x2 - x1);
  auto load = [&](int component) {
    const Gathered g(a, component, st.y, st.yp);
    const auto& c = static_cast<const Connector&>(*s.components()[static_cast<std::size_t>(component)]);
    return -c.force(local_state(c, 0.0, g.y, g.yp));  // compression carries the body
  };
  // A linear problem: Newton lands on the solution to round-off (cond ~ 1e2); 1e-10 of W.
  EXPECT_NEAR(load(1), P1, 1e-10 * W);
  EXPECT_NEAR(load(2), P2, 1e-10 * W);
  const double u1 = -P1 / k1, u2 = -P2 / k2, pitch = (u1 - u2) / (x2 - x1), z = u1 + pitch * x1;
  EXPECT_NEAR(st.y[a.q_index(b.dof[body_z])], z, 1e-10 * std::abs(z));
  EXPECT_NEAR(st.y[a.q_index(b.dof[body_pitch])], pitch, 1e-10 * std::abs(pitch));
  // The rear (x1: more loaded, not stiff enough to make up for it) sinks more: nose up, a
  // negative pitch (positive pitch turns +x downwards).
  EXPECT_LT(pitch, 0.0);
}

// Exact solution of f'' + (k / c) f' + (k / m) f = 0 from (f0, f0') at t0: the force of a
// mass m on a Maxwell element with linear damper c (f = k (x - s), c s' = f, m x'' = -f give
// f' = k (x' - f / c), f'' = -k f / m - (k / c) f'). On a branch of slope c of a piecewise
// damper the same holds: s' = f / c + constant, which the derivative removes.
struct MaxwellBranch {
  double k, c, m, t0, f0, df0;
  double force(double t) const {
    const double alpha = k / (2.0 * c), w2 = k / m, tau = t - t0;
    const double disc = alpha * alpha - w2;
    if (disc > 0.0) {
      const double fast = -alpha - std::sqrt(disc), slow = w2 / fast;  // product of the roots = w2
      const double B = (df0 - fast * f0) / (slow - fast), A = f0 - B;
      return A * std::exp(fast * tau) + B * std::exp(slow * tau);
    }
    const double wd = std::sqrt(-disc);
    return std::exp(-alpha * tau) * (f0 * std::cos(wd * tau) + (df0 + alpha * f0) / wd * std::sin(wd * tau));
  }
  double rate(double t) const {  // central difference of the closed form, h = 1e-7 s
    return (force(t + 1e-7) - force(t - 1e-7)) / 2e-7;
  }
};

struct MaxwellRun {
  std::vector<double> t, f;
  RunSummary summary;
};

MaxwellRun run_maxwell(double mass, const PiecewiseLinearCurve& damper, double x0, double t_end) {
  System s;
  const BodyDofs b = add_body_dofs(s, "mass", "x", RotationKinematics::small);
  s.set_initial(b.dof[body_x], x0, 0.0);
  RigidBodyProperties p;
  p.mass = mass;
  s.add<RigidBody>(b, p);
  s.add<Connector>(BodyPoint::on(b, Eigen::Vector3d::Zero()), BodyPoint::fixed(), Eigen::Vector3d::UnitX(),
                   std::make_shared<MaxwellLaw>(kYawDamperSeries, damper));
  Assembler a(s);
  testing::State st(a);  // stroke s = 0: the spring takes the step x0 at t = 0
  IdaOptions o;
  o.t_end = t_end;
  o.output_interval = 1e-3;
  o.rtol = 1e-10;
  o.atol = 1e-14;  // m and m/s: x0 is 5e-4 .. 5e-3 m
  o.max_order = 5;  // smooth between the knee events: full order
  o.event_location = true;  // stop at the knee (off by default, see IdaOptions)
  o.error_test = ErrorTestScope::all;  // the stroke (an internal variable) included
  struct ForceWatch final : Observer {
    const Assembler* a;
    MaxwellRun* out;
    bool on_output(double t, std::span<const double> y, std::span<const double> yp) override {
      const Gathered g(*a, 1, y, yp);
      const Component& c = *a->system().components()[1];
      out->t.push_back(t);
      out->f.push_back(static_cast<const Connector&>(c).force(local_state(c, t, g.y, g.yp)));
      return true;
    }
  };
  MaxwellRun r;
  ForceWatch w;
  w.a = &a;
  w.out = &r;
  r.summary = IdaIntegrator(o).run(a, st.y, st.yp, &w);
  return r;
}

TEST(VehiclePartsDynamics, MaxwellWithLinearDamperRingsAsTheClosedForm) {
  // m = 1000 kg on k_s = 8.8 MN/m in series with c = 2.45 MN s/m: f rings at
  // sqrt(k/m - (k/2c)^2) = 93.8 rad/s and decays at k / 2c = 1.8 1/s.
  const double m = 1000.0, c = kYawDamperLow, x0 = 5e-4;
  const MaxwellRun r = run_maxwell(m, PiecewiseLinearCurve::linear(c), x0, 1.0);
  ASSERT_TRUE(r.summary.ok()) << r.summary.report();
  EXPECT_EQ(r.summary.root_stops, 0);  // a linear damper has no knee
  const double f0 = kYawDamperSeries * x0;
  const MaxwellBranch exact{kYawDamperSeries, c, m, 0.0, f0, -kYawDamperSeries * f0 / c};  // f' = k (0 - f0 / c)
  double worst = 0.0;
  for (std::size_t i = 0; i < r.t.size(); ++i) worst = std::max(worst, std::abs(r.f[i] - exact.force(r.t[i])));
  // About 15 cycles at rtol 1e-10: measured global error 3e-8 of f0; bound 1e-6 f0 (a wrong
  // cj term or sign in the Maxwell rows shifts the frequency or the decay at O(1)).
  EXPECT_LT(worst, 1e-6 * f0) << r.summary.report();
}

TEST(VehiclePartsDynamics, MaxwellYawDamperRelaxesAcrossTheKnee) {
  // The yaw damper's Maxwell element stretched by x0 = 5 mm at t = 0 (f0 = 44 kN, above the
  // knee force c1 v_k = 9.8 kN) on a mass so heavy (1e9 kg) that its end is held: the force
  // relaxes fast on the 50 kN s/m branch (time constant c2 / k_s = 5.7 ms) down to the
  // knee, then on the 2.45 MN s/m branch with time constant c1 / k_s = 0.278 s. Closed
  // form per branch (MaxwellBranch), f and f' continuous at the knee (g continuous).
  const double m = 1e9, x0 = 5e-3, k = kYawDamperSeries;
  const auto damper = PiecewiseLinearCurve::bilinear(kYawDamperLow, kYawDamperKnee, kYawDamperHigh);
  const MaxwellRun r = run_maxwell(m, damper, x0, 1.5);
  ASSERT_TRUE(r.summary.ok()) << r.summary.report();
  EXPECT_EQ(r.summary.root_stops, 1) << r.summary.report();  // the knee, once

  const double f0 = k * x0, knee_force = kYawDamperLow * kYawDamperKnee;
  const MaxwellBranch high{k, kYawDamperHigh, m, 0.0, f0, -k * damper.inverse(f0)};  // f' = k (0 - s')
  // Knee time by bisection on the (monotone) closed form: to 1e-15 s.
  double lo = 0.0, hi = 0.2;
  for (int i = 0; i < 100; ++i) ((high.force(0.5 * (lo + hi)) > knee_force) ? lo : hi) = 0.5 * (lo + hi);
  const double t_knee = 0.5 * (lo + hi);
  EXPECT_NEAR(t_knee, kYawDamperHigh / k * std::log((f0 - knee_force + kYawDamperHigh * kYawDamperKnee) /
                                                    (kYawDamperHigh * kYawDamperKnee)),
              1e-5);  // held-end estimate tau2 ln(...): off by 6e-7 s (the mass creeps); bound 1e-5 s
  const MaxwellBranch low{k, kYawDamperLow, m, t_knee, knee_force, high.rate(t_knee)};
  double worst = 0.0, worst_relaxation = 0.0;
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const double t = r.t[i];
    const double f = t < t_knee ? high.force(t) : low.force(t);
    worst = std::max(worst, std::abs(r.f[i] - f));
    if (t > t_knee + 0.05)  // pure relaxation with time constant c1 / k_s after the knee
      worst_relaxation = std::max(worst_relaxation,
                                  std::abs(r.f[i] - knee_force * std::exp(-(t - t_knee) * k / kYawDamperLow)));
  }
  // rtol 1e-10 on x, s (5 mm) gives force errors near k * 1e-12 m ~ 1e-5 N; the knee time
  // is located by IDA's root finder to about 1e-12 s and f' there is 3.5e4 N/s, and the
  // closed form's f'(t_knee) by a 1e-7 s central difference (error ~1e-9 relative).
  // Measured 4e-5 N; bound 1e-8 f0 = 4.4e-4 N.
  EXPECT_LT(worst, 1e-8 * f0) << r.summary.report();
  // Held-end relaxation: the heavy mass creeps (slow root c1 / m = 2.5e-3 1/s) and moves
  // at 1e-6 m/s at the knee, a 1e-3 relative trace (measured 8e-4); bound 3e-3 of the knee
  // force.
  EXPECT_LT(worst_relaxation, 3e-3 * knee_force);
}

// Potential energy of the table stopper at elongation d: the exact integral of the
// piecewise-linear table (trapezoids), written independently of the law.
double stopper_energy(double d) {
  const double p = std::abs(d) - kStopperGap;
  if (p <= 0.0) return 0.0;
  double e = 0.0, x_prev = 0.0, f_prev = 0.0;
  const std::size_t n = kStopperForces.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double x = kStopperDisplacements[i] - kStopperGap, f = kStopperForces[i];
    if (p <= x) {
      const double fp = f_prev + (f - f_prev) * (p - x_prev) / (x - x_prev);
      return e + 0.5 * (f_prev + fp) * (p - x_prev);
    }
    e += 0.5 * (f_prev + f) * (x - x_prev);
    x_prev = x;
    f_prev = f;
  }
  const double tail = (kStopperForces[n - 1] - kStopperForces[n - 2]) /
                      (kStopperDisplacements[n - 1] - kStopperDisplacements[n - 2]);
  return e + f_prev * (p - x_prev) + 0.5 * tail * (p - x_prev) * (p - x_prev);
}

TEST(VehiclePartsDynamics, TableStopperImpactsConserveEnergy) {
  // A 3 t truck frame at 0.5 m/s between the two sides of the lateral stopper (20 mm gap,
  // force table, no damping): each impact stores 375 J, more than the table's 333.5 J up
  // to 48 mm, so the stroke enters the extrapolated last slope. Energy
  // 1/2 m v^2 + V(d) is conserved, the rebound speed equals the impact speed, and the
  // maximum stroke solves V(d_max) = 1/2 m v0^2.
  const double m = 3.0e3, v0 = 0.5;
  System s;
  const BodyDofs b = add_body_dofs(s, "truck", "y", RotationKinematics::small);
  s.set_initial(b.dof[body_y], 0.0, v0);
  RigidBodyProperties p;
  p.mass = m;
  s.add<RigidBody>(b, p);
  s.add<Connector>(BodyPoint::on(b, {0.0, 0.0, 0.3}), BodyPoint::fixed(), Eigen::Vector3d::UnitY(),
                   std::make_shared<StopperLaw>(StopperLaw::table(kStopperGap, kStopperDisplacements, kStopperForces)));
  Assembler a(s);
  testing::State st(a);
  IdaOptions o;
  o.t_end = 0.5;
  o.output_interval = 1e-4;
  o.rtol = 1e-10;
  o.atol = 1e-13;
  o.max_order = 5;  // smooth between the events at every kink
  o.event_location = true;  // stop at every kink (off by default, see IdaOptions)
  o.error_test = ErrorTestScope::all;
  testing::Recorder rec({a.q_index(b.dof[body_y]), a.v_index(b.dof[body_y])});
  const RunSummary sum = IdaIntegrator(o).run(a, st.y, st.yp, &rec);
  ASSERT_TRUE(sum.ok()) << sum.report();
  const double E0 = 0.5 * m * v0 * v0;
  double drift = 0.0, d_max = 0.0, d_min = 0.0;
  for (const auto& row : rec.values) {
    drift = std::max(drift, std::abs(0.5 * m * row[1] * row[1] + stopper_energy(row[0]) - E0));
    d_max = std::max(d_max, row[0]);
    d_min = std::min(d_min, row[0]);
  }
  // rtol 1e-10 per step over 1775 steps and 24 restarts: measured drift 3.4e-9 E0; bound
  // 1e-7 E0. A wrong table segment or slope shows at 1e-2 E0 or more.
  EXPECT_LT(drift, 1e-7 * E0) << sum.report();
  // Max stroke in the tail: 333.5 J + 49 kN p + 1/2 (23.5 kN / 4 mm) p^2 = 375 J.
  const double tail = 23.5e3 / 0.004, table_energy = stopper_energy(0.048);
  EXPECT_NEAR(table_energy, 333.5, 1e-9);
  const double pen = (-49.0e3 + std::sqrt(49.0e3 * 49.0e3 + 2.0 * tail * (E0 - table_energy))) / tail;
  // Sampled every 1e-4 s: at the turning point the sampling error is at most a dt^2 / 2
  // with a = 54 kN / 3 t, i.e. 1e-7 m (measured 3e-9 and 1.6e-8 m); bound 5e-7 m.
  EXPECT_NEAR(d_max, 0.048 + pen, 5e-7);
  EXPECT_NEAR(d_min, -(0.048 + pen), 5e-7);
  // Rebound speed in the free flight at the end: measured 7e-10 relative; bound 1e-7.
  EXPECT_NEAR(std::abs(rec.values.back()[1]), v0, 1e-7 * v0);
  // Each impact crosses the gap and five knots in and out: 12 events; two impacts.
  EXPECT_EQ(sum.root_stops, 24) << sum.report();
}

}  // namespace
}  // namespace railquake
