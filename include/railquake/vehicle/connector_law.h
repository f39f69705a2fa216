// Force laws of a suspension connector (model.md section 1; used by vehicle/connector.h).
// A law gives the tension f(d, d', z) of a connector from its elongation d, its rate d' and
// its own internal variables z (with their rate laws F_z(d, d', z, z') = 0), the partial
// derivatives the connector needs for its Jacobian, and signed root functions at every kink
// (contact, knee of a piecewise law) so that IDA can stop there (numerics.md).
// Tension positive: f > 0 pulls the two ends together when d > 0.
#pragma once

#include <array>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "railquake/elements/gap_spring.h"  // GapSide

namespace railquake {

// An odd, non-decreasing, piecewise-linear function through the origin:
//   c(x) = sign(x) C(|x|),
// C linear between (0, 0), (x_1, y_1), ..., (x_n, y_n) and continued beyond x_n with
// tail_slope. Used for a damper's force-velocity law (x = velocity) and a stopper's contact
// force (x = penetration beyond the gap). Evaluation does no allocation.
class PiecewiseLinearCurve {
 public:
  // knots x_i > 0 strictly increasing, values y_i with every segment slope >= 0 (y_1 >= 0,
  // y non-decreasing), tail_slope >= 0, all finite, as many values as knots (none: a
  // straight line of slope tail_slope). std::invalid_argument naming the entry otherwise.
  PiecewiseLinearCurve(std::vector<double> knots, std::vector<double> values, double tail_slope);
  // c(x) = slope x.
  static PiecewiseLinearCurve linear(double slope);
  // slope1 up to |x| = knee, then slope2: the bilinear damper (c1 up to v_k, then c2).
  static PiecewiseLinearCurve bilinear(double slope1, double knee, double slope2);

  double value(double x) const;
  // dc/dx; at a knot, the slope of the segment beyond it.
  double slope(double x) const;
  // True when every slope is > 0, so c has an inverse on the whole line.
  bool invertible() const { return min_slope_ > 0.0; }
  // True when c(x) = 0 everywhere.
  bool identically_zero() const;
  // c^-1(y) and its derivative 1 / c'(c^-1(y)); std::logic_error if not invertible().
  double inverse(double y) const;
  double inverse_slope(double y) const;

  const std::vector<double>& knots() const { return knots_; }
  const std::vector<double>& values() const { return values_; }
  double tail_slope() const { return slopes_.back(); }

 private:
  // Segment of |x| (0 .. n): [x_{i}, x_{i+1}) with x_0 = 0, x_{n+1} = infinity.
  std::size_t segment(double abs_x) const;
  std::size_t value_segment(double abs_y) const;
  std::vector<double> knots_, values_, slopes_;  // slopes_: n + 1 segments
  double min_slope_ = 0.0;
};

// What a law sees of its connector, all in the connector's own frame.
struct ConnectorMotion {
  double t = 0.0;
  double displacement = 0.0;  // d = (u_a - u_b) . e
  double rate = 0.0;          // d'
  std::span<const double> internal, internal_rate;  // z, z' (num_internal())
};

inline constexpr int kMaxConnectorInternal = 2;

// Partial derivatives of a law at a motion; the connector chains them with its kinematic
// coefficients. rate_law_internal holds dF_z/dz + cj dF_z/dz'.
struct ConnectorLawPartials {
  double force_displacement = 0.0;  // df/dd
  double force_rate = 0.0;          // df/dd'
  std::array<double, kMaxConnectorInternal> force_internal{};         // df/dz_k
  std::array<double, kMaxConnectorInternal> rate_law_displacement{};  // dF_z,k/dd
  std::array<double, kMaxConnectorInternal> rate_law_rate{};          // dF_z,k/dd'
  Eigen::Matrix<double, kMaxConnectorInternal, kMaxConnectorInternal> rate_law_internal =
      Eigen::Matrix<double, kMaxConnectorInternal, kMaxConnectorInternal>::Zero();
};

class ConnectorLaw {
 public:
  virtual ~ConnectorLaw() = default;
  virtual std::string_view type_name() const = 0;

  // Internal variables (at most kMaxConnectorInternal) and their rate laws.
  virtual int num_internal() const { return 0; }
  virtual bool internal_is_differential(int /*k*/) const { return true; }
  virtual double internal_initial_value(int /*k*/) const { return 0.0; }
  // F_z (size num_internal()); nothing by default.
  virtual void rate_residual(const ConnectorMotion& /*m*/, std::span<double> /*r*/) const {}

  virtual double force(const ConnectorMotion& m) const = 0;
  // `p` arrives zeroed.
  virtual void partials(const ConnectorMotion& m, double cj, ConnectorLawPartials& p) const = 0;

  // Signed root functions, one per kink crossing.
  virtual int num_roots() const { return 0; }
  virtual void roots(const ConnectorMotion& /*m*/, std::span<double> /*g*/) const {}
};

// f = preload + k d + c d'. k, c >= 0 (not both zero), all finite.
class LinearSpringDamperLaw final : public ConnectorLaw {
 public:
  LinearSpringDamperLaw(double stiffness, double damping, double preload = 0.0);
  std::string_view type_name() const override { return "linear_spring_damper"; }
  double force(const ConnectorMotion& m) const override;
  void partials(const ConnectorMotion& m, double cj, ConnectorLawPartials& p) const override;

 private:
  double k_, c_, f0_;
};

// f = c(d') with a piecewise-linear force-velocity curve, e.g. the yaw damper
// PiecewiseLinearCurve::bilinear(2.45e6, 0.004, 5e4) (parameters.md). Roots d' -+ v_i at
// each knee v_i.
class PiecewiseDamperLaw final : public ConnectorLaw {
 public:
  explicit PiecewiseDamperLaw(PiecewiseLinearCurve force_velocity);
  std::string_view type_name() const override { return "piecewise_damper"; }
  const PiecewiseLinearCurve& curve() const { return curve_; }
  double force(const ConnectorMotion& m) const override;
  void partials(const ConnectorMotion& m, double cj, ConnectorLawPartials& p) const override;
  int num_roots() const override { return 2 * static_cast<int>(curve_.knots().size()); }
  void roots(const ConnectorMotion& m, std::span<double> g) const override;

 private:
  PiecewiseLinearCurve curve_;
};

// Maxwell element: a spring k_s in series with a damper of force-velocity law c(.). One
// internal variable, the damper stroke s:
//   f = k_s (d - s)               (the spring carries the damper's force)
//   F_z = s' - c^-1(f) = 0        (the damper's stroke rate for that force)
// c must be invertible (every slope > 0: a saturating damper has no stroke rate for a
// force above its plateau). At rest (static solve, s' = 0) c^-1(f) = 0 gives f = 0: a
// Maxwell element carries no static load. Roots f -+ c(v_i) at each knee. On a linear
// damper c, with d held, f relaxes as exp(-t k_s / c) (time constant c / k_s).
class MaxwellLaw final : public ConnectorLaw {
 public:
  MaxwellLaw(double series_stiffness, PiecewiseLinearCurve damper_force_velocity);
  std::string_view type_name() const override { return "maxwell"; }
  double series_stiffness() const { return k_; }
  const PiecewiseLinearCurve& damper() const { return damper_; }
  int num_internal() const override { return 1; }
  void rate_residual(const ConnectorMotion& m, std::span<double> r) const override;
  double force(const ConnectorMotion& m) const override;
  void partials(const ConnectorMotion& m, double cj, ConnectorLawPartials& p) const override;
  int num_roots() const override { return 2 * static_cast<int>(damper_.knots().size()); }
  void roots(const ConnectorMotion& m, std::span<double> g) const override;

 private:
  double k_;
  PiecewiseLinearCurve damper_;
};

// Stopper with a free gap (the body-truck lateral stopper, the axle-box stoppers):
//   f = k_free d                                    for |d| <= gap
//     = k_free d + C(d - gap)                       for d > gap   (side positive or both)
//     = k_free d - C(-d - gap)                      for d < -gap  (side negative or both)
// with C a contact curve of the penetration beyond the gap: a second stiffness
// (bilinear()) or a force table (table()). Roots, per active side, d -+ gap and
// d -+ (gap + p_i) at each knot p_i of the table.
class StopperLaw final : public ConnectorLaw {
 public:
  // gap >= 0, k_free >= 0, finite; contact curve as given (penetration beyond the gap).
  StopperLaw(double gap, PiecewiseLinearCurve contact, GapSide side = GapSide::both,
             double free_stiffness = 0.0);
  // Second stiffness k_contact > 0 beyond the gap.
  static StopperLaw bilinear(double gap, double contact_stiffness, GapSide side = GapSide::both,
                             double free_stiffness = 0.0);
  // Contact force table against |d| (not the penetration): forces[i] at displacements[i]
  // (> gap, strictly increasing; forces > 0, strictly increasing), zero at the gap, linear
  // in between and beyond the last point with the last segment's slope; the table force
  // adds to k_free d. E.g. parameters.md's lateral stopper: gap 0.020 m, 2/5/11/25.5/49 kN
  // at 26/32/38/44/48 mm.
  static StopperLaw table(double gap, const std::vector<double>& displacements,
                          const std::vector<double>& forces, GapSide side = GapSide::both,
                          double free_stiffness = 0.0);

  std::string_view type_name() const override { return "stopper"; }
  double gap() const { return gap_; }
  GapSide side() const { return side_; }
  const PiecewiseLinearCurve& contact() const { return contact_; }
  double force(const ConnectorMotion& m) const override;
  void partials(const ConnectorMotion& m, double cj, ConnectorLawPartials& p) const override;
  int num_roots() const override;
  void roots(const ConnectorMotion& m, std::span<double> g) const override;

 private:
  bool positive_side() const { return side_ != GapSide::negative; }
  bool negative_side() const { return side_ != GapSide::positive; }
  double gap_;
  PiecewiseLinearCurve contact_;
  GapSide side_;
  double k_free_;
};

// One side of a stroke stop: a free clearance `gap` [m] (>= 0) from the reference, then a
// contact curve C of the penetration beyond it (force [N] against metres past the gap).
struct StrokeStop {
  double gap = 0.0;
  PiecewiseLinearCurve contact = PiecewiseLinearCurve::linear(0.0);
  // A force table against the stroke |s| from the reference (not the penetration):
  // forces[i] at strokes[i] (> gap, strictly increasing; forces > 0, strictly increasing),
  // zero at the gap, linear in between and beyond the last point with the last segment's
  // slope (one point: a second stiffness forces[0] / (strokes[0] - gap)), as
  // StopperLaw::table. std::invalid_argument naming the entry otherwise.
  static StrokeStop table(double gap, const std::vector<double>& strokes, const std::vector<double>& forces);
  // A second stiffness k > 0 beyond the gap.
  static StrokeStop bilinear(double gap, double stiffness);
};

// Stroke stops of an air spring (model.md section 1: "air-spring stroke stops"): a bump
// stop (compression) and a rebound stop (extension) in parallel with the vertical air
// spring, acting on the stroke measured from a reference elongation d_ref:
//   s = d - d_ref
//   f = + C_r(s - g_r)      for s >  g_r    (rebound: the body lifts off the truck)
//     = - C_b(-s - g_b)     for s < -g_b    (bump: the body comes down onto the truck)
//     = 0                   otherwise       (free stroke; the air spring itself is separate)
// with d = (u_body - u_truck) . e_z for the air spring (compression d < 0). d_ref is the
// static, levelled elongation: an air spring's levelling valve restores the static height
// under any static load, so the stops' clearances are fixed relative to that height, not to
// the unloaded spring (build_train sets d_ref = -(body weight / 4) / k_z). Gaps may differ
// (g_b != g_r); either side may be absent (nullopt), not both. Roots, per present side:
// s -+ g and s -+ (g + p_i) at each knot p_i of its curve (bump side: the minus signs).
class StrokeStopLaw final : public ConnectorLaw {
 public:
  // reference finite; bump / rebound as given (at least one present).
  StrokeStopLaw(double reference, std::optional<StrokeStop> bump, std::optional<StrokeStop> rebound);

  std::string_view type_name() const override { return "stroke_stop"; }
  double reference() const { return reference_; }
  const std::optional<StrokeStop>& bump() const { return bump_; }
  const std::optional<StrokeStop>& rebound() const { return rebound_; }
  double force(const ConnectorMotion& m) const override;
  void partials(const ConnectorMotion& m, double cj, ConnectorLawPartials& p) const override;
  int num_roots() const override;
  void roots(const ConnectorMotion& m, std::span<double> g) const override;

 private:
  double reference_;
  std::optional<StrokeStop> bump_, rebound_;
};

}  // namespace railquake
