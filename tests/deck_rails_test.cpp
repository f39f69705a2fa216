// Rails that follow the deck (track/deck_rails.h) and the wheel/rail contact on them: the
// rail line equals the deck away from joints, is C1 across them, its slope is the derivative
// of its displacement; the contact's Jacobian with the structure columns against finite
// differences, action = -reaction, and the piece change on accepted steps.
#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <memory>
#include <random>

#include "railquake/contact/wheel_rail_contact.h"
#include "railquake/structure/viaduct.h"
#include "railquake/system/jacobian_check.h"
#include "railquake/system/system.h"
#include "railquake/track/deck_rails.h"
#include "structure_support.h"

namespace railquake {
namespace {

// Blocks 24 m with girders 8 m between them (x: RF0 0-24, AG1 24-32, RF1 32-56, ...), and
// without girders (direct block-to-block joints: the deck jumps there).
struct Deck {
  System sys;
  std::unique_ptr<Viaduct> viaduct;
  std::unique_ptr<DeckRails> rails;
  std::vector<double> q;
  Deck(bool girders, double transition = 3.4, int blocks = 4) {
    viaduct = std::make_unique<Viaduct>(sys, testing::uniform_line(blocks, girders), ViaductOptions{}, nullptr);
    DeckRailOptions o;
    o.transition_length = transition;
    rails = std::make_unique<DeckRails>(*viaduct, o);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    q.resize(static_cast<std::size_t>(sys.num_dofs()));
    for (DofId d = 0; d < sys.num_dofs(); ++d)  // lateral ~ 0.1 m, yaw ~ 5 mrad
      q[static_cast<std::size_t>(d)] = sys.dof_name(d).find("yaw") != std::string::npos ? 5e-3 * u(rng) : 0.1 * u(rng);
  }
};

TEST(DeckRails, AwayFromJointsTheRailIsTheDeck) {
  // Outside the transitions the piece is the row's own deck line: the same DeckPoint
  // coefficients, so equal to round-off (1e-15 m on 0.1 m displacements).
  for (bool girders : {true, false}) {
    Deck d(girders);
    const Line& line = d.viaduct->line();
    for (const StructureBlock& b : line.blocks)
      for (double f : {0.25, 0.5, 0.75}) {
        const double x = b.x_start + f * b.length;
        EXPECT_NEAR(d.rails->displacement(d.q, x), d.viaduct->deck_lateral(d.q, x), 1e-15) << b.id << " " << f;
      }
  }
}

TEST(DeckRails, ContinuousWithContinuousSlopeAcrossJoints) {
  // At each transition end the blend weight is 0 or 1 and its derivative 0: values and
  // slopes from either side agree (values to the slope times the 2e-9 m between the two
  // points; slopes to 1e-9, the curvature times that distance being far smaller). Inside, the slope is the derivative
  // of the displacement: central differences with h = 1e-4 m have an O(h^2 u''') error,
  // u''' ~ 12 jump / l^3 ~ 0.03 1/m^2 for 0.1 m jumps: 1e-8 absolute is ample.
  for (bool girders : {true, false}) {
    Deck d(girders);
    const Line& line = d.viaduct->line();
    const double l = d.rails->options().transition_length;
    for (std::size_t j = 1; j < line.blocks.size(); ++j) {
      const double xj = line.blocks[j].x_start;
      for (double end : {xj - 0.5 * l, xj + 0.5 * l}) {
        const double a = d.rails->displacement(d.q, end - 1e-9), b = d.rails->displacement(d.q, end + 1e-9);
        // 2e-9 m apart on slopes below 0.05 (girder 0.2 m / 8 m + yaw): 1e-10 + round-off.
        EXPECT_NEAR(a, b, 2e-9 * 0.05 + 1e-12);
        EXPECT_NEAR(d.rails->slope(d.q, end - 1e-9), d.rails->slope(d.q, end + 1e-9), 1e-9);
      }
      for (double f = -0.45; f <= 0.45; f += 0.15) {
        const double x = xj + f * l, h = 1e-4;
        const double fd = (d.rails->displacement(d.q, x + h) - d.rails->displacement(d.q, x - h)) / (2 * h);
        EXPECT_NEAR(d.rails->slope(d.q, x), fd, 1e-8) << "joint " << j << " f " << f;
      }
    }
  }
}

TEST(DeckRails, NoTransitionIsTheDeckEverywhere) {
  Deck d(false, 0.0);
  for (double x = 0.5; x < d.viaduct->line().x_end(); x += 1.7)
    EXPECT_NEAR(d.rails->displacement(d.q, x), d.viaduct->deck_lateral(d.q, x), 1e-15);
}

TEST(DeckRails, FollowerKeepsThePieceThatPieceAtGives) {
  // DeckFollower::update skips the lookup while x stays in the piece's [x_lo, x_hi): along
  // the line forwards and backwards, in 1 cm steps and in steps that land on every joint and
  // transition end exactly, the follower's piece is always piece_at(x)'s (id and DOFs).
  for (bool girders : {true, false})
    for (double l : {3.4, 0.0}) {
      Deck d(girders, l, 5);
      const Line& line = d.viaduct->line();
      std::vector<double> xs;
      for (double x = line.x_start(); x < line.x_end(); x += 0.01) xs.push_back(x);
      for (std::size_t j = 1; j < line.blocks.size(); ++j)
        for (double e : {0.0, -0.5 * l, 0.5 * l}) xs.push_back(line.blocks[j].x_start + e);
      std::sort(xs.begin(), xs.end());
      for (int pass = 0; pass < 2; ++pass) {
        DeckFollower f(d.rails.get(), xs.front());
        for (double x : xs) {
          f.update(x);
          const DeckRails::Piece p = d.rails->piece_at(x);
          ASSERT_EQ(f.piece().id, p.id) << "x = " << x << " girders " << girders << " l " << l;
          ASSERT_TRUE(std::equal(p.dofs.begin(), p.dofs.begin() + p.count, f.piece().dofs.begin())) << "x = " << x;
          ASSERT_LE(p.x_lo, x);
          ASSERT_TRUE(x < p.x_hi || x == line.x_end()) << "x = " << x;
        }
        std::reverse(xs.begin(), xs.end());
      }
    }
}

TEST(DeckRails, TheFollowersPiecesAheadAreThePiecesItWillReach) {
  // DeckFollower::ahead (what a wheel anticipates for the pattern, Component::
  // anticipated_dofs): the DOFs of the next pieces in the direction of travel are those of
  // the pieces update() reaches next, walking in 1 cm steps, in both directions; at the end
  // of the line it returns what is left.
  for (double l : {3.4, 0.0}) {
    Deck d(true, l, 5);
    const Line& line = d.viaduct->line();
    for (int heading : {1, -1}) {
      const double x0 = heading > 0 ? line.x_start() + 0.005 : line.x_end() - 0.005;
      DeckFollower f(d.rails.get(), x0);
      std::vector<DofId> ahead;
      f.ahead(3, heading, ahead);
      std::vector<DofId> reached;
      int pieces = 0;
      DeckFollower walker(d.rails.get(), x0);
      for (double x = x0; pieces < 3 && x > line.x_start() && x < line.x_end(); x += 0.01 * heading) {
        const int before = walker.piece().id;
        walker.update(x);
        if (walker.piece().id != before) {
          reached.insert(reached.end(), walker.piece().dofs.begin(), walker.piece().dofs.begin() + walker.piece().count);
          ++pieces;
        }
      }
      EXPECT_EQ(pieces, 3) << "heading " << heading << " l " << l;
      EXPECT_EQ(ahead, reached) << "heading " << heading << " l " << l;
      // From the last piece of the line, nothing lies ahead.
      DeckFollower last(d.rails.get(), heading > 0 ? line.x_end() - 1e-9 : line.x_start());
      std::vector<DofId> none;
      last.ahead(2, heading, none);
      EXPECT_TRUE(none.empty()) << "heading " << heading << " l " << l;
    }
  }
}

TEST(DeckRails, RejectsATransitionLongerThanARow) {
  System sys;
  Viaduct v(sys, testing::uniform_line(3, true), ViaductOptions{}, nullptr);
  DeckRailOptions o;
  o.transition_length = 8.0;  // the girders are 8 m
  EXPECT_THROW(DeckRails(v, o), std::invalid_argument);
  o.transition_length = -1.0;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("transition_length"), std::string::npos);
}

// ---- The contact on deck rails ----------------------------------------------------------

const WheelRailParameters kParams{};
const double kStatic = kParams.hertz_G * std::pow(56.4e3, 2.0 / 3.0);

LocalState local(const Eigen::VectorXd& x, int n, double t) {
  LocalState s;
  s.t = t;
  s.q = std::span<const double>(x.data(), n);
  s.v = std::span<const double>(x.data() + n, n);
  return s;
}

struct DeckContact {
  Deck deck{true};
  WheelsetDofs w;
  DeckContact() {
    w = WheelsetDofs{deck.sys.add_dof("ws.y"), deck.sys.add_dof("ws.z"), deck.sys.add_dof("ws.roll"),
                     deck.sys.add_dof("ws.yaw")};
  }
  // Local state: the wheelset at (y, z), the deck DOFs from q and rates 0.02 m/s, 1e-3 rad/s.
  Eigen::VectorXd state(const WheelRailContact& c, double y_rel, double z) const {
    const int n = c.num_dofs();
    Eigen::VectorXd x = Eigen::VectorXd::Zero(2 * n);
    double yR = 0.0;
    // The rail's lateral position at the wheel, vehicle frame, from a probe.
    for (int k = 4; k < n; ++k) {
      const DofId d = c.dofs()[static_cast<std::size_t>(k)];
      x[k] = deck.q[static_cast<std::size_t>(d)];
      x[n + k] = deck.sys.dof_name(d).find("yaw") != std::string::npos ? 1e-3 : 0.02;
    }
    const WheelRailState p = c.state(local(x, n, 0.0));
    yR = -p.lateral_displacement;
    x[0] = yR + y_rel;
    x[1] = z;
    x[2] = 1e-4;
    x[3] = 2e-4;
    x[n] = 0.01;
    x[n + 1] = 0.003;
    return x;
  }
};

TEST(DeckRailsContact, JacobianWithStructureColumnsMatchesFiniteDifferences) {
  // As the beam-rail contact's test: AD against central differences, 1e-6 row-scaled. x0 in
  // a row piece (10 m) and in a transition (23.5 m, 0.5 m before the girder's start).
  JacobianCheckOptions o;
  o.tolerance = 1e-6;
  for (double x0 : {10.0, 23.5})
    for (int heading : {1, -1})
      for (int side : {1, -1}) {
        DeckContact f;
        const WheelRailContact c(f.w, side, WheelPath{x0, 75.0, heading}, kParams,
                                 std::make_shared<PrescribedRails>(PrescribedRailsSpec{}), f.deck.rails.get());
        ASSERT_GT(c.num_dofs(), 4);
        SCOPED_TRACE("x0 " + std::to_string(x0) + " side " + std::to_string(side) + " heading " + std::to_string(heading));
        const Eigen::VectorXd xp = Eigen::VectorXd::Zero(2 * c.num_dofs());
        for (double y : {0.001, side * 0.008}) {
          const Eigen::VectorXd x = f.state(c, y, -kStatic - side * kParams.contact_half_distance * 1e-4);
          const WheelRailState st = c.state(local(x, c.num_dofs(), 0.0));
          ASSERT_TRUE(st.in_contact);
          EXPECT_EQ(st.flange_contact, y != 0.001);
          const auto r = check_component_jacobian(c, 0.0, x, xp, 100.0, o);
          EXPECT_TRUE(r.ok) << r.report();
        }
      }
}

TEST(DeckRailsContact, ActionEqualsMinusReaction) {
  // A rigid lateral translation of the deck (every lateral DOF by delta, yaws 0) moves the
  // rail by delta: the shape coefficients of the lateral DOFs sum to 1 (two rows' lines,
  // blended). The rows weighted so give the force on the track: -heading times the wheel's
  // lateral residual. Round-off: 1e-12 of the force.
  for (double x0 : {10.0, 23.5, 31.0})
    for (int heading : {1, -1})
      for (int side : {1, -1}) {
        DeckContact f;
        const WheelRailContact c(f.w, side, WheelPath{x0, 75.0, heading}, kParams,
                                 std::make_shared<PrescribedRails>(PrescribedRailsSpec{}), f.deck.rails.get());
        const Eigen::VectorXd x = f.state(c, side * 0.008, -kStatic);
        Eigen::VectorXd r = Eigen::VectorXd::Zero(c.num_rows());
        ASSERT_EQ(c.residual(local(x, c.num_dofs(), 0.0), r), EvalStatus::ok);
        double lat = 0.0;
        for (int k = 4; k < c.num_dofs(); ++k)
          if (f.deck.sys.dof_name(c.dofs()[static_cast<std::size_t>(k)]).find("yaw") == std::string::npos) lat += r[k];
        EXPECT_NEAR(lat, -heading * r[0], 1e-12 * std::abs(r[0]) + 1e-9);
        EXPECT_GT(std::abs(r[0]), 1e3);
      }
}

TEST(DeckRailsContact, AcceptStepChangesThePieceAcrossAJoint) {
  // From 20 m at 75 m/s: the row RF0 until 22.3 m, the transition at 24 m, then the girder
  // AG1 from 25.7 m (with its four DOFs: RF0's and RF1's lateral and yaw).
  DeckContact f;
  WheelRailContact c(f.w, 1, WheelPath{20.0, 75.0, 1}, kParams,
                     std::make_shared<PrescribedRails>(PrescribedRailsSpec{}), f.deck.rails.get());
  EXPECT_EQ(c.num_dofs(), 4 + 2);
  const std::uint64_t v0 = c.coupling_version();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(2 * 12);
  c.reset_to_time(3.0 / 75.0);  // x = 23 m: in the transition
  EXPECT_EQ(c.num_dofs(), 4 + 4);
  EXPECT_GT(c.coupling_version(), v0);
  c.reset_to_time(7.0 / 75.0);  // x = 27 m: on the girder
  EXPECT_EQ(c.num_dofs(), 4 + 4);
  c.reset_to_time(20.0 / 75.0);  // x = 40 m: on RF1
  EXPECT_EQ(c.num_dofs(), 4 + 2);
  (void)x;
}

}  // namespace
}  // namespace railquake
