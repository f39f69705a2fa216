// Wheel/rail contact of one wheel: Jacobian (automatic differentiation) against finite
// differences in each regime, and the contact law against its closed forms: Hertz static
// deflection, linear creep at small creepage (F = f22 xi), saturation at mu N, flange
// force k_p dy, and the rail input's convective irregularity rate.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "railquake/contact/wheel_rail_contact.h"
#include "railquake/system/jacobian_check.h"

namespace railquake {
namespace {

const WheelRailParameters kParams{};
constexpr double kV = 75.0;
const double kStatic = kParams.hertz_G * std::pow(56.4e3, 2.0 / 3.0);  // static compression

std::shared_ptr<const RailInput> still_rails() { return std::make_shared<PrescribedRails>(PrescribedRailsSpec{}); }

WheelRailContact make(int side, double speed = kV, std::shared_ptr<const RailInput> rails = still_rails()) {
  return WheelRailContact(WheelsetDofs{0, 1, 2, 3}, side, WheelPath{0.0, speed, 1}, kParams,
                          std::move(rails));
}

// Local state [q(4), v(4)] for a given lateral, vertical position etc.
Eigen::VectorXd state(double y, double z, double roll, double yaw, double vy = 0.0,
                      double vz = 0.0, double vroll = 0.0, double vyaw = 0.0) {
  Eigen::VectorXd x(8);
  x << y, z, roll, yaw, vy, vz, vroll, vyaw;
  return x;
}

WheelRailState evaluate(const WheelRailContact& c, const Eigen::VectorXd& x, double t = 0.0) {
  LocalState s;
  s.t = t;
  s.q = std::span<const double>(x.data(), 4);
  s.v = std::span<const double>(x.data() + 4, 4);
  return c.state(s);
}

void expect_jacobian(const WheelRailContact& c, const Eigen::VectorXd& x, const char* regime) {
  const Eigen::VectorXd xp = Eigen::VectorXd::Zero(8);
  JacobianCheckOptions o;
  o.tolerance = 1e-6;  // AD vs central differences with h ~ 1e-8: O(h^2 f''') and round-off
  const auto r = check_component_jacobian(c, 0.0, x, xp, 100.0, o);
  EXPECT_TRUE(r.ok) << regime << ": " << r.report();
}

TEST(WheelRail, JacobianInEveryRegime) {
  for (int side : {1, -1}) {
    const WheelRailContact c = make(side);
    // tread contact, small creep (unsaturated)
    const auto tread = state(0.001, -kStatic, 1e-4, 1e-4, 0.01, 0.0, 0.002, 0.001);
    EXPECT_FALSE(evaluate(c, tread).flange_contact);
    EXPECT_LT(evaluate(c, tread).saturation, 3.0);
    expect_jacobian(c, tread, "tread");
    // saturated creep (large lateral slip)
    const auto sat = state(0.001, -kStatic, 0.0, 0.0, 2.0);
    EXPECT_GT(evaluate(c, sat).saturation, 3.0);
    expect_jacobian(c, sat, "saturated");
    // flange contact: 8 mm towards this wheel's flange
    const auto fl = state(side * 0.008, -kStatic, 0.0, 0.0, 0.01);
    EXPECT_TRUE(evaluate(c, fl).flange_contact);
    expect_jacobian(c, fl, "flange");
    // lifted (wheel raised 2 mm): no force at all
    const auto up = state(0.0, 0.002, 0.0, 0.0, 0.1);
    EXPECT_FALSE(evaluate(c, up).in_contact);
    expect_jacobian(c, up, "lifted");
  }
  // standstill (V = 0): regularised friction
  const WheelRailContact still = make(1, 0.0);
  expect_jacobian(still, state(0.001, -kStatic, 0.0, 0.0, 0.003), "standstill");
}

TEST(WheelRail, HertzForceAtTheStaticDeflection) {
  // d = G P^(2/3) (paper Eq. 3, G = 4.42e-8): at that compression, on the tread centre,
  // the normal force is the static wheel load 56.4 kN (angle atan(1/40): vertical part
  // N cos a). Exact up to round-off: 1e-9 relative.
  const WheelRailState s = evaluate(make(1), state(0.0, -kStatic, 0.0, 0.0));
  const double a = std::atan(1.0 / 40.0);
  const double expected = std::pow(kStatic * std::cos(a) / kParams.hertz_G, 1.5);
  EXPECT_NEAR(s.normal_force, expected, 1e-9 * expected);
  EXPECT_NEAR(s.normal_force, 56.4e3, 0.01 * 56.4e3);  // cos a = 0.9997: within 1 %
  EXPECT_NEAR(s.rise, -kStatic, 1e-15);
}

TEST(WheelRail, LinearCreepAtSmallCreepage) {
  // Lateral creepage xi_y = 1e-5 from a lateral velocity 7.5e-4 m/s at V = 75 m/s, wheel on
  // the tread centre at static load: F_y = -f22 xi_y (1 - u/3 + ...) with u = f22 xi/(mu N)
  // = 5.3e-3, so the linear law holds to u/3 = 0.18 %: bound 3e-3. The conicity's spin
  // creepage (V/r0) sin a would add 1.1 kN and move u to 0.07 (the saturation curve then
  // lowers the slope by 4 %), so f23 = 0 here; the difference of two slips removes any
  // constant part.
  WheelRailParameters p = kParams;
  p.f23 = 0.0;
  const WheelRailContact c(WheelsetDofs{0, 1, 2, 3}, 1, WheelPath{0.0, kV, 1}, p, still_rails());
  const double xi = 1e-5;
  const WheelRailState s1 = evaluate(c, state(0.0, -kStatic, 0, 0, xi * kV));
  const WheelRailState s0 = evaluate(c, state(0.0, -kStatic, 0, 0, 0.0));
  const double N_scale = std::pow(s0.normal_force / kParams.reference_load, 2.0 / 3.0);
  EXPECT_NEAR(s1.creep_lateral - s0.creep_lateral, -kParams.f22 * N_scale * xi,
              3e-3 * kParams.f22 * N_scale * xi);
}

TEST(WheelRail, CreepSaturatesAtMuN) {
  // Large slip: |F| = mu N exactly beyond u = 3 (Shen-Hedrick-Elkins).
  const WheelRailState s = evaluate(make(1), state(0.0, -kStatic, 0, 0, 5.0));
  EXPECT_NEAR(std::hypot(s.creep_lateral, s.creep_longitudinal), kParams.friction * s.normal_force,
              1e-9 * s.normal_force);
}

TEST(WheelRail, FlangeForceIsKpTimesDy) {
  // 9 mm towards the flange with 6 mm clearance, wheel on the tread: dy = 3 mm minus the
  // (negative) rise term, which is zero since h < 0 in contact: Q_f = k_p * 3 mm.
  for (int side : {1, -1}) {
    const WheelRailState s = evaluate(make(side), state(side * 0.009, -kStatic, 0, 0));
    ASSERT_TRUE(s.flange_contact);
    const double dy = 0.009 - kParams.flange_clearance;
    EXPECT_NEAR(s.flange_force, kParams.rail_lateral_stiffness * dy, 1e-6);
    // The flange pushes the wheel back towards the track centre.
    EXPECT_LT(side * s.lateral_force, 0.0);
  }
}

TEST(WheelRail, FlangeGapGrowsWithRise) {
  // Axle lifted 10 mm at 11 mm lateral: the rise is h = 10 mm - gamma * 11 mm (the cone's
  // radius grows towards the flange) = 9.725 mm, so u = 6 mm + h / tan 65 deg = 10.53 mm and
  // the flange touches with dy = 0.47 mm; at 10 mm lateral it is clear.
  const WheelRailContact c = make(1);
  EXPECT_FALSE(evaluate(c, state(0.010, 0.010, 0, 0)).flange_contact);
  const WheelRailState s = evaluate(c, state(0.011, 0.010, 0, 0));
  ASSERT_TRUE(s.flange_contact);
  const double h = 0.010 - 0.011 / 40.0;
  EXPECT_NEAR(s.rise, h, 1e-15);
  EXPECT_NEAR(s.flange_force, kParams.rail_lateral_stiffness * (0.011 - 0.006 - h / std::tan(kParams.flange_angle)), 1e-6);
}

TEST(WheelRail, LateralForceHasNoJumpAtFlangeOnset) {
  // The tread's lateral creep is withdrawn over the first 0.5 mm of flange overlap
  // (smoothstep): across dy = 0 the total lateral force changes by O(delta) only. With a
  // lateral slip of 0.05 m/s the creep force is ~ 20 kN; a jump would show as that much
  // between dy = -1e-9 and +1e-9 m. Bound: k_p 2e-9 m + the creep's smoothstep change
  // (3 (1e-9/5e-4)^2 of 20 kN) + the slope of the tread force over 2e-9 m: well under 1 N.
  const WheelRailContact c = make(1);
  const double onset = kParams.flange_clearance;  // at zero rise the gap is the clearance
  const WheelRailState a = evaluate(c, state(onset - 1e-9, -kStatic, 0, 0, 0.05));
  const WheelRailState b = evaluate(c, state(onset + 1e-9, -kStatic, 0, 0, 0.05));
  ASSERT_FALSE(a.flange_contact);
  ASSERT_TRUE(b.flange_contact);
  ASSERT_GT(std::abs(a.creep_lateral), 5e3);
  EXPECT_NEAR(a.lateral_force, b.lateral_force, 1.0);
  // Past the fade band only the flange pressure acts laterally (the paper's law).
  const WheelRailState f = evaluate(c, state(onset + 2 * kParams.flange_creep_fade, -kStatic, 0, 0, 0.05));
  EXPECT_EQ(f.creep_lateral, 0.0);
  // Inside the band, half way: smoothstep(1/2) = 1/2 of the creep remains.
  const WheelRailState h = evaluate(c, state(onset + 0.5 * kParams.flange_creep_fade, -kStatic, 0, 0, 0.05));
  EXPECT_GT(std::abs(h.creep_lateral), 0.3 * std::abs(a.creep_lateral));
  EXPECT_LT(std::abs(h.creep_lateral), 0.7 * std::abs(a.creep_lateral));
  expect_jacobian(c, state(onset + 0.3 * kParams.flange_creep_fade, -kStatic, 0, 0, 0.05), "creep fade");
}

TEST(WheelRail, FlangeFaceLiftsTheWheelAndFadesAtTheTip) {
  // Flange contact at rest (no sliding along the face: friction tanh(0) = 0): the face
  // normal at 65 deg carries N_f = Q_f / sin 65, whose vertical part Q_f cot 65 lifts the
  // wheel on top of the tread's N cos a.
  const WheelRailContact c = make(1, 0.0);
  const WheelRailState s = evaluate(c, state(0.009, -kStatic, 0, 0));
  ASSERT_TRUE(s.flange_contact);
  const double a = std::atan(1.0 / 40.0);
  EXPECT_NEAR(s.vertical_force - s.normal_force * std::cos(a),
              s.flange_force / std::tan(kParams.flange_angle), 1e-6);
  // Climbing the face with a lateral overlap dy = 1 mm held: at h = 20 mm the flange
  // tip is 10 mm below the crown, far from the blend, so the force is the face's k_p dy
  // (paper Eq. 6) exactly; it goes to zero continuously as the rise reaches the flange
  // height (the tip passes the gauge corner) and stays zero beyond.
  const double g = 1.0 / 40.0, ta = std::tan(kParams.flange_angle);
  auto on_face = [&](double h, double dy) {  // axle position for rise h and overlap dy (roll 0)
    const double eta = kParams.flange_clearance + h / ta + dy;
    return state(eta, h + g * eta, 0, 0);
  };
  const WheelRailState f20 = evaluate(c, on_face(0.020, 0.001));
  ASSERT_TRUE(f20.flange_contact);
  EXPECT_NEAR(f20.flange_force, kParams.rail_lateral_stiffness * 0.001, 1e-6 * kParams.rail_lateral_stiffness * 0.001);
  EXPECT_NEAR(f20.tip_on_crown_share, 0.0, 0.0);
  double previous = f20.flange_normal_force, largest_step = 0.0;
  for (double h = 0.020; h <= 0.031; h += 1e-5) {
    const WheelRailState st = evaluate(c, on_face(h, 0.001));
    largest_step = std::max(largest_step, std::abs(st.flange_normal_force - previous));
    previous = st.flange_normal_force;
  }
  // Lipschitz bound of k pen with |d pen / dh| <= 1 over steps of 1e-5 m: k * 1e-5 (3.7 kN
  // per step, against a force of 33 kN): a jump would show as the whole force at once.
  const double k = kParams.rail_lateral_stiffness / std::pow(std::sin(kParams.flange_angle), 2);
  EXPECT_LT(largest_step, 1.01 * k * 1e-5);
  EXPECT_EQ(previous, 0.0);  // at h = 31 mm, past the tip: nothing
  EXPECT_FALSE(evaluate(c, state(0.040, 0.035, 0, 0)).flange_contact);
  expect_jacobian(c, on_face(0.020, 0.001), "flange face, high");
  expect_jacobian(c, on_face(0.0295, 0.001), "face/tip blend");
}

TEST(WheelRail, RolledWheelsetShiftsItsContactPoint) {
  // Roll 0.064 rad at y = 0: the contact points move by s b (cos phi - 1) + r0 sin phi, the
  // two wheels' mean r0 sin(0.064) = 27.5 mm (r0 phi to 0.02 mm), each within b (1 - cos phi)
  // = 1.5 mm of it. eta, the lateral displacement and the flange overlap all carry it.
  const double roll = 0.064, b = kParams.contact_half_distance, r0 = kParams.nominal_radius;
  double mean = 0.0;
  for (int side : {1, -1}) {
    const WheelRailContact c = make(side, 0.0);
    const WheelRailState st = evaluate(c, state(0.0, 0.0, roll, 0.0));
    const double shift = side * b * (std::cos(roll) - 1.0) + r0 * std::sin(roll);
    // Sums of a few products of size 1: round-off 1e-16 m; bound 1e-12 m.
    EXPECT_NEAR(st.lateral_displacement, shift, 1e-12) << "side " << side;
    EXPECT_NEAR(st.eta, side * shift, 1e-12);
    const double rise = st.rise;
    EXPECT_NEAR(st.flange_overlap,
                side * shift - (kParams.flange_clearance + std::max(rise, 0.0) / std::tan(kParams.flange_angle)), 1e-12);
    EXPECT_NEAR(st.lateral_displacement, r0 * roll, b * (1.0 - std::cos(roll)) + 1e-4);
    mean += 0.5 * st.lateral_displacement;
  }
  EXPECT_NEAR(mean, r0 * std::sin(roll), 1e-12);
  EXPECT_NEAR(mean, 0.0275, 5e-5);
  // The Jacobian at a large roll (0.3 rad), both wheels, in flange contact and on the tread.
  expect_jacobian(make(1, kV), state(-0.1, -0.223 - kStatic, 0.3, 0.001, 0.02, 0.01, 0.1, 0.01), "rolled, left");
  expect_jacobian(make(-1, kV), state(-0.13, 0.22, 0.3, 0.001, 0.02, 0.01, 0.1, 0.01), "rolled, right");
}

TEST(WheelRail, FlangeTipOverTheRailHeadIsNotPushedBack) {
  // A wheel held laterally beyond the flange tip line (eta = eta_tip + delta) and lowered
  // from 35 mm rise until its tip bears 4 mm into the crown: at rest (no sliding, friction
  // tanh(0) = 0) no lateral flange force at all (the old law pushed it inwards with
  // k_p (eta - u(h)), ~ 174 kN), a vertical force k pen from the crown once the tip is
  // below the crown, continuous in h, and nothing beyond the rail head's field edge (the
  // wheel falls outside, into the post-derailment contact).
  const WheelRailContact c = make(1, 0.0);
  const double g = 1.0 / 40.0, H = kParams.flange_height;
  const double eta_tip = kParams.flange_clearance + H / std::tan(kParams.flange_angle);
  const double k = kParams.rail_lateral_stiffness / std::pow(std::sin(kParams.flange_angle), 2);
  for (double delta : {0.005, 0.010, 0.030}) {
    const double eta = eta_tip + delta;
    double previous = 0.0, largest_step = 0.0, largest = 0.0;
    for (double h = 0.035; h >= H - 0.004; h -= 1e-5) {
      const WheelRailState st = evaluate(c, state(eta, h + g * eta, 0, 0));
      EXPECT_FALSE(st.in_contact);  // the tread is far above the rail
      EXPECT_EQ(st.lateral_force, 0.0) << "delta " << delta << " h " << h;
      if (h < H - 1e-9) {
        ASSERT_TRUE(st.flange_contact);
        EXPECT_NEAR(st.tip_on_crown_share, 1.0, 0.0);
        // k (H - h) on the crown: the same numbers in another order, bound 1e-9 relative.
        EXPECT_NEAR(st.vertical_force, k * (H - h), 1e-9 * k * H);
      }
      largest_step = std::max(largest_step, std::abs(st.vertical_force - previous));
      largest = std::max(largest, st.vertical_force);
      previous = st.vertical_force;
    }
    EXPECT_LT(largest_step, 1.01 * k * 1e-5) << "delta " << delta;
    EXPECT_GT(largest, 0.9 * k * 0.004);
    expect_jacobian(c, state(eta, H - 0.002 + g * eta, 0, 0, 0.01, -0.02), "tip on the crown");
  }
  // Beyond the field edge (delta > rail_head_width): no flange contact, whatever the rise.
  for (double h : {0.010, 0.025, 0.029})
    EXPECT_FALSE(evaluate(c, state(eta_tip + kParams.rail_head_width + 0.003, h, 0, 0)).flange_contact);
  // At the edge the force fades out continuously (pen_e -> 0), pushing outwards (off).
  const WheelRailState edge = evaluate(c, state(eta_tip + kParams.rail_head_width - 0.0005, H - 0.003, 0, 0));
  ASSERT_TRUE(edge.flange_contact);
  EXPECT_GE(edge.lateral_force, 0.0);
  expect_jacobian(c, state(eta_tip + kParams.rail_head_width - 0.001, H - 0.003, 0, 0, 0.01, -0.02), "field edge");
  expect_jacobian(c, state(eta_tip + kParams.rail_head_width + 0.01, 0.02, 0, 0, 0.01, -0.02), "off the rail");
}

TEST(WheelRail, IrregularityEntersWithItsConvectiveRate) {
  // Alignment e_y = a sin(2 pi x / L): seen by a wheel at speed V, the rail's lateral velocity
  // is V e_y'(x); it enters the lateral slip w_y = y' - y_R' - V yaw.
  PrescribedRailsSpec spec;
  spec.alignment_left = make_sine_irregularity(0.004, 25.0);
  spec.alignment_right = spec.alignment_left;
  auto rails = std::make_shared<PrescribedRails>(spec);
  const RailPointMotion m = rails->motion(RailSide::left, 0.0, 0.0, kV);
  EXPECT_NEAR(m.vy, kV * 0.004 * 2.0 * std::numbers::pi / 25.0, 1e-12);
  // A wheelset following the rail exactly (y = e_y, y' = V e_y') has no lateral slip: the
  // creep force equals that of a wheelset at rest on still, straight rails.
  const WheelRailContact moving = make(1, kV, rails);
  const WheelRailContact straight = make(1);
  const WheelRailState a = evaluate(moving, state(0.0, -kStatic, 0, 0, m.vy));
  const WheelRailState b = evaluate(straight, state(0.0, -kStatic, 0, 0, 0.0));
  EXPECT_NEAR(a.creep_lateral, b.creep_lateral, 1e-9);
}

TEST(WheelRail, RejectsBadParameters) {
  WheelRailParameters p;
  p.flange_angle = 2.0;
  std::string why;
  EXPECT_FALSE(p.IsValid(&why));
  EXPECT_EQ(why, "flange_angle must be in (0, pi/2) rad");
  EXPECT_THROW(WheelRailContact(WheelsetDofs{0, 1, 2, 3}, 1, WheelPath{0, 10, 1}, p, still_rails()),
               std::invalid_argument);
  EXPECT_THROW(WheelRailContact(WheelsetDofs{0, 1, 2, -1}, 1, WheelPath{0, 10, 1}, kParams, still_rails()),
               std::invalid_argument);
}

}  // namespace
}  // namespace railquake
