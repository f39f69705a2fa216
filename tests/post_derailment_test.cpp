// Post-derailment contact of one wheel (model.md section 3): the Jacobian (automatic
// differentiation) against finite differences in every case, with and without a deck; the
// static law in each case against k times the depth; a level drop of a wheelset on the
// surface against the linear spring-damper's closed form; a wheel pushed into the external
// guide is stopped, and without a guide it deviates; sleepers give a larger peak force than
// a flat surface; inactive means exactly zero; bad parameters are named.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>

#include "railquake/contact/post_derailment.h"
#include "railquake/elements/external_force.h"
#include "railquake/elements/point_mass.h"
#include "railquake/integrators/ida.h"
#include "railquake/structure/viaduct.h"
#include "railquake/system/jacobian_check.h"
#include "railquake/track/deck_rails.h"
#include "deck_fixture.h"
#include "test_support.h"

namespace railquake {
namespace {

constexpr double kWheelsetMass = 2000.0;  // [P] 2.0 t
constexpr double kRollInertia = 1045.0;   // [D] parameters.md
const PostDerailmentParameters kDefaults{};
const PostDerailmentGeometry kGeo = PostDerailmentGeometry::from(kDefaults);

std::shared_ptr<const RailInput> still_rails() {
  return std::make_shared<PrescribedRails>(PrescribedRailsSpec{});
}

// Local state [q(4), v(4)] from the rail-frame eta and rise of side s (rails at rest).
Eigen::VectorXd at(int s, double eta, double rise, double roll = 0.0, double yaw = 0.0,
                   double vy = 0.0, double vz = 0.0, double vroll = 0.0, double vyaw = 0.0) {
  const double b = kDefaults.contact_half_distance;
  Eigen::VectorXd x(8);
  x << s * eta, rise - s * b * roll, roll, yaw, vy, vz, vroll, vyaw;
  return x;
}

// Rise that puts the flange tip (level) `depth` below the surface.
double on_surface(double depth) { return kGeo.surface_h - depth - kGeo.h_tip; }

LocalState local(const Eigen::VectorXd& x, int n, double t) {
  LocalState s;
  s.t = t;
  s.q = std::span<const double>(x.data(), n);
  s.v = std::span<const double>(x.data() + n, n);
  return s;
}

PostDerailmentState evaluate(const PostDerailmentContact& c, const Eigen::VectorXd& x, double t = 0.0) {
  return c.state(local(x, c.num_dofs(), t));
}

Eigen::VectorXd residual(const PostDerailmentContact& c, const Eigen::VectorXd& x, double t = 0.0) {
  Eigen::VectorXd r(c.num_rows());
  EXPECT_EQ(c.residual(local(x, c.num_dofs(), t), r), EvalStatus::ok);
  return r;
}

PostDerailmentContact make(int side, PostDerailmentParameters p = kDefaults, WheelPath path = {0.0, 0.0, 1},
                           const DeckRails* deck = nullptr) {
  return PostDerailmentContact(WheelsetDofs{0, 1, 2, 3}, side, path, p, still_rails(), deck);
}

void expect_jacobian(const PostDerailmentContact& c, const Eigen::VectorXd& x, double t, const char* what) {
  const Eigen::VectorXd xp = Eigen::VectorXd::Zero(x.size());
  JacobianCheckOptions o;
  // AD vs central differences (h = 1e-6 |x|, floor 1e-8): truncation O(h^2 f''') with the
  // sharpest scales here 1 mm (corner blend) and 0.01 m/s (friction), i.e. <= 1e-8 relative;
  // round-off eps |F| / h ~ 1e-3 N/m against rows of 1e8 N/m. A wrong entry shows at O(1).
  o.tolerance = 1e-6;
  const auto r = check_component_jacobian(c, t, x, xp, 300.0, o);
  EXPECT_TRUE(r.ok) << what << ": " << r.report();
}

// ---------------------------------------------------------------------------------------

TEST(PostDerailment, GeometryOfTheDefaults) {
  // The outline from the parameters (exact arithmetic on the defaults, 1e-12).
  EXPECT_NEAR(kGeo.e_root, -0.0385, 1e-12);                      // 32.5 + 6 mm
  EXPECT_NEAR(kGeo.e_tip, -0.0385 - (0.030 - 0.0385 / 40.0) / std::tan(65.0 * std::numbers::pi / 180.0), 1e-12);
  EXPECT_NEAR(kGeo.e_back, -0.065, 1e-12);
  EXPECT_NEAR(kGeo.e_out, 0.060, 1e-12);
  EXPECT_NEAR(kGeo.h_tip, -0.030, 1e-12);  // below the nominal contact point
  EXPECT_NEAR(kGeo.h_root, -0.0385 / 40.0, 1e-12);
  EXPECT_NEAR(kGeo.guide_e0, 0.0325 + 0.16, 1e-12);
  EXPECT_NEAR(kGeo.guide_h1, -0.19 + 0.235, 1e-12);
  EXPECT_LT(kGeo.e_back, kGeo.e_tip);  // the flange tip has a width
}

TEST(PostDerailment, JacobianInEveryCase) {
  for (int s : {1, -1}) {
    const PostDerailmentContact c = make(s, kDefaults, WheelPath{0.0, 20.0, 1});
    // Fall on the surface: derailed outwards, flange tip 2 mm in, slow lateral slide (tanh
    // in its linear range), roll so that the tip is not level (no tie of two vertices).
    auto x = at(s, 0.12, on_surface(0.002), 0.002, 0.001, 0.003, -0.1, 0.01, 0.0);
    auto st = evaluate(c, x);
    EXPECT_TRUE(st.on_surface && !st.on_rail && !st.on_guide);
    expect_jacobian(c, x, 0.1, "on surface");
    // Friction sliding (saturated tanh), yawed.
    x = at(s, 0.12, on_surface(0.002), -0.001, 0.01, 1.0, 0.05, -0.02, 0.01);
    EXPECT_TRUE(evaluate(c, x).on_surface);
    expect_jacobian(c, x, 0.1, "sliding");
    // Collision with the guide's side, on the surface, moving outwards.
    x = at(s, 0.1325 + 0.003, on_surface(0.001), 0.001, 0.0, 0.2, 0.0, 0.01);
    st = evaluate(c, x);
    EXPECT_TRUE(st.on_guide && st.on_surface && !st.on_rail);
    expect_jacobian(c, x, 0.1, "guide side");
    // Landing on the rail top: the flange tip 1 mm into the rail top.
    x = at(s, 0.06, -kGeo.h_tip - 0.001, 0.001, 0.0, 0.01, -0.3);
    st = evaluate(c, x);
    EXPECT_TRUE(st.on_rail && !st.on_surface && !st.on_guide);
    expect_jacobian(c, x, 0.1, "rail top");
    // Collision with the rail's side: the flange back face 2 mm into the rail's field face.
    x = at(s, 0.0975 - 0.002, on_surface(0.001), 0.0015, 0.0, -0.3, 0.0);
    st = evaluate(c, x);
    EXPECT_TRUE(st.on_rail && st.on_surface);
    EXPECT_GT(st.lateral_force_outward, 0.0);
    expect_jacobian(c, x, 0.1, "rail side");
    // On the guide's top (the tread 1 mm into it).
    x = at(s, 0.20, kGeo.guide_h1 + 0.0075 / 40.0 - 0.001, 0.0005, 0.0, 0.05, -0.1);
    st = evaluate(c, x);
    EXPECT_TRUE(st.on_guide && !st.on_surface && !st.on_rail);
    expect_jacobian(c, x, 0.1, "guide top");
    // A corner: the flange's back-face bottom corner inside the rail's field-side top corner,
    // depths comparable (about 1 mm each, inside the corner blend); s roll < 0 tilts the tip
    // so that its lowest point over the rail is unique.
    x = at(s, 0.0325 - 0.0008 - kGeo.e_back, -kGeo.h_tip - 0.0009, -0.0005 * s, 0.0, 0.01, -0.01);
    st = evaluate(c, x);
    EXPECT_TRUE(st.on_rail);
    expect_jacobian(c, x, 0.1, "rail corner");
  }
  // Internal guide: the wheel moved inwards, its back face against the guide while its
  // tread still touches the rail head.
  PostDerailmentParameters internal = kDefaults;
  internal.guide = GuideDevice::internal;
  for (int s : {1, -1}) {
    const PostDerailmentContact c = make(s, internal, WheelPath{0.0, 20.0, 1});
    const auto x = at(s, -(0.0775 + 0.002), -0.0017, 0.0005, 0.0, -0.2 * s, 0.0);  // moving inwards
    const auto st = evaluate(c, x);
    EXPECT_TRUE(st.on_guide && st.on_rail);
    EXPECT_GT(st.lateral_force_outward, 0.0);  // pushed back outwards
    expect_jacobian(c, x, 0.1, "internal guide");
  }
  // Sleepers at speed: 20 mm before a sleeper's leading edge (the disc's sag 0.4 mm).
  PostDerailmentParameters sl = kDefaults;
  sl.surface = TrackSurface::sleepers;
  for (int heading : {1, -1}) {
    const double t = 0.05, V = 75.0, x_wheel = 5 * sl.sleeper_spacing - heading * (0.5 * sl.sleeper_width + 0.02);
    const PostDerailmentContact c = make(1, sl, WheelPath{x_wheel - heading * V * t, V, heading});
    const auto x = at(1, 0.12, on_surface(0.002), 0.001, 0.001, 0.01, -0.2);
    const auto st = evaluate(c, x, t);
    EXPECT_TRUE(st.on_surface);
    EXPECT_LT(st.surface_penetration, 0.002);  // the sag lifts the sleeper's edge
    expect_jacobian(c, x, t, "sleeper edge");
  }
}

// A two-row line on the deck: RF0 [0, 24], AG1 [24, 32], RF1 [32, 56].
using testing::DeckFixture;

TEST(PostDerailment, JacobianOnTheDeck) {
  DeckFixture f;
  // Local DOFs 0..3 are the wheelset's; they need not exist in f.system for a local check.
  for (int heading : {1, -1})
    for (double x_wheel : {10.0, 23.5, 28.0}) {  // a row, a transition, the girder
      const double t = 0.02, V = 20.0;
      const PostDerailmentContact c = make(1, kDefaults, WheelPath{x_wheel - heading * V * t, V, heading}, f.deck.get());
      const int n = c.num_dofs();
      ASSERT_GT(n, 4);
      Eigen::VectorXd x = Eigen::VectorXd::Zero(2 * n);
      const auto w = at(1, 0.1325 + 0.003, on_surface(0.001), 0.001, 0.002, 0.2, 0.0, 0.01);
      x.head(4) = w.head(4);
      x.segment(n, 4) = w.tail(4);
      x.segment(4, n - 4) = testing::random_vector(n - 4, 5e-5, 21);   // deck DOFs (m, rad): < 0.6 mm at the rail
      x.tail(n - 4) = testing::random_vector(n - 4, 2e-2, 22);        // and their rates
      const auto st = evaluate(c, x, t);
      EXPECT_TRUE(st.on_guide && st.on_surface);
      expect_jacobian(c, x, t, "deck");
    }
}

TEST(PostDerailment, DeckReactionBalancesAndFollowsThePiece) {
  DeckFixture f;
  const double V = 20.0;
  const PostDerailmentContact c0 = make(1, kDefaults, WheelPath{20.0, V, 1}, f.deck.get());
  PostDerailmentContact c = make(1, kDefaults, WheelPath{20.0, V, 1}, f.deck.get());
  const int n = c.num_dofs();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(2 * n);
  const auto w = at(1, 0.1325 + 0.003, on_surface(0.001), 0.0, 0.0, 0.1);
  x.head(4) = w.head(4);
  x.segment(n, 4) = w.tail(4);
  const Eigen::VectorXd r = residual(c, x, 0.0);
  ASSERT_GT(std::abs(r[0]), 1e4);  // guide and friction forces act
  // A rigid lateral translation u of the structure (every block's lateral DOF) with the
  // wheel (y += heading u): forces unchanged, and the reaction does no net work,
  // r . delta = 0 (action = -reaction). Exact up to round-off: 1e-9 relative.
  Eigen::VectorXd delta = Eigen::VectorXd::Zero(2 * n);
  delta[0] = 1.0;
  for (int k = 4; k < n; ++k)
    for (int blk = 0; blk < f.viaduct->num_blocks(); ++blk)
      if (f.viaduct->has_dofs(blk) && c.dofs()[k] == f.viaduct->lateral_dof(blk)) delta[k] = 1.0;
  const Eigen::VectorXd r_moved = residual(c, x + 0.003 * delta, 0.0);
  EXPECT_LT((r_moved.head(4) - r.head(4)).norm(), 1e-9 * r.head(4).norm());
  EXPECT_LT(std::abs(r.dot(delta.head(n))), 1e-9 * r.norm());
  // The piece changes on reset_to_time / accept_step only: at t = 0.3 the wheel (x = 26)
  // is on the girder past the transition.
  const auto v0 = c.coupling_version();
  const int piece0 = c.deck_piece();
  c.reset_to_time(0.3);
  EXPECT_NE(c.deck_piece(), piece0);
  EXPECT_GT(c.coupling_version(), v0);
  EXPECT_EQ(c0.deck_piece(), piece0);
  // Off the deck at construction: out_of_range.
  EXPECT_THROW(make(1, kDefaults, WheelPath{-5.0, V, 1}, f.deck.get()), std::out_of_range);
}

TEST(PostDerailment, StaticLawInEachCase) {
  // At rest (no rates: no damping, tanh(0) = 0 friction) each force is k times the depth
  // of the minimal translation; exact up to round-off (1e-9 relative).
  const PostDerailmentParameters& p = kDefaults;
  for (int s : {1, -1}) {
    const PostDerailmentContact c = make(s);
    // On the surface, level: the flat tip 2 mm in. Roll moment at the middle of the part
    // below the surface: from the back face to the flange face 2 mm above the tip.
    auto st = evaluate(c, at(s, 0.12, on_surface(0.002)));
    EXPECT_NEAR(st.surface_force, p.surface_stiffness * 0.002, 1e-9 * st.surface_force);
    EXPECT_NEAR(st.vertical_force, st.surface_force, 1e-9 * st.surface_force);
    EXPECT_EQ(st.lateral_force, 0.0);
    EXPECT_NEAR(st.surface_penetration, 0.002, 1e-12);
    Eigen::VectorXd r = residual(c, at(s, 0.12, on_surface(0.002)));
    const double arm = s * (p.contact_half_distance + 0.5 * (kGeo.e_back + kGeo.e_tip + 0.002 / std::tan(p.flange_angle)));
    EXPECT_NEAR(-r[2], arm * st.vertical_force, 1e-9 * std::abs(arm * st.vertical_force));
    EXPECT_EQ(r[3], 0.0);
    // In the air, 10 mm above the surface: nothing.
    st = evaluate(c, at(s, 0.12, on_surface(-0.010)));
    EXPECT_FALSE(st.on_surface || st.on_rail || st.on_guide);
    EXPECT_NEAR(st.surface_penetration, -0.010, 1e-12);
    EXPECT_TRUE(residual(c, at(s, 0.12, on_surface(-0.010))).isZero(0.0));
    // Guide side, in the air: pushed inwards by k_g times 2 mm.
    st = evaluate(c, at(s, 0.1325 + 0.002, on_surface(-0.010)));
    EXPECT_TRUE(st.on_guide && !st.on_surface);
    EXPECT_NEAR(st.lateral_force_outward, -p.guide_stiffness * 0.002, 1e-9 * p.guide_stiffness * 0.002);
    EXPECT_NEAR(st.guide_penetration, 0.002, 1e-12);
    EXPECT_NEAR(st.vertical_force, 0.0, 1e-9);
    // ... at the middle of the outer part's height within the guide: from the cone at the
    // guide face (local e = 0.058 m) to the guide's top; roll moment -dz F_y about the axle.
    {
      const double rise = on_surface(-0.010);
      const double h_c = 0.5 * (0.058 * p.tread_gradient + rise + kGeo.guide_h1);
      const double dz = h_c - p.nominal_radius - rise;
      r = residual(c, at(s, 0.1325 + 0.002, rise));
      EXPECT_NEAR(-r[2], -dz * st.lateral_force, 1e-9 * std::abs(dz * st.lateral_force));
    }
    // Rail side, in the air: the back face 2 mm into the rail's field face, pushed outwards.
    st = evaluate(c, at(s, 0.0975 - 0.002, on_surface(-0.010)));
    EXPECT_TRUE(st.on_rail && !st.on_surface);
    EXPECT_NEAR(st.lateral_force_outward, p.rail_lateral_stiffness * 0.002, 1e-9 * p.rail_lateral_stiffness * 0.002);
    // Rail top: the flange tip (flat, over the rail head) 1 mm in.
    st = evaluate(c, at(s, 0.06, -kGeo.h_tip - 0.001));
    EXPECT_NEAR(st.vertical_force, p.rail_vertical_stiffness * 0.001, 1e-9 * p.rail_vertical_stiffness * 0.001);
    EXPECT_NEAR(st.lateral_force, 0.0, 1e-6);
    // Guide top: the tread's lowest point over the guide 1 mm in (the cone rises outwards,
    // so the lowest point is at the guide's inner edge, 7.5 mm inside the contact point).
    st = evaluate(c, at(s, 0.20, kGeo.guide_h1 + 0.0075 / 40.0 - 0.001));
    EXPECT_NEAR(st.vertical_force, p.guide_stiffness * 0.001, 1e-9 * p.guide_stiffness * 0.001);
    EXPECT_TRUE(st.on_guide && !st.on_rail && !st.on_surface);
  }
}

TEST(PostDerailment, HandOverFromTheRunningContactIsClear) {
  // WheelRailContact switches a wheel when its rise h (at the contact point on the cone,
  // h = rise - gradient eta here) reaches flange_height with eta >= flange_clearance +
  // flange_height / tan(flange angle) (its DerailSwitch). There this outline's flange tip is
  // just over the rail head and gradient eta = 0.5 mm above it: no force at the hand-over.
  // 1 mm lower it stands on the rail top: the landing case.
  const WheelRailParameters wr;
  const double eta = wr.flange_clearance + wr.flange_height / std::tan(wr.flange_angle);
  for (int s : {1, -1}) {
    const PostDerailmentContact c = make(s);
    const double rise = wr.flange_height + kDefaults.tread_gradient * eta;
    auto st = evaluate(c, at(s, eta + 1e-4, rise));
    EXPECT_FALSE(st.on_rail || st.on_surface || st.on_guide);
    EXPECT_TRUE(residual(c, at(s, eta + 1e-4, rise)).isZero(0.0));
    st = evaluate(c, at(s, eta + 1e-4, rise - 0.001));
    EXPECT_TRUE(st.on_rail);
    EXPECT_GT(st.vertical_force, 0.0);
    // Inwards: the tread's outer face clears the rail head's gauge face at
    // eta = -(e_out + w/2); 0.1 mm beyond, at rail-top height, the wheel touches nothing.
    const double inward = -(kGeo.e_out + kGeo.rail_half_width) - 1e-4;
    st = evaluate(c, at(s, inward, 0.0));
    EXPECT_FALSE(st.on_rail || st.on_surface || st.on_guide);
    st = evaluate(c, at(s, inward + 2e-4, -kGeo.h_out - 0.0005));  // 0.1 mm over the head: on it
    EXPECT_TRUE(st.on_rail);
  }
}

TEST(PostDerailment, FrictionOpposesSlidingAndRollsWithYaw) {
  const PostDerailmentParameters& p = kDefaults;
  const double V = 20.0;
  const PostDerailmentContact c = make(1, p, WheelPath{0.0, V, 1});
  // Sliding at 1 m/s = 100 v_reg: tanh(100) = 1 to 1e-86: F = -mu N exactly (1e-9 rel.).
  auto st = evaluate(c, at(1, 0.12, on_surface(0.002), 0.0, 0.0, 1.0));
  EXPECT_NEAR(st.lateral_force, -p.friction * st.surface_force, 1e-9 * st.surface_force);
  // The same lateral speed with yaw = vy / V: a yawed wheel rolls sideways, no slide.
  st = evaluate(c, at(1, 0.12, on_surface(0.002), 0.0, 1.0 / V, 1.0));
  EXPECT_NEAR(st.lateral_force, 0.0, 1e-9 * st.surface_force);
}

TEST(PostDerailment, InactiveIsExactlyZero) {
  PostDerailmentContact c = make(1, kDefaults, WheelPath{0.0, 20.0, 1});
  const auto x = at(1, 0.1325 + 0.003, on_surface(0.002), 0.001, 0.0, 0.2, -0.1);
  ASSERT_FALSE(residual(c, x).isZero(0.0));  // active: forces
  EXPECT_TRUE(c.active());
  c.set_active(false);
  EXPECT_FALSE(c.active());
  EXPECT_TRUE(residual(c, x).isZero(0.0));
  Eigen::MatrixXd J(c.num_rows(), c.num_cols());
  EXPECT_EQ(c.jacobian(local(x, 4, 0.0), 300.0, J), EvalStatus::ok);
  EXPECT_TRUE(J.isZero(0.0));
  EXPECT_TRUE(evaluate(c, x).on_guide);  // the state still reports (for the switch)
}

// A wheel that dropped beside its rail on the field side and is driven back against the
// rail's field face: the lateral push keeps the side it took at first touch. Without that
// memory, past the middle of the flange's overlap with the rail box (dl+ = dl-: at 48.75 mm
// for the defaults, in the air) the flange would be pushed on through the rail, inwards.
// Static law (no rates), in the air 10 mm above the surface; depth d of the back face into
// the rail's field face. At d = 50 mm: flange dl+ = 50 mm, dl- = 41.5 mm; the tread piece's
// inner edge 23.5 mm into the rail from the field side (outwards either way). Forces are k
// times depths, so exact up to round-off: 1e-9 of k x 50 mm, as in StaticLawInEachCase (the
// other side's push, k (23.5 - 41.5 mm), is 91.5 mm x k away).
TEST(PostDerailment, ALateralPushKeepsItsSideUntilThePairSeparates) {
  PostDerailmentParameters p = kDefaults;
  p.max_penetration = 0.2;  // the depths here are beyond the default guard; the law is checked
  const double k = p.rail_lateral_stiffness;
  for (int s : {1, -1}) {
    PostDerailmentContact c = make(s, p);
    const double rise = on_surface(-0.010);
    auto x_at = [&](double d) { return at(s, 0.0975 - d, rise); };
    // Fresh (no history) at 50 mm: the flange is pushed inwards, through the rail.
    c.reset_to_time(0.0);
    PostDerailmentState st = evaluate(c, x_at(0.050));
    EXPECT_EQ(st.push_sides[0], -1);
    EXPECT_NEAR(st.lateral_force_outward, k * (0.0235 - 0.0415), 1e-9 * k * 0.05);
    // Driven in from first touch, accepting each step: still pushed outwards at 50 mm.
    c.reset_to_time(0.0);
    for (double d = 0.002; d < 0.0495; d += 0.004) c.accept_step(local(x_at(d), 4, 0.0));
    st = evaluate(c, x_at(0.050));
    EXPECT_EQ(st.push_sides[0], 1);
    EXPECT_EQ(st.push_sides[2], 1);
    EXPECT_NEAR(st.lateral_force_outward, k * (0.050 + 0.0235), 1e-9 * k * 0.05);
    // Residual and state agree (the residual reads the same kept side).
    const Eigen::VectorXd r = residual(c, x_at(0.050));
    EXPECT_NEAR(-s * r[0], st.lateral_force_outward, 1e-9 * k * 0.05);
    // Clear of the rail (and accepted there): the side is forgotten.
    c.accept_step(local(at(s, 0.12, rise), 4, 0.0));
    EXPECT_EQ(evaluate(c, at(s, 0.12, rise)).push_sides, (std::array<int, 4>{}));
    EXPECT_EQ(evaluate(c, x_at(0.050)).push_sides[0], -1);
  }
}

TEST(PostDerailment, TooDeepIsRecoverable) {
  const PostDerailmentContact c = make(1);
  Eigen::VectorXd r(4);
  const auto x = at(1, 0.12, on_surface(0.06));  // beyond max_penetration 0.05
  EXPECT_EQ(c.residual(local(x, 4, 0.0), r), EvalStatus::recoverable);
  EXPECT_NEAR(evaluate(c, x).surface_penetration, 0.06, 1e-12);  // the state still reports
}

// ---------------------------------------------------------------------------------------
// A wheelset (4 DOFs with masses) with both wheels on post-derailment contacts.

struct Wheelset {
  System system;
  DofId y, z, roll, yaw;
  PostDerailmentContact* left = nullptr;
  PostDerailmentContact* right = nullptr;
  Wheelset(const PostDerailmentParameters& p, WheelPath path, double y0, double z0, double vz0,
           double gravity, double lateral_force = 0.0, double vertical_load = 0.0) {
    y = system.add_dof("ws.y", y0);
    z = system.add_dof("ws.z", z0, vz0);
    roll = system.add_dof("ws.roll");
    yaw = system.add_dof("ws.yaw");
    system.add<PointMass>(y, kWheelsetMass);
    system.add<PointMass>(z, kWheelsetMass, gravity);
    system.add<PointMass>(roll, kRollInertia);
    system.add<PointMass>(yaw, kRollInertia);
    if (lateral_force != 0.0) system.add<ExternalForce>(y, make_constant(lateral_force));
    if (vertical_load != 0.0) system.add<ExternalForce>(z, make_constant(-vertical_load));
    const WheelsetDofs w{y, z, roll, yaw};
    left = &system.add<PostDerailmentContact>(w, 1, path, p, still_rails());
    right = &system.add<PostDerailmentContact>(w, -1, path, p, still_rails());
  }
};

// Records the left wheel's state and the wheelset's velocities on the output grid.
class WheelWatch final : public Observer {
 public:
  WheelWatch(Assembler& a, const Wheelset& w) : a_(a), w_(w) {}
  bool on_output(double t, std::span<const double> y, std::span<const double> yp) override {
    times.push_back(t);
    left.push_back(w_.left->state(a_.local_state(*w_.left, t, y, yp)));
    right.push_back(w_.right->state(a_.local_state(*w_.right, t, y, yp)));
    vy.push_back(y[a_.v_index(w_.y)]);
    vz.push_back(y[a_.v_index(w_.z)]);
    roll.push_back(y[a_.q_index(w_.roll)]);
    return true;
  }
  std::vector<double> times, vy, vz, roll;
  std::vector<PostDerailmentState> left, right;

 private:
  Assembler& a_;
  const Wheelset& w_;
};

struct Drop {
  double start = NAN, end = NAN, rebound = NAN, peak = 0.0, max_roll = 0.0;
  double first_force = NAN;     // at the first output with d > 0
  double non_elastic_work = 0.0;  // per wheel: integral of (N - k d) vz dt over d > 0
  RunSummary summary;
};

// Level drop at v0 from 0.5 mm above the surface, no gravity. Contact starts where the
// penetration d turns positive and ends where the unclamped normal force k d + c d' (d' = -vz
// for a level drop) falls to zero, both linearly interpolated on a 1 us grid.
Drop drop(double zeta, double v0, double onset_depth) {
  PostDerailmentParameters p = kDefaults;
  p.damping_ratio = zeta;
  p.damping_onset_depth = onset_depth;
  p.damping_mass = 0.5 * kWheelsetMass;  // each wheel carries half: the ratio is exact
  const double gap = 0.0005;
  Wheelset w(p, WheelPath{0.0, 0.0, 1}, 0.12, on_surface(-gap), -v0, 0.0);
  Assembler a(w.system);
  testing::State st(a);
  WheelWatch watch(a, w);
  IdaOptions o;
  o.t_end = gap / v0 + 0.012;
  o.output_interval = 1e-6;
  o.rtol = 1e-9;
  o.atol = 1e-12;
  o.max_order = 5;  // as tests/impact_test.cpp: one smooth mode between kinks
  o.error_test = ErrorTestScope::all;
  Drop d;
  d.summary = IdaIntegrator(o).run(a, st.y, st.yp, &watch);
  const double k = p.surface_stiffness, c = 2.0 * zeta * std::sqrt(k * p.damping_mass);
  double g_prev = NAN, pen_prev = NAN;
  for (std::size_t i = 0; i < watch.times.size(); ++i) {
    const double pen = watch.left[i].surface_penetration;
    const double g = pen > 0.0 ? k * pen - c * watch.vz[i] : k * pen;
    if (i > 0) {
      const double t0 = watch.times[i - 1], t1 = watch.times[i];
      if (pen_prev <= 0.0 && pen > 0.0 && std::isnan(d.start)) {
        d.start = t0 + (t1 - t0) * (-pen_prev) / (pen - pen_prev);
        d.first_force = watch.left[i].surface_force;
      }
      if (g_prev > 0.0 && g <= 0.0) d.end = t0 + (t1 - t0) * g_prev / (g_prev - g);
      // Trapezoid of (N - k d+) vz: the kinetic energy change of one wheel's half.
      auto f = [&](std::size_t j) {
        const double dj = std::max(0.0, watch.left[j].surface_penetration);
        return (watch.left[j].surface_force - k * dj) * watch.vz[j];
      };
      d.non_elastic_work += 0.5 * (t1 - t0) * (f(i - 1) + f(i));
    }
    g_prev = g;
    pen_prev = pen;
    d.peak = std::max(d.peak, watch.left[i].surface_force);
    d.max_roll = std::max(d.max_roll, std::abs(watch.roll[i]));
  }
  d.rebound = watch.vz.back();
  return d;
}

TEST(PostDerailment, UndampedDropMatchesTheLinearSpring) {
  const double v0 = 1.0, m = kWheelsetMass, k = kDefaults.surface_stiffness;
  const Drop d = drop(0.0, v0, 0.0);
  ASSERT_TRUE(d.summary.ok()) << d.summary.report();
  const double duration = std::numbers::pi * std::sqrt(m / (2.0 * k));  // 8.11 ms
  const double peak = v0 * std::sqrt(m * k / 2.0);                      // 387 kN per wheel
  std::printf("undamped drop: duration %.6e s (closed form %.6e), rebound %.9f m/s (%.1f), "
              "peak %.6e N (%.6e)\n", d.end - d.start, duration, d.rebound, v0, d.peak, peak);
  // The start is at gap / v0 in free flight (exact on the linear interpolation: 1e-9 s).
  EXPECT_NEAR(d.start, 0.0005 / v0, 1e-9);
  // rtol 1e-9 on a 1 us grid; the kinks at contact are found by the error test alone
  // (tests/impact_test.cpp measured 1e-10 s and 5e-9 there): bounds 1e-7 s, 1e-6 and, for
  // the peak, the grid's sampling of a cosine, (omega dt)^2 / 8 = 2e-8, plus rtol: 1e-6.
  EXPECT_NEAR(d.end - d.start, duration, 1e-7);
  EXPECT_NEAR(d.rebound, v0, 1e-6);
  EXPECT_NEAR(d.peak, peak, 1e-6 * peak);
  EXPECT_LT(d.max_roll, 1e-9);  // symmetric: the wheelset stays level
}

TEST(PostDerailment, DampedDropLosesTheDampersEnergy) {
  const double v0 = 1.0, zeta = 0.1, m1 = 0.5 * kWheelsetMass, k = kDefaults.surface_stiffness;
  const Drop d = drop(zeta, v0, 0.0);  // plain Kelvin-Voigt: the closed form
  ASSERT_TRUE(d.summary.ok()) << d.summary.report();
  // Closed form of m1 d'' + c d' + k d = 0, d(0) = 0, d'(0) = v0:
  //   d = v0/wd e^(-zeta w t) sin(wd t),  d' = v0 e^(-zeta w t) (cos wd t - zeta w / wd sin wd t),
  // the wheel leaves when the normal force k d + c d' falls to 0 (no sticking), before d = 0:
  // at the first root t_s of w d + 2 zeta d' = 0; the rebound speed is -d'(t_s).
  const double w = std::sqrt(k / m1), wd = w * std::sqrt(1.0 - zeta * zeta);
  auto dd = [&](double t) { return v0 / wd * std::exp(-zeta * w * t) * std::sin(wd * t); };
  auto dv = [&](double t) {
    return v0 * std::exp(-zeta * w * t) * (std::cos(wd * t) - zeta * w / wd * std::sin(wd * t));
  };
  auto g = [&](double t) { return w * dd(t) + 2.0 * zeta * dv(t); };
  double lo = 0.5 * std::numbers::pi / wd, hi = std::numbers::pi / wd;  // g(lo) > 0 > g(hi)
  for (int i = 0; i < 200; ++i) (g(0.5 * (lo + hi)) > 0.0 ? lo : hi) = 0.5 * (lo + hi);
  const double ts = 0.5 * (lo + hi), rebound = -dv(ts);
  double peak = 0.0;
  for (int i = 0; i <= 100000; ++i) {
    const double t = ts * i / 100000.0;
    peak = std::max(peak, m1 * (w * w * dd(t) + 2.0 * zeta * w * dv(t)));
  }
  std::printf("damped drop (zeta %.2f): contact %.6e s (closed form %.6e), rebound %.6f m/s (%.6f; "
              "energy kept %.4f), peak %.6e N (%.6e)\n", zeta, d.end - d.start, ts, d.rebound, rebound,
              d.rebound * d.rebound / (v0 * v0), d.peak, peak);
  EXPECT_GT(d.rebound, 0.0);  // upwards after the bounce
  EXPECT_LT(d.rebound, v0);
  // The force jumps to c v0 at the first touch: IDA resolves that by its error test; rtol
  // 1e-9 leaves 1e-6 s and 1e-5 relative as safe bounds (measured values printed above).
  EXPECT_NEAR(d.end - d.start, ts, 1e-6);
  EXPECT_NEAR(d.rebound, rebound, 1e-5 * v0);
  EXPECT_NEAR(d.peak, peak, 1e-4 * peak);
  // Bound: the wheel leaves before the linear oscillator's half cycle ends (no sticking), so
  // it keeps more than that half cycle's energy, exp(-2 pi zeta / sqrt(1 - zeta^2)) = 0.53.
  EXPECT_GT(d.rebound * d.rebound / (v0 * v0),
            std::exp(-2.0 * std::numbers::pi * zeta / std::sqrt(1.0 - zeta * zeta)));
  // Energy: what one wheel's half of the wheelset lost is the work of the non-elastic part
  // of the contact force, N - k d (the elastic part's work is 0 over a passage from d = 0 to
  // d = 0). Trapezoid on the 1 us grid across the c v0 jump at touch: ~ dt c v0^2 / 2 = 0.04 J
  // of 223 J; bound 1e-3 relative.
  const double lost = 0.5 * m1 * (v0 * v0 - d.rebound * d.rebound);
  EXPECT_NEAR(-d.non_elastic_work, lost, 1e-3 * lost);
  EXPECT_NEAR(d.first_force, 2.0 * zeta * std::sqrt(k * m1) * v0, 0.02 * 2.0 * zeta * std::sqrt(k * m1) * v0);
}

TEST(PostDerailment, DampingGrowsInWithoutAJump) {
  // The default law: the damper grows in over damping_onset_depth (0.5 mm), so the force
  // starts from 0 at touch, and loses less than the plain Kelvin-Voigt law (which damps at
  // full strength from the first touch) but still loses: rebound between the two.
  const double v0 = 1.0, m1 = 0.5 * kWheelsetMass, k = kDefaults.surface_stiffness;
  const Drop kv = drop(kDefaults.damping_ratio, v0, 0.0);
  const Drop d = drop(kDefaults.damping_ratio, v0, kDefaults.damping_onset_depth);
  ASSERT_TRUE(d.summary.ok()) << d.summary.report();
  std::printf("default damping: rebound %.6f m/s (Kelvin-Voigt %.6f), peak %.6e N (%.6e), "
              "force at first touch %.1f N (Kelvin-Voigt %.1f)\n",
              d.rebound, kv.rebound, d.peak, kv.peak, d.first_force, kv.first_force);
  EXPECT_GT(d.rebound, kv.rebound);
  EXPECT_LT(d.rebound, v0);
  // At the first 1 us output the depth is ~ v0 1 us = 1 um: k d + c (d / 0.5 mm) v0 ~ 150 N,
  // not the c v0 = 77 kN of the jump. Bound 1 kN.
  EXPECT_LT(d.first_force, 1e3);
  const double lost = 0.5 * m1 * (v0 * v0 - d.rebound * d.rebound);
  EXPECT_NEAR(-d.non_elastic_work, lost, 1e-3 * lost);  // as above, no jump to cross
  EXPECT_LT(d.peak, v0 * std::sqrt(k * m1) * 1.01);       // below the undamped spring's peak
}

// A derailed wheelset on the surface (left wheel outwards, right inwards), at rest under
// gravity, pushed to the left by a constant force F.
struct Push {
  double max_eta = -1.0, max_depth = 0.0, final_guide_force = NAN, final_vy = NAN, final_eta = NAN;
  bool ever_past_guide = false;
  double past_guide_time = NAN;
  RunSummary summary;
};

Push push(GuideDevice guide, double force, double t_end) {
  PostDerailmentParameters p = kDefaults;
  p.guide = guide;
  const double g = kStandardGravity;
  const double static_depth = 0.5 * kWheelsetMass * g / p.surface_stiffness;
  Wheelset w(p, WheelPath{0.0, 0.0, 1}, 0.11, on_surface(static_depth), 0.0, g, force);
  Assembler a(w.system);
  testing::State st(a);
  WheelWatch watch(a, w);
  IdaOptions o;
  o.t_end = t_end;
  o.output_interval = 1e-4;
  o.rtol = 1e-6;
  o.atol = 1e-9;
  o.max_step = 1e-3;
  Push r;
  r.summary = IdaIntegrator(o).run(a, st.y, st.yp, &watch);
  for (std::size_t i = 0; i < watch.times.size(); ++i) {
    r.max_eta = std::max(r.max_eta, watch.left[i].eta);
    r.max_depth = std::max(r.max_depth, watch.left[i].guide_penetration);
    if (watch.left[i].past_guide && !r.ever_past_guide) {
      r.ever_past_guide = true;
      r.past_guide_time = watch.times[i];
    }
  }
  r.final_guide_force = watch.left.back().guide_force;
  r.final_vy = watch.vy.back();
  r.final_eta = watch.left.back().eta;
  return r;
}

constexpr double kPush = 20e3;  // N: 1.0 times the wheelset's weight, 3.4 times its friction

TEST(PostDerailment, ExternalGuideStopsTheWheel) {
  const Push r = push(GuideDevice::external, kPush, 1.0);
  ASSERT_TRUE(r.summary.ok()) << r.summary.report();
  const double k = kDefaults.guide_stiffness;
  const double eta_touch = kGeo.guide_e0 - kGeo.e_out;  // outer face on the guide: 0.1325
  const double gap = eta_touch - 0.11;                  // 22.5 mm of run-up
  // Energy bound, with no dissipation at all (friction and dampers only lower it):
  // F (gap + d) = k d^2 / 2  ->  d = F/k + sqrt((F/k)^2 + 2 F gap / k) = 3.2 mm.
  const double d_max = kPush / k + std::sqrt(std::pow(kPush / k, 2) + 2.0 * kPush * gap / k);
  std::printf("external guide: max eta %.5f m (touch at %.5f, bound %.5f), max depth %.3e m, "
              "final guide force %.1f N (F = %.1f), final depth F/k = %.3e\n",
              r.max_eta, eta_touch, eta_touch + d_max, r.max_depth, r.final_guide_force, kPush, kPush / k);
  EXPECT_GT(r.max_eta, eta_touch);  // it reached the guide
  // eta is the axle's; the face at the contact height differs by roll (r0 - h): roll is
  // below 1e-4 rad here, i.e. 0.05 mm: allowance 0.1 mm.
  EXPECT_LT(r.max_eta, eta_touch + d_max + 1e-4);
  EXPECT_LT(r.max_depth, d_max);
  EXPECT_FALSE(r.ever_past_guide);
  // At rest against the guide: the guide carries F (tanh friction is 0 at rest). Settled to
  // 1 % after 1 s of damped bounces (zeta 0.1 grown in over 0.5 mm, and the surface friction).
  EXPECT_NEAR(r.final_guide_force, kPush, 0.01 * kPush);
  EXPECT_NEAR(r.final_vy, 0.0, 1e-3);
}

TEST(PostDerailment, WithoutGuideTheWheelDeviates) {
  const Push r = push(GuideDevice::none, kPush, 0.4);
  ASSERT_TRUE(r.summary.ok()) << r.summary.report();
  std::printf("no guide: past the (would-be) guide at t = %.4f s, final eta %.4f m\n",
              r.past_guide_time, r.final_eta);
  EXPECT_TRUE(r.ever_past_guide);
  // Past the guide's far face: the back face beyond 0.0325 + 0.16 + 0.10 m.
  EXPECT_GT(r.final_eta + kGeo.e_back, kGeo.guide_e1);
  // Sliding against friction: a = (F - mu m g) / m (the wheels carry m g together); the back
  // face reaches the far face after 0.2925 + 0.065 - 0.11 m of travel.
  const double a = (kPush - kDefaults.friction * kWheelsetMass * kStandardGravity) / kWheelsetMass;
  const double t_free = std::sqrt(2.0 * (kGeo.guide_e1 - kGeo.e_back - 0.11) / a);
  EXPECT_NEAR(r.past_guide_time, t_free, 0.02 * t_free);  // +-1e-4 grid, tanh creep < 1 %
}

// Running at speed with a wheel load of 56.4 kN (the car's share as a constant force).
double peak_force(TrackSurface surface, double speed, double t_end, double zeta = kDefaults.damping_ratio) {
  PostDerailmentParameters p = kDefaults;
  p.surface = surface;
  p.damping_ratio = zeta;
  const double g = kStandardGravity, load = 2.0 * 56.4e3 - kWheelsetMass * g;
  const double static_depth = 56.4e3 / p.surface_stiffness;
  // Start over the middle of sleeper 2 (at rest on its top).
  Wheelset w(p, WheelPath{2.0 * p.sleeper_spacing, speed, 1}, 0.12, on_surface(static_depth), 0.0, g, 0.0, load);
  Assembler a(w.system);
  testing::State st(a);
  WheelWatch watch(a, w);
  IdaOptions o;
  o.t_end = t_end;
  o.output_interval = 1e-5;
  o.max_step = 5e-5;  // 3.75 mm of travel at 75 m/s: no sleeper edge is stepped over
  o.rtol = 1e-6;
  o.atol = 1e-9;
  const RunSummary s = IdaIntegrator(o).run(a, st.y, st.yp, &watch);
  EXPECT_TRUE(s.ok()) << s.report();
  double peak = 0.0;
  for (const auto& x : watch.left) peak = std::max(peak, x.surface_force);
  return peak;
}

TEST(PostDerailment, SleepersGiveALargerImpactThanAFlatSurface) {
  const double V = 75.0, t_end = 0.05;  // 3.75 m: six sleepers
  const double flat = peak_force(TrackSurface::flat, V, t_end);
  const double sleepers = peak_force(TrackSurface::sleepers, V, t_end);
  const double undamped = peak_force(TrackSurface::sleepers, V, t_end, 0.0);
  std::printf("at %.0f m/s: peak wheel-surface force flat %.1f kN, sleepers %.1f kN, undamped %.1f kN "
              "(sleeper flexural limit 900 kN, paper's maximum 1500 kN)\n", V, flat / 1e3, sleepers / 1e3,
              undamped / 1e3);
  ::testing::Test::RecordProperty("flat_peak_N", std::to_string(flat));
  ::testing::Test::RecordProperty("sleeper_peak_N", std::to_string(sleepers));
  // Flat: the static 56.4 kN (started at equilibrium; 1 % for the integrator's start).
  EXPECT_NEAR(flat, 56.4e3, 0.01 * 56.4e3);
  // The disc leaves each sleeper's trailing edge ballistically (following it would take
  // V^2/R = 12000 m/s^2, the load gives 56 m/s^2), falls ~1 mm over the 0.38 m crib and meets
  // the next leading edge ~30 mm ahead of it, where the edge closes on it at V dx / R ~ 5 m/s
  // for ~0.4 ms: a step of ~1 mm in well under the 8 ms contact period, so the spring gives
  // about k times the step plus the load (measured undamped: 203 kN) and the damper adds
  // c f(d) times the closing speed (default: 330 kN). Converged to 1 %: 403.7 vs 406.6 kN with
  // max step 10 us and rtol 1e-8 (plain Kelvin-Voigt law). Asserted: above 3 times the
  // static load, damped or not.
  EXPECT_GT(sleepers, 3.0 * flat);
  EXPECT_GT(undamped, 3.0 * flat);
}

TEST(PostDerailment, RejectsBadParameters) {
  auto expect_named = [](PostDerailmentParameters p, const char* field) {
    std::string why;
    EXPECT_FALSE(p.IsValid(&why)) << field;
    EXPECT_NE(why.find(field), std::string::npos) << why;
    EXPECT_THROW(make(1, p), std::invalid_argument) << field;
  };
  std::string why;
  EXPECT_TRUE(kDefaults.IsValid(&why)) << why;
  PostDerailmentParameters p;
  p = kDefaults; p.surface_stiffness = -1.0; expect_named(p, "surface_stiffness");
  p = kDefaults; p.rail_vertical_stiffness = NAN; expect_named(p, "rail_vertical_stiffness");
  p = kDefaults; p.guide_height = 0.0; expect_named(p, "guide_height");
  p = kDefaults; p.flange_angle = 2.0; expect_named(p, "flange_angle");
  p = kDefaults; p.flange_back_offset = 0.04; expect_named(p, "flange_back_offset");
  p = kDefaults; p.wheel_width = 0.05; expect_named(p, "wheel_width");
  p = kDefaults; p.surface_depth = 0.02; expect_named(p, "surface_depth");
  p = kDefaults; p.surface = TrackSurface::sleepers; p.sleeper_width = 0.7; expect_named(p, "sleeper_width");
  p = kDefaults; p.damping_ratio = 1.5; expect_named(p, "damping_ratio");
  p = kDefaults; p.friction = -0.1; expect_named(p, "friction");
  p = kDefaults; p.slip_speed = 0.0; expect_named(p, "slip_speed");
  p = kDefaults; p.max_penetration = 0.0; expect_named(p, "max_penetration");
  // The message names the value and the rule too.
  p = kDefaults; p.surface_stiffness = -1.0;
  p.IsValid(&why);
  EXPECT_EQ(why, "surface_stiffness = -1 must be > 0 and finite");
  // Constructor arguments.
  EXPECT_THROW(PostDerailmentContact(WheelsetDofs{0, 1, 2, 3}, 0, {}, kDefaults, still_rails()), std::invalid_argument);
  EXPECT_THROW(PostDerailmentContact(WheelsetDofs{0, 1, 2, -1}, 1, {}, kDefaults, still_rails()), std::invalid_argument);
  EXPECT_THROW(PostDerailmentContact(WheelsetDofs{0, 1, 2, 3}, 1, {}, kDefaults, nullptr), std::invalid_argument);
  EXPECT_THROW(PostDerailmentContact(WheelsetDofs{0, 1, 2, 3}, 1, WheelPath{0.0, -1.0, 1}, kDefaults, still_rails()),
               std::invalid_argument);
}

}  // namespace
}  // namespace railquake
