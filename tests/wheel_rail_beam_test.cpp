// Wheel/rail contact on a RailTrack's rail beam (the contact's second constructor): the
// Jacobian with the rail columns against finite differences, action = -reaction between
// wheel and rail, and with a zero beam the same forces as the contact on prescribed rails.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "railquake/contact/wheel_rail_contact.h"
#include "railquake/elements/point_mass.h"
#include "railquake/integrators/ida.h"
#include "railquake/integrators/static_equilibrium.h"
#include "railquake/system/assembler.h"
#include "railquake/system/constants.h"
#include "railquake/system/jacobian_check.h"
#include "railquake/system/system.h"
#include "railquake/track/rail_track.h"

namespace railquake {
namespace {

const WheelRailParameters kParams{};
constexpr double kV = 75.0;
const double kStatic = kParams.hertz_G * std::pow(56.4e3, 2.0 / 3.0);

// A rail track on the fixed ground, 20 elements of 0.625 m from x = 0, behind the four
// wheelset DOFs 0..3.
struct Fixture {
  System sys;
  WheelsetDofs w;
  std::unique_ptr<RailTrack> track;
  Fixture() {
    w = WheelsetDofs{sys.add_dof("y"), sys.add_dof("z"), sys.add_dof("roll"), sys.add_dof("yaw")};
    RailTrackOptions o;
    o.x_start = 0.0;
    o.x_end = 20 * 0.625;
    track = std::make_unique<RailTrack>(sys, "track", o,
                                        [](double, int, TrackDirection) { return DeckPoint{}; });
  }
};

std::shared_ptr<const RailInput> irregular_rails() {
  PrescribedRailsSpec spec;
  spec.alignment_left = make_sine_irregularity(1e-3, 7.3, 0.4);
  spec.alignment_right = make_sine_irregularity(-0.7e-3, 11.0, 1.1);
  spec.level_left = make_sine_irregularity(0.5e-3, 5.1, 0.2);
  spec.level_right = make_sine_irregularity(0.8e-3, 9.0, 2.0);
  return std::make_shared<PrescribedRails>(spec);
}

// Wheel at x0 = 6.3 m (element 10, local coordinate 0.08).
WheelRailContact on_track(const Fixture& f, int side, int heading,
                          std::shared_ptr<const RailInput> rails = irregular_rails()) {
  return WheelRailContact(f.w, side, WheelPath{6.3, kV, heading}, kParams, std::move(rails),
                          f.track.get());
}

// Local [q(12), v(12)]: wheelset, lateral rail element, vertical rail element. The rail
// DOFs (deflection, rotation, deflection, rotation) are non-zero, ~0.1-1 mm.
Eigen::VectorXd state(double y, double z, double vy, bool zero_rail = false) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(24);
  x.head<4>() << y, z, 1e-4, 2e-4;
  x.segment<4>(12) << vy, 0.003, 0.002, 0.001;
  if (!zero_rail) {
    x.segment<4>(4) << 2e-4, 3e-5, -1e-4, -2e-5;     // lateral rail q
    x.segment<4>(8) << -8e-4, 2e-4, -6e-4, -1e-4;    // vertical rail q
    x.segment<4>(16) << 0.01, -0.002, 0.005, 0.003;  // lateral rail v
    x.segment<4>(20) << -0.02, 0.004, 0.01, -0.002;  // vertical rail v
  }
  return x;
}

LocalState local(const Eigen::VectorXd& x, int n, double t) {
  LocalState s;
  s.t = t;
  s.q = std::span<const double>(x.data(), n);
  s.v = std::span<const double>(x.data() + n, n);
  return s;
}

Eigen::VectorXd residual(const Component& c, const Eigen::VectorXd& x, double t) {
  Eigen::VectorXd r = Eigen::VectorXd::Zero(c.num_rows());
  EXPECT_EQ(c.residual(local(x, c.num_dofs(), t), r), EvalStatus::ok);
  return r;
}

// The rail point (vehicle frame) the wheel sees at time t with state()'s rail DOFs: from a
// probe at y = z = 0 (roll 1e-4 as in state()). A wheel at z_R - kStatic - s b 1e-4 (the
// roll's lift taken out) has the compression kStatic + dr(eta).
std::pair<double, double> rail_point(const WheelRailContact& c, double t, int side) {
  const Eigen::VectorXd probe = state(0.0, 0.0, 0.0);
  const WheelRailState p = c.state(local(probe, 12, t));
  const double yR = -p.lateral_displacement;
  // h = -(z_R - (z + s b roll) + dr) with z = 0.
  const double zR = -p.rise + side * kParams.contact_half_distance * 1e-4 -
                    kParams.geometry->at(p.eta).radius_change;
  return {yR, zR};
}

TEST(WheelRailBeam, DofsAreWheelsetThenLateralThenVerticalRailElement) {
  Fixture f;
  for (int heading : {1, -1})
    for (int side : {1, -1}) {
      const WheelRailContact c = on_track(f, side, heading);
      const int rail = side * heading > 0 ? 0 : 1;
      EXPECT_EQ(c.track_rail(), rail);
      ASSERT_EQ(c.num_dofs(), 12);
      const auto lat = f.track->sample(rail, TrackDirection::lateral, 6.3);
      const auto vert = f.track->sample(rail, TrackDirection::vertical, 6.3);
      EXPECT_EQ(lat.element, 10);
      for (int k = 0; k < 4; ++k) {
        EXPECT_EQ(c.dofs()[k], k);
        EXPECT_EQ(c.dofs()[4 + k], lat.dofs[k]);
        EXPECT_EQ(c.dofs()[8 + k], vert.dofs[k]);
      }
    }
  EXPECT_THROW(WheelRailContact(f.w, 1, WheelPath{6.3, kV, 1}, kParams, irregular_rails(), static_cast<const RailTrack*>(nullptr)),
               std::invalid_argument);
  EXPECT_THROW(WheelRailContact(f.w, 1, WheelPath{20.0, kV, 1}, kParams, irregular_rails(),
                                f.track.get()),
               std::out_of_range);
}

TEST(WheelRailBeam, JacobianWithRailColumnsMatchesFiniteDifferences) {
  // Forward AD against central differences (h ~ 1e-8 relative 1e-6): O(h^2 f''') and
  // round-off, as the contact's own test: 1e-6 on the row-scaled error. At t = 0 the wheel
  // is inside its element; at the second t it is 1 % of an element past the element's end
  // (Hermite extrapolation, as between two accepted steps).
  Fixture f;
  JacobianCheckOptions o;
  o.tolerance = 1e-6;
  const Eigen::VectorXd xp = Eigen::VectorXd::Zero(24);
  for (int heading : {1, -1})
    for (int side : {1, -1}) {
      const WheelRailContact c = on_track(f, side, heading);
      // x past the element [6.25, 6.875] by 1 % of its length, either way.
      const double x_out = heading > 0 ? 6.875 + 0.00625 : 6.25 - 0.00625;
      for (double t : {0.0, (x_out - 6.3) / (heading * kV)}) {
        SCOPED_TRACE("side " + std::to_string(side) + " heading " + std::to_string(heading) +
                     " t " + std::to_string(t));
        const auto [yR, zR] = rail_point(c, t, side);
        const Eigen::VectorXd tread = state(yR + 0.001, zR - kStatic - side * kParams.contact_half_distance * 1e-4, 0.01);
        const WheelRailState st = c.state(local(tread, 12, t));
        EXPECT_TRUE(st.in_contact);
        EXPECT_FALSE(st.flange_contact);
        auto r = check_component_jacobian(c, t, tread, xp, 100.0, o);
        EXPECT_TRUE(r.ok) << "tread: " << r.report();
        const Eigen::VectorXd flange = state(yR + side * 0.008, zR - kStatic - side * kParams.contact_half_distance * 1e-4, 0.01);
        EXPECT_TRUE(c.state(local(flange, 12, t)).flange_contact);
        r = check_component_jacobian(c, t, flange, xp, 100.0, o);
        EXPECT_TRUE(r.ok) << "flange: " << r.report();
      }
    }
}

TEST(WheelRailBeam, ActionEqualsMinusReaction) {
  // A rigid translation of the rail by delta (deflections delta, rotations 0: Hermite
  // n_0 + n_2 = 1, also extrapolated) weights the rail rows to the force the rail feels;
  // that is minus the wheel's: lateral sum = -heading r_y (the vehicle's y is heading times
  // the line's), vertical sum = -r_z. Round-off only: 1e-12 relative to the force.
  Fixture f;
  for (int heading : {1, -1})
    for (int side : {1, -1})
      for (double t : {0.0, 0.004}) {
        const WheelRailContact c = on_track(f, side, heading);
        const auto [yR, zR] = rail_point(c, t, side);
        for (double y : {0.001, side * 0.008}) {  // tread, flange
          const Eigen::VectorXd x = state(yR + y, zR - kStatic - side * kParams.contact_half_distance * 1e-4, 0.01);
          const WheelRailState st = c.state(local(x, 12, t));
          ASSERT_TRUE(st.in_contact);
          EXPECT_EQ(st.flange_contact, y != 0.001);
          const Eigen::VectorXd r = residual(c, x, t);
          const double lat = r[4] + r[6], vert = r[8] + r[10];
          const double scale = std::abs(r[0]) + std::abs(r[1]);
          EXPECT_NEAR(lat, -heading * r[0], 1e-12 * scale);
          EXPECT_NEAR(vert, -r[1], 1e-12 * scale);
          EXPECT_GT(std::abs(vert), 1e4);  // a real load (tens of kN)
        }
      }
}

TEST(WheelRailBeam, ZeroBeamGivesTheUncoupledForcesExactly) {
  // All rail DOFs 0: the rail point is the prescribed one, so the wheel's rows and the
  // state are bit for bit those of the contact on the same prescribed rails.
  Fixture f;
  const auto rails = irregular_rails();
  for (int heading : {1, -1})
    for (int side : {1, -1}) {
      const WheelRailContact c = on_track(f, side, heading, rails);
      const WheelRailContact plain(f.w, side, WheelPath{6.3, kV, heading}, kParams, rails);
      for (double y : {0.001, side * 0.008}) {
        const Eigen::VectorXd x = state(y, -kStatic, 0.01, /*zero_rail=*/true);
        Eigen::VectorXd x8(8);
        x8 << x.head<4>(), x.segment<4>(12);
        const Eigen::VectorXd r = residual(c, x, 0.002), r8 = residual(plain, x8, 0.002);
        for (int i = 0; i < 4; ++i) EXPECT_EQ(r[i], r8[i]) << i;
        const WheelRailState a = c.state(local(x, 12, 0.002)), b = plain.state(local(x8, 4, 0.002));
        EXPECT_EQ(a.normal_force, b.normal_force);
        EXPECT_EQ(a.lateral_force, b.lateral_force);
        EXPECT_EQ(a.flange_force, b.flange_force);
        EXPECT_EQ(a.lateral_displacement, b.lateral_displacement);
        EXPECT_GT(a.normal_force, 0.0);
      }
    }
}

TEST(WheelRailBeam, AcceptStepMovesToTheNextElement) {
  Fixture f;
  WheelRailContact c = on_track(f, 1, 1);
  const auto v0 = c.coupling_version();
  const Eigen::VectorXd x = Eigen::VectorXd::Zero(24);
  c.accept_step(local(x, 12, 0.001));  // x = 6.375: still element 10
  EXPECT_EQ(c.lateral_element(), 10);
  EXPECT_EQ(c.coupling_version(), v0);
  c.accept_step(local(x, 12, 0.01));  // x = 7.05: element 11
  EXPECT_EQ(c.lateral_element(), 11);
  EXPECT_EQ(c.vertical_element(), 11);
  EXPECT_GT(c.coupling_version(), v0);
  const auto s = f.track->sample(0, TrackDirection::vertical, 7.05);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(c.dofs()[8 + k], s.dofs[k]);
}

// A wheelset (both wheels) on the two rails of a track on fasteners, assembled: statics by
// KINSOL, then IDA at 20 m/s across 19 elements (the contacts change element: pattern
// rebuilds). The rail's deflection under each wheel is the beam on elastic foundation's
// P beta / (2 k) (k = fastener stiffness / spacing) within the discrete-fastener error that
// the rail-track tests measured for a load between fasteners (3.5e-2 at beta s = 0.87, the
// vertical case; 5e-2 here; measured 0.402 vs 0.409 mm, -1.7 %); the wheelset stays on the static path (vertical speed-effect of
// a quasi-static load at 20 m/s, far below the track's critical speed: z within 2 % of the
// static value) and the run completes.
TEST(WheelRailBeam, WheelsetRunsAcrossElementsOnTheStaticDeflection) {
  System sys;
  const WheelsetDofs w{sys.add_dof("y"), sys.add_dof("z"), sys.add_dof("roll"), sys.add_dof("yaw")};
  const double m = 11500.0;  // axle load 2 x 56.4 kN: the car's share with the wheelset
  sys.add<PointMass>(w.y, m);
  sys.add<PointMass>(w.z, m, kStandardGravity);
  sys.add<PointMass>(w.roll, m * 0.8);
  sys.add<PointMass>(w.yaw, m * 0.8);
  RailTrackOptions o;
  o.x_start = 0.0;
  o.x_end = 48 * 0.625;
  RailTrack track(sys, "track", o, [](double, int, TrackDirection) { return DeckPoint{}; });
  const auto rails = std::make_shared<PrescribedRails>(PrescribedRailsSpec{});
  const WheelPath path{10.0 + 0.3125, 20.0, 1};  // midway between two fasteners
  auto& left = sys.add<WheelRailContact>(w, 1, path, kParams, rails, &track);
  sys.add<WheelRailContact>(w, -1, path, kParams, rails, &track);
  Assembler a(sys);
  std::vector<double> y(static_cast<std::size_t>(a.size())), yp(y.size());
  a.initial_state(y, yp);
  y[static_cast<std::size_t>(a.q_index(w.z))] = -kStatic;  // Hertz from zero carries nothing
  StaticOptions so;
  so.jacobian_shift = 1.0;  // a wheelset at rest has no lateral creep stiffness
  const RunSummary st = solve_static_equilibrium(a, so, y, yp);
  ASSERT_TRUE(st.ok()) << st.report();
  const double P = m * kStandardGravity / 2.0;
  const double k = o.fastener_vertical_stiffness / o.fastener_spacing;
  const double beta = std::pow(k / (4.0 * o.young_modulus * o.inertia_vertical), 0.25);
  const double w_closed = P * beta / (2.0 * k);
  std::vector<double> q(static_cast<std::size_t>(sys.num_dofs()));
  for (DofId d = 0; d < sys.num_dofs(); ++d) q[static_cast<std::size_t>(d)] = y[static_cast<std::size_t>(a.q_index(d))];
  const double w_rail = -track.displacement(q, 0, TrackDirection::vertical, path.x0);
  RecordProperty("rail_deflection_m", std::to_string(w_rail));
  RecordProperty("closed_form_m", std::to_string(w_closed));
  EXPECT_NEAR(w_rail / w_closed, 1.0, 5e-2);
  const double z_static = y[static_cast<std::size_t>(a.q_index(w.z))];
  IdaOptions io;
  io.t_end = 0.6;  // 12 m: 19 elements
  io.rtol = 1e-5;
  io.atol = 1e-9;
  io.output_interval = 1e-3;
  const RunSummary r = IdaIntegrator(io).run(a, y, yp, nullptr);
  ASSERT_TRUE(r.ok()) << r.report();
  // It crossed the 19 elements (each a coupling change); the pattern, which reserves the
  // next kTrackElementsAhead elements at each rebuild, was rebuilt about every fourth.
  EXPECT_GE(r.coupling_changes, 19);
  EXPECT_LE(r.pattern_rebuilds, r.coupling_changes / WheelRailContact::kTrackElementsAhead + 1);
  RecordProperty("pattern_rebuilds", std::to_string(r.pattern_rebuilds));
  RecordProperty("coupling_changes", std::to_string(r.coupling_changes));
  EXPECT_NEAR(y[static_cast<std::size_t>(a.q_index(w.z))] / z_static, 1.0, 2e-2);
  EXPECT_EQ(left.dofs().size(), 12u);
}

}  // namespace
}  // namespace railquake
