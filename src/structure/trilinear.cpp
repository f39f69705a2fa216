// The tri-linear skeleton and the Takeda-type hysteresis of a structure block (model.md
// section 5; Takeda, Sozen and Nielsen 1970; the tri-linear form as in Otani 1981). The law
// is a walk along a piecewise-linear path: from the committed point, in the direction of
// the motion, segment after segment (skeleton, unloading line, reloading line), each one
// ending at a kink where the next rule takes over. trial() walks a copy of the history,
// commit() keeps it, so both follow the same branch logic by construction.
#include "railquake/structure/trilinear.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "railquake/system/constants.h"

namespace railquake {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;

double sign_of(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }
bool finite_positive(double x) { return std::isfinite(x) && x > 0.0; }
std::string num(double x) { return std::to_string(x); }

}  // namespace

double TrilinearSkeleton::force(double d) const {
  const double dc = crack_displacement(), dy = yield_displacement();
  const double x = std::fabs(d);
  double f;
  if (x <= dc) f = k1 * x;
  else if (x <= dy) f = crack_force + k2 * (x - dc);
  else f = yield_force + k3 * (x - dy);
  return d < 0.0 ? -f : f;
}

bool TrilinearSkeleton::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) { if (error) *error = m; return false; };
  if (!finite_positive(k1)) return fail("k1 (" + num(k1) + ") must be > 0 and finite");
  if (!finite_positive(crack_force)) return fail("crack_force (" + num(crack_force) + ") must be > 0 and finite");
  if (!finite_positive(k2) || !(k2 < k1))
    return fail("k2 (" + num(k2) + ") must be in (0, k1 = " + num(k1) + ")");
  if (!std::isfinite(yield_force) || !(yield_force > crack_force))
    return fail("yield_force (" + num(yield_force) + ") must be finite and > crack_force (" + num(crack_force) + ")");
  if (!std::isfinite(k3) || !(k3 >= 0.0) || !(k3 < k2))
    return fail("k3 (" + num(k3) + ") must be in [0, k2 = " + num(k2) + ")");
  if (!std::isfinite(ultimate_ductility) || !(ultimate_ductility > 1.0))
    return fail("ultimate_ductility (" + num(ultimate_ductility) + ") must be finite and > 1");
  return true;
}

bool SkeletonRatios::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) { if (error) *error = m; return false; };
  // crack_ratio < 1 puts the crack below the yield force; yield_secant_ratio < 1 makes
  // K2 < K1 (K2 / K1 = r (1 - c) / (1 - c r) with c = crack_ratio, r = yield_secant_ratio).
  if (!(crack_ratio > 0.0 && crack_ratio < 1.0))
    return fail("crack_ratio (" + num(crack_ratio) + ") must be in (0, 1)");
  if (!(yield_secant_ratio > 0.0 && yield_secant_ratio < 1.0))
    return fail("yield_secant_ratio (" + num(yield_secant_ratio) + ") must be in (0, 1)");
  // K3 < K2: K3 / Ky = post_yield_ratio and K2 / Ky = (1 - c) / (1 - c r).
  const double k2_over_ky = (1.0 - crack_ratio) / (1.0 - crack_ratio * yield_secant_ratio);
  if (!(post_yield_ratio >= 0.0 && post_yield_ratio < k2_over_ky))
    return fail("post_yield_ratio (" + num(post_yield_ratio) + ") must be in [0, " + num(k2_over_ky) +
                ") (K3 below K2)");
  if (!std::isfinite(ultimate_ductility) || !(ultimate_ductility > 1.0))
    return fail("ultimate_ductility (" + num(ultimate_ductility) + ") must be finite and > 1");
  return true;
}

TrilinearSkeleton skeleton_from_block(double mass, double kh, double teq, const SkeletonRatios& ratios) {
  if (!finite_positive(mass)) throw std::invalid_argument("skeleton_from_block: mass (" + num(mass) + ") must be > 0");
  if (!finite_positive(kh)) throw std::invalid_argument("skeleton_from_block: kh (" + num(kh) + ") must be > 0");
  if (!finite_positive(teq)) throw std::invalid_argument("skeleton_from_block: teq (" + num(teq) + ") must be > 0");
  std::string error;
  if (!ratios.IsValid(&error)) throw std::invalid_argument("skeleton_from_block: " + error);
  // parameters.md "Structure": Fy = kh m g, Ky = m (2 pi / Teq)^2 (the secant at yield, so
  // Teq is the period of the block on it), K1 = Ky / yield_secant_ratio.
  const double omega = 2.0 * kPi / teq;
  const double ky = mass * omega * omega;
  const double fy = kh * mass * kStandardGravity;
  const double dy = fy / ky;
  TrilinearSkeleton s;
  s.k1 = ky / ratios.yield_secant_ratio;
  s.crack_force = ratios.crack_ratio * fy;
  s.yield_force = fy;
  const double dc = s.crack_force / s.k1;
  s.k2 = (fy - s.crack_force) / (dy - dc);  // through (dc, Fc) and (dy, Fy)
  s.k3 = ratios.post_yield_ratio * ky;
  s.ultimate_ductility = ratios.ultimate_ductility;
  if (!s.IsValid(&error)) throw std::invalid_argument("skeleton_from_block: " + error);
  return s;
}

// The history, and the rules that move it from one segment to the next.
struct TrilinearHysteresis::Path {
  const TrilinearSkeleton* sk;
  double alpha;
  double d, f, max_pos, max_neg;
  Branch branch;
  double side, line_d, line_f, line_k, target_d, target_f, resume_k;
  bool resume_skeleton;

  double excursion(double s) const { return s > 0.0 ? max_pos : -max_neg; }
  void reach(double x) {
    max_pos = std::max(max_pos, x);
    max_neg = std::min(max_neg, x);
  }

  // R2: Kr = (Fc + Fy) / (dc + dy), the slope of the line from one crack point to the
  // opposite yield point (Takeda et al. 1970), softened by (dy / d_m)^alpha once that side
  // has yielded; capped at K1 (never reached for a valid skeleton: the base value is a
  // mediant of K1 and Ky, both <= K1).
  double unloading_stiffness(double s) const {
    const double dc = sk->crack_displacement(), dy = sk->yield_displacement();
    double kr = (sk->crack_force + sk->yield_force) / (dc + dy);
    const double m = excursion(s);
    if (m > dy) kr *= std::pow(dy / m, alpha);
    return std::min(kr, sk->k1);
  }

  // R2 / R4: a reversal at the current point, the motion now going towards s. The side of
  // F_r is that of the branch left behind (-s), also where F_r = 0 (a reversal exactly at
  // the zero point of a reloading line gives a zero-length unloading line).
  void begin_unloading(double s, bool from_skeleton) {
    const double from_side = -s;
    resume_skeleton = from_skeleton;
    if (!from_skeleton) resume_k = line_k;  // target_d / target_f stay: R5 resumes them
    branch = Branch::unloading;
    side = from_side;
    line_d = d;
    line_f = f;
    line_k = unloading_stiffness(from_side);
  }
  double zero_point() const { return line_d - line_f / line_k; }

  // R3 at the zero point (d, 0), moving towards side s.
  void begin_reloading(double s) {
    const double dc = sk->crack_displacement();
    const double m = excursion(s);
    double td, tf;
    if (m > dc) { td = s * m; tf = sk->force(td); }
    else { td = s * dc; tf = s * sk->crack_force; }
    const double unloading_k = line_k;
    branch = Branch::reloading;
    side = s;
    line_d = d;
    line_f = 0.0;
    if ((td - d) * s > 0.0) {
      line_k = tf / (td - d);
      target_d = td;
      target_f = tf;
      return;
    }
    // The zero point lies at or beyond the target: the unloading line crossed the target's
    // displacement still carrying the force of the other side (with the default ratios:
    // unloading from dc < d_r < 1.64 dc). R3 has no line there; the unloading line goes on
    // through F = 0 until it meets the skeleton (continuous, no new slope).
    line_k = unloading_k;
    target_d = s * meeting_point(s * d, unloading_k);
    target_f = std::isfinite(target_d) ? sk->force(target_d) : s * kInfinity;
  }

  // Where the line k (x - x0), x measured outward on one side from x0 >= dc, meets the
  // skeleton (x > x0); infinity when it never does (k <= the skeleton's slope).
  double meeting_point(double x0, double k) const {
    const double dc = sk->crack_displacement(), dy = sk->yield_displacement();
    if (x0 < dy && k > sk->k2) {
      const double x = (sk->crack_force - sk->k2 * dc + k * x0) / (k - sk->k2);
      if (x <= dy) return x;
    }
    if (k > sk->k3) return std::max(x0, (sk->yield_force - sk->k3 * dy + k * x0) / (k - sk->k3));
    return kInfinity;
  }

  // The segment from the current point towards s: its far end and slope. False when a
  // reversal must first start a new line at the current point (then done here).
  bool segment(double s, double* end, double* k) {
    const double dc = sk->crack_displacement(), dy = sk->yield_displacement();
    switch (branch) {
      case Branch::virgin:  // R1: elastic both ways up to the crack point ahead
        *end = s * dc;
        *k = sk->k1;
        return true;
      case Branch::skeleton: {
        if (s != side) {
          // R1 still holds at the crack point itself (cracking needs d_m > dc).
          if (std::max(max_pos, -max_neg) <= dc) branch = Branch::virgin;
          else begin_unloading(s, true);
          return false;
        }
        const double x = std::fabs(d);
        if (x < dc) { *end = side * dc; *k = sk->k1; }
        else if (x < dy) { *end = side * dy; *k = sk->k2; }
        else { *end = side * kInfinity; *k = sk->k3; }
        return true;
      }
      case Branch::unloading:  // towards -side: to F = 0; towards side: back to its start (R5)
        *end = (s == side) ? line_d : zero_point();
        *k = line_k;
        return true;
      case Branch::reloading:
        if (s != side) { begin_unloading(s, false); return false; }
        *end = target_d;
        *k = line_k;
        return true;
    }
    return false;
  }

  // The force inside the current segment: from the line's anchor (not by increments), so
  // one big step and many small ones give the same numbers.
  double value(double x) const {
    switch (branch) {
      case Branch::virgin: return sk->k1 * x;
      case Branch::skeleton: return sk->force(x);
      case Branch::unloading:
      case Branch::reloading: return line_f + line_k * (x - line_d);
    }
    return 0.0;
  }

  // At the segment's far end: the exact kink value, then the rule that takes over. The
  // state at a kink is that of the next segment in the direction of motion.
  void arrive(double end, double s) {
    switch (branch) {
      case Branch::virgin:
        d = end; f = sk->force(end); reach(end);
        branch = Branch::skeleton;  // cracking
        side = s;
        return;
      case Branch::skeleton:
        d = end; f = sk->force(end); reach(end);
        return;
      case Branch::unloading:
        if (s == side) {  // R5: back at the start point
          d = line_d; f = line_f; reach(d);
          if (resume_skeleton) { branch = Branch::skeleton; return; }
          branch = Branch::reloading;  // the interrupted reloading line, from here on
          line_k = resume_k;
          return;
        }
        d = end; f = 0.0; reach(end);
        begin_reloading(s);
        return;
      case Branch::reloading:  // R3: at the target the skeleton resumes
        d = target_d; f = target_f; reach(d);
        branch = Branch::skeleton;
        side = s;
        return;
    }
  }
};

TrilinearHysteresis::TrilinearHysteresis(const TrilinearSkeleton& skeleton, double unloading_exponent)
    : skeleton_(skeleton), alpha_(unloading_exponent) {
  std::string error;
  if (!skeleton.IsValid(&error)) throw std::invalid_argument("TrilinearHysteresis: " + error);
  if (!(unloading_exponent >= 0.0 && unloading_exponent <= 1.0))
    throw std::invalid_argument("TrilinearHysteresis: unloading_exponent (" + num(unloading_exponent) +
                                ") must be in [0, 1]");
}

TrilinearHysteresis::Path TrilinearHysteresis::path() const {
  return Path{&skeleton_, alpha_, d_, f_, max_pos_, max_neg_, branch_, side_, line_d_, line_f_,
              line_k_, target_d_, target_f_, resume_k_, resume_skeleton_};
}

void TrilinearHysteresis::adopt(const Path& p) {
  d_ = p.d; f_ = p.f; max_pos_ = p.max_pos; max_neg_ = p.max_neg; branch_ = p.branch;
  side_ = p.side; line_d_ = p.line_d; line_f_ = p.line_f; line_k_ = p.line_k;
  target_d_ = p.target_d; target_f_ = p.target_f; resume_k_ = p.resume_k;
  resume_skeleton_ = p.resume_skeleton;
}

TrilinearHysteresis::Response TrilinearHysteresis::follow(double d, Path* p) const {
  *p = path();
  if (!std::isfinite(d)) return {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  // The motion's direction; at the committed point, the branch that continues the last one.
  double s = sign_of(d - d_);
  if (s == 0.0) s = direction_ != 0.0 ? direction_ : 1.0;
  // Each pass either starts a line at the current point or reaches a kink. The longest
  // chain (unloading back to its start, the resumed line to its target, the skeleton past
  // dy) has fewer than 10 passes; the bound only guards against a logic error.
  for (int pass = 0; pass < 32; ++pass) {
    double end = 0.0, k = 0.0;
    if (!p->segment(s, &end, &k)) continue;
    if ((end - d) * s > 0.0) {  // d lies inside this segment
      p->f = p->value(d);
      p->d = d;
      p->reach(d);
      return {p->f, k};
    }
    p->arrive(end, s);
  }
  return {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
}

TrilinearHysteresis::Response TrilinearHysteresis::trial(double d) const {
  Path p;
  return follow(d, &p);
}

void TrilinearHysteresis::commit(double d) {
  if (!std::isfinite(d)) throw std::invalid_argument("TrilinearHysteresis::commit: d (" + num(d) + ") must be finite");
  Path p;
  follow(d, &p);
  if (d != d_) direction_ = sign_of(d - d_);
  adopt(p);
}

void TrilinearHysteresis::reset() {
  d_ = f_ = 0.0;
  max_pos_ = max_neg_ = 0.0;
  branch_ = Branch::virgin;
  direction_ = side_ = 0.0;
  line_d_ = line_f_ = line_k_ = target_d_ = target_f_ = resume_k_ = 0.0;
  resume_skeleton_ = false;
}

double TrilinearHysteresis::ductility() const {
  return std::max(max_pos_, -max_neg_) / skeleton_.yield_displacement();
}
bool TrilinearHysteresis::cracked() const {
  return std::max(max_pos_, -max_neg_) > skeleton_.crack_displacement();
}
bool TrilinearHysteresis::yielded() const { return ductility() > 1.0; }
bool TrilinearHysteresis::ultimate_exceeded() const { return ductility() > skeleton_.ultimate_ductility; }

}  // namespace railquake
