// Issue 15, suspension limits: the air-spring bump / rebound stroke stops (StrokeStopLaw,
// vehicle/connector_law.h) and the anti-roll bar (vehicle/anti_roll_bar.h), each against
// something independent:
// - the stop's force-stroke curve against its table, worked out by hand, at a point in
//   every segment on both sides, at the table points and in the extrapolated tails;
// - every analytic Jacobian (the law through a Connector, the bar) against central finite
//   differences (system/jacobian_check.h) in every regime;
// - the assembled default car: the stops sit at zero stroke at the static equilibrium (the
//   levelled height), the bar adds exactly its stiffness to the linearised K, and the body's
//   roll stiffness on held trucks under a static roll moment is 4 k_z b2^2 + 2 k_bar - W_b h
//   (the last: the gravity stiffness of the finite-rotation car; none on small rotations);
// - a quarter body bouncing into both stops under IDA with event location: energy
//   conserved, turning points from the energy balance;
// - a large static roll moment on the car (wheelsets held laterally): the bump stop engages
//   and carries the table's force at its stroke, and the body rolls less than without stops;
// - the rolling modes of the default car with and without the bar (modal.h);
// - the vehicle file's new keys: read into their fields, pinned file:line:col messages.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstdio>
#include <string>
#include <vector>

#include <Eigen/LU>

#include "railquake/analysis/modal.h"
#include "railquake/elements/external_force.h"
#include "railquake/integrators/ida.h"
#include "railquake/io/model_file.h"
#include "railquake/io/vehicle_file.h"
#include "railquake/system/jacobian_check.h"
#include "railquake/vehicle/anti_roll_bar.h"
#include "railquake/vehicle/connector.h"
#include "railquake/vehicle/connector_law.h"
#include "railquake/elements/rigid_body.h"
#include "test_support.h"
#include "vehicle_support.h"

namespace railquake {
namespace {

using testing::random_vector;

// The default tables of car.h, written out here (not read from VehicleParameters) so that
// a changed default shows as a failure here too.
constexpr double kBumpGap = 0.040, kReboundGap = 0.060;  // m
const std::vector<double> kBumpStroke = {0.045, 0.050, 0.055, 0.060};       // m
const std::vector<double> kBumpForce = {2.5e3, 7.5e3, 15.0e3, 25.0e3};      // N
const std::vector<double> kReboundStroke = {0.065};                         // m
const std::vector<double> kReboundForce = {50.0e3};                         // N

StrokeStopLaw default_stops(double reference) {
  return StrokeStopLaw(reference, StrokeStop::table(kBumpGap, kBumpStroke, kBumpForce),
                       StrokeStop::table(kReboundGap, kReboundStroke, kReboundForce));
}

double law_force(const ConnectorLaw& law, double d) { return law.force(ConnectorMotion{0.0, d, 0.0, {}, {}}); }

// The static elongation of an air spring of the default car: -(32 t g / 4) / 200 kN/m.
const double kStatic = -(32.0e3 * 9.80665 / 4.0) / 2.0e5;

TEST(SuspensionLimitsLaw, StaticElongationOfTheDefaultCar) {
  // -0.39226600 m: 78.45 kN per air spring on 200 kN/m. Same arithmetic: 1e-15 m.
  EXPECT_NEAR(VehicleParameters{}.air_spring_static_elongation(), kStatic, 1e-15);
  EXPECT_NEAR(kStatic, -0.392266, 1e-6);
}

TEST(SuspensionLimitsLaw, ForceStrokeCurveFollowsTheTableOnBothSides) {
  const StrokeStopLaw law = default_stops(kStatic);
  auto f = [&](double stroke) { return law_force(law, kStatic + stroke); };
  // Free stroke, both sides of the static height, up to the gaps: exactly zero.
  // (The gaps themselves only to round-off: s = (d_ref + g) - d_ref is g to ~1e-17 m.)
  for (double s : {0.0, 0.02, -0.02, 0.0399, -0.0399, 0.0599}) EXPECT_EQ(f(s), 0.0) << s;
  EXPECT_NEAR(f(0.060), 0.0, 1e-9);
  EXPECT_NEAR(f(-0.040), 0.0, 1e-9);
  // Bump (compression, s < 0): pushes apart, tension negative. Hand interpolation of the
  // table (slopes 0.5, 1, 1.5, 2 MN/m; 2 MN/m beyond 60 mm). The numbers are short decimals
  // and the stroke is offset by kStatic = -0.39 m, so round-off in s is ~1e-16 m, times
  // 2e6 N/m: bound 1e-8 N.
  const double tol = 1e-8;
  EXPECT_NEAR(f(-0.0425), -1250.0, tol);            // segment 1: 0.5 MN/m x 2.5 mm
  EXPECT_NEAR(f(-0.0475), -5000.0, tol);            // segment 2: 2.5 kN + 1 MN/m x 2.5 mm
  EXPECT_NEAR(f(-0.0525), -11250.0, tol);           // segment 3: 7.5 kN + 1.5 MN/m x 2.5 mm
  EXPECT_NEAR(f(-0.0575), -20000.0, tol);           // segment 4: 15 kN + 2 MN/m x 2.5 mm
  EXPECT_NEAR(f(-0.0700), -25000.0 - 2.0e6 * 0.010, tol);  // tail: last slope continued
  for (std::size_t i = 0; i < kBumpStroke.size(); ++i)
    EXPECT_NEAR(f(-kBumpStroke[i]), -kBumpForce[i], tol) << i;  // the table points
  // Rebound (extension, s > 0): pulls together, tension positive; 10 MN/m past 60 mm.
  EXPECT_NEAR(f(0.0625), 25000.0, tol);
  EXPECT_NEAR(f(0.065), 50000.0, tol);
  EXPECT_NEAR(f(0.0700), 100000.0, tol);  // tail
  // Slopes: the segment's, the outer one at a knot (d is exact here only to round-off, so
  // points are taken mid-segment).
  auto k = [&](double stroke) {
    ConnectorLawPartials p;
    law.partials(ConnectorMotion{0.0, kStatic + stroke, 0.0, {}, {}}, 100.0, p);
    EXPECT_EQ(p.force_rate, 0.0);
    return p.force_displacement;
  };
  EXPECT_EQ(k(0.0), 0.0);
  // Slopes come from the table as (f_i - f_{i-1}) / (s_i - s_{i-1}): round-off of the
  // 5 mm differences, ~1e-15 relative; bound 1e-9 relative.
  EXPECT_NEAR(k(-0.0425), 0.5e6, 1e-3);
  EXPECT_NEAR(k(-0.0475), 1.0e6, 1e-3);
  EXPECT_NEAR(k(-0.0525), 1.5e6, 1e-3);
  EXPECT_NEAR(k(-0.0575), 2.0e6, 1e-3);
  EXPECT_NEAR(k(-0.08), 2.0e6, 1e-3);
  EXPECT_NEAR(k(0.0625), 10.0e6, 1e-2);
  EXPECT_NEAR(k(0.09), 10.0e6, 1e-2);
}

TEST(SuspensionLimitsLaw, OneSidedAndBilinearStops) {
  // Only a rebound stop, a second stiffness: nothing in compression whatever the stroke.
  const StrokeStopLaw rebound_only(0.1, std::nullopt, StrokeStop::bilinear(0.02, 3.0e6));
  EXPECT_EQ(law_force(rebound_only, 0.1 - 0.5), 0.0);
  EXPECT_NEAR(law_force(rebound_only, 0.1 + 0.05), 3.0e6 * 0.03, 1e-8);  // round-off on 9e4 N
  EXPECT_EQ(rebound_only.num_roots(), 1);
  // Only a bump stop with zero gap: acts from the reference down.
  const StrokeStopLaw bump_only(0.0, StrokeStop::bilinear(0.0, 1.0e6), std::nullopt);
  EXPECT_EQ(law_force(bump_only, 1e-3), 0.0);
  EXPECT_NEAR(law_force(bump_only, -1e-3), -1.0e3, 1e-9);
  EXPECT_EQ(bump_only.num_roots(), 1);
}

TEST(SuspensionLimitsLaw, RootsAreSignedAtEveryKink) {
  const StrokeStopLaw law = default_stops(kStatic);
  ASSERT_EQ(law.num_roots(), 2 + 5);  // rebound: gap + 1 knot; bump: gap + 4 knots
  std::array<double, 7> g{};
  // Rebound first: s - 0.060, s - 0.065; then bump: s + 0.040, s + 0.045, ..., s + 0.060.
  law.roots(ConnectorMotion{0.0, kStatic - 0.052, 0.0, {}, {}}, g);
  EXPECT_LT(g[0], 0.0);
  EXPECT_LT(g[1], 0.0);
  EXPECT_LT(g[2], 0.0);  // past the bump gap (s + 0.040 < 0)
  EXPECT_LT(g[3], 0.0);
  EXPECT_LT(g[4], 0.0);  // past 50 mm
  EXPECT_GT(g[5], 0.0);  // not yet 55 mm
  EXPECT_GT(g[6], 0.0);
  // Each root is zero exactly at its kink: the stroke where it vanishes is the kink's.
  law.roots(ConnectorMotion{0.0, kStatic, 0.0, {}, {}}, g);
  const double kinks[] = {0.060, 0.065, -0.040, -0.045, -0.050, -0.055, -0.060};
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(g[static_cast<std::size_t>(i)], -kinks[i], 1e-15) << i;
}

TEST(SuspensionLimitsLaw, RejectsBadParameters) {
  auto expect_invalid = [](auto make, const std::string& fragment) {
    try {
      make();
      ADD_FAILURE() << "no exception; expected one mentioning '" << fragment << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  expect_invalid([] { StrokeStop::table(-0.01, {0.05}, {1e3}); }, "stroke stop table: gap = -0.01");
  expect_invalid([] { StrokeStop::table(0.04, {0.03}, {1e3}); }, "displacements[0] = 0.03");
  expect_invalid([] { StrokeStop::table(0.04, {0.05, 0.06}, {1e3, 1e3}); }, "forces[1] = 1000");
  expect_invalid([] { StrokeStop::table(0.04, {}, {}); }, "as many forces");
  expect_invalid([] { StrokeStop::bilinear(0.04, 0.0); }, "stiffness = 0");
  expect_invalid([] { StrokeStopLaw(0.0, std::nullopt, std::nullopt); }, "neither");
  expect_invalid([] { StrokeStopLaw(NAN, StrokeStop::bilinear(0.0, 1.0), std::nullopt); }, "reference = nan");
  expect_invalid([] { StrokeStopLaw(0.0, StrokeStop{-1.0, PiecewiseLinearCurve::linear(1.0)}, std::nullopt); },
                 "bump gap = -1");
  expect_invalid([] { StrokeStopLaw(0.0, std::nullopt, StrokeStop{}); }, "rebound contact curve is identically zero");
}

// --- Jacobians ----------------------------------------------------------------------------

using testing::local_state;

// Tolerance 1e-6 on the row-scaled error, as in vehicle_parts_test.cpp: the law is linear
// within a segment, so central differences (h = 1e-8 where |x| is small) have no truncation
// error, only round-off O(eps |F| / h) ~ 1e-8 of the row scale; a wrong entry or sign
// shows at O(1). Points are placed mid-segment, >= 2.5 mm from any kink, far beyond h.
TEST(SuspensionLimitsJacobian, StopThroughAConnectorInEveryRegime) {
  System system;
  const BodyDofs body = add_body_dofs(system, "body", "y z roll pitch yaw");
  const BodyDofs truck = add_body_dofs(system, "truck1", "y z roll pitch yaw");
  // The left air spring of the front truck (car.cpp's points).
  const BodyPoint a = BodyPoint::on(body, {8.75, 1.23, 0.90 - 1.52});
  const BodyPoint b = BodyPoint::on(truck, {0.0, 1.23, 0.90 - 0.51});
  const Connector stop(a, b, Eigen::Vector3d::UnitZ(), std::make_shared<StrokeStopLaw>(default_stops(kStatic)));
  // The body's z DOF: its coefficient along e_z is 1 under any rotation of the body, so
  // shifting it sets d.
  const int z_body = static_cast<int>(std::find(stop.dofs().begin(), stop.dofs().end(), body.dof[body_z]) -
                                      stop.dofs().begin());
  ASSERT_LT(z_body, stop.num_dofs());
  const Eigen::VectorXd yp = random_vector(stop.num_cols(), 0.1, 41);
  int checked = 0;
  for (double s : {0.0, 0.03, -0.03, -0.0425, -0.0475, -0.0525, -0.0575, -0.07, 0.0625, 0.08}) {
    Eigen::VectorXd y = random_vector(stop.num_cols(), 0.005, 42);
    const double d_now = stop.relative_displacement(local_state(stop, 0.3, y, yp));
    y[z_body] += kStatic + s - d_now;
    const double d = stop.relative_displacement(local_state(stop, 0.3, y, yp));
    ASSERT_NEAR(d, kStatic + s, 1e-12);
    const auto r = check_component_jacobian(stop, 0.3, y, yp, 250.0);
    EXPECT_TRUE(r.ok) << "stroke " << s << ": " << r.report();
    ++checked;
  }
  EXPECT_EQ(checked, 10);
}

TEST(SuspensionLimitsJacobian, AntiRollBarWithAndWithoutDamping) {
  System system;
  const BodyDofs body = add_body_dofs(system, "body", "y z roll pitch yaw");
  const BodyDofs truck = add_body_dofs(system, "truck1", "y z roll pitch yaw");
  for (double c : {0.0, 3.0e4}) {
    const AntiRollBar bar(body, truck, 2.0e6, c);
    ASSERT_EQ(bar.num_dofs(), 2);
    EXPECT_EQ(bar.dofs()[0], body.dof[body_roll]);
    EXPECT_EQ(bar.dofs()[1], truck.dof[body_roll]);
    const Eigen::VectorXd y = random_vector(bar.num_cols(), 0.05, 51), yp = random_vector(bar.num_cols(), 0.1, 52);
    const auto r = check_component_jacobian(bar, 0.0, y, yp, 250.0);
    EXPECT_TRUE(r.ok) << "damping " << c << ": " << r.report();
    // Every non-zero entry lies in jacobian_structure(), and every structural entry is used.
    const auto structure = bar.jacobian_structure();
    EXPECT_EQ(structure.size(), c > 0.0 ? 8u : 4u);
    for (int i = 0; i < r.J_analytic.rows(); ++i)
      for (int j = 0; j < r.J_analytic.cols(); ++j) {
        const bool listed = std::find(structure.begin(), structure.end(), std::make_pair(i, j)) != structure.end();
        EXPECT_EQ(listed, r.J_analytic(i, j) != 0.0) << i << "," << j;
      }
    // Residual by hand: +M on the body's roll row, -M on the truck's (exact arithmetic of
    // the same two products: 1e-9 N m on moments of 1e5 N m).
    Eigen::VectorXd res(2);
    ASSERT_EQ(bar.residual(local_state(bar, 0.0, y, yp), res), EvalStatus::ok);
    const double m = 2.0e6 * (y[0] - y[1]) + c * (y[2] - y[3]);
    EXPECT_NEAR(res[0], m, 1e-9);
    EXPECT_NEAR(res[1], -m, 1e-9);
  }
  EXPECT_THROW(AntiRollBar(body, truck, 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(AntiRollBar(body, truck, -1.0), std::invalid_argument);
  EXPECT_THROW(AntiRollBar(body, truck, 1.0, NAN), std::invalid_argument);
  EXPECT_THROW(AntiRollBar(body, body, 1.0), std::invalid_argument);
  const BodyDofs no_roll = add_body_dofs(system, "slider", "y z");
  EXPECT_THROW(AntiRollBar(body, no_roll, 1.0), std::invalid_argument);
}

// --- dynamics ----------------------------------------------------------------------------

// The potential of the default stops at stroke s, integrated here by hand: the trapezoids
// of the table, then the tail's triangle and rectangle.
double stop_energy(double s) {
  auto side = [](double x, double gap, const std::vector<double>& stroke, const std::vector<double>& force,
                 double tail) {
    double e = 0.0, x0 = gap, f0 = 0.0;
    for (std::size_t i = 0; i < stroke.size(); ++i) {
      if (x <= x0) return e;
      const double x1 = std::min(x, stroke[i]);
      const double f1 = f0 + (force[i] - f0) * (x1 - x0) / (stroke[i] - x0);
      e += 0.5 * (f0 + f1) * (x1 - x0);
      if (x <= stroke[i]) return e;
      x0 = stroke[i];
      f0 = force[i];
    }
    return e + f0 * (x - x0) + 0.5 * tail * (x - x0) * (x - x0);
  };
  return s >= 0.0 ? side(s, kReboundGap, kReboundStroke, kReboundForce, 1.0e7)
                  : side(-s, kBumpGap, kBumpStroke, kBumpForce, 2.0e6);
}

TEST(SuspensionLimitsDynamics, AQuarterBodyBouncesIntoBothStopsAndConservesEnergy) {
  // A quarter of the car body (8 t) on one air spring (200 kN/m) and its stops, no gravity
  // and no damping, so the reference is the spring's rest (0): started at 0.35 m/s down, it
  // stores 490 J, which takes it past the bump gap into the table's fourth segment (the
  // spring alone holds 302.5 J at 55 mm, the table 87.5 J up to 55 mm), then up past the
  // 60 mm rebound gap into the 10 MN/m cable (360 J in the spring at 60 mm). IDA stops at
  // every kink (event location), so each segment is integrated smoothly.
  const double m = 8.0e3, k = 2.0e5, v0 = -0.35;
  System sys;
  const BodyDofs b = add_body_dofs(sys, "body", "z");
  sys.set_initial(b.dof[body_z], 0.0, v0);
  RigidBodyProperties p;
  p.mass = m;
  p.gravity = 0.0;
  sys.add<RigidBody>(b, p);
  const BodyPoint at = BodyPoint::on(b, Eigen::Vector3d::Zero());
  sys.add<Connector>(at, BodyPoint::fixed(), Eigen::Vector3d::UnitZ(), std::make_shared<LinearSpringDamperLaw>(k, 0.0));
  sys.add<Connector>(at, BodyPoint::fixed(), Eigen::Vector3d::UnitZ(), std::make_shared<StrokeStopLaw>(default_stops(0.0)));
  Assembler a(sys);
  testing::State st(a);
  IdaOptions o;
  o.t_end = 1.2;  // down into the bump stop, up into the rebound stop, down again
  o.output_interval = 1e-4;
  o.rtol = 1e-10;
  o.atol = 1e-13;
  o.max_order = 5;
  o.event_location = true;
  o.error_test = ErrorTestScope::all;
  testing::Recorder rec({a.q_index(b.dof[body_z]), a.v_index(b.dof[body_z])});
  const RunSummary sum = IdaIntegrator(o).run(a, st.y, st.yp, &rec);
  ASSERT_TRUE(sum.ok()) << sum.report();
  const double E0 = 0.5 * m * v0 * v0;
  double drift = 0.0, z_max = 0.0, z_min = 0.0;
  for (const auto& row : rec.values) {
    drift = std::max(drift, std::abs(0.5 * m * row[1] * row[1] + 0.5 * k * row[0] * row[0] + stop_energy(row[0]) - E0));
    z_max = std::max(z_max, row[0]);
    z_min = std::min(z_min, row[0]);
  }
  // As VehiclePartsDynamics.TableStopperImpactsConserveEnergy: rtol 1e-10 per step,
  // measured drift 9.4e-9 E0, bound 1e-7 E0; a wrong segment, slope or side
  // shows at 1e-2 E0 or more (the smallest segment's energy, 6.25 J, is 1.3e-2 E0).
  EXPECT_LT(drift, 1e-7 * E0) << sum.report();
  // Turning points from the energy balance, solved by hand in their segments:
  //   bump, segment 4 (55-60 mm, 2 MN/m from 15 kN):
  //     1/2 k x^2 + 87.5 J + 15 kN (x - 55 mm) + 1/2 2e6 (x - 55 mm)^2 = E0
  //   rebound, cable (10 MN/m from 60 mm): 1/2 k x^2 + 1/2 1e7 (x - 60 mm)^2 = E0.
  auto root = [](double A, double B, double C) { return (-B + std::sqrt(B * B - 4 * A * C)) / (2 * A); };
  const double u = root(0.5 * k + 1.0e6, k * 0.055 + 15.0e3, 0.5 * k * 0.055 * 0.055 + 87.5 - E0);
  const double w = root(0.5 * k + 5.0e6, k * 0.060, 0.5 * k * 0.060 * 0.060 - E0);
  EXPECT_NEAR(stop_energy(-0.055), 87.5, 1e-9);  // 6.25 + 25 + 56.25 J
  ASSERT_GT(u, 0.0);
  ASSERT_LT(u, 0.005);
  ASSERT_GT(w, 0.0);
  ASSERT_LT(w, 0.005);
  // Sampled every 1e-4 s: at a turning point the sampling error is at most a dt^2 / 2,
  // a <= (k x + stop force) / m ~ 35 m/s^2 (bump) and 7 m/s^2 (rebound): 2e-7 m (measured
  // 1.8e-9 and 5.2e-9 m: 58.37 mm of bump, 64.01 mm of rebound); bound 5e-7 m.
  EXPECT_NEAR(z_min, -(0.055 + u), 5e-7);
  EXPECT_NEAR(z_max, 0.060 + w, 5e-7);
  std::printf("drift %.2e E0, bump turning point %+.1e m, rebound %+.1e m, %ld root stops\n", drift / E0,
              z_min + (0.055 + u), z_max - (0.060 + w), static_cast<long>(sum.root_stops));
  RecordProperty("bump_max_stroke_m", std::to_string(-z_min));
  RecordProperty("rebound_max_stroke_m", std::to_string(z_max));
  // Events: the bump (gap and knots 45, 50, 55 mm, in and out) at least once, the rebound
  // gap in and out at least once (measured 14: the second descent enters the bump again).
  EXPECT_GE(sum.root_stops, 8 + 2) << sum.report();
}

// --- the assembled car --------------------------------------------------------------------

VehicleParameters without_bar() {
  VehicleParameters p;
  p.anti_roll_bar_stiffness = 0.0;
  p.anti_roll_bar_damping = 0.0;
  return p;
}

int count_named(const System& s, const std::string& fragment) {
  int n = 0;
  for (const auto& c : s.components()) n += c->name().find(fragment) != std::string::npos;
  return n;
}

TEST(SuspensionLimitsCar, StopsAtZeroStrokeAtTheStaticEquilibrium) {
  testing::TrainOnRails t(PrescribedRailsSpec{}, 0.0);
  EXPECT_EQ(count_named(t.system, ".air_spring_stop."), 4);
  EXPECT_EQ(count_named(t.system, ".anti_roll_bar"), 2);
  int stops = 0;
  for (std::size_t i = 0; i < t.system.components().size(); ++i) {
    const auto* c = dynamic_cast<const Connector*>(t.system.components()[i].get());
    if (!c || c->name().find(".air_spring_stop.") == std::string::npos) continue;
    const auto& law = dynamic_cast<const StrokeStopLaw&>(c->law());
    EXPECT_NEAR(law.reference(), kStatic, 1e-15);
    // Gather the connector's local state from the global one.
    const int nd = c->num_dofs();
    Eigen::VectorXd y(c->num_cols()), yp = Eigen::VectorXd::Zero(c->num_cols());
    for (int k = 0; k < nd; ++k) {
      y[k] = t.y[static_cast<std::size_t>(t.assembler->q_index(c->dofs()[static_cast<std::size_t>(k)]))];
      y[nd + k] = t.y[static_cast<std::size_t>(t.assembler->v_index(c->dofs()[static_cast<std::size_t>(k)]))];
    }
    const LocalState s = local_state(*c, 0.0, y, yp);
    // The static solve converges to 1e-6 N on forces ~1e5 N; the air spring's 200 kN/m
    // then places the stroke to ~1e-11 m. Bound 1e-6 m: far inside the 40 mm gap, and a
    // wrong reference (the unloaded spring: 0.39 m off) fails by 5 orders.
    EXPECT_NEAR(c->relative_displacement(s) - kStatic, 0.0, 1e-6) << c->name();
    EXPECT_EQ(c->force(s), 0.0) << c->name();
    ++stops;
  }
  EXPECT_EQ(stops, 4);

  VehicleParameters off = without_bar();
  off.air_spring_stops = false;
  testing::TrainOnRails t0(PrescribedRailsSpec{}, 0.0, 1, off);
  EXPECT_EQ(count_named(t0.system, ".air_spring_stop."), 0);
  EXPECT_EQ(count_named(t0.system, ".anti_roll_bar"), 0);
  // Same static state with and without them (they carry nothing at rest): 1e-9 m, the
  // static solves' own accuracy on a 1e-6 N residual over stiffnesses >= 2e5 N/m.
  ASSERT_EQ(t0.y.size(), t.y.size());
  for (std::size_t i = 0; i < t.y.size(); ++i) EXPECT_NEAR(t.y[i], t0.y[i], 1e-9) << i;
}

// K over the given DOF names (others held), linearised at the static state.
Eigen::MatrixXd stiffness(testing::TrainOnRails& t, const std::vector<std::string>& dofs) {
  ModalOptions o;
  o.dofs = dofs;
  const LinearisedSystem l = linearise(*t.assembler, 0.0, t.y, t.yp, o);
  EXPECT_TRUE(l.ok()) << l.message;
  return l.K;
}

TEST(SuspensionLimitsCar, AntiRollBarAddsExactlyItsRollStiffness) {
  testing::TrainOnRails with(PrescribedRailsSpec{}, 0.0);
  testing::TrainOnRails without(PrescribedRailsSpec{}, 0.0, 1, without_bar());
  const std::vector<std::string> dofs = {"car1.body.y", "car1.body.roll", "car1.truck1.roll", "car1.truck2.roll"};
  const Eigen::MatrixXd dK = stiffness(with, dofs) - stiffness(without, dofs);
  const double k = VehicleParameters{}.anti_roll_bar_stiffness;
  // The bar carries no static load, so both static states agree (to 1e-9 m, above) and K
  // differs by the bar alone: +2k on the body roll (two bars), +k on each truck roll, -k
  // between; nothing on the body's y. Bound 1e-6 k: the difference of two K entries of
  // ~1e7 (contact and primary) each exact to round-off times the static states' 1e-9 m
  // difference through the Hertz curvature.
  Eigen::MatrixXd want = Eigen::MatrixXd::Zero(4, 4);
  want(1, 1) = 2 * k;
  want(2, 2) = want(3, 3) = k;
  want(1, 2) = want(2, 1) = want(1, 3) = want(3, 1) = -k;
  EXPECT_LT((dK - want).cwiseAbs().maxCoeff(), 1e-6 * k) << "dK =\n" << dK;
}

TEST(SuspensionLimitsCar, BodyRollStiffnessOnHeldTrucksUnderAStaticMoment) {
  // A static roll moment M on the body, the trucks held (only the body's DOFs kept): the
  // body sways and rolls, K x = M e_roll. The closed form is
  //   M / roll = 4 k_z b2^2 + 2 k_bar - W_b h,   h = body_cg_height - air_spring_height
  // (the four air springs' vertical pairs at +-b2 and the two bars; the lateral springs'
  // roll stiffness 4 k_y h^2 is cancelled exactly by the sway they allow, the stops and the
  // lateral stopper are in their free ranges, the yaw dampers and longitudinal springs see
  // no roll). The last term is the finite-rotation car's gravity (pendulum) stiffness: the
  // air springs, compressed by W_b / 4 each, hold the body at points h = 0.62 m below its
  // CG, and their lever arms turn with it (connector.h's geometric stiffness f H, with
  // H_roll,roll = -r_z = h per spring): -W_b h = -194.56 kN m/rad. The small-rotation car
  // (finite_rotations = false, H = 0) has none.
  // Measured (finite): 5 015 756.064 N m/rad with the bars, 1 015 756.064 without, the
  // closed form's 5 210 320 and 1 210 320 (4 k_z b2^2 = 1.21032 MN m/rad) less 194 563.936;
  // the small-rotation car: 5 210 320 and 1 210 320.
  // Tolerance 1e-9 relative on both: K is analytic (no differences); its one state-dependent
  // entry, the gravity term, is the air springs' static tension, which the static solve
  // gives to its 1e-6 N residual on 78 kN (1e-11); the 5x5 solve adds round-off. A missing
  // or doubled gravity term is off by 3.9e-2 (with bars) or 0.19 (without).
  const VehicleParameters p;
  const std::vector<std::string> body = {"car1.body.y", "car1.body.z", "car1.body.roll", "car1.body.pitch",
                                         "car1.body.yaw"};
  const double moment = 1.0e4;  // N m
  const double W_b = p.body_mass * kStandardGravity, h = p.body_cg_height - p.air_spring_height;
  for (bool finite : {true, false}) {
    for (double k_bar : {p.anti_roll_bar_stiffness, 0.0}) {
      VehicleParameters q = p;
      q.anti_roll_bar_stiffness = k_bar;
      q.finite_rotations = finite;
      testing::TrainOnRails t(PrescribedRailsSpec{}, 0.0, 1, q);
      const Eigen::MatrixXd K = stiffness(t, body);
      Eigen::VectorXd f = Eigen::VectorXd::Zero(5);
      f[2] = moment;
      const Eigen::VectorXd x = K.fullPivLu().solve(f);
      const double k_roll = moment / x[2];
      const double want = 4 * p.air_spring_vertical * p.air_spring_half_span * p.air_spring_half_span + 2 * k_bar -
                          (finite ? W_b * h : 0.0);
      EXPECT_NEAR(k_roll / want, 1.0, 1e-9) << (finite ? "finite" : "small") << " rotations, k_bar " << k_bar
                                            << ": " << k_roll << " N m/rad against " << want;
      char value[32];
      std::snprintf(value, sizeof value, "%.3f", k_roll);
      RecordProperty(std::string("body_roll_stiffness_") + (k_bar > 0 ? "with_bar" : "without_bar") +
                         (finite ? "" : "_small_rotations"),
                     value);
      std::printf("%s rotations, k_bar %.0f: k_roll %.3f N m/rad, closed form %.3f, relative %.2e\n",
                  finite ? "finite" : "small", k_bar, k_roll, want, k_roll / want - 1.0);
    }
  }
}

// The lateral spring to ground that holds each wheelset of a RolledCar, N/m.
constexpr double kWheelsetHold = 1.0e8;

// A car whose body carries a constant roll moment, at its (non-linear) static equilibrium,
// its wheelsets held laterally by stiff springs to the ground (centre to a fixed point,
// along y). Why: a car standing still has no lateral stiffness inside the flange clearance
// (conical treads: the two wheels' lateral contact components cancel at equal loads),
// while the roll moment unloads one side: N_L != N_R tilts that balance by ~(N_R - N_L)
// gamma, 496 N per wheelset here (small rotations 409 N), which only the flange would carry.
// Without the hold the static solve fails (KINSOL line search, measured at 50 kN m on both
// the finite- and the small-rotation car at this commit): Newton from the centred guess
// meets that neutral plateau. The springs carry the force with a 5 um shift (measured),
// against the 6 mm clearance; the body's roll on its trucks does not depend on it (the
// test checks this against a ten times stiffer hold).
struct RolledCar {
  System system;
  TrainHandles handles;
  std::unique_ptr<Assembler> assembler;
  std::vector<double> y, yp;
  RolledCar(const VehicleParameters& p, double moment, double hold = kWheelsetHold) {
    handles = build_train(system, p, TrainSpec{1, 0.0, 1, 0.0}, std::make_shared<PrescribedRails>(PrescribedRailsSpec{}));
    system.add<ExternalForce>(handles.cars[0].body.dof[body_roll], make_constant(moment)).set_name("roll_moment");
    for (std::size_t i = 0; i < handles.cars[0].wheelsets.size(); ++i)
      system
          .add<Connector>(BodyPoint::on(handles.cars[0].wheelsets[i], Eigen::Vector3d::Zero()), BodyPoint::fixed(),
                          Eigen::Vector3d::UnitY(), std::make_shared<LinearSpringDamperLaw>(hold, 0.0))
          .set_name("car1.ws" + std::to_string(i + 1) + ".lateral_hold");
    assembler = std::make_unique<Assembler>(system);
    y.assign(static_cast<std::size_t>(assembler->size()), 0.0);
    yp = y;
    assembler->initial_state(y, yp);
    StaticOptions o = train_static_options();
    o.function_tolerance = 1e-6;
    const RunSummary s = solve_train_static(*assembler, p, handles, y, yp, o);
    EXPECT_EQ(s.reason, TerminationReason::completed) << s.report();
  }
  double q(DofId d) const { return y[static_cast<std::size_t>(assembler->q_index(d))]; }
  double relative_roll(int truck) const {
    return q(handles.cars[0].body.dof[body_roll]) - q(handles.cars[0].trucks[static_cast<std::size_t>(truck)].dof[body_roll]);
  }
  // (stroke from static, force) of a stop connector.
  std::pair<double, double> stop(const std::string& name) const {
    for (const auto& c : system.components()) {
      if (c->name() != name) continue;
      const auto& conn = dynamic_cast<const Connector&>(*c);
      const int nd = conn.num_dofs();
      Eigen::VectorXd yl(conn.num_cols()), ypl = Eigen::VectorXd::Zero(conn.num_cols());
      for (int k = 0; k < nd; ++k) {
        yl[k] = q(conn.dofs()[static_cast<std::size_t>(k)]);
        yl[nd + k] = 0.0;
      }
      const LocalState s = local_state(conn, 0.0, yl, ypl);
      return {conn.relative_displacement(s) - kStatic, conn.force(s)};
    }
    ADD_FAILURE() << "no component " << name;
    return {0.0, 0.0};
  }
};

// The bump table, interpolated here by hand (independent of PiecewiseLinearCurve).
double bump_table(double compression) {
  double s_prev = kBumpGap, f_prev = 0.0;
  for (std::size_t i = 0; i < kBumpStroke.size(); ++i) {
    if (compression <= kBumpStroke[i])
      return f_prev + (kBumpForce[i] - f_prev) * (compression - s_prev) / (kBumpStroke[i] - s_prev);
    s_prev = kBumpStroke[i];
    f_prev = kBumpForce[i];
  }
  return kBumpForce.back() + 2.0e6 * (compression - kBumpStroke.back());
}

TEST(SuspensionLimitsCar, LargeRollMomentEngagesTheBumpStop) {
  // No bar, so that the air springs alone resist roll: 4 k_z b2^2 = 1.21 MN m/rad, less the
  // finite-rotation car's gravity stiffness W_b h = 0.19 MN m/rad. A +48 kN m moment
  // (positive roll lifts the left side, +y up: the right air springs compress) rolls the
  // body on its trucks 0.0485 rad without stops (measured; 0.0397 on small rotations): 60
  // (49) mm at the air springs, past the 40 mm bump clearance. With the stops the right
  // side goes 45.1 mm (42.5) into the bump stop, whose push lifts the body, so the left
  // side extends 58.3 mm (48.8), short of the 60 mm rebound clearance (at the 50 kN m of
  // the small-rotation calibration the finite car's left side reaches 60.01 mm and touches
  // the rebound stop). Both cars, the wheelsets held laterally (RolledCar).
  for (bool finite : {true, false}) {
    VehicleParameters p = without_bar();
    p.finite_rotations = finite;
    const std::string tag = finite ? "" : "_small_rotations";
    const double moment = 4.8e4;
    RolledCar free_car([&] { VehicleParameters q = p; q.air_spring_stops = false; return q; }(), moment);
    RolledCar stopped(p, moment);
    const double roll_free = free_car.relative_roll(0), roll_stopped = stopped.relative_roll(0);
    RecordProperty("relative_roll_without_stops_rad" + tag, std::to_string(roll_free));
    RecordProperty("relative_roll_with_stops_rad" + tag, std::to_string(roll_stopped));
    EXPECT_GT(roll_free * p.air_spring_half_span, 0.045) << tag;  // past the bump gap without stops
    EXPECT_LT(roll_stopped, roll_free) << tag;
    // The hold does not shape the result: ten times stiffer, the same roll on the trucks.
    // The wheelsets move ~5 um on 1e8 N/m; the trucks' lateral position follows them, their
    // roll hardly: measured difference 1.6e-8 rad (4e-7 relative) on finite rotations,
    // 1e-17 on small ones; bound 1e-5 relative.
    RolledCar stiffer(p, moment, 10.0 * kWheelsetHold);
    EXPECT_NEAR(stiffer.relative_roll(0), roll_stopped, 1e-5 * roll_stopped) << tag;
    std::printf("%s rotations: relative roll %.6f rad without stops, %.6f with (stiffer hold: %+.1e)\n",
                finite ? "finite" : "small", roll_free, roll_stopped, stiffer.relative_roll(0) - roll_stopped);
    for (const char* truck : {"truck1", "truck2"}) {
      const auto [s_right, f_right] = stopped.stop(std::string("car1.") + truck + ".air_spring_stop.right");
      const auto [s_left, f_left] = stopped.stop(std::string("car1.") + truck + ".air_spring_stop.left");
      // Right side compressed past the gap: the stop pushes (tension < 0) with the table's
      // force at its stroke. Tolerance 1e-6 relative: the static solve's 1e-6 N residual.
      EXPECT_LT(s_right, -kBumpGap) << truck << tag;
      EXPECT_NEAR(-f_right, bump_table(-s_right), 1e-6 * std::abs(f_right) + 1e-3) << truck << tag;
      // Left side extended, but not to the 60 mm rebound clearance: free.
      EXPECT_GT(s_left, 0.0) << truck << tag;
      EXPECT_LT(s_left, kReboundGap) << truck << tag;
      EXPECT_EQ(f_left, 0.0) << truck << tag;
      RecordProperty(std::string(truck) + "_bump_stroke_m" + tag, std::to_string(s_right));
      RecordProperty(std::string(truck) + "_bump_force_N" + tag, std::to_string(f_right));
      std::printf("  %s: bump stroke %.6f m, stop force %.3f N (table %.3f N); left stroke %.6f m\n", truck,
                  s_right, f_right, -bump_table(-s_right), s_left);
    }
  }
}

// --- rolling modes -----------------------------------------------------------------------

using testing::BodyMode;
using testing::body_rolling_modes;

std::pair<BodyMode, BodyMode> lower_and_upper(testing::TrainOnRails& t) {
  const auto modes = body_rolling_modes(t);
  const BodyMode* lower = nullptr;
  const BodyMode* upper = nullptr;
  for (const auto& m : modes) {
    if (m.lower && !lower) lower = &m;
    if (!m.lower && !upper) upper = &m;
  }
  EXPECT_NE(lower, nullptr);
  EXPECT_NE(upper, nullptr);
  return {lower ? *lower : BodyMode{}, upper ? *upper : BodyMode{}};
}

TEST(SuspensionLimitsModes, AntiRollBarRaisesTheUpperCentreRoll) {
  // Measured at 75 m/s (Hz, damping ratio):
  //                      finite rotations     small rotations
  //   lower, with bar    0.6845  0.0806       0.6912  0.0806
  //   upper, with bar    1.1935  0.1706       1.2168  0.1643
  //   lower, no bar      0.4927  0.1823       0.5342  0.1544
  //   upper, no bar      0.8986  0.1763       0.9184  0.1827
  // The finite car's gravity stiffness -W_b h (194.6 kN m/rad, against the body's 1.21 MN
  // m/rad on its air springs alone) softens every roll: most the lower-centre one without
  // the bar (-7.8 %), whose roll stiffness is the smallest, 1.0-2.2 % the others.
  std::array<std::array<BodyMode, 4>, 2> measured{};  // [finite, small][lw, uw, l0, u0]
  for (bool finite : {true, false}) {
    VehicleParameters p, p0 = without_bar();
    p.finite_rotations = p0.finite_rotations = finite;
    testing::TrainOnRails with(PrescribedRailsSpec{}, 75.0, 1, p);
    testing::TrainOnRails without(PrescribedRailsSpec{}, 75.0, 1, p0);
    const auto [lw, uw] = lower_and_upper(with);
    const auto [l0, u0] = lower_and_upper(without);
    measured[finite ? 0 : 1] = {lw, uw, l0, u0};
    const std::string tag = finite ? "" : "_small_rotations";
    for (const auto& [name, m] : {std::pair{"lower_with_bar", lw}, {"upper_with_bar", uw},
                                  {"lower_without_bar", l0}, {"upper_without_bar", u0}}) {
      RecordProperty(std::string(name) + tag + "_hz", std::to_string(m.frequency));
      RecordProperty(std::string(name) + tag + "_damping", std::to_string(m.damping));
      std::printf("%-6s %-18s %.4f Hz  damping %.4f  (y+roll share %.2f)\n", finite ? "finite" : "small", name,
                  m.frequency, m.damping, m.share);
    }
    // Without the bar: the bands of car_modes_test.cpp (the stops are in their free range
    // at the static state, so they change nothing linear).
    EXPECT_GT(l0.frequency, 0.4) << tag;
    EXPECT_LT(l0.frequency, 0.7) << tag;
    EXPECT_GT(u0.frequency, 0.8) << tag;
    EXPECT_LT(u0.frequency, 1.3) << tag;
    // With the default bar (2 MN m/rad per truck) both rolls stiffen. The upper-centre roll
    // must rise clearly: ratio measured 1.328 (finite) and 1.325 (small), bound 1.25, which
    // a bar of half the stiffness (1 MN m/rad per truck, as if one of the two were missing)
    // fails: its upper-centre roll lies at 1.079 Hz (small: 1.101), ratio 1.20 on both. It
    // stays below the paper's ~1.3 Hz (3 MN m/rad: 1.287 Hz, small 1.313, with the
    // lower-centre roll at 0.699 and 0.704 Hz). The lower-centre roll (mostly sway on the
    // lateral springs) stays below the paper's 0.7 Hz.
    EXPECT_GT(uw.frequency / u0.frequency, 1.25) << tag;
    EXPECT_LT(uw.frequency, 1.6) << tag;
    EXPECT_GT(lw.frequency, l0.frequency) << tag;
    EXPECT_LT(lw.frequency, 0.7) << tag;
    // All four damped (the air springs' vertical dampers and the lateral dampers act).
    for (double z : {lw.damping, uw.damping, l0.damping, u0.damping}) {
      EXPECT_GT(z, 0.0) << tag;
      EXPECT_LT(z, 1.0) << tag;
    }
  }
  // Finite against small rotations: the gravity stiffness only softens, by less than 10 %
  // (measured 1.0-7.8 %).
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_LT(measured[0][i].frequency, measured[1][i].frequency) << i;
    EXPECT_GT(measured[0][i].frequency, 0.9 * measured[1][i].frequency) << i;
  }
}

// --- the vehicle file ---------------------------------------------------------------------

std::string vehicle_error(const std::string& text) {
  try {
    parse_vehicle(text, "v.yaml");
  } catch (const ModelError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ModelError for:\n" << text;
  return "";
}

TEST(SuspensionLimitsFile, NewKeysReachTheirFields) {
  const VehicleParameters v = parse_vehicle(
      "air_spring_bump_gap: 0.03\n"
      "air_spring_bump_stroke: [0.035, 0.05]\n"
      "air_spring_bump_force: [1000, 9000]\n"
      "air_spring_rebound_gap: 0.07\n"
      "air_spring_rebound_stroke: [0.08]\n"
      "air_spring_rebound_force: [20000]\n"
      "anti_roll_bar_stiffness: 1.5e6\n"
      "anti_roll_bar_damping: 1.0e4\n",
      "v.yaml");
  EXPECT_TRUE(v.air_spring_stops);
  EXPECT_EQ(v.air_spring_bump_gap, 0.03);
  EXPECT_EQ(v.air_spring_bump_stroke, (std::vector<double>{0.035, 0.05}));
  EXPECT_EQ(v.air_spring_bump_force, (std::vector<double>{1000, 9000}));
  EXPECT_EQ(v.air_spring_rebound_gap, 0.07);
  EXPECT_EQ(v.air_spring_rebound_stroke, (std::vector<double>{0.08}));
  EXPECT_EQ(v.air_spring_rebound_force, (std::vector<double>{20000}));
  EXPECT_EQ(v.anti_roll_bar_stiffness, 1.5e6);
  EXPECT_EQ(v.anti_roll_bar_damping, 1.0e4);
  // Switched off: no stops, no bar (the tables are then not checked against the gaps).
  const VehicleParameters off =
      parse_vehicle("air_spring_stops: false\nanti_roll_bar_stiffness: 0\nair_spring_bump_gap: 0.5\n", "v.yaml");
  EXPECT_FALSE(off.air_spring_stops);
  EXPECT_EQ(off.anti_roll_bar_stiffness, 0.0);
  // The shipped file writes them (and reads back as the defaults: train_model_test.cpp).
  const VehicleParameters shipped = load_vehicle(std::string(RAILQUAKE_SOURCE_DIR) + "/models/vehicle_shinkansen.yaml");
  EXPECT_EQ(shipped.air_spring_bump_stroke, kBumpStroke);
  EXPECT_EQ(shipped.air_spring_bump_force, kBumpForce);
  EXPECT_EQ(shipped.air_spring_rebound_stroke, kReboundStroke);
  EXPECT_EQ(shipped.air_spring_rebound_force, kReboundForce);
  EXPECT_EQ(shipped.air_spring_bump_gap, kBumpGap);
  EXPECT_EQ(shipped.air_spring_rebound_gap, kReboundGap);
  EXPECT_EQ(shipped.anti_roll_bar_stiffness, 2.0e6);
}

TEST(SuspensionLimitsFile, BadValuesArePinnedAtTheirLine) {
  // Unknown key.
  EXPECT_EQ(vehicle_error("name: x\nanti_roll_bar: none\n").rfind(
                "v.yaml:2:1: error: unknown key 'anti_roll_bar' in the vehicle; allowed: ", 0),
            0u);
  // A negative bar stiffness, a quoted gap, a non-bool switch.
  EXPECT_EQ(vehicle_error("name: x\nanti_roll_bar_stiffness: -2e6\n"),
            "v.yaml:2:26: error: 'anti_roll_bar_stiffness' in the vehicle must be >= 0, got -2e6 "
            "[non-negative]");
  EXPECT_EQ(vehicle_error("air_spring_bump_gap: \"0.04\"\n"),
            "v.yaml:1:22: error: 'air_spring_bump_gap' in the vehicle must be a number, got the "
            "quoted string \"0.04\" [type]");
  EXPECT_NE(vehicle_error("air_spring_stops: yes\n").find("v.yaml:1:19: error:"), std::string::npos);
  // A table point inside its gap, out of order, unequal lengths, falling forces.
  EXPECT_EQ(vehicle_error("name: x\nair_spring_bump_stroke: [0.035, 0.05, 0.06, 0.07]\n"),
            "v.yaml:2:26: error: 'air_spring_bump_stroke' in the vehicle must exceed "
            "air_spring_bump_gap (0.04): air_spring_bump_stroke[0] = 0.035 [table]");
  EXPECT_EQ(vehicle_error("air_spring_rebound_stroke: [0.07, 0.065]\n"
                          "air_spring_rebound_force: [1, 2]\n"),
            "v.yaml:1:35: error: 'air_spring_rebound_stroke' in the vehicle must be strictly "
            "increasing: air_spring_rebound_stroke[1] = 0.065 after 0.07 [table]");
  EXPECT_EQ(vehicle_error("air_spring_rebound_force: [1, 2]\n"),
            "v.yaml:1:27: error: 'air_spring_rebound_force' in the vehicle has 2 items but "
            "'air_spring_rebound_stroke' has 1 (the other list is the default's: give both) [table]");
  EXPECT_EQ(vehicle_error("name: x\n\nair_spring_bump_force: [3000, 2000, 4000, 5000]\n"),
            "v.yaml:3:31: error: 'air_spring_bump_force' in the vehicle must be strictly "
            "increasing: air_spring_bump_force[1] = 2000 after 3000 [table]");
  // A cross-field rule left to IsValid: the default table against a wider gap, at the gap.
  EXPECT_EQ(vehicle_error("name: x\nair_spring_rebound_gap: 0.07\n"),
            "v.yaml:2:25: error: invalid vehicle parameters: air_spring_rebound_stroke entries "
            "must exceed air_spring_rebound_gap [vehicle-parameter]");
}

}  // namespace
}  // namespace railquake
