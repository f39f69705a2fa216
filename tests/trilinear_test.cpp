// The tri-linear skeleton and its Takeda-type hysteresis (structure/trilinear.h; Takeda,
// Sozen and Nielsen 1970; Otani 1981), checked against closed forms worked out here from
// the rules R1-R5, not from the law's code: the skeleton of parameters.md's check block,
// a cyclic path through every rule, loop areas, the pure trial / commit design.
#include "railquake/structure/trilinear.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "options_support.h"

namespace railquake {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kG = 9.80665;  // standard gravity, written out: an independent check

// parameters.md's check block: 500 t, kh = 0.6, Teq = 0.7 s, default ratios.
struct Block {
  Block() = default;
  Block(const TrilinearSkeleton& s, double a) : sk(s), alpha(a) {}
  TrilinearSkeleton sk = skeleton_from_block(500e3, 0.6, 0.7);
  double alpha = 0.4;
  double K1 = sk.k1, K2 = sk.k2, K3 = sk.k3, Fc = sk.crack_force, Fy = sk.yield_force;
  double dc = Fc / K1, dy = dc + (Fy - Fc) / K2;
  double Kr0 = (Fc + Fy) / (dc + dy);  // R2
  // The skeleton by its three lines (header), odd in d.
  double skel(double d) const {
    const double x = std::fabs(d);
    const double f = x <= dc ? K1 * x : (x <= dy ? Fc + K2 * (x - dc) : Fy + K3 * (x - dy));
    return d < 0 ? -f : f;
  }
  // R2's Kr for a side whose excursion is dm.
  double kr(double dm) const { return dm > dy ? Kr0 * std::pow(dy / dm, alpha) : Kr0; }
};

std::string show(double x) {  // for RecordProperty: the measured numbers in the XML report
  std::ostringstream o;
  o.precision(3);
  o << std::scientific << x;
  return o.str();
}

struct Point {
  double d, f;
};

// F on a polyline whose vertices are in the order of a monotonic leg.
double on_polyline(const std::vector<Point>& v, double d) {
  for (std::size_t i = 0; i + 1 < v.size(); ++i) {
    const double lo = std::min(v[i].d, v[i + 1].d), hi = std::max(v[i].d, v[i + 1].d);
    if (d >= lo && d <= hi && hi > lo)
      return v[i].f + (v[i + 1].f - v[i].f) * (d - v[i].d) / (v[i + 1].d - v[i].d);
  }
  ADD_FAILURE() << "d = " << d << " is off the polyline";
  return 0.0;
}

// Commits n equal steps from the current displacement to `to`, returning the points.
std::vector<Point> drive(TrilinearHysteresis& law, double to, int n) {
  std::vector<Point> out;
  const double from = law.displacement();
  for (int i = 1; i <= n; ++i) {
    const double d = i == n ? to : from + (to - from) * i / n;
    law.commit(d);
    out.push_back({d, law.force()});
  }
  return out;
}
int steps_for(double from, double to, double h) {
  return std::max(1, static_cast<int>(std::ceil(std::fabs(to - from) / h)));
}

// The dissipated energy along committed points by the trapezoid rule.
double trapezoid(Point start, const std::vector<Point>& path) {
  double e = 0.0;
  Point a = start;
  for (const Point& b : path) {
    e += 0.5 * (a.f + b.f) * (b.d - a.d);
    a = b;
  }
  return e;
}
double polygon_area(const std::vector<Point>& v) {  // shoelace
  double a = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Point& p = v[i];
    const Point& q = v[(i + 1) % v.size()];
    a += p.d * q.f - q.d * p.f;
  }
  return 0.5 * std::fabs(a);
}

TEST(Trilinear, SkeletonFromBlockMatchesParametersCheck) {
  const Block b;
  // dy = kh g (Teq / 2 pi)^2 = 0.07303 m; the closed form is a few roundings away from the
  // code's Fy / Ky via dc + (Fy - Fc) / K2: 1e-12 relative.
  const double dy = 0.6 * kG * std::pow(0.7 / (2.0 * kPi), 2);
  EXPECT_NEAR(b.sk.yield_displacement(), dy, 1e-12 * dy);
  EXPECT_NEAR(b.sk.yield_displacement(), 0.073, 0.0005);  // parameters.md's "73 mm"
  const double ky = 500e3 * std::pow(2.0 * kPi / 0.7, 2);
  EXPECT_NEAR(b.Fy, 0.6 * 500e3 * kG, 1e-12 * b.Fy);
  EXPECT_NEAR(b.sk.secant_yield_stiffness(), ky, 1e-12 * ky);
  EXPECT_NEAR(ky / b.K1, 0.38, 1e-12);
  EXPECT_NEAR(b.Fc / b.Fy, 0.33, 1e-12);
  EXPECT_NEAR(b.K3 / ky, 0.02, 1e-12);
  // K2 / K1 = r (1 - c) / (1 - c r) = 0.2911 ("0.3 K1" in parameters.md, rounded).
  EXPECT_NEAR(b.K2 / b.K1, 0.38 * 0.67 / (1.0 - 0.33 * 0.38), 1e-12);
  EXPECT_NEAR(b.K2 / b.K1, 0.29, 0.002);
  // On the skeleton: Fc at dc, Fy at dy, Fy + 0.02 Ky dy = 1.02 Fy at 2 dy.
  EXPECT_NEAR(b.sk.force(b.dc), b.Fc, 1e-12 * b.Fy);
  EXPECT_NEAR(b.sk.force(dy), b.Fy, 1e-12 * b.Fy);
  EXPECT_NEAR(b.sk.force(2 * dy), 1.02 * b.Fy, 1e-12 * b.Fy);
  EXPECT_NEAR(b.sk.force(-2 * dy), -1.02 * b.Fy, 1e-12 * b.Fy);
  EXPECT_EQ(problem(b.sk), "");
}

TEST(Trilinear, MonotonicLoadingFollowsTheSkeleton) {
  const Block b;
  for (double s : {1.0, -1.0}) {
    TrilinearHysteresis law(b.sk);
    const auto path = drive(law, s * 5.0 * b.dy, 5000);
    for (const Point& p : path) {
      // Same lines, same arithmetic up to rounding: 1e-12 Fy.
      EXPECT_NEAR(p.f, b.skel(p.d), 1e-12 * b.Fy) << "d = " << p.d;
    }
    law.reset();
    for (double x : {0.5 * b.dc, 0.5 * (b.dc + b.dy), 3.0 * b.dy}) {
      const double k = x < b.dc ? b.K1 : (x < b.dy ? b.K2 : b.K3);
      EXPECT_NEAR(law.trial(s * x).stiffness, k, 1e-12 * b.K1);
    }
    // The right-hand slope at a kink in the direction of motion.
    EXPECT_EQ(law.trial(s * b.dc).stiffness, b.K2);
    law.commit(s * b.dc);
    EXPECT_EQ(law.trial(s * b.dc).stiffness, b.K2);  // continuing
    EXPECT_FALSE(law.cracked());                     // d_m = dc: not yet
    EXPECT_EQ(law.trial(0.5 * s * b.dc).stiffness, b.K1);  // so back is elastic (R1)
  }
}

TEST(Trilinear, BelowCrackingIsElasticWithoutHysteresis) {
  const Block b;
  TrilinearHysteresis law(b.sk);
  const double a = 0.9 * b.dc;
  std::vector<Point> path;
  for (double to : {a, -a, a, -a, 0.0}) {
    const auto leg = drive(law, to, 200);
    path.insert(path.end(), leg.begin(), leg.end());
  }
  for (const Point& p : path) EXPECT_NEAR(p.f, b.K1 * p.d, 1e-12 * b.Fc);
  // Zero energy over the closed cycles: each trapezoid term is exact on a line and the
  // terms cancel pairwise, so only rounding remains (1e-12 Fc dc).
  EXPECT_NEAR(trapezoid({0.0, 0.0}, path), 0.0, 1e-12 * b.Fc * b.dc);
  EXPECT_FALSE(law.cracked());
  EXPECT_EQ(law.trial(0.3 * b.dc).stiffness, b.K1);
  // Up to the crack point and back is still elastic (cracking needs |d| > dc).
  law.commit(b.dc);
  law.commit(0.0);
  EXPECT_NEAR(law.force(), 0.0, 1e-12 * b.Fc);
}

// The cyclic path of the brief, extended to cover R4 twice and R5 both ways; the expected
// polyline of each leg is worked out by hand from R1-R5.
struct Leg {
  double to;
  std::vector<Point> vertices;  // from the leg's start to its end
};

std::vector<Leg> cyclic_path(const Block& b) {
  const double dy = b.dy, dc = b.dc, Fc = b.Fc, Fy = b.Fy;
  auto S = [&](double d) { return b.skel(d); };
  auto zero = [](double dr, double fr, double k) { return dr - fr / k; };  // R2's d0
  std::vector<Leg> legs;
  // L1 0 -> 0.5 dy: the skeleton (R1, then cracked).
  const double FA = S(0.5 * dy);
  legs.push_back({0.5 * dy, {{0, 0}, {dc, Fc}, {0.5 * dy, FA}}});
  // L2 -> -0.5 dy: R2 with Kr0 (unyielded), R3 towards the crack point of the uncracked
  // negative side, then its skeleton.
  const double z1 = zero(0.5 * dy, FA, b.Kr0);
  legs.push_back({-0.5 * dy, {{0.5 * dy, FA}, {z1, 0}, {-dc, -Fc}, {-0.5 * dy, -FA}}});
  // L3 -> 2 dy: R2, R3 towards the positive side's excursion point (0.5 dy), skeleton.
  const double z2 = zero(-0.5 * dy, -FA, b.Kr0);
  const double F2 = S(2 * dy);
  legs.push_back({2 * dy, {{-0.5 * dy, -FA}, {z2, 0}, {0.5 * dy, FA}, {dy, Fy}, {2 * dy, F2}}});
  // L4 -> -2 dy: R2 yielded (Kr at 2 dy), R3 towards (-0.5 dy, -FA).
  const double z3 = zero(2 * dy, F2, b.kr(2 * dy));
  legs.push_back({-2 * dy, {{2 * dy, F2}, {z3, 0}, {-0.5 * dy, -FA}, {-dy, -Fy}, {-2 * dy, -F2}}});
  // L5 -> 3 dy.
  const double z4 = zero(-2 * dy, -F2, b.kr(2 * dy));
  const double F3 = S(3 * dy);
  legs.push_back({3 * dy, {{-2 * dy, -F2}, {z4, 0}, {2 * dy, F2}, {3 * dy, F3}}});
  // L6 -> dy: R2 (Kr at 3 dy) past F = 0 onto R3's line towards (-2 dy, -F2).
  const double z5 = zero(3 * dy, F3, b.kr(3 * dy));
  const double P6 = -F2 * (z5 - dy) / (z5 + 2 * dy);
  legs.push_back({dy, {{3 * dy, F3}, {z5, 0}, {dy, P6}}});
  // L7 -> 2.5 dy: R4 on that reloading line: R2 from (dy, P6) with the negative side's Kr
  // (excursion 2 dy), then R3 towards (3 dy, F3).
  const double z6 = zero(dy, P6, b.kr(2 * dy));
  const double P7 = F3 * (2.5 * dy - z6) / (3 * dy - z6);
  legs.push_back({2.5 * dy, {{dy, P6}, {z6, 0}, {2.5 * dy, P7}}});
  // L8 -> -dy: R4 again (positive side, Kr at 3 dy), R3 towards (-2 dy, -F2).
  const double z7 = zero(2.5 * dy, P7, b.kr(3 * dy));
  const double P8 = -F2 * (z7 + dy) / (z7 + 2 * dy);
  legs.push_back({-dy, {{2.5 * dy, P7}, {z7, 0}, {-dy, P8}}});
  // L9 -> -0.8 dy: R4: unloading from (-dy, P8), Kr at 2 dy, stopping before F = 0.
  const double P9 = P8 + b.kr(2 * dy) * 0.2 * dy;
  legs.push_back({-0.8 * dy, {{-dy, P8}, {-0.8 * dy, P9}}});
  // L10 -> -1.5 dy: R5: back along that unloading line to its start, then on towards the
  // target of the negative side, (-2 dy, -F2): the reloading line from z7 again.
  const double P10 = -F2 * (z7 + 1.5 * dy) / (z7 + 2 * dy);
  legs.push_back({-1.5 * dy, {{-0.8 * dy, P9}, {-dy, P8}, {-1.5 * dy, P10}}});
  // L11 -> -2.5 dy: to the target, then the skeleton.
  const double F25 = S(2.5 * dy);
  legs.push_back({-2.5 * dy, {{-1.5 * dy, P10}, {-2 * dy, -F2}, {-2.5 * dy, -F25}}});
  // L12 -> -1.8 dy: R2 from the skeleton (Kr at 2.5 dy), before F = 0.
  const double P12 = -F25 + b.kr(2.5 * dy) * 0.7 * dy;
  legs.push_back({-1.8 * dy, {{-2.5 * dy, -F25}, {-1.8 * dy, P12}}});
  // L13 -> -3 dy: R5 from an unloading line that started on the skeleton: the skeleton.
  legs.push_back({-3 * dy, {{-1.8 * dy, P12}, {-2.5 * dy, -F25}, {-3 * dy, -F3}}});
  // L14 -> 0: R2 (Kr at 3 dy), R3 towards (3 dy, F3).
  const double z8 = zero(-3 * dy, -F3, b.kr(3 * dy));
  const double P14 = F3 * (0 - z8) / (3 * dy - z8);
  legs.push_back({0.0, {{-3 * dy, -F3}, {z8, 0}, {0.0, P14}}});
  // L15 -> -3.5 dy: R4 (Kr at 3 dy) through F = 0, R3 towards (-3 dy, -F3), skeleton.
  const double z9 = zero(0.0, P14, b.kr(3 * dy));
  legs.push_back({-3.5 * dy, {{0.0, P14}, {z9, 0}, {-3 * dy, -F3}, {-3.5 * dy, S(-3.5 * dy)}}});
  return legs;
}

TEST(Trilinear, CyclicPathMatchesTheRulesWorkedByHand) {
  const Block b;
  const auto legs = cyclic_path(b);
  // The hand-worked points must be what the legs say they are (the rule's preconditions).
  ASSERT_GT(legs[1].vertices[1].d, -b.dc);   // L2: zero point before the crack point
  ASSERT_LT(legs[8].vertices[1].f, 0.0);     // L9 stops before F = 0
  ASSERT_LT(legs[11].vertices[1].f, 0.0);    // L12 too
  TrilinearHysteresis law(b.sk);
  double max_error = 0.0, max_slope_error = 0.0;
  for (std::size_t i = 0; i < legs.size(); ++i) {
    const Leg& leg = legs[i];
    ASSERT_NEAR(law.displacement(), leg.vertices.front().d, 1e-15);
    const double from = law.displacement();
    const int n = steps_for(from, leg.to, 0.01 * b.dy);
    for (int j = 1; j <= n; ++j) {
      const double d = j == n ? leg.to : from + (leg.to - from) * j / n;
      // The slope trial() gives against the polyline's, away from its vertices (where the
      // right-hand rule picks one side).
      bool near_vertex = false;
      for (const Point& v : leg.vertices) near_vertex |= std::fabs(d - v.d) < 1e-9 * b.dy;
      const auto r = law.trial(d);
      if (!near_vertex) {
        const double h = 1e-6 * b.dy;
        const double s = leg.to > from ? 1.0 : -1.0;
        const double slope = (on_polyline(leg.vertices, d) - on_polyline(leg.vertices, d - s * h)) / (s * h);
        max_slope_error = std::max(max_slope_error, std::fabs(r.stiffness - slope) / b.K1);
      }
      law.commit(d);
      const double expected = on_polyline(leg.vertices, d);
      max_error = std::max(max_error, std::fabs(law.force() - expected) / b.Fy);
      // Exact piecewise-linear arithmetic on both sides: 1e-9 Fy is rounding with margin
      // (measured: about 1e-15).
      ASSERT_NEAR(law.force(), expected, 1e-9 * b.Fy) << "leg " << i + 1 << ", d / dy = " << d / b.dy;
    }
    EXPECT_NEAR(law.force(), leg.vertices.back().f, 1e-9 * b.Fy) << "leg " << i + 1;
  }
  // A finite difference over 1e-6 dy of the hand polyline: rounding of ~1e-16 Fy / 1e-6 dy
  // gives ~1e-9 K1; segments shorter than h near a vertex are skipped above.
  EXPECT_LT(max_slope_error, 1e-6);
  RecordProperty("max_force_error_over_Fy", show(max_error));
  RecordProperty("max_slope_error_over_K1", show(max_slope_error));
  EXPECT_NEAR(law.max_positive(), 3.0 * b.dy, 1e-15);
  EXPECT_NEAR(law.max_negative(), -3.5 * b.dy, 1e-15);
  EXPECT_TRUE(law.cracked());
  EXPECT_TRUE(law.yielded());
  EXPECT_NEAR(law.ductility(), 3.5, 1e-12);
}

TEST(Trilinear, BigStepsGiveTheSameForcesAsSmallSteps) {
  // One commit per leg crosses several segments at once (unloading, F = 0, reloading, the
  // skeleton); as long as no reversal falls inside a step the history is the same.
  const Block b;
  const auto legs = cyclic_path(b);
  TrilinearHysteresis fine(b.sk), coarse(b.sk), medium(b.sk);
  double worst = 0.0;
  for (const Leg& leg : legs) {
    drive(fine, leg.to, 1000);
    drive(medium, leg.to, 3);
    coarse.commit(leg.to);
    for (const TrilinearHysteresis* law : {&medium, &coarse}) {
      worst = std::max(worst, std::fabs(law->force() - fine.force()) / b.Fy);
      EXPECT_EQ(law->max_positive(), fine.max_positive());
      EXPECT_EQ(law->max_negative(), fine.max_negative());
      // And the same future: trials on both sides of the committed point.
      for (double x : {-3.0, -1.2, -0.4, 0.1, 0.7, 1.9, 3.3}) {
        const auto a = law->trial(x * b.dy), c = fine.trial(x * b.dy);
        worst = std::max(worst, std::fabs(a.force - c.force) / b.Fy);
        EXPECT_NEAR(a.stiffness, c.stiffness, 1e-12 * b.K1);
      }
    }
  }
  // Forces are evaluated from the lines' anchors, not by increments: the same to rounding
  // (1e-12 Fy; measured: 0).
  EXPECT_LT(worst, 1e-12);
  RecordProperty("max_big_vs_small_step_difference_over_Fy", show(worst));
}

TEST(Trilinear, RandomReversalsStayBoundedAndAgreeAcrossStepSizes) {
  // 400 reversals (a fixed-seed LCG: reproducible everywhere): targets anywhere in +-4 dy,
  // and small moves of up to 0.3 dy from the current point, so that inner loops (R4, R5)
  // occur. Each leg is committed in 1 to 40 steps and, in a second
  // law, in one step. Invariants: the force stays within the skeleton force at each side's
  // target, S(max(d_m, dc)) (R3's lines aim at those points, R2's only lower |F|; 1e-12 Fy
  // for rounding), and both histories agree (1e-12 Fy; measured: 0, since forces come from
  // the same anchors). Twice: the check block, and a strongly hardening skeleton with
  // alpha = 1 where the softened Kr falls below K3 (the zero-point rule's line may then
  // never meet the skeleton).
  TrilinearSkeleton hard;
  hard.k1 = 1.0; hard.crack_force = 0.1; hard.k2 = 0.9; hard.yield_force = 1.0; hard.k3 = 0.85;
  for (const Block& b : {Block{}, Block{hard, 1.0}}) {
    unsigned long long state = 12345;
    auto uniform = [&] {
      state = state * 6364136223846793005ULL + 1442695040888963407ULL;
      return static_cast<double>(state >> 11) / 9007199254740992.0;  // [0, 1)
    };
    TrilinearHysteresis fine(b.sk, b.alpha), coarse(b.sk, b.alpha);
    double worst = 0.0, worst_bound = 0.0;
    int inner = 0;
    for (int i = 0; i < 400; ++i) {
      const bool small = uniform() < 0.4;
      inner += small;
      // It starts just past cracking, where zero points fall beyond the opposite target.
      const double prefix[] = {1.2, -1.5, 1.25, -1.0, 1.6, -1.3};
      const double to = i < 6 ? prefix[i] * b.dc
                              : (small ? fine.displacement() + 0.3 * b.dy * (2 * uniform() - 1) : 4.0 * b.dy * (2 * uniform() - 1));
      for (const Point& p : drive(fine, to, 1 + static_cast<int>(40 * uniform()))) {
        ASSERT_TRUE(std::isfinite(p.f));
        const double above = p.f - b.skel(std::max(fine.max_positive(), b.dc)),
                     below = b.skel(std::min(fine.max_negative(), -b.dc)) - p.f;
        worst_bound = std::max({worst_bound, above / b.Fy, below / b.Fy});
      }
      coarse.commit(to);
      worst = std::max(worst, std::fabs(fine.force() - coarse.force()) / b.Fy);
    }
    EXPECT_GT(inner, 100);
    EXPECT_LT(worst_bound, 1e-12);
    EXPECT_LT(worst, 1e-12);
    EXPECT_TRUE(fine.yielded());
    RecordProperty(b.alpha == 1.0 ? "random_hard_big_vs_small_over_Fy" : "random_big_vs_small_over_Fy", show(worst));
  }
}

TEST(Trilinear, ZeroPointBeyondTheTargetContinuesTheUnloadingLine) {
  // Unloading from just past the crack point: the line of slope Kr0 reaches F = 0 beyond
  // -dc, behind R3's target (-dc, -Fc); the unloading line goes on to the skeleton (the
  // precision stated in the header).
  const Block b;
  TrilinearHysteresis law(b.sk);
  const double dr = 1.2 * b.dc, Fr = b.skel(dr);
  drive(law, dr, 100);
  const double z = dr - Fr / b.Kr0;
  ASSERT_LT(z, -b.dc);
  // Fr - Kr0 (dr + x) = -(Fc + K2 (x - dc)) at x = |d| on the negative K2 line.
  const double x = (Fr - b.Kr0 * dr + b.Fc - b.K2 * b.dc) / (b.Kr0 - b.K2);
  ASSERT_GT(x, -z);
  ASSERT_LT(x, b.dy);
  const std::vector<Point> expected{{dr, Fr}, {-x, -b.skel(x)}, {-b.dy, -b.Fy}, {-2 * b.dy, b.skel(-2 * b.dy)}};
  const auto path = drive(law, -2 * b.dy, 2000);
  for (const Point& p : path) EXPECT_NEAR(p.f, on_polyline(expected, p.d), 1e-9 * b.Fy);
  // From the crack point itself the line ends exactly at the opposite yield point (Kr0 is
  // the slope from (dc, Fc) to (-dy, -Fy)): the rule meets R3's yield-point intuition.
  TrilinearHysteresis at_crack(b.sk);
  at_crack.commit(b.dc * (1 + 1e-12));
  const auto end = at_crack.trial(-b.dy);
  EXPECT_NEAR(end.force, -b.Fy, 1e-9 * b.Fy);
}

TEST(Trilinear, NumbersTheHeaderQuotes) {
  // The header's precisions quote, for the default ratios: zero points beyond -dc after
  // unloading from dc < d_r < 1.64 dc, and a reloading line of 1.21 K1 towards the crack
  // point after unloading from 0.5 dy.
  const Block b;
  auto zero_after = [&](double dr) { return dr - b.skel(dr) / b.Kr0; };  // R2 from the skeleton
  EXPECT_LT(zero_after(1.64 * b.dc), -b.dc);
  EXPECT_GT(zero_after(1.65 * b.dc), -b.dc);
  TrilinearHysteresis law(b.sk);
  law.commit(0.5 * b.dy);
  const double z = zero_after(0.5 * b.dy);
  const auto r = law.trial(0.5 * (z - b.dc));  // half-way along the reloading line
  EXPECT_NEAR(r.stiffness / b.K1, 1.21, 0.005);
  EXPECT_NEAR(r.stiffness, b.Fc / (b.dc + z), 1e-12 * b.K1);
}

TEST(Trilinear, ZeroPointRuleWhoseLineNeverMeetsTheSkeleton) {
  // A strongly hardening skeleton with alpha = 1: after 3 dy, Kr = Kr0 / 3 < K3, so the
  // unloading line that passes F = 0 beyond -dc never meets the skeleton; it goes on, and
  // R4 / R5 on it behave as on any line (1e-9 Fy: exact arithmetic, rounding only).
  TrilinearSkeleton hard;
  hard.k1 = 1.0; hard.crack_force = 0.1; hard.k2 = 0.9; hard.yield_force = 1.0; hard.k3 = 0.85;
  const Block b(hard, 1.0);
  TrilinearHysteresis law(b.sk, b.alpha);
  drive(law, 3 * b.dy, 100);
  const double dm = 3 * b.dy, Fr = b.skel(dm), kr = b.Kr0 / 3;
  ASSERT_LT(dm - Fr / kr, -b.dc);
  ASSERT_LT(kr, b.K3);
  auto line = [&](double d) { return Fr + kr * (d - dm); };
  for (const Point& p : drive(law, -8 * b.dy, 500)) EXPECT_NEAR(p.f, line(p.d), 1e-9 * b.Fy);
  EXPECT_NEAR(law.trial(-8 * b.dy).stiffness, kr, 1e-12);
  const double F8 = line(-8 * b.dy), kr8 = b.Kr0 / 8;  // R4 from there, the negative side's Kr
  drive(law, -7 * b.dy, 50);
  EXPECT_NEAR(law.force(), F8 + kr8 * b.dy, 1e-9 * b.Fy);
  drive(law, -9 * b.dy, 50);  // R5: back to (-8 dy, F8), then on along the line
  EXPECT_NEAR(law.force(), line(-9 * b.dy), 1e-9 * b.Fy);
  EXPECT_GT(law.force(), b.skel(-9 * b.dy));  // inside the skeleton
}

TEST(Trilinear, LoopAreaIsTheEnergyDissipatedPerCycle) {
  const Block b;
  auto loop_vertices = [&](double da) {
    // Stabilised loop at +-da after a first excursion there: R2 from each tip with Kr(da),
    // R3 towards the other tip (the excursion point), a parallelogram.
    const double F = b.skel(da), z = da - F / b.kr(da);
    return std::vector<Point>{{da, F}, {z, 0.0}, {-da, -F}, {-z, 0.0}};
  };
  auto first_excursion = [&](TrilinearHysteresis& law, double da) {
    drive(law, da, 100);
    drive(law, -da, 200);
  };
  // Steps that hit the kinks (the zero points, passed as waypoints in the same direction):
  // the trapezoid rule is exact on each linear piece, so only rounding remains (1e-9).
  const double da = 2.0 * b.dy;
  const auto v = loop_vertices(da);
  const double area = polygon_area(v);
  {
    TrilinearHysteresis law(b.sk);
    first_excursion(law, da);
    const Point start{law.displacement(), law.force()};
    std::vector<Point> path;
    for (double to : {-v[1].d, da, v[1].d, -da}) {
      const auto leg = drive(law, to, steps_for(law.displacement(), to, 0.01 * b.dy));
      path.insert(path.end(), leg.begin(), leg.end());
    }
    const double e = trapezoid(start, path);
    EXPECT_GT(e, 0.0);
    EXPECT_NEAR(e, area, 1e-9 * area);
    RecordProperty("loop_area_2dy_over_Fy_dy", show(area / (b.Fy * b.dy)));
    RecordProperty("loop_trapezoid_relative_error", show(std::fabs(e - area) / area));
  }
  // Uniform steps that miss the kinks: each kink inside a step of width h costs at most
  // |dk| h^2 / 8 (the chord error of a single kink), two kinks per cycle.
  {
    TrilinearHysteresis law(b.sk);
    first_excursion(law, da);
    const Point start{law.displacement(), law.force()};
    const double h = 2 * da / 397;  // 397 steps per half cycle: no step ends on +-z
    std::vector<Point> path;
    for (double to : {da, -da}) {
      const auto leg = drive(law, to, 397);
      path.insert(path.end(), leg.begin(), leg.end());
    }
    const double k_reload = v[0].f / (v[0].d - v[3].d);
    const double bound = 2 * std::fabs(b.kr(da) - k_reload) * h * h / 8;
    const double e = trapezoid(start, path);
    EXPECT_LE(std::fabs(e - area), bound + 1e-9 * area);
    RecordProperty("uniform_step_error_over_bound", show(std::fabs(e - area) / bound));
  }
  // The law's energy per stabilised cycle (kinks hit, as above): positive, equal to the
  // loop's area, and growing with the amplitude, from below yield to well past it.
  double previous = 0.0;
  for (double mu : {0.6, 1.2, 1.5, 2.0, 3.0, 5.0}) {
    const double a = mu * b.dy;
    const auto w = loop_vertices(a);
    TrilinearHysteresis law(b.sk);
    first_excursion(law, a);
    const Point start{law.displacement(), law.force()};
    std::vector<Point> path;
    for (double to : {-w[1].d, a, w[1].d, -a}) {
      const auto leg = drive(law, to, steps_for(law.displacement(), to, 0.01 * b.dy));
      path.insert(path.end(), leg.begin(), leg.end());
    }
    const double e = trapezoid(start, path);
    EXPECT_NEAR(e, polygon_area(w), 1e-9 * polygon_area(w)) << "mu = " << mu;
    EXPECT_GT(e, previous) << "mu = " << mu;
    previous = e;
  }
}

TEST(Trilinear, UltimateDuctilityIsReportedNotAnError) {
  const Block b;
  TrilinearHysteresis law(b.sk);
  drive(law, 9.9 * b.dy, 990);
  EXPECT_FALSE(law.ultimate_exceeded());
  EXPECT_NEAR(law.ductility(), 9.9, 1e-12);
  drive(law, 10.5 * b.dy, 60);
  EXPECT_TRUE(law.ultimate_exceeded());
  EXPECT_NEAR(law.ductility(), 10.5, 1e-12);
  // The law goes on with K3 beyond d_u.
  EXPECT_NEAR(law.force(), b.Fy + b.K3 * 9.5 * b.dy, 1e-12 * b.Fy);
  EXPECT_EQ(law.trial(11 * b.dy).stiffness, b.K3);
  // The negative side counts as well.
  TrilinearHysteresis other(b.sk);
  other.commit(-10.2 * b.dy);
  EXPECT_TRUE(other.ultimate_exceeded());
  EXPECT_NEAR(other.ductility(), 10.2, 1e-12);
  other.reset();
  EXPECT_FALSE(other.ultimate_exceeded());
  EXPECT_FALSE(other.cracked());
  EXPECT_EQ(other.force(), 0.0);
}

struct Snapshot {
  double d, f, max_pos, max_neg, ductility;
  bool cracked, yielded, ultimate;
  std::vector<double> probes;
  bool operator==(const Snapshot&) const = default;
};
Snapshot snapshot(const TrilinearHysteresis& law, double dy) {
  Snapshot s{law.displacement(), law.force(), law.max_positive(), law.max_negative(), law.ductility(),
             law.cracked(), law.yielded(), law.ultimate_exceeded(), {}};
  for (double x = -4.0; x <= 4.0; x += 0.37) {
    const auto r = law.trial(x * dy);
    s.probes.push_back(r.force);
    s.probes.push_back(r.stiffness);
  }
  return s;
}

TEST(Trilinear, TrialIsPureAndAtTheCommittedPointGivesTheCommittedForce) {
  const Block b;
  const auto legs = cyclic_path(b);
  TrilinearHysteresis law(b.sk);
  for (const Leg& leg : legs) {
    drive(law, leg.to, 7);
    const Snapshot before = snapshot(law, b.dy);
    for (int i = 0; i < 50; ++i) law.trial((-5.0 + 0.21 * i) * b.dy);
    EXPECT_TRUE(snapshot(law, b.dy) == before);  // bitwise: nothing changed
    EXPECT_EQ(law.trial(law.displacement()).force, law.force());
  }
  // At the committed point: the stiffness of the branch continuing the last motion.
  law.reset();
  law.commit(2 * b.dy);
  EXPECT_EQ(law.trial(2 * b.dy).stiffness, b.K3);        // the skeleton
  law.commit(1.8 * b.dy);
  EXPECT_NEAR(law.trial(1.8 * b.dy).stiffness, b.kr(2 * b.dy), 1e-12 * b.K1);  // unloading
  law.commit(0.0);                                      // past F = 0: reloading to -dc
  const double z = 2 * b.dy - b.skel(2 * b.dy) / b.kr(2 * b.dy);
  ASSERT_GT(z, 0.0);
  EXPECT_NEAR(law.trial(0.0).stiffness, b.Fc / (b.dc + z), 1e-12 * b.K1);  // (z, 0) to (-dc, -Fc)
  // A NaN trial gives NaN and changes nothing; a NaN commit is refused.
  const Snapshot before = snapshot(law, b.dy);
  EXPECT_TRUE(std::isnan(law.trial(std::nan("")).force));
  EXPECT_THROW(law.commit(std::nan("")), std::invalid_argument);
  EXPECT_TRUE(snapshot(law, b.dy) == before);
}

TEST(Trilinear, TrialIsContinuousAndItsStiffnessIsItsSlope) {
  // From committed states all along the cyclic path: scan trial(d) over +-4 dy. Continuity:
  // between scan points at most one kink, so the chord lies between the two slopes
  // (margin 1e-9 for rounding). Slope: the one-sided difference over 1e-5 dy of a linear
  // piece is exact to rounding (~1e-16 Fy / 1e-5 dy, i.e. ~1e-10 K1; checked to 1e-7).
  const Block b;
  const auto legs = cyclic_path(b);
  TrilinearHysteresis law(b.sk);
  double worst_slope = 0.0;
  int checked = 0;
  for (const Leg& leg : legs) {
    drive(law, leg.to, 5);
    const double step = 1e-3 * b.dy, h = 1e-5 * b.dy;
    auto previous = law.trial(-4 * b.dy);
    for (double d = -4 * b.dy + step; d <= 4 * b.dy; d += step) {
      const auto r = law.trial(d);
      const double chord = (r.force - previous.force) / step;
      const double lo = std::min(r.stiffness, previous.stiffness), hi = std::max(r.stiffness, previous.stiffness);
      EXPECT_GE(chord, lo - 1e-9 * b.K1) << "d / dy = " << d / b.dy;
      EXPECT_LE(chord, hi + 1e-9 * b.K1) << "d / dy = " << d / b.dy;
      previous = r;
      // The direction of motion from the committed point decides the right-hand side.
      const double s = d >= law.displacement() ? 1.0 : -1.0;
      const auto ahead = law.trial(d + s * h), mid = law.trial(d + 0.5 * s * h);
      if (ahead.stiffness == r.stiffness && mid.stiffness == r.stiffness) {
        worst_slope = std::max(worst_slope, std::fabs((ahead.force - r.force) / (s * h) - r.stiffness) / b.K1);
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 100000);
  EXPECT_LT(worst_slope, 1e-7);
  RecordProperty("max_stiffness_vs_difference_over_K1", show(worst_slope));
}

TEST(Trilinear, InvalidInputsAreRefusedNamingTheField) {
  const TrilinearSkeleton good = Block{}.sk;
  auto with = [&](auto change) { TrilinearSkeleton s = good; change(s); return problem(s); };
  EXPECT_NE(with([](auto& s) { s.k1 = 0.0; }).find("k1"), std::string::npos);
  EXPECT_NE(with([](auto& s) { s.k1 = std::nan(""); }).find("k1"), std::string::npos);
  EXPECT_NE(with([](auto& s) { s.crack_force = -1.0; }).find("crack_force"), std::string::npos);
  EXPECT_NE(with([](auto& s) { s.k2 = s.k1; }).find("k2"), std::string::npos);
  EXPECT_NE(with([](auto& s) { s.k2 = 0.0; }).find("k2"), std::string::npos);
  EXPECT_NE(with([](auto& s) { s.yield_force = s.crack_force; }).find("yield_force"), std::string::npos);
  EXPECT_NE(with([](auto& s) { s.k3 = s.k2; }).find("k3"), std::string::npos);
  EXPECT_NE(with([](auto& s) { s.k3 = -1.0; }).find("k3"), std::string::npos);
  EXPECT_NE(with([](auto& s) { s.ultimate_ductility = 1.0; }).find("ultimate_ductility"), std::string::npos);
  // The message carries the value as well.
  EXPECT_NE(with([](auto& s) { s.crack_force = -1.0; }).find("-1.0"), std::string::npos);

  auto ratio = [](auto change) { SkeletonRatios r; change(r); return problem(r); };
  EXPECT_EQ(problem(SkeletonRatios{}), "");
  EXPECT_NE(ratio([](auto& r) { r.crack_ratio = 1.0; }).find("crack_ratio"), std::string::npos);
  EXPECT_NE(ratio([](auto& r) { r.crack_ratio = 0.0; }).find("crack_ratio"), std::string::npos);
  EXPECT_NE(ratio([](auto& r) { r.yield_secant_ratio = 1.0; }).find("yield_secant_ratio"), std::string::npos);
  EXPECT_NE(ratio([](auto& r) { r.yield_secant_ratio = std::nan(""); }).find("yield_secant_ratio"), std::string::npos);
  EXPECT_NE(ratio([](auto& r) { r.post_yield_ratio = 0.8; }).find("post_yield_ratio"), std::string::npos);
  EXPECT_NE(ratio([](auto& r) { r.post_yield_ratio = -0.01; }).find("post_yield_ratio"), std::string::npos);
  EXPECT_NE(ratio([](auto& r) { r.ultimate_ductility = 0.5; }).find("ultimate_ductility"), std::string::npos);

  auto message = [](auto f) {
    try { f(); } catch (const std::invalid_argument& e) { return std::string(e.what()); }
    return std::string("no exception");
  };
  EXPECT_NE(message([] { skeleton_from_block(0.0, 0.6, 0.7); }).find("mass"), std::string::npos);
  EXPECT_NE(message([] { skeleton_from_block(5e5, -0.6, 0.7); }).find("kh"), std::string::npos);
  EXPECT_NE(message([] { skeleton_from_block(5e5, 0.6, 0.0); }).find("teq"), std::string::npos);
  SkeletonRatios bad;
  bad.crack_ratio = 1.5;
  EXPECT_NE(message([&] { skeleton_from_block(5e5, 0.6, 0.7, bad); }).find("crack_ratio"), std::string::npos);
  EXPECT_NE(message([&] { TrilinearHysteresis(good, -0.1); }).find("unloading_exponent"), std::string::npos);
  EXPECT_NE(message([&] { TrilinearHysteresis(good, 1.5); }).find("unloading_exponent"), std::string::npos);
  EXPECT_NE(message([&] { TrilinearHysteresis(good, std::nan("")); }).find("unloading_exponent"), std::string::npos);
  TrilinearSkeleton broken = good;
  broken.k3 = 2 * good.k2;
  EXPECT_NE(message([&] { TrilinearHysteresis law(broken); }).find("k3"), std::string::npos);
  EXPECT_NO_THROW(TrilinearHysteresis(good, 0.0));
  EXPECT_NO_THROW(TrilinearHysteresis(good, 1.0));
}

}  // namespace
}  // namespace railquake
