// A rigid rectangular block rocking on two unilateral (Hertz) corner contacts with friction:
// the finite-rotation body (elements/rigid_body.h) with the ground point contact
// (contact/ground_point_contact.h), against the exact large-angle rocking equation of
// Housner (1963),
//   theta'' = -p^2 sin(alpha - theta),   p^2 = m g R / I_O = 3 g / (4 R),
// (theta the tilt about the pivoting corner, alpha = atan(b / h), R = sqrt(b^2 + h^2),
// I_O = 4/3 m R^2 about the corner), integrated independently by classical Runge-Kutta at a
// step of 1e-5 s, and against its static toppling limit: a block under a slowly ramped
// lateral acceleration a tips over at a / g = tan(alpha) = b / h.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "railquake/contact/ground_point_contact.h"
#include "railquake/elements/external_force.h"
#include "railquake/integrators/ida.h"
#include "railquake/system/assembler.h"
#include "railquake/system/jacobian_check.h"
#include "railquake/elements/body.h"
#include "railquake/elements/rigid_body.h"
#include "test_support.h"

namespace railquake {
namespace {

// A block 1.0 m wide (b = 0.5) and 3.0 m tall (h = 1.5): alpha = 0.3217 rad, R = 1.581 m,
// p = 2.154 rad/s. Hertz G 1e-9 m/N^(2/3): under its 29.4 kN weight a corner sinks 0.95 mm;
// with G = 1e-10 (the rocking run) 0.1 mm, an angle error of 6e-5 rad against alpha.
constexpr double kB = 0.5, kH = 1.5, kMass = 3000.0, kG = 9.80665;

struct Block {
  System system;
  BodyDofs body;
  double inertia = kMass * (4 * kB * kB + 4 * kH * kH) / 12.0;  // about the CG, (w^2 + h^2) m / 12
  Block(double hertz_G, double friction = 0.8) {
    body = add_body_dofs(system, "block", "y z roll");
    RigidBodyProperties p;
    p.mass = kMass;
    p.roll_inertia = inertia;
    system.add<RigidBody>(body, p);
    GroundPointContactParameters c;
    c.hertz_G = hertz_G;
    c.friction = friction;
    c.slip_speed = 1e-4;
    for (double side : {1.0, -1.0})
      system.add<GroundPointContact>(BodyPoint::on(body, Eigen::Vector3d(0, side * kB, -kH)), c);
  }
};

double alpha() { return std::atan(kB / kH); }
double radius() { return std::hypot(kB, kH); }

// Housner's equation by RK4: time of first impact (theta = 0) and theta on a grid.
struct Housner {
  std::vector<double> t, theta;
  double impact = -1.0;
};
Housner housner(double theta0, double dt_out, double t_max) {
  const double p2 = 3.0 * kG / (4.0 * radius()), a = alpha();
  auto f = [&](double th) { return -p2 * std::sin(a - th); };
  Housner h;
  double th = theta0, w = 0.0, t = 0.0;
  const double dt = 1e-5;
  double next_out = 0.0;
  while (t < t_max) {
    if (t >= next_out - 1e-12) {
      h.t.push_back(t);
      h.theta.push_back(th);
      next_out += dt_out;
    }
    const double k1t = w, k1w = f(th);
    const double k2t = w + 0.5 * dt * k1w, k2w = f(th + 0.5 * dt * k1t);
    const double k3t = w + 0.5 * dt * k2w, k3w = f(th + 0.5 * dt * k2t);
    const double k4t = w + dt * k3w, k4w = f(th + dt * k3t);
    const double th_new = th + dt / 6 * (k1t + 2 * k2t + 2 * k3t + k4t);
    const double w_new = w + dt / 6 * (k1w + 2 * k2w + 2 * k3w + k4w);
    if (th_new <= 0.0 && h.impact < 0.0) h.impact = t + dt * th / (th - th_new);  // linear in the last step
    th = th_new;
    w = w_new;
    t += dt;
  }
  return h;
}

// The block tilted by theta on its right corner (y = -b), at rest: the CG is the corner
// plus the rotated arm (b, h).
void place_tilted(const Assembler& a, const Block& blk, double theta, std::span<double> y, double sink) {
  y[a.q_index(blk.body.dof[body_y])] = -kB + kB * std::cos(theta) - kH * std::sin(theta);
  y[a.q_index(blk.body.dof[body_z])] = -kH + kB * std::sin(theta) + kH * std::cos(theta) - sink;
  y[a.q_index(blk.body.dof[body_roll])] = theta;
}

TEST(RockingBlock, GroundContactJacobianAgainstDifferences) {
  Block blk(1e-9);
  const auto& contacts = blk.system.components();
  for (const auto& c : contacts) {
    if (c->type_name() != "ground_point_contact") continue;
    // In contact at a large roll, sliding and sticking.
    Eigen::VectorXd y(6), yp = Eigen::VectorXd::Zero(6);
    y << 0.1, -0.9, 0.4, 2e-5, -0.05, 0.3;
    const auto r = check_component_jacobian(*c, 0.0, y, yp, 100.0);
    EXPECT_TRUE(r.ok) << r.report();
    y << 0.1, -0.9, 0.4, 0.5, -0.05, 0.3;
    const auto r2 = check_component_jacobian(*c, 0.0, y, yp, 100.0);
    EXPECT_TRUE(r2.ok) << r2.report();
  }
}

TEST(RockingBlock, FreeRockingFollowsHousnerUntilTheFirstImpact) {
  Block blk(1e-10);
  Assembler a(blk.system);
  testing::State st(a);
  const double theta0 = 0.5 * alpha();
  // The corner's static sink under the whole weight, (G W)^(2/3) with W on one corner.
  const double sink = 1e-10 * std::pow(kMass * kG, 2.0 / 3.0);
  place_tilted(a, blk, theta0, st.y, sink);
  IdaOptions o;
  o.t_end = 1.2;
  o.output_interval = 0.01;
  o.rtol = 1e-7;
  o.atol = 1e-10;
  o.error_test = ErrorTestScope::all;
  testing::Recorder rec({a.q_index(blk.body.dof[body_roll])});
  const RunSummary sum = IdaIntegrator(o).run(a, st.y, st.yp, &rec);
  ASSERT_TRUE(sum.ok()) << sum.report();
  const Housner ref = housner(theta0, 0.01, 1.2);
  ASSERT_GT(ref.impact, 0.0);
  // The first impact from the run: roll crosses zero.
  double impact = -1.0;
  double worst = 0.0;
  for (std::size_t i = 1; i < rec.times.size(); ++i) {
    const double th0 = rec.values[i - 1][0], th1 = rec.values[i][0];
    if (impact < 0.0 && th0 > 0.0 && th1 <= 0.0)
      impact = rec.times[i - 1] + (rec.times[i] - rec.times[i - 1]) * th0 / (th0 - th1);
    if (impact < 0.0 && rec.times[i] < ref.impact - 0.02) {
      const auto k = static_cast<std::size_t>(std::lround(rec.times[i] / 0.01));
      ASSERT_LT(k, ref.theta.size());
      worst = std::max(worst, std::abs(th1 - ref.theta[k]));
    }
  }
  RecordProperty("housner_impact_s", std::to_string(ref.impact));
  RecordProperty("model_impact_s", std::to_string(impact));
  RecordProperty("worst_roll_error_rad", std::to_string(worst));
  // The Hertz corner (0.1 mm of sink, 6e-5 rad of tilt against alpha = 0.32) and the
  // regularised friction (creep below 1e-4 m/s) make the pivot slightly compliant:
  // measured, the roll history is within 8e-6 rad of Housner's and the impact 0.7 ms later
  // (0.6132 s against 0.6125 s). Bounds 5e-5 rad and 2 ms. The linearised equation
  // theta'' = -p^2 (alpha - theta) (theta = alpha - (alpha - theta0) cosh(p t)) impacts at
  // 0.6113 s and strays from the exact history by ~5e-4 rad near the impact: the history
  // bound tells the exact large-angle dynamics from it.
  EXPECT_LT(worst, 5e-5) << sum.report();
  EXPECT_NEAR(impact, ref.impact, 2e-3);
}

TEST(RockingBlock, TiltedQuasiStaticallyItTopplesAtTanAlpha) {
  // A lateral acceleration ramped slowly (0 to 0.45 g over 30 s: the block's rocking period
  // is ~1 s, so the load is quasi-static) applied as a force m a on the CG. The block
  // tips over when a / g = b / h = 1/3; from then on the overturning moment of its weight
  // grows with the tilt (finite rotations), so it falls: the roll passes alpha.
  Block blk(1e-9);
  const double ramp = 0.45 * kG / 30.0;  // m/s^2 per s
  blk.system.add<ExternalForce>(blk.body.dof[body_y],
                                make_table({0.0, 30.0}, {0.0, kMass * ramp * 30.0}));
  Assembler a(blk.system);
  testing::State st(a);
  place_tilted(a, blk, 0.0, st.y, 1e-9 * std::pow(kMass * kG / 2.0, 2.0 / 3.0));
  IdaOptions o;
  o.t_end = 30.0;
  o.rtol = 1e-6;
  o.atol = 1e-9;
  o.output_interval = 0.005;
  testing::Recorder rec({a.q_index(blk.body.dof[body_z]), a.q_index(blk.body.dof[body_roll])});
  const RunSummary sum = IdaIntegrator(o).run(a, st.y, st.yp, &rec);
  // The run may stop once the block lies on its side and its top corner goes through
  // the ground (no contact there): what matters is when it tips. The windward corner
  // (y = -b: the force pushes towards +y) lifts off when its penetration reaches zero.
  const BodyPoint windward = BodyPoint::on(blk.body, Eigen::Vector3d(0, -kB, -kH));
  double tip = -1.0, fell = -1.0;
  for (std::size_t i = 0; i < rec.times.size(); ++i) {
    const double z = rec.values[i][0], roll = rec.values[i][1];
    const double corner_z = point_displacement(windward, {0.0, 0.0, z, roll, 0.0, 0.0}).z();
    if (tip < 0.0 && corner_z >= 0.0) tip = rec.times[i];
    if (fell < 0.0 && std::abs(roll) > alpha()) fell = rec.times[i];
  }
  ASSERT_GT(tip, 0.0) << sum.report();
  const double a_tip = ramp * tip / kG;
  RecordProperty("lift_off_a_over_g", std::to_string(a_tip));
  // Lift-off of the windward corner at a / g = b / h exactly (statics: the weight's line
  // of action reaches the leeward corner). The Hertz corners' compliance tilts the block by
  // (difference of sinks) / (2 b) ~ 1e-3 rad before lift-off, which moves the weight's line
  // by h 1e-3 = 1.5 mm of b = 500 mm (0.3 %), and the 5 ms output grid resolves 8e-5 g:
  // bound 1 %.
  EXPECT_NEAR(a_tip, kB / kH, 0.01 * kB / kH);
  // Once the corner lifts, the weight's overturning moment grows with the tilt (finite
  // rotations: the lever arm turns), so the block falls: the roll passes alpha within
  // a few of its rocking periods (measured 1.6 s).
  ASSERT_GT(fell, tip) << "the block tipped but did not fall";
  EXPECT_LT(fell - tip, 3.0);
}

}  // namespace
}  // namespace railquake
