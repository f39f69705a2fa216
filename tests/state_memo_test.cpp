// The contacts' memo of their last state query (system/state_memo.h): the memo matches a
// state only bit for bit; and it is invisible, that is a contact asked for its state before
// and after each of its non-const calls answers as a twin that was never asked before,
// across deck pieces, kept push sides and the derailment switch.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <vector>

#include "railquake/contact/post_derailment.h"
#include "railquake/contact/wheel_rail_contact.h"
#include "railquake/system/state_memo.h"
#include "deck_fixture.h"

namespace railquake {
namespace {

LocalState local(const std::vector<double>& x, int n, double t) {
  LocalState s;
  s.t = t;
  s.q = std::span<const double>(x.data(), static_cast<std::size_t>(n));
  s.v = std::span<const double>(x.data() + n, static_cast<std::size_t>(n));
  return s;
}

TEST(StateMemo, MatchesOnlyTheSameStateBitForBit) {
  LocalStateMemo<double, 4> memo;
  std::vector<double> x{0.1, -0.2, 0.3, 0.0, 1.0, 2.0, -3.0, 4.0};
  EXPECT_EQ(memo.find(local(x, 4, 0.5)), nullptr);  // empty
  memo.store(local(x, 4, 0.5), 42.0);
  ASSERT_NE(memo.find(local(x, 4, 0.5)), nullptr);
  EXPECT_EQ(*memo.find(local(x, 4, 0.5)), 42.0);
  const std::vector<double> copy = x;  // another vector with the same values matches
  EXPECT_NE(memo.find(local(copy, 4, 0.5)), nullptr);
  // One ulp in t or in any entry of q or v: no match.
  EXPECT_EQ(memo.find(local(x, 4, std::nextafter(0.5, 1.0))), nullptr);
  for (std::size_t i = 0; i < x.size(); ++i) {
    std::vector<double> y = x;
    y[i] = std::nextafter(y[i], 10.0);
    EXPECT_EQ(memo.find(local(y, 4, 0.5)), nullptr) << "entry " << i;
  }
  // -0 is not +0 (a law may tell them apart: signs, atan2).
  std::vector<double> negative_zero = x;
  negative_zero[3] = -0.0;
  EXPECT_EQ(memo.find(local(negative_zero, 4, 0.5)), nullptr);
  // Another number of DOFs: no match (the first three entries agree).
  EXPECT_EQ(memo.find(local(x, 3, 0.5)), nullptr);
  memo.clear();
  EXPECT_EQ(memo.find(local(x, 4, 0.5)), nullptr);
  // Internals, or more DOFs than it holds: nothing is stored, the next query evaluates.
  memo.store(local(x, 4, 0.5), 1.0);
  LocalState with_z = local(x, 4, 0.5);
  with_z.z = std::span<const double>(x.data(), 1);
  EXPECT_EQ(memo.find(with_z), nullptr);
  memo.store(with_z, 2.0);
  EXPECT_FALSE(memo.holds());
  const std::vector<double> wide(10, 0.0);
  memo.store(local(wide, 5, 0.5), 3.0);
  EXPECT_FALSE(memo.holds());
}

// Every field that a state reports, compared bit for bit (field by field: a struct's padding
// bytes are not part of its value).
bool same_double(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

bool same_bits(const PostDerailmentState& a, const PostDerailmentState& b) {
  bool ok = a.on_surface == b.on_surface && a.on_rail == b.on_rail && a.on_guide == b.on_guide &&
            a.past_guide == b.past_guide && a.push_sides == b.push_sides;
  for (auto f : {&PostDerailmentState::x, &PostDerailmentState::eta, &PostDerailmentState::rise,
                 &PostDerailmentState::surface_force, &PostDerailmentState::rail_force,
                 &PostDerailmentState::guide_force, &PostDerailmentState::surface_penetration,
                 &PostDerailmentState::rail_penetration, &PostDerailmentState::guide_penetration,
                 &PostDerailmentState::lateral_force, &PostDerailmentState::vertical_force,
                 &PostDerailmentState::lateral_force_outward})
    ok = ok && same_double(a.*f, b.*f);
  return ok;
}

bool same_bits(const WheelRailState& a, const WheelRailState& b) {
  bool ok = a.in_contact == b.in_contact && a.flange_contact == b.flange_contact;
  for (auto f : {&WheelRailState::x, &WheelRailState::lateral_displacement, &WheelRailState::eta,
                 &WheelRailState::rise, &WheelRailState::normal_force, &WheelRailState::vertical_force,
                 &WheelRailState::lateral_force, &WheelRailState::lateral_force_outward,
                 &WheelRailState::creep_longitudinal, &WheelRailState::creep_lateral,
                 &WheelRailState::flange_force, &WheelRailState::flange_normal_force,
                 &WheelRailState::flange_penetration, &WheelRailState::tip_on_crown_share,
                 &WheelRailState::saturation, &WheelRailState::normal_compression,
                 &WheelRailState::flange_overlap})
    ok = ok && same_double(a.*f, b.*f);
  return ok;
}

// A two-row line on the deck: RF0 [0, 24], AG1 [24, 32], RF1 [32, 56].
using testing::DeckFixture;

// A dropped wheel driven against its rail's field face and back while it runs from the
// rail-fastened row over the transition onto the girder (x = 20 -> 30.4 m at 20 m/s): the
// pushes keep their sides (push_sides changes at accept_step) and the deck piece changes.
// `asked` answers state() before and after each accept_step at the same state; `twin` gets
// the same accept_steps and answers only after them. Both must agree to the bit, and the
// sequence must include a step where the query before accept_step differs from the one after
// (else a memo kept across accept_step could not be caught): the first touch of the rail,
// where the push's side is first kept. A step onto a piece with another number of DOFs is
// not asked again (the old state no longer fits).
TEST(StateMemo, APostDerailmentContactAnswersAsATwinNeverAsked) {
  DeckFixture f;
  PostDerailmentParameters p{};
  p.max_penetration = 0.2;  // the depths here are beyond the default guard; the state still reports
  const PostDerailmentGeometry g = PostDerailmentGeometry::from(p);
  const double rise = g.surface_h + 0.010 - g.h_tip;  // 10 mm above the surface
  const WheelPath path{20.0, 20.0, 1};
  const auto rails = std::make_shared<PrescribedRails>(PrescribedRailsSpec{});
  PostDerailmentContact asked(WheelsetDofs{0, 1, 2, 3}, 1, path, p, rails, f.deck.get());
  PostDerailmentContact twin(WheelsetDofs{0, 1, 2, 3}, 1, path, p, rails, f.deck.get());
  int changed_by_accept = 0, pieces = 0;
  int last_piece = asked.deck_piece();
  for (int i = 0; i <= 60; ++i) {
    const double t = 0.0087 * i;
    // Depth of the back face into the rail's field face: in to 48 mm and out again.
    const double d = 0.048 * std::sin(3.14159 * i / 30.0);
    const int n = asked.num_dofs();
    ASSERT_EQ(twin.num_dofs(), n);
    std::vector<double> x(static_cast<std::size_t>(2 * n), 0.0);
    x[0] = 0.0975 - d;
    x[1] = rise;
    x[static_cast<std::size_t>(n + 1)] = -0.05;  // sinking at 5 cm/s: the dampers act
    for (int k = 4; k < n; ++k) x[static_cast<std::size_t>(k)] = 2e-5 * (k - 3);  // the deck's DOFs
    const LocalState s = local(x, n, t);
    const PostDerailmentState before = asked.state(s);
    asked.accept_step(s);
    twin.accept_step(s);
    if (asked.deck_piece() != last_piece) ++pieces;
    last_piece = asked.deck_piece();
    if (asked.num_dofs() != n) continue;  // another piece size: the old s no longer fits
    const PostDerailmentState after = asked.state(s);
    EXPECT_TRUE(same_bits(after, twin.state(s))) << "step " << i;
    EXPECT_TRUE(same_bits(asked.state(s), after)) << "step " << i;  // a hit gives the same
    if (!same_bits(before, after)) ++changed_by_accept;
  }
  EXPECT_GE(pieces, 1);             // the wheel crossed onto another deck piece
  EXPECT_GE(changed_by_accept, 1);  // the test has teeth: an accept_step changed the answer (first touch)
  // set_active and reset_to_time clear it too.
  std::vector<double> x(static_cast<std::size_t>(2 * asked.num_dofs()), 0.0);
  x[0] = 0.0975 - 0.030;
  x[1] = rise;
  const LocalState s = local(x, asked.num_dofs(), 0.52);
  (void)asked.state(s);
  asked.reset_to_time(0.52);
  twin.reset_to_time(0.52);
  EXPECT_TRUE(same_bits(asked.state(s), twin.state(s)));
  asked.set_active(false);
  twin.set_active(false);
  EXPECT_TRUE(same_bits(asked.state(s), twin.state(s)));
}

// The running contact on the deck, over the same run, with the derailment switch on: the
// wheel climbs over the flange on the way (the switch fires at an accept_step) and the deck
// piece changes.
TEST(StateMemo, AWheelRailContactAnswersAsATwinNeverAsked) {
  DeckFixture f;
  const WheelRailParameters p{};
  const WheelPath path{20.0, 20.0, 1};
  const auto rails = std::make_shared<PrescribedRails>(PrescribedRailsSpec{});
  WheelRailContact asked(WheelsetDofs{0, 1, 2, 3}, 1, path, p, rails, f.deck.get());
  WheelRailContact twin(WheelsetDofs{0, 1, 2, 3}, 1, path, p, rails, f.deck.get());
  WheelRailContact::DerailSwitch sw;
  sw.enabled = true;
  for (WheelRailContact* c : {&asked, &twin}) c->set_derail_switch(sw);
  int changed_by_accept = 0, pieces = 0;
  for (int i = 0; i <= 60; ++i) {
    const double t = 0.0087 * i;
    const int n = asked.num_dofs();
    ASSERT_EQ(twin.num_dofs(), n);
    std::vector<double> x(static_cast<std::size_t>(2 * n), 0.0);
    x[0] = 0.0005 * i;  // outwards, 30 mm at the end
    x[1] = 0.0006 * i;  // rising, 36 mm at the end: over the flange's height
    x[static_cast<std::size_t>(n)] = 0.02;  // y' (creep)
    for (int k = 4; k < n; ++k) x[static_cast<std::size_t>(k)] = 2e-5 * (k - 3);
    const LocalState s = local(x, n, t);
    const WheelRailState before = asked.state(s);
    const auto dofs_before = asked.dofs();
    asked.accept_step(s);
    twin.accept_step(s);
    if (asked.dofs() != dofs_before) ++pieces;
    if (asked.num_dofs() != n) continue;  // another piece size: the old s no longer fits
    const WheelRailState after = asked.state(s);
    EXPECT_TRUE(same_bits(after, twin.state(s))) << "step " << i;
    if (!same_bits(before, after)) ++changed_by_accept;
  }
  EXPECT_GE(pieces, 1);
  EXPECT_TRUE(asked.derailed());
  EXPECT_TRUE(twin.derailed());
  EXPECT_GE(changed_by_accept, 1);
}

}  // namespace
}  // namespace railquake
