// The track of model.md section 4 (src/track/rail_track.cpp): fastener Jacobians against
// finite differences; the rail on discrete fasteners against the closed forms of a beam on a
// continuous (Winkler) elastic foundation, under a point load and over a step of the deck
// between two blocks; IDA with an oscillating deck well below the track's own resonance;
// options refused by name; the Winkler option (WinklerFoundation per element): its Jacobian,
// total support stiffness, and the point-load and kink closed forms with their FE errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <numbers>
#include <stdexcept>
#include <tuple>

#include "options_support.h"
#include "railquake/elements/external_force.h"
#include "railquake/elements/point_mass.h"
#include "railquake/elements/spring_damper.h"
#include "railquake/integrators/ida.h"
#include "railquake/integrators/static_equilibrium.h"
#include "railquake/system/jacobian_check.h"
#include "railquake/track/rail_track.h"
#include "test_support.h"

namespace railquake {
namespace {

using testing::random_vector;

constexpr TrackDirection kLat = TrackDirection::lateral, kVert = TrackDirection::vertical;

// ---------------------------------------------------------------------------------------
// 1. Fastener

TEST(Fastener, JacobianMatchesFiniteDifferences) {
  // Several deck terms, negative coefficients, a repeated DOF (summed) and the rail DOF in
  // the middle of the numbering. Central differences with relative step 1e-6 on a linear
  // law: truncation error zero, round-off ~ eps |F| / h ~ 1e-10 relative; the checker's
  // default 1e-6 on the row-scaled error leaves margin and catches a wrong entry at O(1).
  const DeckPoint deck{{{0, 1.0}, {1, -2.5}, {3, 0.75}, {4, -0.3}, {1, 0.5}}};
  const Fastener f(2, deck, 3.0e7, 1.0e4);
  ASSERT_EQ(f.num_dofs(), 5);  // rail + 4 distinct deck DOFs
  EXPECT_EQ(f.dofs().front(), 2);
  for (unsigned seed : {1u, 2u, 3u}) {
    const auto r = check_component_jacobian(f, 0.1, random_vector(10, 1e-3, seed),
                                            random_vector(10, 1e-2, seed + 10), 300.0);
    EXPECT_TRUE(r.ok) << r.report();
  }
  // Spring only / damper only: the structure drops the zero columns, and the check (which
  // zeroes entries outside the structure) still passes.
  const Fastener spring(2, deck, 3.0e7, 0.0), damper(2, deck, 0.0, 1.0e4);
  EXPECT_EQ(spring.jacobian_structure().size(), 25u);
  EXPECT_EQ(damper.jacobian_structure().size(), 25u);
  EXPECT_TRUE(check_component_jacobian(spring, 0.0, random_vector(10, 1e-3, 4),
                                       random_vector(10, 1e-2, 5), 300.0).ok);
  EXPECT_TRUE(check_component_jacobian(damper, 0.0, random_vector(10, 1e-3, 6),
                                       random_vector(10, 1e-2, 7), 300.0).ok);
  // To the fixed ground (empty DeckPoint): a one-DOF spring-damper.
  const Fastener ground(0, DeckPoint{}, 3.0e7, 1.0e4);
  EXPECT_EQ(ground.num_dofs(), 1);
  EXPECT_TRUE(check_component_jacobian(ground, 0.0, random_vector(2, 1e-3, 8),
                                       random_vector(2, 1e-2, 9), 300.0).ok);
}

TEST(Fastener, ResidualIsPlusFOnTheRailAndMinusCjFOnTheDeck) {
  // rail DOF 0, deck u = 2 q1 - 0.5 q2.
  const double k = 3.0e7, c = 1.0e4;
  const Fastener f(0, DeckPoint{{{1, 2.0}, {2, -0.5}}}, k, c);
  const std::vector<double> q{1e-3, 2e-4, -4e-4}, v{0.01, -0.02, 0.03}, zero(3, 0.0);
  LocalState s;
  s.q = q;
  s.v = v;
  s.qp = v;
  s.vp = zero;
  Eigen::VectorXd r(3);
  ASSERT_EQ(f.residual(s, r), EvalStatus::ok);
  const double F = k * (q[0] - (2.0 * q[1] - 0.5 * q[2])) + c * (v[0] - (2.0 * v[1] - 0.5 * v[2]));
  // A few products of O(1e4 N) terms: round-off 1e-16 relative; bound 1e-12 relative.
  EXPECT_NEAR(r[0], F, 1e-12 * std::abs(F));
  EXPECT_NEAR(r[1], -2.0 * F, 1e-12 * std::abs(F));
  EXPECT_NEAR(r[2], 0.5 * F, 1e-12 * std::abs(F));
}

TEST(Fastener, RefusesBadArguments) {
  EXPECT_THROW(Fastener(1, DeckPoint{{{0, 1.0}, {1, 0.5}}}, 3e7, 1e4), std::invalid_argument);
  EXPECT_THROW(Fastener(1, DeckPoint{{{-1, 1.0}}}, 3e7, 1e4), std::invalid_argument);
  EXPECT_THROW(Fastener(-1, DeckPoint{}, 3e7, 1e4), std::invalid_argument);
  EXPECT_THROW(Fastener(0, DeckPoint{}, -1.0, 1e4), std::invalid_argument);
  EXPECT_THROW(Fastener(0, DeckPoint{}, 3e7, -1.0), std::invalid_argument);
  EXPECT_THROW(Fastener(0, DeckPoint{{{1, NAN}}}, 3e7, 1e4), std::invalid_argument);
  // Terms that cancel are dropped: only the rail and DOF 3 remain.
  const Fastener f(0, DeckPoint{{{1, 1.0}, {3, 2.0}, {1, -1.0}}}, 3e7, 1e4);
  EXPECT_EQ(f.dofs(), (std::vector<DofId>{0, 3}));
}

TEST(RailTrack, AssembledJacobianMatchesFiniteDifferences) {
  // The whole assembled track on a two-DOF deck (y + (x - 0.6) psi laterally, z
  // vertically): fasteners, beam elements and the CSC pattern built from the fasteners'
  // structure. Linear: same reasoning and tolerance (1e-6) as above.
  System s;
  const DofId y = s.add_dof("deck.y"), psi = s.add_dof("deck.psi"), z = s.add_dof("deck.z");
  RailTrackOptions o;
  o.x_start = 0.0;
  o.x_end = 1.25;
  RailTrack track(s, "track", o, [&](double x, int, TrackDirection d) {
    return d == kLat ? DeckPoint{{{y, 1.0}, {psi, x - 0.6}}} : DeckPoint{{{z, 1.0}}};
  });
  Assembler a(s);
  const int n = static_cast<int>(a.size());
  const auto r = check_system_jacobian(a, 0.0, random_vector(n, 1e-3, 21),
                                       random_vector(n, 1e-2, 22), 400.0);
  EXPECT_TRUE(r.ok) << r.report();
}

TEST(RailTrack, BuildsFourLinesAndOneFastenerPerNodeAndDirection) {
  System s;
  RailTrackOptions o;
  o.x_start = 2.0;
  o.x_end = 2.0 + 8 * 0.625;
  std::vector<std::tuple<double, int, TrackDirection>> calls;
  RailTrack track(s, "t", o, [&](double x, int rail, TrackDirection d) {
    calls.emplace_back(x, rail, d);
    return DeckPoint{};
  });
  EXPECT_EQ(track.num_nodes(), 9);
  EXPECT_EQ(track.node_x(4), 2.0 + 4 * 0.625);
  EXPECT_EQ(s.num_dofs(), 4 * 9 * 2);
  ASSERT_EQ(calls.size(), 4u * 9u);
  int fasteners = 0, beams = 0;
  for (const auto& c : s.components()) {
    fasteners += c->type_name() == "fastener";
    beams += c->type_name() == "beam_element";
  }
  EXPECT_EQ(fasteners, 36);
  EXPECT_EQ(beams, 32);
  EXPECT_TRUE(s.find_dof("t.L.y.w0").has_value());
  EXPECT_TRUE(s.find_dof("t.R.z.r8").has_value());
  EXPECT_EQ(track.line(1, kVert).deflection_dof(3), *s.find_dof("t.R.z.w3"));
  EXPECT_EQ(s.components().back()->name(), "t.R.z.f8");
  for (int rail : {0, 1})
    for (TrackDirection d : {kLat, kVert}) {
      const int n = static_cast<int>(std::count_if(calls.begin(), calls.end(), [&](const auto& c) {
        return std::get<1>(c) == rail && std::get<2>(c) == d;
      }));
      EXPECT_EQ(n, 9);
    }
  EXPECT_EQ(std::get<0>(calls[5]), track.node_x(5));
  EXPECT_THROW(track.line(2, kLat), std::out_of_range);
  EXPECT_THROW(track.node_x(9), std::out_of_range);
  const std::vector<double> q(static_cast<std::size_t>(s.num_dofs()), 0.0);
  EXPECT_THROW(track.displacement(q, 0, kLat, 1.0), std::out_of_range);
  EXPECT_THROW(track.displacement(q, 0, kLat, 7.1), std::out_of_range);
  EXPECT_EQ(track.displacement(q, 0, kLat, o.x_end + 1e-12), 0.0);  // at the end, within 1e-9
}

// ---------------------------------------------------------------------------------------
// Beam on an elastic foundation: helpers

struct Foundation {
  double EI, k, beta;  // k = fastener stiffness / spacing (smeared)
};

Foundation foundation(const RailTrackOptions& o, TrackDirection d) {
  const bool lat = d == kLat;
  Foundation f;
  f.EI = o.young_modulus * (lat ? o.inertia_lateral : o.inertia_vertical);
  f.k = (lat ? o.fastener_lateral_stiffness : o.fastener_vertical_stiffness) / o.fastener_spacing;
  f.beta = std::pow(f.k / (4.0 * f.EI), 0.25);
  return f;
}

StaticOptions static_options() {
  StaticOptions so;
  // Internal forces up to ~1e5 N: round-off ~1e-11 N. 1e-6 N against fastener stiffnesses
  // of 1e7 N/m is a displacement error < 1e-13 m, 1e-10 of the millimetre deflections.
  so.function_tolerance = 1e-6;
  return so;
}

// ---------------------------------------------------------------------------------------
// 2. Point load on a long rail, fasteners to the fixed ground

struct PointLoadErrors {
  double at_load = 0.0, at_one_over_beta = 0.0;  // / peak closed-form deflection
  double max_error = 0.0;  // the largest: at the load, the nodes, 1/beta and 2/beta
  double other_rail_max = 0.0;  // m
  double beta_spacing = 0.0;
  double max_node_error = 0.0;  // over the loaded rail's nodes only
  double w0 = 0.0;           // peak closed-form deflection
  std::vector<double> w;     // the loaded rail's nodal deflections
};

// Load P on the left rail at x_load = 0 (a fastener) or x_load = spacing / 2 (midway);
// the track spans +-50 m around it (beta * 50 m > 60: the free ends are invisible).
PointLoadErrors point_load(TrackDirection d, double spacing, bool midway,
                           RailSupport support = RailSupport::discrete) {
  RailTrackOptions o;
  o.support = support;
  o.fastener_spacing = spacing;
  o.fastener_lateral_stiffness *= spacing / 0.625;  // same smeared k at every spacing
  o.fastener_vertical_stiffness *= spacing / 0.625;
  const int half = static_cast<int>(std::lround(50.0 / spacing));
  o.x_start = -half * spacing;
  o.x_end = half * spacing;
  System s;
  RailTrack track(s, "track", o, [](double, int, TrackDirection) { return DeckPoint{}; });
  const BeamLine& line = track.line(0, d);
  const double P = 5.0e4;  // N
  const double L = spacing, x_load = midway ? 0.5 * L : 0.0;
  if (midway) {  // consistent nodal loads of a point load at xi = 1/2: P N(1/2)
    const Eigen::Vector4d N = BeamElement::shape(0.5, L);
    const auto dofs = line.element_dofs(half);
    for (int i = 0; i < 4; ++i) s.add<ExternalForce>(dofs[i], make_constant(P * N[i]));
  } else {
    s.add<ExternalForce>(line.deflection_dof(half), make_constant(P));
  }
  Assembler a(s);
  testing::State st(a);
  const RunSummary sum = solve_static_equilibrium(a, static_options(), st.y, st.yp);
  EXPECT_EQ(sum.reason, TerminationReason::completed) << sum.report();

  const Foundation f = foundation(o, d);
  const double w0 = P * f.beta / (2.0 * f.k);
  auto closed = [&](double x) {
    const double bx = f.beta * std::abs(x - x_load);
    return w0 * std::exp(-bx) * (std::cos(bx) + std::sin(bx));
  };
  PointLoadErrors e;
  e.beta_spacing = f.beta * spacing;
  e.w0 = w0;
  for (int i = 0; i < track.num_nodes(); ++i) {
    const double x = track.node_x(i), w = st.y[a.q_index(line.deflection_dof(i))];
    e.w.push_back(w);
    e.max_error = std::max(e.max_error, std::abs(w - closed(x)) / w0);
    e.max_node_error = e.max_error;
    e.other_rail_max = std::max(e.other_rail_max,
                                std::abs(st.y[a.q_index(track.line(1, d).deflection_dof(i))]));
  }
  // At the load. Midway the nodal values are exact (Hermite elements are exact for an
  // Euler-Bernoulli beam under nodal and consistent loads) and inside the loaded element the
  // exact deflection is the Hermite interpolant plus the clamped-clamped particular solution
  // P L^3 / (192 EI) at midspan.
  double w_load = track.displacement(st.y, 0, d, x_load);
  if (midway) w_load += P * L * L * L / (192.0 * f.EI);
  e.at_load = std::abs(w_load - w0) / w0;
  // Off the loaded element the Hermite interpolant is exact too (the unloaded beam's
  // deflection is cubic between fasteners).
  const double x1 = x_load + 1.0 / f.beta, x2 = x_load - 2.0 / f.beta;
  e.at_one_over_beta = std::abs(track.displacement(st.y, 0, d, x1) - closed(x1)) / w0;
  e.max_error = std::max({e.max_error, e.at_load, e.at_one_over_beta,
                          std::abs(track.displacement(st.y, 0, d, x2) - closed(x2)) / w0});
  return e;
}

TEST(RailTrack, PointLoadMatchesBeamOnElasticFoundation) {
  // Closed form (Hetenyi): w(x) = P beta / (2 k) e^{-beta|x|} (cos beta|x| + sin beta|x|),
  // beta = (k / 4 EI)^(1/4), k = fastener stiffness / spacing. The FE solution is the exact
  // one of the rail on discrete fasteners, so the difference is the discreteness alone. It
  // scales as (beta s)^4 at the load: measured (errors / peak deflection), at a fastener and
  // midway between two, at s = 0.625 m and 0.3125 m (fastener stiffness halved with it):
  //   lateral,  beta s 1.148 / 0.574: at a fastener 1.89e-2 / 9.05e-4, midway 3.47e-2 / 1.70e-3
  //   vertical, beta s 0.871 / 0.436: at a fastener 5.61e-3 / 2.80e-4, midway 1.02e-2 / 5.38e-4
  // i.e. 0.008-0.011 (beta s)^4 at a fastener, 0.015-0.020 (beta s)^4 midway; the errors at
  // the other nodes and at x = 1/beta, 2/beta are smaller (at 1/beta: 3.2e-3 lateral, 1.3e-3
  // vertical at a fastener). Bounds: 0.015 and 0.03 (beta s)^4 on the largest error, and
  // halving s must cut it by more than 10 (measured 19-21, against 16 for (beta s)^4).
  for (TrackDirection d : {kLat, kVert})
    for (bool midway : {false, true}) {
      SCOPED_TRACE(std::string(d == kLat ? "lateral" : "vertical") +
                   (midway ? ", load midway" : ", load at a fastener"));
      const PointLoadErrors e = point_load(d, 0.625, midway);
      const PointLoadErrors h = point_load(d, 0.3125, midway);
      const double C = midway ? 0.03 : 0.015;
      EXPECT_LT(e.max_error, C * std::pow(e.beta_spacing, 4));
      EXPECT_LT(h.max_error, C * std::pow(h.beta_spacing, 4));
      EXPECT_GT(e.max_error / h.max_error, 10.0);
      EXPECT_LT(e.at_one_over_beta, 0.5 * e.max_error);
      // The rails are coupled only through the deck, here the ground: the other rail stays
      // at exactly zero.
      EXPECT_EQ(e.other_rail_max, 0.0);
    }
}

// ---------------------------------------------------------------------------------------
// 3. A kink between two blocks

struct KinkErrors {
  double at_joint = 0.0, max_over_nodes = 0.0;  // / Delta
  double beta_spacing = 0.0;
  // Against the closed form for the base ramping linearly over the element that holds the
  // joint (what the Winkler option's deck is): the step's solution averaged over [x - s/2,
  // x + s/2]. / Delta.
  double max_vs_ramp = 0.0;
};

KinkErrors kink(TrackDirection d, double spacing, RailSupport support = RailSupport::discrete) {
  RailTrackOptions o;
  o.support = support;
  o.fastener_spacing = spacing;
  o.fastener_lateral_stiffness *= spacing / 0.625;
  o.fastener_vertical_stiffness *= spacing / 0.625;
  // The joint at x = 0 midway between two fasteners: the discrete problem is then exactly
  // antisymmetric about (u0 + u1) / 2, like the continuous one.
  const int n = static_cast<int>(std::lround(40.0 / spacing));
  o.x_start = -(n + 0.5) * spacing;
  o.x_end = (n + 0.5) * spacing;
  const double Delta = 5e-3;  // m
  System s;
  // Two block DOFs, each on a stiff spring (1e12 N/m against a total fastener force of
  // order k Delta / (4 beta) ~ 1e4 N) to the ground at 0 and at Delta. The comparison uses
  // their computed displacements, so the springs' give (~3e-8 m) does not enter.
  const DofId b0 = s.add_dof("block0"), b1 = s.add_dof("block1");
  s.add<SpringDamper>(EndPoint::at(b0), EndPoint::fixed(), 1e12, 0.0);
  s.add<SpringDamper>(EndPoint::at(b1), EndPoint::moving(make_constant(Delta)), 1e12, 0.0);
  RailTrack track(s, "track", o, [&](double x, int, TrackDirection dir) {
    if (dir != d) return DeckPoint{};
    return DeckPoint{{{x < 0.0 ? b0 : b1, 1.0}}};
  });
  Assembler a(s);
  testing::State st(a);
  const RunSummary sum = solve_static_equilibrium(a, static_options(), st.y, st.yp);
  EXPECT_EQ(sum.reason, TerminationReason::completed) << sum.report();
  const double u0 = st.y[a.q_index(b0)], u1 = st.y[a.q_index(b1)], step = u1 - u0;
  const Foundation f = foundation(o, d);
  auto closed = [&](double x) {
    const double bx = f.beta * x;
    return x > 0.0 ? u0 + step - 0.5 * step * std::exp(-bx) * std::cos(bx)
                   : u0 + 0.5 * step * std::exp(bx) * std::cos(bx);
  };
  // Antiderivative of closed() (continuous at 0, G(0) = D / (4 beta) from both sides):
  //   x > 0: (u0 + D) x + D/(4 beta) e^{-bx} (cos bx - sin bx),
  //   x < 0: u0 x + D/(4 beta) e^{bx} (cos bx + sin bx).
  auto primitive = [&](double x) {
    const double b = f.beta, bx = b * x;
    return x > 0.0 ? (u0 + step) * x + step / (4.0 * b) * std::exp(-bx) * (std::cos(bx) - std::sin(bx))
                   : u0 * x + step / (4.0 * b) * std::exp(bx) * (std::cos(bx) + std::sin(bx));
  };
  auto ramp = [&](double x) {
    return (primitive(x + 0.5 * spacing) - primitive(x - 0.5 * spacing)) / spacing;
  };
  KinkErrors e;
  e.beta_spacing = f.beta * spacing;
  for (int rail : {0, 1}) {
    const BeamLine& line = track.line(rail, d);
    for (int i = 0; i < track.num_nodes(); ++i) {
      const double x = track.node_x(i), w = st.y[a.q_index(line.deflection_dof(i))];
      e.max_over_nodes = std::max(e.max_over_nodes, std::abs(w - closed(x)) / Delta);
      e.max_vs_ramp = std::max(e.max_vs_ramp, std::abs(w - ramp(x)) / Delta);
    }
    e.at_joint = std::max(e.at_joint, std::abs(track.displacement(st.y, rail, d, 0.0) - 0.5 * (u0 + u1)) / Delta);
  }
  return e;
}

TEST(RailTrack, KinkBetweenBlocksIsSmoothedOverOneOverBeta) {
  // Deck (foundation base) stepping from u0 (x < 0) to u1 = u0 + D (x > 0). Closed form
  // (derived here): w = u0 + D/2 + phi with phi odd, so phi(0) = phi''(0) = 0 (w to w''' are
  // continuous across a step of the base: no point load there); for x > 0,
  // EI phi'''' + k phi = k D/2 gives phi = D/2 + e^{-beta x} (A cos + B sin) beta x, and
  // phi(0) = 0 -> A = -D/2, phi''(0) = -2 beta^2 B = 0 -> B = 0:
  //   x > 0: w = u0 + D - (D/2) e^{-beta x} cos beta x,  x < 0: w = u0 + (D/2) e^{beta x} cos beta x.
  // Measured largest error over the nodes of both rails (/ D), s = 0.625 / 0.3125 m:
  //   lateral (beta s 1.148 / 0.574) 1.81e-2 / 4.49e-3; vertical (0.871 / 0.436) 9.80e-3 / 2.56e-3,
  // i.e. 0.013-0.014 (beta s)^2 (the step falls between two fasteners, so the discrete base
  // differs from the smeared one by O(s) over a length 1/beta). Bound 0.02 (beta s)^2, and
  // halving s must cut it by more than 3 (measured 3.8-4.0). At the joint the rail sits at
  // (u0 + u1) / 2 by antisymmetry of the discrete problem too: measured < 5e-16 D, bound
  // 1e-10 D (round-off of a solve with the 1e12 N/m block springs, cond ~1e6-1e8).
  for (TrackDirection d : {kLat, kVert}) {
    SCOPED_TRACE(d == kLat ? "lateral" : "vertical");
    const KinkErrors e = kink(d, 0.625), h = kink(d, 0.3125);
    EXPECT_LT(e.max_over_nodes, 0.02 * e.beta_spacing * e.beta_spacing);
    EXPECT_LT(h.max_over_nodes, 0.02 * h.beta_spacing * h.beta_spacing);
    EXPECT_GT(e.max_over_nodes / h.max_over_nodes, 3.0);
    EXPECT_LT(e.at_joint, 1e-10);
    EXPECT_LT(h.at_joint, 1e-10);
  }
}

// ---------------------------------------------------------------------------------------
// 4. Dynamics: the rail follows a slowly oscillating deck

// One deck block DOF: a mass (kg, or kg m^2 for a rotation) on a spring-damper (about 20 Hz,
// 20 % damping) to a ground moving as a harmonic of `amplitude` at `hz`, 6 cycles with 1.5
// of ramp.
void add_shaken_block(System& s, DofId d, double mass, double amplitude, double hz) {
  const double w = 2.0 * std::numbers::pi * 20.0, k = mass * w * w;
  s.add<PointMass>(d, mass);
  s.add<SpringDamper>(EndPoint::at(d), EndPoint::moving(make_ramped_harmonic(amplitude, hz, 6.0, 1.5)), k,
                      2.0 * 0.2 * std::sqrt(k * mass));
}

TEST(RailTrack, RailFollowsSlowDeckMotionUnderIda) {
  // A 10 m track on one deck block with sway y, yaw psi and heave z: the deck under
  // fastener x is y + (x - 5) psi laterally (negative coefficients on the left half) and z
  // vertically. Each block DOF is a mass on a spring-damper (about 20 Hz, 20 % damping) to a
  // ground moving as a ramped harmonic of 2, 3 and 2.5 Hz; the rail's own lowest mode (the
  // rail mass on its fasteners) is sqrt(k_f / (m s)) / 2 pi = 141 Hz laterally, 200 Hz
  // vertically.
  System s;
  const DofId y = s.add_dof("deck.y"), psi = s.add_dof("deck.psi"), z = s.add_dof("deck.z");
  auto block = [&](DofId d, double mass, double amplitude, double hz) { add_shaken_block(s, d, mass, amplitude, hz); };
  block(y, 2e5, 10e-3, 2.0);     // kg, m
  block(psi, 2e6, 1e-3, 3.0);    // kg m^2, rad: +-5 mm at the track ends
  block(z, 2e5, 5e-3, 2.5);
  RailTrackOptions o;
  o.x_start = 0.0;
  o.x_end = 10.0;
  auto deck = [&](double x, int, TrackDirection d) {
    return d == kLat ? DeckPoint{{{y, 1.0}, {psi, x - 5.0}}} : DeckPoint{{{z, 1.0}}};
  };
  RailTrack track(s, "track", o, deck);
  Assembler a(s);
  testing::State st(a);
  IdaOptions io;
  io.t_end = 1.25;
  io.output_interval = 2e-3;
  io.rtol = 1e-6;
  io.atol = 1e-10;  // m, on motions of 5-10 mm
  // Record every q: rail nodes and deck.
  std::vector<Assembler::Index> idx;
  for (DofId d = 0; d < s.num_dofs(); ++d) idx.push_back(a.q_index(d));
  testing::Recorder rec(idx);
  const RunSummary sum = IdaIntegrator(io).run(a, st.y, st.yp, &rec);
  ASSERT_TRUE(sum.ok()) << sum.report();

  // Rail minus deck, at the nodes and midway between them (a linear deck profile is
  // interpolated exactly by the Hermite shapes), over the whole run.
  double err[2] = {0.0, 0.0}, amp[2] = {0.0, 0.0};
  for (const auto& row : rec.values) {
    std::vector<double> q(row.begin(), row.end());
    for (int rail : {0, 1})
      for (TrackDirection d : {kLat, kVert})
        for (int i = 0; i < track.num_nodes(); ++i)
          for (double off : {0.0, 0.5}) {
            const double x = track.node_x(i) + off * o.fastener_spacing;
            if (x > o.x_end) continue;
            double u = 0.0;
            for (auto [dof, c] : deck(x, rail, d).terms) u += c * q[static_cast<std::size_t>(dof)];
            const int k = static_cast<int>(d);
            err[k] = std::max(err[k], std::abs(track.displacement(q, rail, d, x) - u));
            amp[k] = std::max(amp[k], std::abs(u));
          }
  }
  // Quasi-static estimate: a rail moving with its deck lags it by (f / f_n)^2 of each
  // component's amplitude (base excitation through spring and damper: relative motion
  // m w^2 u / (k - m w^2 + i c w) ~ (w / w_n)^2 u); laterally 10 mm (2 / 141.3)^2 + 5 mm
  // (3 / 141.3)^2 = 4.3e-6 m, vertically 5 mm (2.5 / 200)^2 = 7.8e-7 m. Measured
  // 3.85e-6 m and 8.33e-7 m (0.90 and 1.07 of the estimate; IDA's own error, from rtol 1e-6
  // against 1e-7, 2e-9 m). Bounds: between 0.5 and 1.5 of the estimate: the rail follows
  // the deck to 3e-4 of its motion, and lags it by its inertia as it should.
  const double m = o.mass_per_length * o.fastener_spacing;
  const double wn_lat = std::sqrt(o.fastener_lateral_stiffness / m);
  const double wn_vert = std::sqrt(o.fastener_vertical_stiffness / m);
  const double two_pi = 2.0 * std::numbers::pi;
  const double est_lat = 10e-3 * std::pow(two_pi * 2.0 / wn_lat, 2) +
                         5e-3 * std::pow(two_pi * 3.0 / wn_lat, 2);
  const double est_vert = 5e-3 * std::pow(two_pi * 2.5 / wn_vert, 2);
  EXPECT_GT(amp[0], 10e-3);  // the deck did move (sway + yaw at the ends)
  EXPECT_GT(amp[1], 4e-3);
  EXPECT_GT(err[0], 0.5 * est_lat);
  EXPECT_LT(err[0], 1.5 * est_lat);
  EXPECT_GT(err[1], 0.5 * est_vert);
  EXPECT_LT(err[1], 1.5 * est_vert);

  // displacement() at a node is that node's DOF, bit for bit.
  const std::vector<double> q(st.y.begin(), st.y.begin() + s.num_dofs());
  for (int rail : {0, 1})
    for (TrackDirection d : {kLat, kVert})
      for (int i = 0; i < track.num_nodes(); ++i)
        EXPECT_EQ(track.displacement(q, rail, d, track.node_x(i)),
                  q[static_cast<std::size_t>(track.line(rail, d).deflection_dof(i))]);
}

// ---------------------------------------------------------------------------------------
// 5. The rail at a point: sample(), displacement(), slope(), velocity() (the wheel/rail
//    contact's interface)

std::string show(double x) {  // for RecordProperty: the measured numbers in the XML report
  char b[32];
  std::snprintf(b, sizeof b, "%.3e", x);
  return b;
}

// A track from x = 2 to 7 m (8 elements of 0.625 m) on the ground, and a q of that system.
struct SampledTrack {
  System s;
  RailTrackOptions o;
  std::unique_ptr<RailTrack> track;
  SampledTrack() {
    o.x_start = 2.0;
    o.x_end = 2.0 + 8 * 0.625;
    track = std::make_unique<RailTrack>(s, "t", o,
                                        [](double, int, TrackDirection) { return DeckPoint{}; });
  }
  std::vector<double> random_q(double scale, unsigned seed) const {
    const Eigen::VectorXd r = random_vector(s.num_dofs(), scale, seed);
    return std::vector<double>(r.begin(), r.end());
  }
  // Points strictly inside the elements (local coordinate 0.013, 0.37, 0.987: never within
  // 0.008 m of a node), and their element.
  std::vector<std::pair<double, int>> interior_points() const {
    std::vector<std::pair<double, int>> p;
    for (int e = 0; e + 1 < track->num_nodes(); ++e)
      for (double xi : {0.013, 0.37, 0.987})
        p.emplace_back(track->node_x(e) + xi * o.fastener_spacing, e);
    return p;
  }
};

TEST(RailSample, ShapeFunctionsAtNodesAndTheirSums) {
  const SampledTrack t;
  const double L = t.o.fastener_spacing;
  double worst = 0.0;
  for (int rail : {0, 1})
    for (TrackDirection d : {kLat, kVert}) {
      const BeamLine& line = t.track->line(rail, d);
      for (int i = 0; i < t.track->num_nodes(); ++i) {
        SCOPED_TRACE("node " + std::to_string(i));
        const RailTrack::RailSample s = t.track->sample(rail, d, t.track->node_x(i));
        // At an interior node the element starting there; at x_end the last one.
        const bool last = i == t.track->num_nodes() - 1;
        const int e = last ? i - 1 : i;
        ASSERT_EQ(s.element, e);
        EXPECT_EQ(s.dofs, line.element_dofs(e));
        EXPECT_EQ(s.dofs[last ? 2 : 0], line.deflection_dof(i));
        EXPECT_EQ(s.dofs[last ? 3 : 1], line.rotation_dof(i));
        const std::array<double, 4> n_node = last ? std::array<double, 4>{0, 0, 1, 0}
                                                  : std::array<double, 4>{1, 0, 0, 0};
        const std::array<double, 4> dn_node = last ? std::array<double, 4>{0, 0, 0, 1}
                                                   : std::array<double, 4>{0, 1, 0, 0};
        for (std::size_t k = 0; k < 4; ++k) {
          EXPECT_NEAR(s.n[k], n_node[k], 1e-15) << k;
          EXPECT_NEAR(s.dn[k], dn_node[k], 1e-15) << k;
        }
      }
      // Everywhere (at and between the nodes, 101 points per element): a rigid translation
      // (w = 1, theta = 0 at both nodes) is interpolated as 1 with zero slope, and a rigid
      // rotation about the element's left node (w = 0, L; theta = 1, 1) as x - x_i with
      // slope 1. Each sum is a few O(1) products: round-off of a few eps; measured
      // 4.4e-16 (2 eps), bound 1e-15.
      for (int e = 0; e + 1 < t.track->num_nodes(); ++e)
        for (int j = 0; j <= 100; ++j) {
          const double x = t.track->node_x(e) + j / 100.0 * L;
          const RailTrack::RailSample s = t.track->sample(rail, d, x);
          const double xl = x - t.track->node_x(s.element);  // from the sample's own element
          const double err[4] = {s.n[0] + s.n[2] - 1.0, s.dn[0] + s.dn[2],
                                 s.n[1] + s.n[3] + L * s.n[2] - xl,
                                 s.dn[1] + s.dn[3] + L * s.dn[2] - 1.0};
          for (double v : err) worst = std::max(worst, std::abs(v));
        }
    }
  EXPECT_LT(worst, 1e-15);
  RecordProperty("shape_sums_max_error", show(worst));
}

TEST(RailSample, SlopeAndDisplacementAgreeWithFiniteDifferencesOfDisplacement) {
  // Random q (1e-3 m and rad), h = 1e-5 m. Inside an element u is a cubic, so the central
  // difference is (u(x+h) - u(x-h)) / 2h = u' + h^2/6 u''' exactly, with
  // u''' = 12 (w_i - w_j) / L^3 + 6 (theta_i + theta_j) / L^2 constant over the element
  // (|u'''| <= 0.11 m^-2 here, h^2/6 |u'''| <= 1.7e-12). Round-off: the sums' eps |u| / h
  // ~ 1e-13, and the rounding of x +- h and of the local coordinate (~2e-15 m) times
  // |u'| / h ~ 1e-12. Bound per point: h^2/6 |u'''_e| + R, R = 4 eps (|x| 8e-3 + 3e-3) / h
  // (2.5e-12 .. 5.2e-12; 8e-3 and 3e-3 the Hermite bounds of |u'| and |u| on this q), and
  // the sharper |FD - u' - h^2/6 u'''_e| < R (the error is the truncation term, sign
  // included). Measured over 2 seeds, 4 lines, 24 points each: FD error 0.9e-12 ..
  // 1.9e-12 (h^2/6 |u'''| 0.8e-12 .. 1.7e-12), at most 0.43 of the bound; beyond the
  // truncation term 6e-14 .. 1.7e-13, <= 0.07 R. The points stay 0.008 m > h away from
  // the nodes, where u'' jumps.
  const SampledTrack t;
  const double L = t.o.fastener_spacing, h = 1e-5, eps = std::numeric_limits<double>::epsilon();
  double worst_ratio = 0.0, worst_err = 0.0, worst_trunc = 0.0, worst_excess = 0.0;
  for (unsigned seed : {31u, 32u}) {
    const std::vector<double> q = t.random_q(1e-3, seed);
    auto at = [&](DofId dof) { return q[static_cast<std::size_t>(dof)]; };
    for (int rail : {0, 1})
      for (TrackDirection d : {kLat, kVert}) {
        const BeamLine& line = t.track->line(rail, d);
        for (const auto& [x, e] : t.interior_points()) {
          const RailTrack::RailSample s = t.track->sample(rail, d, x);
          ASSERT_EQ(s.element, e);
          // displacement() and slope() are the sample's sums (same order: bit for bit).
          double u = 0.0, du = 0.0;
          for (std::size_t k = 0; k < 4; ++k) {
            u += s.n[k] * at(s.dofs[k]);
            du += s.dn[k] * at(s.dofs[k]);
          }
          EXPECT_EQ(t.track->displacement(q, rail, d, x), u);
          EXPECT_EQ(t.track->slope(q, rail, d, x), du);
          const double u3 =
              12.0 * (at(line.deflection_dof(e)) - at(line.deflection_dof(e + 1))) / (L * L * L) +
              6.0 * (at(line.rotation_dof(e)) + at(line.rotation_dof(e + 1))) / (L * L);
          const double fd = (t.track->displacement(q, rail, d, x + h) -
                             t.track->displacement(q, rail, d, x - h)) / (2.0 * h);
          const double err = std::abs(fd - du);
          const double trunc = h * h / 6.0 * std::abs(u3);
          const double bound = trunc + 4.0 * eps * (x * 8e-3 + 3e-3) / h;
          EXPECT_LT(err, bound) << "x " << x;
          // Sharper: the error is the truncation term itself, sign included.
          const double excess = std::abs(fd - du - h * h / 6.0 * u3);
          EXPECT_LT(excess, bound - trunc) << "x " << x;
          worst_excess = std::max(worst_excess, excess / (bound - trunc));
          worst_ratio = std::max(worst_ratio, err / bound);
          worst_err = std::max(worst_err, err);
          worst_trunc = std::max(worst_trunc, trunc);
        }
      }
  }
  RecordProperty("fd_slope_max_error", show(worst_err));
  RecordProperty("fd_truncation_max", show(worst_trunc));
  RecordProperty("fd_error_over_bound_max", show(worst_ratio));
  RecordProperty("fd_beyond_truncation_over_roundoff_max", show(worst_excess));
}

TEST(RailSample, RigidRotationAndCubicsAreInterpolatedExactly) {
  // w = a + b x at every node, theta = b: u(x) = a + b x and u' = b everywhere (Hermite
  // cubics hold every linear field), at 801 points (nodes included). Values ~ 1e-3 m:
  // round-off ~ eps |u| ~ 2e-19; measured 4.9e-19, bound 1e-12. A global cubic p
  // (w = p(x_i), theta = p'(x_i)) is held too, to round-off: u = p, u' = p' (values up to
  // ~ 7e-3: measured 3.5e-18, bound 1e-15).
  const SampledTrack t;
  const double a = 1.3e-3, b = -2.1e-4;
  double worst_rot = 0.0, worst_cub = 0.0;
  auto p = [](double x) {
    const double s = x - 4.5;
    return 1e-3 * (1.0 + 0.5 * s - 0.3 * s * s + 0.2 * s * s * s);
  };
  auto dp = [](double x) {
    const double s = x - 4.5;
    return 1e-3 * (0.5 - 0.6 * s + 0.6 * s * s);
  };
  for (int rail : {0, 1})
    for (TrackDirection d : {kLat, kVert}) {
      const BeamLine& line = t.track->line(rail, d);
      std::vector<double> rot(static_cast<std::size_t>(t.s.num_dofs()), 0.0), cub = rot;
      for (int i = 0; i < t.track->num_nodes(); ++i) {
        const double x = t.track->node_x(i);
        rot[static_cast<std::size_t>(line.deflection_dof(i))] = a + b * x;
        rot[static_cast<std::size_t>(line.rotation_dof(i))] = b;
        cub[static_cast<std::size_t>(line.deflection_dof(i))] = p(x);
        cub[static_cast<std::size_t>(line.rotation_dof(i))] = dp(x);
      }
      for (int j = 0; j <= 800; ++j) {
        const double x = t.o.x_start + j * (t.o.x_end - t.o.x_start) / 800.0;
        const double eu = std::abs(t.track->displacement(rot, rail, d, x) - (a + b * x));
        const double es = std::abs(t.track->slope(rot, rail, d, x) - b);
        EXPECT_LT(eu, 1e-12) << x;
        EXPECT_LT(es, 1e-12) << x;
        const double cu = std::abs(t.track->displacement(cub, rail, d, x) - p(x));
        const double cs = std::abs(t.track->slope(cub, rail, d, x) - dp(x));
        EXPECT_LT(cu, 1e-15) << x;
        EXPECT_LT(cs, 1e-15) << x;
        worst_rot = std::max({worst_rot, eu, es});
        worst_cub = std::max({worst_cub, cu, cs});
      }
    }
  RecordProperty("rigid_rotation_max_error", show(worst_rot));
  RecordProperty("cubic_max_error", show(worst_cub));
}

TEST(RailSample, ContinuousAcrossNodesAndNodeValuesExact) {
  // The Hermite rail is C1. At an interior node x_i (sampled in the element that starts
  // there, xi = 0) and at x_i - delta (the previous element, xi = 1 - 1.6e-5), Taylor in the
  // previous element's cubic gives
  //   u(x_i - delta) = u(x_i) - delta u'(x_i) + delta^2/2 u''_- - delta^3/6 u''',
  //   u'(x_i - delta) = u'(x_i) - delta u''_- + delta^2/2 u''',
  // u''_- = 6 (w_{i-1} - w_i) / L^2 + (2 theta_{i-1} + 4 theta_i) / L its curvature at x_i.
  // With u(x_i), u'(x_i) read from the next element, a jump of u or u' across the node
  // (O(1e-4) for a wrong DOF) would show. Bounds: the remaining terms, delta^2/2 |u''_-| +
  // delta^3/6 |u'''| (~1e-12) and delta^2/2 |u'''| (<= 5e-12), plus round-off 1e-16 and
  // 1e-15. Measured 1.6e-17 and 4.85e-12 (the latter exceeds delta^2/2 |u'''| by < 1e-18).
  // At a node the values are that node's DOFs bit for bit.
  const SampledTrack t;
  const std::vector<double> q = t.random_q(1e-3, 41);
  auto at = [&](DofId dof) { return q[static_cast<std::size_t>(dof)]; };
  const double L = t.o.fastener_spacing;
  double worst_u = 0.0, worst_du = 0.0;
  for (int rail : {0, 1})
    for (TrackDirection d : {kLat, kVert}) {
      const BeamLine& line = t.track->line(rail, d);
      for (int i = 0; i < t.track->num_nodes(); ++i) {
        const double x = t.track->node_x(i);
        EXPECT_EQ(t.track->displacement(q, rail, d, x), at(line.deflection_dof(i)));
        EXPECT_EQ(t.track->slope(q, rail, d, x), at(line.rotation_dof(i)));
        if (i == 0 || i + 1 == t.track->num_nodes()) continue;
        const double xm = x - 1e-5, delta = x - xm;
        ASSERT_EQ(t.track->sample(rail, d, xm).element, i - 1);
        ASSERT_EQ(t.track->sample(rail, d, x).element, i);
        const double wl = at(line.deflection_dof(i - 1)), wr = at(line.deflection_dof(i));
        const double rl = at(line.rotation_dof(i - 1)), rr = at(line.rotation_dof(i));
        const double u2 = 6.0 * (wl - wr) / (L * L) + (2.0 * rl + 4.0 * rr) / L;
        const double u3 = 12.0 * (wl - wr) / (L * L * L) + 6.0 * (rl + rr) / (L * L);
        const double u = t.track->displacement(q, rail, d, x), du = t.track->slope(q, rail, d, x);
        const double eu = std::abs(t.track->displacement(q, rail, d, xm) -
                                   (u - delta * du + 0.5 * delta * delta * u2));
        const double edu = std::abs(t.track->slope(q, rail, d, xm) - (du - delta * u2));
        EXPECT_LT(eu, 0.5 * delta * delta * std::abs(u2) +
                          delta * delta * delta / 6.0 * std::abs(u3) + 1e-16);
        EXPECT_LT(edu, 0.5 * delta * delta * std::abs(u3) + 1e-15);
        worst_u = std::max(worst_u, eu);
        worst_du = std::max(worst_du, edu);
      }
    }
  RecordProperty("across_node_u_residual_max", show(worst_u));
  RecordProperty("across_node_slope_residual_max", show(worst_du));
}

TEST(RailSample, VelocityIsTheDisplacementOfTheVelocityVector) {
  // The rate at fixed x: the same sums on v, bit for bit (and not those on q).
  const SampledTrack t;
  const std::vector<double> q = t.random_q(1e-3, 51), v = t.random_q(1e-2, 52);
  for (int rail : {0, 1})
    for (TrackDirection d : {kLat, kVert})
      for (int j = 0; j <= 80; ++j) {
        const double x = std::min(t.o.x_start + j * (t.o.x_end - t.o.x_start) / 80.0 + 0.0017,
                                  t.o.x_end);
        EXPECT_EQ(t.track->velocity(v, rail, d, x), t.track->displacement(v, rail, d, x));
        EXPECT_NE(t.track->velocity(v, rail, d, x), t.track->displacement(q, rail, d, x));
      }
}

TEST(RailSample, OffTheTrackThrows) {
  const SampledTrack t;
  const std::vector<double> q = t.random_q(1e-3, 61);
  const double x0 = t.o.x_start, x1 = t.o.x_end, tol = 1e-9 * (x1 - x0);
  for (double x : {x0 - 1e-6, x1 + 1e-6, x0 - 10.0, x1 + 3.0, std::nan("")}) {
    SCOPED_TRACE("x " + std::to_string(x));
    EXPECT_THROW(t.track->sample(0, kLat, x), std::out_of_range);
    EXPECT_THROW(t.track->displacement(q, 1, kVert, x), std::out_of_range);
    EXPECT_THROW(t.track->slope(q, 0, kVert, x), std::out_of_range);
    EXPECT_THROW(t.track->velocity(q, 1, kLat, x), std::out_of_range);
  }
  EXPECT_THROW(t.track->sample(2, kLat, 3.0), std::out_of_range);
  EXPECT_THROW(t.track->sample(-1, kVert, 3.0), std::out_of_range);
  // Within 1e-9 relative beyond an end: taken at the end node.
  const int last = t.track->num_nodes() - 1;
  const RailTrack::RailSample a = t.track->sample(0, kLat, x0 - 0.5 * tol);
  const RailTrack::RailSample b = t.track->sample(1, kVert, x1 + 0.5 * tol);
  EXPECT_EQ(a.element, 0);
  EXPECT_EQ(a.n, (std::array<double, 4>{1, 0, 0, 0}));
  EXPECT_EQ(b.element, last - 1);
  EXPECT_EQ(b.n, (std::array<double, 4>{0, 0, 1, 0}));
  EXPECT_EQ(t.track->slope(q, 1, kVert, x1 + 0.5 * tol),
            q[static_cast<std::size_t>(t.track->line(1, kVert).rotation_dof(last))]);
  // A q too short for the track's DOFs.
  EXPECT_THROW(t.track->displacement(std::vector<double>(3, 0.0), 1, kVert, 5.0),
               std::out_of_range);
}

// ---------------------------------------------------------------------------------------
// 6. Options

RailTrackOptions valid_options() {
  RailTrackOptions o;
  o.x_start = 0.0;
  o.x_end = 10.0;
  return o;
}

TEST(RailTrackOptions, RefusesEachBadValueByName) {
  EXPECT_EQ(problem(valid_options()), "");
  auto bad = [](auto mutate) {
    RailTrackOptions o = valid_options();
    mutate(o);
    return problem(o);
  };
  const std::string whole =
      " must be x_start (0.000000) plus a whole number (1 .. 1e8) of fastener_spacing "
      "(0.625000), within 1e-9 relative";
  EXPECT_EQ(problem(RailTrackOptions{}), "x_end (0.000000) must be > x_start (0.000000)");
  EXPECT_EQ(bad([](RailTrackOptions& o) { o.fastener_spacing = 0.0; }),
            "fastener_spacing (0.000000) must be > 0");
  EXPECT_EQ(bad([](RailTrackOptions& o) { o.fastener_spacing = -0.625; }),
            "fastener_spacing (-0.625000) must be > 0");
  EXPECT_EQ(bad([](RailTrackOptions& o) { o.x_end = 10.3; }), "x_end (10.300000)" + whole);
  EXPECT_EQ(bad([](RailTrackOptions& o) { o.x_end = 0.3; }), "x_end (0.300000)" + whole);
  EXPECT_NE(bad([](RailTrackOptions& o) { o.x_end = 10.0 + 1e-6; }), "");  // 1e-7 relative
  EXPECT_EQ(bad([](RailTrackOptions& o) { o.x_end = 10.0 + 1e-12; }), "");  // round-off
  EXPECT_EQ(bad([](RailTrackOptions& o) {
              o.x_start = 0.1;
              o.x_end = 0.1 + 16 * 0.625;
            }),
            "");
  EXPECT_EQ(bad([](RailTrackOptions& o) { o.x_end = INFINITY; }),
            "x_start (0.000000) and x_end (inf) must be finite");
  EXPECT_EQ(bad([](RailTrackOptions& o) { o.fastener_lateral_stiffness = -30e6; }),
            "fastener_lateral_stiffness (-30000000.000000) must be > 0");
  EXPECT_EQ(bad([](RailTrackOptions& o) { o.fastener_vertical_stiffness = 0.0; }),
            "fastener_vertical_stiffness (0.000000) must be > 0");
  EXPECT_EQ(bad([](RailTrackOptions& o) { o.fastener_vertical_damping = -1.0; }),
            "fastener_vertical_damping (-1.000000) must be >= 0");
  EXPECT_EQ(bad([](RailTrackOptions& o) { o.fastener_lateral_damping = NAN; }),
            "fastener_lateral_damping (nan) must be >= 0");
  EXPECT_EQ(bad([](RailTrackOptions& o) { o.young_modulus = 0.0; }),
            "young_modulus (0.000000) must be > 0");
  EXPECT_EQ(bad([](RailTrackOptions& o) { o.inertia_lateral = -1.0; }),
            "inertia_lateral (-1.000000) must be > 0");
  EXPECT_EQ(bad([](RailTrackOptions& o) { o.inertia_vertical = 0.0; }),
            "inertia_vertical (0.000000) must be > 0");
  EXPECT_EQ(bad([](RailTrackOptions& o) { o.mass_per_length = 0.0; }),
            "mass_per_length (0.000000) must be > 0");
  EXPECT_EQ(bad([](RailTrackOptions& o) { o.stiffness_damping = -1e-5; }),
            "stiffness_damping (-0.000010) must be >= 0");
  EXPECT_EQ(bad([](RailTrackOptions& o) { o.gauge = 0.0; }), "gauge (0.000000) must be > 0");
  EXPECT_EQ(bad([](RailTrackOptions& o) { o.support = static_cast<RailSupport>(2); }),
            "support (2) must be discrete (0) or winkler (1)");
  EXPECT_EQ(bad([](RailTrackOptions& o) { o.support = RailSupport::winkler; }), "");
  EXPECT_EQ(RailTrackOptions{}.support, RailSupport::discrete);  // the default
  // Zero damping is allowed.
  EXPECT_EQ(bad([](RailTrackOptions& o) {
              o.stiffness_damping = o.fastener_lateral_damping = o.fastener_vertical_damping = 0.0;
            }),
            "");
}

TEST(RailTrackOptions, TrackRefusesInvalidOptionsAndAnEmptyDeckMap) {
  System s;
  RailTrackOptions o = valid_options();
  o.fastener_spacing = -1.0;
  const DeckMap ground = [](double, int, TrackDirection) { return DeckPoint{}; };
  try {
    RailTrack track(s, "t", o, ground);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "rail track 't': fastener_spacing (-1.000000) must be > 0");
  }
  EXPECT_THROW(RailTrack(s, "t", valid_options(), DeckMap{}), std::invalid_argument);
  // A deck map that names the rail DOF itself (the first DOF the track creates is
  // "u.L.y.w0", DOF 0 of this empty system): Fastener's refusal surfaces.
  System s2;
  EXPECT_THROW(RailTrack(s2, "u", valid_options(),
                         [](double, int, TrackDirection) { return DeckPoint{{{0, 1.0}}}; }),
               std::invalid_argument);
}


// ---------------------------------------------------------------------------------------
// 7. The Winkler option: the fasteners smeared into a continuous foundation

TEST(WinklerFoundation, JacobianMatchesFiniteDifferences) {
  // Rail element DOFs 2, 3, 5, 6; deck points with three terms at end i and two (one
  // repeated, one shared with end i) at end j, negative coefficients. Linear law: as for the
  // fastener, central differences leave round-off only; the checker's 1e-6 on the
  // row-scaled error catches a wrong entry at O(1).
  const DeckPoint di{{{0, 1.0}, {1, -2.5}, {4, 0.75}}};
  const DeckPoint dj{{{0, 1.0}, {7, -0.3}, {7, 0.1}, {1, 0.4}}};
  const double L = 0.625;
  const WinklerFoundation w({2, 3, 5, 6}, L, di, dj, 4.8e7, 1.6e4);
  ASSERT_EQ(w.num_dofs(), 8);  // 4 rail + deck 0, 1, 4, 7
  EXPECT_EQ(w.dofs(), (std::vector<DofId>{2, 3, 5, 6, 0, 1, 4, 7}));
  for (unsigned seed : {1u, 2u, 3u}) {
    const auto r = check_component_jacobian(w, 0.1, random_vector(16, 1e-3, seed),
                                            random_vector(16, 1e-2, seed + 10), 300.0);
    EXPECT_TRUE(r.ok) << r.report();
  }
  // A held rail DOF (-1) is skipped; spring-only and damper-only structures drop columns.
  const WinklerFoundation held({-1, 3, 5, -1}, L, di, dj, 4.8e7, 0.0);
  EXPECT_EQ(held.dofs(), (std::vector<DofId>{3, 5, 0, 1, 4, 7}));
  EXPECT_EQ(held.jacobian_structure().size(), 36u);
  EXPECT_TRUE(check_component_jacobian(held, 0.0, random_vector(12, 1e-3, 4),
                                       random_vector(12, 1e-2, 5), 300.0).ok);
  const WinklerFoundation damper({2, 3, 5, 6}, L, DeckPoint{}, dj, 0.0, 1.6e4);
  EXPECT_EQ(damper.num_dofs(), 7);
  EXPECT_TRUE(check_component_jacobian(damper, 0.0, random_vector(14, 1e-3, 6),
                                       random_vector(14, 1e-2, 7), 300.0).ok);

  // The rail block of G is the consistent "mass" pattern (L/420 [156 22L 54 -13L; ...]) and
  // a deck DOF with coefficient 1 at both ends integrates to L against itself, -L/2 against
  // each w: 4-point Gauss is exact for these degree <= 6 products; round-off a few eps.
  const WinklerFoundation one({0, 1, 2, 3}, L, DeckPoint{{{4, 1.0}}}, DeckPoint{{{4, 1.0}}},
                              1.0, 0.0);
  const Eigen::Matrix4d M = BeamElement::mass_matrix(L, 1.0);
  EXPECT_LT((one.gram().topLeftCorner(4, 4) - M).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_NEAR(one.gram()(4, 4), L, 1e-15);
  EXPECT_NEAR(one.gram()(0, 4), -0.5 * L, 1e-15);
  EXPECT_NEAR(one.gram()(2, 4), -0.5 * L, 1e-15);
  EXPECT_NEAR(one.gram()(1, 4), -L * L / 12.0, 1e-15);
  EXPECT_NEAR(one.gram()(3, 4), L * L / 12.0, 1e-15);
  // Deck linear between the ends: int (1-s)^2 = L/3, int s(1-s) = L/6.
  const WinklerFoundation two({0, 1, 2, 3}, L, DeckPoint{{{4, 1.0}}}, DeckPoint{{{5, 1.0}}},
                              1.0, 0.0);
  EXPECT_NEAR(two.gram()(4, 4), L / 3.0, 1e-15);
  EXPECT_NEAR(two.gram()(4, 5), L / 6.0, 1e-15);
  EXPECT_NEAR(two.gram()(5, 5), L / 3.0, 1e-15);
}

TEST(WinklerFoundation, RefusesBadArguments) {
  const DeckPoint g{};
  EXPECT_THROW(WinklerFoundation({0, 1, 2, 3}, 0.0, g, g, 1e7, 1e4), std::invalid_argument);
  EXPECT_THROW(WinklerFoundation({0, 1, 2, 3}, NAN, g, g, 1e7, 1e4), std::invalid_argument);
  EXPECT_THROW(WinklerFoundation({0, 1, 2, 3}, 0.6, g, g, -1.0, 1e4), std::invalid_argument);
  EXPECT_THROW(WinklerFoundation({0, 1, 2, 3}, 0.6, g, g, 1e7, INFINITY), std::invalid_argument);
  EXPECT_THROW(WinklerFoundation({-1, -1, -1, -1}, 0.6, g, g, 1e7, 1e4), std::invalid_argument);
  EXPECT_THROW(WinklerFoundation({0, 1, 0, 3}, 0.6, g, g, 1e7, 1e4), std::invalid_argument);
  EXPECT_THROW(WinklerFoundation({0, 1, 2, 3}, 0.6, DeckPoint{{{2, 1.0}}}, g, 1e7, 1e4),
               std::invalid_argument);
  EXPECT_THROW(WinklerFoundation({0, 1, 2, 3}, 0.6, g, DeckPoint{{{-2, 1.0}}}, 1e7, 1e4),
               std::invalid_argument);
  EXPECT_THROW(WinklerFoundation({0, 1, 2, 3}, 0.6, g, DeckPoint{{{5, NAN}}}, 1e7, 1e4),
               std::invalid_argument);
  // Terms that cancel at both ends are dropped.
  const WinklerFoundation w({0, 1, 2, 3}, 0.6, DeckPoint{{{5, 1.0}, {5, -1.0}, {6, 1.0}}},
                            DeckPoint{{{5, 0.0}}}, 1e7, 1e4);
  EXPECT_EQ(w.dofs(), (std::vector<DofId>{0, 1, 2, 3, 6}));
}

TEST(RailTrack, WinklerOptionBuildsOneFoundationPerElementAndChecksItsJacobian) {
  System s;
  const DofId y = s.add_dof("deck.y"), psi = s.add_dof("deck.psi"), z = s.add_dof("deck.z");
  RailTrackOptions o;
  o.x_start = 0.0;
  o.x_end = 8 * 0.625;
  o.support = RailSupport::winkler;
  int calls = 0;
  RailTrack track(s, "t", o, [&](double x, int, TrackDirection d) {
    ++calls;
    return d == kLat ? DeckPoint{{{y, 1.0}, {psi, x - 2.5}}} : DeckPoint{{{z, 1.0}}};
  });
  EXPECT_EQ(calls, 4 * 9);
  int fasteners = 0, foundations = 0;
  for (const auto& c : s.components()) {
    fasteners += c->type_name() == "fastener";
    foundations += c->type_name() == "winkler_foundation";
  }
  EXPECT_EQ(fasteners, 0);
  EXPECT_EQ(foundations, 4 * 8);
  EXPECT_EQ(s.components().back()->name(), "t.R.z.wf7");
  Assembler a(s);
  const int n = static_cast<int>(a.size());
  const auto r = check_system_jacobian(a, 0.0, random_vector(n, 1e-3, 23),
                                       random_vector(n, 1e-2, 24), 400.0);
  EXPECT_TRUE(r.ok) << r.report();
}

TEST(RailTrack, WinklerTotalSupportStiffnessIsKwTimesLength) {
  // The 100 m rail (160 elements) translated rigidly by d (w = d, theta = 0 at every node)
  // against a deck DOF held at 0: every element's N q = d exactly (N_1 + N_3 = 1), so the
  // rail's deflection rows sum to k_w L_total d and the deck rows to minus that, in each
  // direction.
  // Sums of 160 x 4 terms of O(1e4 N): round-off ~1e-13 relative; bound 1e-12.
  System s;
  const DofId deck = s.add_dof("deck");
  RailTrackOptions o;
  o.x_start = -50.0;
  o.x_end = 50.0;
  o.support = RailSupport::winkler;
  RailTrack track(s, "t", o, [&](double, int, TrackDirection) { return DeckPoint{{{deck, 1.0}}}; });
  const double d = 1.3e-3;
  std::vector<double> q(static_cast<std::size_t>(s.num_dofs()), 0.0);
  for (int rail : {0, 1})
    for (TrackDirection dir : {kLat, kVert})
      for (int i = 0; i < track.num_nodes(); ++i)
        q[static_cast<std::size_t>(track.line(rail, dir).deflection_dof(i))] = d;
  double rail_sum[2] = {0.0, 0.0}, deck_sum = 0.0;
  for (const auto& c : s.components()) {
    if (c->type_name() != "winkler_foundation") continue;
    const int nd = c->num_dofs();
    std::vector<double> ql(static_cast<std::size_t>(nd)), zero(static_cast<std::size_t>(nd), 0.0);
    for (int i = 0; i < nd; ++i) ql[static_cast<std::size_t>(i)] = q[static_cast<std::size_t>(c->dofs()[static_cast<std::size_t>(i)])];
    LocalState st;
    st.q = ql;
    st.v = zero;
    st.qp = zero;
    st.vp = zero;
    Eigen::VectorXd r(nd);
    ASSERT_EQ(c->residual(st, r), EvalStatus::ok);
    const int k = c->name().find(".y.") != std::string::npos ? 0 : 1;
    // Local rows 0 and 2: the element's two deflection DOFs (all four rail DOFs are free,
    // so the rail block is local 0..3); the rotation rows carry moments, not forces.
    ASSERT_EQ(nd, 5);
    rail_sum[k] += r[0] + r[2];
    deck_sum += r[4];
  }
  const double kl = o.fastener_lateral_stiffness / o.fastener_spacing;
  const double kv = o.fastener_vertical_stiffness / o.fastener_spacing;
  const double Fl = kl * 100.0 * d * 2.0, Fv = kv * 100.0 * d * 2.0;  // two rails
  EXPECT_NEAR(rail_sum[0], Fl, 1e-12 * Fl);
  EXPECT_NEAR(rail_sum[1], Fv, 1e-12 * Fv);
  EXPECT_NEAR(deck_sum, -(Fl + Fv), 1e-12 * (Fl + Fv));
  // Measured: 0 (bit for bit) in all three.
  RecordProperty("support_sum_lateral_rel_error", show(std::abs(rail_sum[0] - Fl) / Fl));
  RecordProperty("support_sum_deck_rel_error", show(std::abs(deck_sum + Fl + Fv) / (Fl + Fv)));
}

TEST(RailTrack, WinklerPointLoadMatchesTheClosedFormToTheBeamDiscretisation) {
  // With RailSupport::winkler the continuous problem is the closed form's, so the error is
  // the Hermite-cubic FE discretisation of a beam on a continuous foundation alone. That is
  // NOT nodally exact (the exact deflection is not cubic between nodes) and converges as
  // (beta s)^4 at the nodes: measured (largest nodal error / peak), load at a node and
  // midway (consistent nodal loads), s = 0.625 / 0.3125 / 0.15625 m (k_f scaled with s):
  //   lateral  (beta s 1.148): node 6.96e-3 / 4.49e-4 / 2.82e-5, midway 7.64e-3 / 6.10e-4 / 4.12e-5
  //   vertical (beta s 0.871): node 2.35e-3 / 1.49e-4 / 9.36e-6, midway 2.89e-3 / 2.11e-4 / 1.38e-5
  // i.e. 0.0040-0.0050 (beta s)^4 at 0.625 m, halving ratios 12.5-15.8 (-> 16). An
  // independent assembly (Hermite K + k_w L/420 [156 ...], dense solve, outside this code)
  // gives the same 6.957e-3 and 2.354e-3 at the loaded node. So at the fastener spacing the
  // FE error is 0.37-0.42 of the discrete-support error at a node (1.89e-2, 5.61e-3), not
  // far below it; ~1e-4 needs s/4. Bounds: 0.0065 (beta s)^4 on the nodal error at each
  // spacing, halving ratios > 11, and < 1e-4 at 0.15625 m.
  // Winkler vs discrete at 0.625 m (largest nodal difference / peak): load at a node 1.19e-2
  // lateral, 3.26e-3 vertical, i.e. 0.63 and 0.58 of the discrete error (its error minus
  // the Winkler FE error, both the same sign: stiffer than the closed form); load midway
  // 1.55e-3 and 7.37e-4 (the two nodal errors, 6.67e-3 / 7.64e-3 lateral, nearly cancel).
  // Bounds for the load at a node: between 0.5 and 0.75 of the discrete error.
  for (TrackDirection d : {kLat, kVert})
    for (bool midway : {false, true}) {
      SCOPED_TRACE(std::string(d == kLat ? "lateral" : "vertical") +
                   (midway ? ", load midway" : ", load at a node"));
      const PointLoadErrors e = point_load(d, 0.625, midway, RailSupport::winkler);
      const PointLoadErrors h = point_load(d, 0.3125, midway, RailSupport::winkler);
      const PointLoadErrors q4 = point_load(d, 0.15625, midway, RailSupport::winkler);
      const PointLoadErrors disc = point_load(d, 0.625, midway);
      ASSERT_EQ(e.w.size(), disc.w.size());
      double diff = 0.0;
      for (std::size_t i = 0; i < e.w.size(); ++i)
        diff = std::max(diff, std::abs(e.w[i] - disc.w[i]) / e.w0);
      for (const PointLoadErrors* x : {&e, &h, &q4})
        EXPECT_LT(x->max_node_error, 0.0065 * std::pow(x->beta_spacing, 4));
      EXPECT_GT(e.max_node_error / h.max_node_error, 11.0);
      EXPECT_GT(h.max_node_error / q4.max_node_error, 11.0);
      EXPECT_LT(q4.max_node_error, 1e-4);
      if (!midway) {
        EXPECT_GT(diff, 0.5 * disc.max_node_error);
        EXPECT_LT(diff, 0.75 * disc.max_node_error);
        EXPECT_LT(e.max_node_error, 0.5 * disc.max_node_error);
      }
      EXPECT_EQ(e.other_rail_max, 0.0);
      const std::string tag = std::string(d == kLat ? "lat" : "vert") + (midway ? "_mid" : "_node");
      RecordProperty("winkler_point_" + tag + "_0625", show(e.max_node_error));
      RecordProperty("winkler_point_" + tag + "_03125", show(h.max_node_error));
      RecordProperty("winkler_point_" + tag + "_015625", show(q4.max_node_error));
      RecordProperty("winkler_vs_discrete_" + tag, show(diff));
    }
}

TEST(RailTrack, WinklerKinkMatchesTheClosedFormOfItsRampedDeck) {
  // The kink of section 3 under RailSupport::winkler. The deck under the element holding the
  // joint ramps linearly from u0 to u1 (the deck is linear between the end deck points), so
  // the continuous problem is the step's closed form averaged over [x - s/2, x + s/2]
  // (KinkErrors::max_vs_ramp). Measured (/ D, nodes of both rails), s = 0.625 / 0.3125 m:
  //   vs the ramp's closed form: lateral 2.84e-4 / 3.50e-5, vertical 1.46e-4 / 1.18e-5
  //     (the FE error: 1.4e-4 .. 2.2e-4 (beta s)^3, halving ratios 8.1 and 12.4);
  //   vs the step's closed form: lateral 1.56e-2 / 4.34e-3, vertical 8.17e-3 / 2.47e-3
  //     (0.011-0.012 (beta s)^2: the ramp itself, as the discrete support's 1.81e-2 / 9.80e-3).
  // Bounds: 3e-4 (beta s)^3 and halving ratio > 6 against the ramp; 0.02 (beta s)^2 and
  // ratio > 2.8 against the step; the joint at (u0 + u1) / 2 by antisymmetry (measured
  // 8.7e-17, bound 1e-10).
  for (TrackDirection d : {kLat, kVert}) {
    SCOPED_TRACE(d == kLat ? "lateral" : "vertical");
    const KinkErrors e = kink(d, 0.625, RailSupport::winkler);
    const KinkErrors h = kink(d, 0.3125, RailSupport::winkler);
    for (const KinkErrors* x : {&e, &h}) {
      EXPECT_LT(x->max_vs_ramp, 3e-4 * std::pow(x->beta_spacing, 3));
      EXPECT_LT(x->max_over_nodes, 0.02 * x->beta_spacing * x->beta_spacing);
      EXPECT_LT(x->at_joint, 1e-10);
    }
    EXPECT_GT(e.max_vs_ramp / h.max_vs_ramp, 6.0);
    EXPECT_GT(e.max_over_nodes / h.max_over_nodes, 2.8);
    const std::string tag = d == kLat ? "lat" : "vert";
    RecordProperty("winkler_kink_vs_ramp_" + tag + "_0625", show(e.max_vs_ramp));
    RecordProperty("winkler_kink_vs_ramp_" + tag + "_03125", show(h.max_vs_ramp));
    RecordProperty("winkler_kink_vs_step_" + tag + "_0625", show(e.max_over_nodes));
  }
}


// ---------------------------------------------------------------------------------------
// 8. A moving window of rail (RailWindowOptions)

RailTrackOptions window_options() {
  RailTrackOptions o;
  o.x_start = 0.0;
  o.x_end = 40.0;
  o.window.length = 10.0;  // 17 slots of 0.625 m
  o.window.block = 2.5;    // 4 spacings
  o.window.lower = 2.0;    // snapped down to the node at 1.875 m
  o.window.velocity = 20.0;
  o.window.t0 = 0.0;
  return o;
}

TEST(RailWindow, SlotsHoldTheNodesOfTheWindowAndItsSeamIsTheOnlyDisabledElement) {
  System s;
  const DofId deck_y = s.add_dof("deck.y");
  RailTrackOptions o = window_options();
  RailTrack track(s, "t", o, [&](double x, int, TrackDirection d) {
    return d == kLat ? DeckPoint{{{deck_y, 1.0 + 0.01 * x}}} : DeckPoint{};
  });
  ASSERT_TRUE(track.windowed());
  const int N = track.num_nodes();
  EXPECT_EQ(N, 17);
  EXPECT_EQ(s.num_dofs(), 1 + 4 * 17 * 2);
  EXPECT_EQ(track.window_lower(), 1.875);
  EXPECT_THROW(track.line(0, kLat), std::logic_error);
  // At t0 slot j holds physical node p0 + ((j - p0) mod N), p0 = 3: slot 3 is the back.
  EXPECT_EQ(track.node_x(3), 1.875);
  EXPECT_EQ(track.node_x(2), 1.875 + 16 * 0.625);
  EXPECT_EQ(track.node_x(0), 1.875 + 14 * 0.625);
  auto disabled = [&](const std::string& line) {
    std::vector<std::string> off;
    for (const auto& c : s.components())
      if (c->type_name() == "beam_element" && c->name().rfind(line, 0) == 0 &&
          !static_cast<const BeamElement&>(*c).enabled())
        off.push_back(c->name());
    return off;
  };
  // The seam: the element from the front node's slot (2) to the back's (3).
  EXPECT_EQ(disabled("t.L.y."), std::vector<std::string>{"t.L.y.e2"});
  EXPECT_EQ(disabled("t.R.z."), std::vector<std::string>{"t.R.z.e2"});
  // A point's element DOFs are the slots of its physical nodes.
  const RailTrack::RailSample a = track.sample(0, kLat, 8.0);  // element 12 (7.5 .. 8.125)
  EXPECT_EQ(a.element, 12);
  EXPECT_EQ(a.x_left, 7.5);
  EXPECT_EQ(a.dofs[0], track.deflection_dof(0, kLat, 12));
  EXPECT_EQ(a.dofs[3], track.rotation_dof(0, kLat, 13));
  EXPECT_THROW(track.sample(0, kLat, 1.8), std::out_of_range);            // behind the window
  EXPECT_THROW(track.sample(0, kLat, 1.875 + 16.1 * 0.625), std::out_of_range);  // ahead
  // An accepted step at 0.3 s (6 m of travel: two blocks) moves the window; the deck DOF at
  // 1 (the deck at 1 + 0.01 x), the rail slots at 0.
  Assembler asm_(s);
  std::vector<double> y(static_cast<std::size_t>(asm_.size()), 0.0), yp = y, F = y;
  y[static_cast<std::size_t>(asm_.q_index(deck_y))] = 1.0;
  y[static_cast<std::size_t>(asm_.v_index(deck_y))] = 0.5;  // deck velocity 0.5 (1 + 0.01 x)
  EXPECT_THROW(asm_.reset_to_time(0.3), std::logic_error);  // no jump without the state
  asm_.accept_step(0.3, y, yp);
  EXPECT_EQ(track.window_lower(), 1.875 + 5.0);
  EXPECT_EQ(track.window_steps(), 1);
  EXPECT_EQ(track.node_x(3), 1.875 + 17 * 0.625);  // slot 3 went to the front ...
  EXPECT_EQ(track.node_x(11), 1.875 + 8 * 0.625);  // ... slot 11 is the new back
  EXPECT_EQ(disabled("t.L.y."), std::vector<std::string>{"t.L.y.e10"});
  EXPECT_EQ(track.sample(0, kLat, 8.0).dofs, a.dofs);  // nodes in both windows keep their DOFs
  // A re-seated node sits on the deck at its new x, by its offsets (its DOFs stay at 0):
  // its fastener carries no force, and the rail there is the deck's position and velocity
  // (slope: the deck's, 0.01); a node that stayed has no offset.
  const double x3 = track.node_x(3);
  const std::vector<double> q(y.begin(), y.begin() + s.num_dofs()), v(y.begin() + s.num_dofs(), y.begin() + 2 * s.num_dofs());
  EXPECT_NEAR(track.displacement(q, 0, kLat, x3, 0.3), 1.0 + 0.01 * x3, 1e-15);
  EXPECT_NEAR(track.velocity(v, 0, kLat, x3, 0.3), 0.5 * (1.0 + 0.01 * x3), 1e-15);
  EXPECT_NEAR(track.slope(q, 0, kLat, x3, 0.3), 0.01, 1e-9);  // central difference of a line
  EXPECT_NEAR(track.displacement(q, 0, kLat, x3, 0.5), (1.0 + 0.01 * x3) * (1.0 + 0.5 * 0.2), 1e-15);
  EXPECT_EQ(track.displacement(q, 0, kLat, 8.0, 0.3), 0.0);
  EXPECT_EQ(track.displacement(q, 0, kVert, x3, 0.3), 0.0);  // vertically on the ground
  EXPECT_THROW(track.displacement(q, 0, kLat, x3), std::logic_error);  // the time is needed
  const Fastener* f = nullptr;
  for (const auto& c : s.components())
    if (c->name() == "t.L.y.f3") f = static_cast<const Fastener*>(c.get());
  ASSERT_NE(f, nullptr);
  Eigen::VectorXd rf(f->num_rows());
  ASSERT_EQ(f->residual(asm_.local_state(*f, 0.3, y, yp), rf), EvalStatus::ok);
  EXPECT_NEAR(rf[0], 0.0, 1e-6);  // N, against k u ~ 3e7 N
  // The element between two re-seated nodes (slots 3 and 4) sees them on the deck too: a
  // rail on a straight deck line is unbent, and moves with the deck as a rigid body.
  const Component* e3 = nullptr;
  for (const auto& c : s.components())
    if (c->name() == "t.L.y.e3") e3 = c.get();
  ASSERT_NE(e3, nullptr);
  Eigen::VectorXd re(e3->num_rows());
  ASSERT_EQ(e3->residual(asm_.local_state(*e3, 0.3, y, yp), re), EvalStatus::ok);
  // K times a rigid line is zero to round-off (K ~ 1e7 N/m, values ~1): 1e-6 N; the damping
  // (beta K) of the rigid velocity likewise. A node not re-seated (at 0, its deck at ~1) is
  // loaded: its fastener pulls with k u.
  EXPECT_LT(re.cwiseAbs().maxCoeff(), 1e-6);
  ASSERT_EQ(asm_.residual(0.3, y, yp, F), EvalStatus::ok);
  EXPECT_GT(std::abs(F[static_cast<std::size_t>(asm_.v_index(track.deflection_dof(0, kLat, 12)))]), 1e7);
  // Clamped to the track at the far end.
  asm_.accept_step(100.0, y, yp);
  EXPECT_EQ(track.window_lower(), 40.0 - 16 * 0.625);
}

TEST(RailWindow, RefusesBadWindowsByName) {
  auto refused = [](auto change) {
    RailTrackOptions o = window_options();
    change(o);
    std::string why;
    return o.IsValid(&why) ? std::string() : why;
  };
  EXPECT_NE(refused([](RailTrackOptions& o) { o.window.length = -1.0; }).find("window.length"), std::string::npos);
  EXPECT_NE(refused([](RailTrackOptions& o) { o.window.block = 0.1; }).find("window.block"), std::string::npos);
  EXPECT_NE(refused([](RailTrackOptions& o) { o.window.block = 9.5; }).find("window.block"), std::string::npos);
  EXPECT_NE(refused([](RailTrackOptions& o) { o.window.length = 50.0; }).find("track's length"), std::string::npos);
  EXPECT_NE(refused([](RailTrackOptions& o) { o.window.velocity = std::nan(""); }).find("finite"), std::string::npos);
  EXPECT_NE(refused([](RailTrackOptions& o) { o.support = RailSupport::winkler; }).find("discrete"), std::string::npos);
  EXPECT_EQ(refused([](RailTrackOptions&) {}), "");
}

TEST(RailWindow, AMovingWindowFollowsTheWholeTrackOnAShakenDeck) {
  // The deck of RailFollowsSlowDeckMotionUnderIda (sway, yaw and heave of one block, 2-3 Hz)
  // under a 40 m track, once whole and once as a 10 m window moving at 20 m/s in 2.5 m
  // steps (9 steps in 1.24 s, none a restart: the re-seated nodes carry offsets). At every output, the window's rail at
  // points of the region it holds (1, 3.7 and 6.5 m ahead of r(t) = 2 + 20 t: at least
  // 0.125 m from its back and 0.67 m from its front, even between the step that passes a
  // block and the accept that moves it) against the whole track's at the same x and time.
  struct Run {
    std::vector<double> times;
    std::vector<std::array<double, 12>> u;  // 3 points x 2 rails x 2 directions
    RunSummary summary;
    int steps = 0;
  };
  auto run = [](bool windowed) {
    System s;
    const DofId y = s.add_dof("deck.y"), psi = s.add_dof("deck.psi"), z = s.add_dof("deck.z");
    auto block = [&](DofId d, double mass, double amplitude, double hz) { add_shaken_block(s, d, mass, amplitude, hz); };
    // Blocks 1e4 times heavier than that test's: the rail's reaction on them (40 m of rail
    // whole, 10 m in the window) then moves them by under 1e-9 of their motion, so that
    // only the window's own error is compared. (That the window's idle rail does not load
    // the structure is the other difference; the coupled comparison has both.)
    block(y, 2e9, 10e-3, 2.0);
    block(psi, 2e10, 1e-4, 3.0);  // +-2 mm at the track ends
    block(z, 2e9, 5e-3, 2.5);
    RailTrackOptions o = window_options();
    if (!windowed) o.window = RailWindowOptions{};
    RailTrack track(s, "track", o, [&](double x, int, TrackDirection d) {
      return d == kLat ? DeckPoint{{{y, 1.0}, {psi, x - 20.0}}} : DeckPoint{{{z, 1.0}}};
    });
    Assembler a(s);
    testing::State st(a);
    struct Probe final : Observer {
      const RailTrack* track = nullptr;
      const Assembler* a = nullptr;
      Run* out = nullptr;
      bool on_output(double t, std::span<const double> yy, std::span<const double>) override {
        std::vector<double> q(yy.begin(), yy.begin() + a->num_dofs());
        std::array<double, 12> u{};
        int k = 0;
        for (double ahead : {1.0, 3.7, 6.5})
          for (int rail : {0, 1})
            for (TrackDirection d : {kLat, kVert}) u[static_cast<std::size_t>(k++)] = track->displacement(q, rail, d, 2.0 + 20.0 * t + ahead, t);
        out->times.push_back(t);
        out->u.push_back(u);
        return true;
      }
    };
    Run r;
    Probe probe;
    probe.track = &track;
    probe.a = &a;
    probe.out = &r;
    IdaOptions io;
    io.t_end = 1.24;
    io.output_interval = 2e-3;
    io.rtol = 1e-6;
    io.atol = 1e-10;
    r.summary = IdaIntegrator(io).run(a, st.y, st.yp, &probe);
    r.steps = track.window_steps();
    return r;
  };
  const Run whole = run(false), win = run(true);
  ASSERT_TRUE(whole.summary.ok()) << whole.summary.report();
  ASSERT_TRUE(win.summary.ok()) << win.summary.report();
  EXPECT_EQ(win.steps, 9);  // floor(24.8 m / 2.5 m)
  EXPECT_EQ(win.summary.restarts, 0);
  ASSERT_EQ(whole.times.size(), win.times.size());
  double err[3][2] = {}, amp[2] = {0.0, 0.0};  // per point (1, 3.7, 6.5 m ahead), per direction
  for (std::size_t i = 0; i < whole.times.size(); ++i)
    for (std::size_t k = 0; k < 12; ++k) {
      double& e = err[k / 4][k % 2];
      e = std::max(e, std::abs(win.u[i][k] - whole.u[i][k]));
      amp[k % 2] = std::max(amp[k % 2], std::abs(whole.u[i][k]));
    }
  // The rail lags its deck by (f / f_n)^2 of its motion (RailFollowsSlowDeckMotionUnderIda:
  // 4.3e-6 m laterally, 7.8e-7 m vertically here). A re-seated node starts on the deck,
  // without that lag: a disturbance of at most the lag, at the front, that decays along the
  // rail (1 / beta = 0.54 m laterally, 0.72 m vertically) and in time (zeta 0.15 at
  // 141-200 Hz: 5-7.5 ms). Measured: lateral 2.2e-7, 4.7e-8, 1.9e-7 m at the three points,
  // vertical 4.5e-8, 5.0e-8, 1.3e-7 m (0.05 and 0.16 of the lag at most). Bound: a fifth
  // of the lag at every point. A node re-seated wrongly (at its old x, without the deck's
  // velocity, or left where it was) gives errors of the deck's own motion (mm).
  EXPECT_GT(amp[0], 9e-3);
  EXPECT_GT(amp[1], 4e-3);
  for (int p = 0; p < 3; ++p) {
    EXPECT_LT(err[p][0], 0.2 * 4.3e-6) << "point " << p;
    EXPECT_LT(err[p][1], 0.2 * 7.8e-7) << "point " << p;
  }
}

}  // namespace
}  // namespace railquake
