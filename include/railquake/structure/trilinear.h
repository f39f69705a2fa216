// The tri-linear hysteresis of a reinforced-concrete structure block (model.md section 5):
// a symmetric skeleton through the crack point and the yield point, with the unloading and
// reloading rules of Takeda, Sozen and Nielsen (1970) as simplified for tri-linear skeletons
// (e.g. Otani 1981). A pure law: trial(d) gives the force and tangent at a trial
// displacement from the committed history (no side effect, so a Newton iteration may call
// it freely); commit(d) moves the history there (only after an accepted step).
//
// Skeleton (symmetric in +-d):  F = K1 d                       for |d| <= dc  (uncracked)
//                               F = Fc + K2 (|d| - dc)         for dc < |d| <= dy
//                               F = Fy + K3 (|d| - dy)         beyond         (yielded)
// with dc = Fc / K1 and dy = dc + (Fy - Fc) / K2.
//
// Rules (side + is d > 0; d_m+ / d_m- = the largest excursion reached on each side, at
// least dc once that side has cracked):
//   R1 While no side has cracked the law is elastic (K1 both ways, no hysteresis).
//   R2 Unloading: at a reversal of the direction of d at the point (d_r, F_r), the force
//      follows a line of stiffness Kr until F = 0:
//        Kr = (Fc + Fy) / (dc + dy)                        if the side of F_r has not yielded,
//        Kr = (Fc + Fy) / (dc + dy) * (dy / d_m)^alpha     if it has (d_m its excursion),
//      alpha = unloading_exponent (0.4). Kr is capped at K1.
//   R3 Reloading: past F = 0 (at d0), a straight line from (d0, 0) towards the target of the
//      side it moves to: the skeleton point at that side's largest excursion if that side
//      has cracked, else that side's crack point (+-dc, +-Fc). At the target: the skeleton.
//   R4 A reversal on a reloading line, before its target: unloading from there by R2.
//   R5 A reversal on an unloading line, before F = 0: back along the same line; past its
//      start point (d_r, F_r), a line from there towards the target of that side (R3's
//      target: it is (d_r, F_r) itself when the unloading started on the skeleton, so
//      the skeleton resumes).
// Precisions (choices made here where the rules above leave one open):
//   - d_m is the largest |d| reached on a side, on any branch; the side has cracked once
//     d_m > dc, yielded once d_m > dy (so Kr is continuous in d_m).
//   - R3 when the zero point d0 lies at or beyond that target (the unloading line crossed
//     the target's displacement still carrying the other side's force; with the default
//     ratios, unloading from dc < d_r < 1.64 dc towards an uncracked side): the unloading
//     line goes on through F = 0 until it meets the skeleton (never, if Kr <= K3 there:
//     then it just goes on).
//   - R3 towards a crack point from a zero point just short of it is steeper than K1
//     (1.21 K1 after unloading from 0.5 dy with the default ratios, unbounded as d0 nears
//     the crack point): that is the rule as stated, kept.
//   - R5's target is that of the reloading line the unloading interrupted (the R3 target
//     wherever that is defined, so the path retraces the line it left).
//   - A state committed exactly at a kink is that of the segment that follows it in the
//     direction of motion (e.g. at d0 it is on the reloading line).
// The ultimate point (d_u = ultimate_ductility * dy) ends the stated skeleton: beyond it the
// law continues with K3 and ultimate_exceeded() reports it (the block's capacity is
// exhausted: a result to report, not an error).
#pragma once

#include <string>

namespace railquake {

struct TrilinearSkeleton {
  double k1 = 0.0;           // initial stiffness, N/m (or N m/rad for a rotation)
  double crack_force = 0.0;  // Fc > 0
  double k2 = 0.0;           // post-crack stiffness, 0 < K2 < K1
  double yield_force = 0.0;  // Fy > Fc
  double k3 = 0.0;           // post-yield stiffness, 0 <= K3 < K2
  double ultimate_ductility = 10.0;  // d_u / dy, > 1

  double crack_displacement() const { return crack_force / k1; }
  double yield_displacement() const { return crack_displacement() + (yield_force - crack_force) / k2; }
  double secant_yield_stiffness() const { return yield_force / yield_displacement(); }
  // F on the skeleton at d (odd in d).
  double force(double d) const;
  bool IsValid(std::string* error) const;
};

// The skeleton of a block of `mass` (kg) from its yield seismic coefficient kh and its
// equivalent period Teq (parameters.md, "Structure", [E]/[D]):
//   Fy = kh m g;  the secant stiffness at yield Ky = m (2 pi / Teq)^2, so dy = Fy / Ky =
//   kh g (Teq / 2 pi)^2 (73 mm at kh 0.6, Teq 0.7 s);  K1 = Ky / yield_secant_ratio (0.38);
//   Fc = crack_ratio Fy (0.33), dc = Fc / K1;  K2 through (dc, Fc) and (dy, Fy) (= 0.29 K1
//   with the defaults, parameters.md's "0.3 K1");  K3 = post_yield_ratio Ky (0.02).
struct SkeletonRatios {
  double crack_ratio = 0.33;
  double yield_secant_ratio = 0.38;
  double post_yield_ratio = 0.02;
  double ultimate_ductility = 10.0;
  bool IsValid(std::string* error) const;
};
TrilinearSkeleton skeleton_from_block(double mass, double kh, double teq,
                                      const SkeletonRatios& ratios = {});

class TrilinearHysteresis {
 public:
  struct Response {
    double force = 0.0;
    double stiffness = 0.0;  // dF/dd of the segment at d (the right-hand one at a kink)
  };

  // std::invalid_argument unless skeleton.IsValid and 0 <= unloading_exponent <= 1.
  explicit TrilinearHysteresis(const TrilinearSkeleton& skeleton, double unloading_exponent = 0.4);

  // The force at a trial displacement from the committed state (pure).
  Response trial(double d) const;
  // Moves the committed state to d (after an accepted step).
  void commit(double d);
  // Back to the virgin state at d = 0.
  void reset();

  const TrilinearSkeleton& skeleton() const { return skeleton_; }
  double displacement() const { return d_; }
  double force() const { return f_; }
  double max_positive() const { return max_pos_; }  // largest d reached (>= 0)
  double max_negative() const { return max_neg_; }  // most negative d reached (<= 0)
  bool cracked() const;
  bool yielded() const;
  bool ultimate_exceeded() const;
  // max(|d_m|) / dy.
  double ductility() const;

 private:
  enum class Branch { virgin, skeleton, unloading, reloading };
  // A copy of the history that follow() walks along the piecewise-linear path, segment by
  // segment (defined in the .cpp; on the stack, so trial() allocates nothing).
  struct Path;
  Response follow(double d, Path* end_state) const;
  Path path() const;           // the committed history
  void adopt(const Path& p);   // becomes the committed history

  TrilinearSkeleton skeleton_;
  double alpha_;
  double d_ = 0.0, f_ = 0.0;
  double max_pos_ = 0.0, max_neg_ = 0.0;
  Branch branch_ = Branch::virgin;
  double direction_ = 0.0;           // sign of the last motion (0 at rest)
  // skeleton: the side (sign of d); unloading: the side of its start force (it moves
  // towards -side_); reloading: the side of its target.
  double side_ = 0.0;
  double line_d_ = 0.0, line_f_ = 0.0;  // anchor of the current line (unloading: its start)
  double line_k_ = 0.0;              // its stiffness (reloading: towards target)
  // reloading: where it meets the skeleton; unloading: the target of the reloading line it
  // interrupted (R4), which R5 resumes past the start (unless resume_skeleton_).
  double target_d_ = 0.0, target_f_ = 0.0;
  double resume_k_ = 0.0;            // unloading: the slope of that interrupted line
  bool resume_skeleton_ = false;     // unloading: it started on the skeleton
};

}  // namespace railquake
