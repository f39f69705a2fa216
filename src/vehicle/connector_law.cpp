#include "railquake/vehicle/connector_law.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace railquake {
namespace {

std::string describe(std::string_view where, std::string_view field, double value, std::string_view rule) {
  std::ostringstream s;
  s << where << ": " << field << " = " << value << ": " << rule;
  return s.str();
}

void require(bool ok, std::string_view where, std::string_view field, double value, std::string_view rule) {
  if (!ok) throw std::invalid_argument(describe(where, field, value, rule));
}

// The contact curve of a force table against |d| beyond a gap (StopperLaw::table,
// StrokeStop::table): penetrations d_i - gap, the forces, the last segment's slope beyond.
PiecewiseLinearCurve table_curve(std::string_view where, double gap, const std::vector<double>& displacements,
                                 const std::vector<double>& forces) {
  if (displacements.empty() || displacements.size() != forces.size())
    throw std::invalid_argument(std::string(where) + ": needs as many forces as displacements, at least one (got " +
                                std::to_string(displacements.size()) + " displacements, " +
                                std::to_string(forces.size()) + " forces)");
  std::vector<double> penetration;
  double d_prev = gap, f_prev = 0.0;
  for (std::size_t i = 0; i < displacements.size(); ++i) {
    require(std::isfinite(displacements[i]) && displacements[i] > d_prev, where,
            "displacements[" + std::to_string(i) + "]", displacements[i],
            i == 0 ? "must be finite and beyond the gap" : "must be finite and beyond the displacement before");
    require(std::isfinite(forces[i]) && forces[i] > f_prev, where, "forces[" + std::to_string(i) + "]", forces[i],
            i == 0 ? "must be finite and > 0" : "must be finite and greater than the force before");
    penetration.push_back(displacements[i] - gap);
    d_prev = displacements[i];
    f_prev = forces[i];
  }
  // Beyond the table: the last segment's slope (from the gap when there is one point).
  const std::size_t n = displacements.size();
  const double d0 = n == 1 ? gap : displacements[n - 2], f0 = n == 1 ? 0.0 : forces[n - 2];
  const double tail = (forces[n - 1] - f0) / (displacements[n - 1] - d0);
  return PiecewiseLinearCurve(std::move(penetration), forces, tail);
}

double sign_of(double x) { return x < 0.0 ? -1.0 : 1.0; }

}  // namespace

// --- PiecewiseLinearCurve -----------------------------------------------------------------

PiecewiseLinearCurve::PiecewiseLinearCurve(std::vector<double> knots, std::vector<double> values,
                                           double tail_slope)
    : knots_(std::move(knots)), values_(std::move(values)) {
  constexpr std::string_view where = "piecewise-linear curve";
  if (knots_.size() != values_.size())
    throw std::invalid_argument(std::string(where) + ": " + std::to_string(knots_.size()) + " knots but " +
                                std::to_string(values_.size()) + " values");
  double x_prev = 0.0, y_prev = 0.0;
  for (std::size_t i = 0; i < knots_.size(); ++i) {
    const std::string k = "knot[" + std::to_string(i) + "]", v = "value[" + std::to_string(i) + "]";
    require(std::isfinite(knots_[i]) && knots_[i] > x_prev, where, k, knots_[i],
            i == 0 ? "must be > 0 and finite" : "must be finite and greater than the knot before");
    require(std::isfinite(values_[i]) && values_[i] >= y_prev, where, v, values_[i],
            i == 0 ? "must be >= 0 and finite (the curve passes through the origin and may not fall)"
                   : "must be finite and not below the value before (the curve may not fall)");
    slopes_.push_back((values_[i] - y_prev) / (knots_[i] - x_prev));
    x_prev = knots_[i];
    y_prev = values_[i];
  }
  require(std::isfinite(tail_slope) && tail_slope >= 0.0, where, "tail_slope", tail_slope, "must be >= 0 and finite");
  slopes_.push_back(tail_slope);
  min_slope_ = *std::min_element(slopes_.begin(), slopes_.end());
}

PiecewiseLinearCurve PiecewiseLinearCurve::linear(double slope) {
  require(std::isfinite(slope) && slope >= 0.0, "linear curve", "slope", slope, "must be >= 0 and finite");
  return PiecewiseLinearCurve({}, {}, slope);
}

PiecewiseLinearCurve PiecewiseLinearCurve::bilinear(double slope1, double knee, double slope2) {
  constexpr std::string_view where = "bilinear curve";
  require(std::isfinite(slope1) && slope1 > 0.0, where, "slope1", slope1, "must be > 0 and finite");
  require(std::isfinite(knee) && knee > 0.0, where, "knee", knee, "must be > 0 and finite");
  require(std::isfinite(slope2) && slope2 >= 0.0, where, "slope2", slope2, "must be >= 0 and finite");
  return PiecewiseLinearCurve({knee}, {slope1 * knee}, slope2);
}

std::size_t PiecewiseLinearCurve::segment(double abs_x) const {
  std::size_t i = 0;
  while (i < knots_.size() && abs_x >= knots_[i]) ++i;
  return i;
}

std::size_t PiecewiseLinearCurve::value_segment(double abs_y) const {
  std::size_t i = 0;
  while (i < values_.size() && abs_y >= values_[i]) ++i;
  return i;
}

double PiecewiseLinearCurve::value(double x) const {
  const double a = std::abs(x);
  const std::size_t i = segment(a);
  const double x0 = i == 0 ? 0.0 : knots_[i - 1], y0 = i == 0 ? 0.0 : values_[i - 1];
  return sign_of(x) * (y0 + slopes_[i] * (a - x0));
}

bool PiecewiseLinearCurve::identically_zero() const {
  return std::all_of(slopes_.begin(), slopes_.end(), [](double s) { return s == 0.0; });
}

double PiecewiseLinearCurve::slope(double x) const { return slopes_[segment(std::abs(x))]; }

double PiecewiseLinearCurve::inverse(double y) const {
  if (!invertible()) throw std::logic_error("piecewise-linear curve: inverse of a curve with a flat segment");
  const double a = std::abs(y);
  const std::size_t i = value_segment(a);
  const double x0 = i == 0 ? 0.0 : knots_[i - 1], y0 = i == 0 ? 0.0 : values_[i - 1];
  return sign_of(y) * (x0 + (a - y0) / slopes_[i]);
}

double PiecewiseLinearCurve::inverse_slope(double y) const {
  if (!invertible()) throw std::logic_error("piecewise-linear curve: inverse of a curve with a flat segment");
  return 1.0 / slopes_[value_segment(std::abs(y))];
}

// --- LinearSpringDamperLaw -----------------------------------------------------------------

LinearSpringDamperLaw::LinearSpringDamperLaw(double stiffness, double damping, double preload)
    : k_(stiffness), c_(damping), f0_(preload) {
  constexpr std::string_view where = "linear_spring_damper";
  require(std::isfinite(stiffness) && stiffness >= 0.0, where, "stiffness", stiffness, "must be >= 0 and finite");
  require(std::isfinite(damping) && damping >= 0.0, where, "damping", damping, "must be >= 0 and finite");
  require(std::isfinite(preload), where, "preload", preload, "must be finite");
  if (stiffness == 0.0 && damping == 0.0)
    throw std::invalid_argument("linear_spring_damper: stiffness and damping are both 0 (the element would do nothing)");
}

double LinearSpringDamperLaw::force(const ConnectorMotion& m) const {
  return f0_ + k_ * m.displacement + c_ * m.rate;
}

void LinearSpringDamperLaw::partials(const ConnectorMotion&, double, ConnectorLawPartials& p) const {
  p.force_displacement = k_;
  p.force_rate = c_;
}

// --- PiecewiseDamperLaw -------------------------------------------------------------------

PiecewiseDamperLaw::PiecewiseDamperLaw(PiecewiseLinearCurve force_velocity) : curve_(std::move(force_velocity)) {
  if (curve_.identically_zero())
    throw std::invalid_argument("piecewise_damper: the force-velocity curve is identically zero (no damping)");
}

double PiecewiseDamperLaw::force(const ConnectorMotion& m) const { return curve_.value(m.rate); }

void PiecewiseDamperLaw::partials(const ConnectorMotion& m, double, ConnectorLawPartials& p) const {
  p.force_rate = curve_.slope(m.rate);
}

void PiecewiseDamperLaw::roots(const ConnectorMotion& m, std::span<double> g) const {
  std::size_t j = 0;
  for (double v : curve_.knots()) {
    g[j++] = m.rate - v;
    g[j++] = m.rate + v;
  }
}

// --- MaxwellLaw ---------------------------------------------------------------------------

MaxwellLaw::MaxwellLaw(double series_stiffness, PiecewiseLinearCurve damper_force_velocity)
    : k_(series_stiffness), damper_(std::move(damper_force_velocity)) {
  require(std::isfinite(series_stiffness) && series_stiffness > 0.0, "maxwell", "series_stiffness",
          series_stiffness, "must be > 0 and finite");
  if (!damper_.invertible())
    throw std::invalid_argument(
        "maxwell: the damper's force-velocity curve has a flat segment (slope 0), so the stroke rate "
        "for a given force is undefined; every slope must be > 0");
}

double MaxwellLaw::force(const ConnectorMotion& m) const { return k_ * (m.displacement - m.internal[0]); }

void MaxwellLaw::rate_residual(const ConnectorMotion& m, std::span<double> r) const {
  r[0] = m.internal_rate[0] - damper_.inverse(force(m));
}

void MaxwellLaw::partials(const ConnectorMotion& m, double cj, ConnectorLawPartials& p) const {
  // f = k (d - s); F_z = s' - g(f), g = c^-1, dg/df = 1 / c'(s').
  const double dg = damper_.inverse_slope(force(m));
  p.force_displacement = k_;
  p.force_internal[0] = -k_;
  p.rate_law_displacement[0] = -dg * k_;
  p.rate_law_internal(0, 0) = dg * k_ + cj;
}

void MaxwellLaw::roots(const ConnectorMotion& m, std::span<double> g) const {
  const double f = force(m);
  std::size_t j = 0;
  for (double knee_force : damper_.values()) {
    g[j++] = f - knee_force;
    g[j++] = f + knee_force;
  }
}

// --- StopperLaw ---------------------------------------------------------------------------

StopperLaw::StopperLaw(double gap, PiecewiseLinearCurve contact, GapSide side, double free_stiffness)
    : gap_(gap), contact_(std::move(contact)), side_(side), k_free_(free_stiffness) {
  require(std::isfinite(gap) && gap >= 0.0, "stopper", "gap", gap, "must be >= 0 and finite");
  require(std::isfinite(free_stiffness) && free_stiffness >= 0.0, "stopper", "free_stiffness", free_stiffness,
          "must be >= 0 and finite");
  if (contact_.identically_zero())
    throw std::invalid_argument("stopper: the contact curve is identically zero (the stopper would never act)");
}

StopperLaw StopperLaw::bilinear(double gap, double contact_stiffness, GapSide side, double free_stiffness) {
  require(std::isfinite(contact_stiffness) && contact_stiffness > 0.0, "stopper", "contact_stiffness",
          contact_stiffness, "must be > 0 and finite");
  return StopperLaw(gap, PiecewiseLinearCurve::linear(contact_stiffness), side, free_stiffness);
}

StopperLaw StopperLaw::table(double gap, const std::vector<double>& displacements, const std::vector<double>& forces,
                             GapSide side, double free_stiffness) {
  constexpr std::string_view where = "stopper table";
  require(std::isfinite(gap) && gap >= 0.0, where, "gap", gap, "must be >= 0 and finite");
  return StopperLaw(gap, table_curve(where, gap, displacements, forces), side, free_stiffness);
}

double StopperLaw::force(const ConnectorMotion& m) const {
  const double d = m.displacement;
  double f = k_free_ * d;
  if (positive_side() && d > gap_) f += contact_.value(d - gap_);
  if (negative_side() && d < -gap_) f += contact_.value(d + gap_);  // c is odd: -C(-d - gap)
  return f;
}

void StopperLaw::partials(const ConnectorMotion& m, double, ConnectorLawPartials& p) const {
  const double d = m.displacement;
  p.force_displacement = k_free_;
  if (positive_side() && d > gap_) p.force_displacement += contact_.slope(d - gap_);
  if (negative_side() && d < -gap_) p.force_displacement += contact_.slope(d + gap_);
}

int StopperLaw::num_roots() const {
  const int per_side = 1 + static_cast<int>(contact_.knots().size());
  return side_ == GapSide::both ? 2 * per_side : per_side;
}

void StopperLaw::roots(const ConnectorMotion& m, std::span<double> g) const {
  const double d = m.displacement;
  std::size_t j = 0;
  if (positive_side()) {
    g[j++] = d - gap_;
    for (double p : contact_.knots()) g[j++] = d - (gap_ + p);
  }
  if (negative_side()) {
    g[j++] = d + gap_;
    for (double p : contact_.knots()) g[j++] = d + (gap_ + p);
  }
}

// --- StrokeStopLaw ------------------------------------------------------------------------

StrokeStop StrokeStop::table(double gap, const std::vector<double>& strokes, const std::vector<double>& forces) {
  constexpr std::string_view where = "stroke stop table";
  require(std::isfinite(gap) && gap >= 0.0, where, "gap", gap, "must be >= 0 and finite");
  return StrokeStop{gap, table_curve(where, gap, strokes, forces)};
}

StrokeStop StrokeStop::bilinear(double gap, double stiffness) {
  constexpr std::string_view where = "stroke stop";
  require(std::isfinite(gap) && gap >= 0.0, where, "gap", gap, "must be >= 0 and finite");
  require(std::isfinite(stiffness) && stiffness > 0.0, where, "stiffness", stiffness, "must be > 0 and finite");
  return StrokeStop{gap, PiecewiseLinearCurve::linear(stiffness)};
}

StrokeStopLaw::StrokeStopLaw(double reference, std::optional<StrokeStop> bump, std::optional<StrokeStop> rebound)
    : reference_(reference), bump_(std::move(bump)), rebound_(std::move(rebound)) {
  constexpr std::string_view where = "stroke_stop";
  require(std::isfinite(reference), where, "reference", reference, "must be finite");
  if (!bump_ && !rebound_) throw std::invalid_argument("stroke_stop: neither a bump nor a rebound stop (the law would do nothing)");
  for (const auto* side : {&bump_, &rebound_}) {
    if (!*side) continue;
    const char* name = side == &bump_ ? "bump gap" : "rebound gap";
    require(std::isfinite((*side)->gap) && (*side)->gap >= 0.0, where, name, (*side)->gap, "must be >= 0 and finite");
    if ((*side)->contact.identically_zero())
      throw std::invalid_argument(std::string("stroke_stop: the ") + (side == &bump_ ? "bump" : "rebound") +
                                  " contact curve is identically zero (the stop would never act)");
  }
}

double StrokeStopLaw::force(const ConnectorMotion& m) const {
  const double s = m.displacement - reference_;
  if (rebound_ && s > rebound_->gap) return rebound_->contact.value(s - rebound_->gap);
  if (bump_ && s < -bump_->gap) return bump_->contact.value(s + bump_->gap);  // c is odd: -C(-s - g_b)
  return 0.0;
}

void StrokeStopLaw::partials(const ConnectorMotion& m, double, ConnectorLawPartials& p) const {
  const double s = m.displacement - reference_;
  if (rebound_ && s > rebound_->gap) p.force_displacement = rebound_->contact.slope(s - rebound_->gap);
  else if (bump_ && s < -bump_->gap) p.force_displacement = bump_->contact.slope(s + bump_->gap);
}

int StrokeStopLaw::num_roots() const {
  int n = 0;
  for (const auto* side : {&bump_, &rebound_})
    if (*side) n += 1 + static_cast<int>((*side)->contact.knots().size());
  return n;
}

void StrokeStopLaw::roots(const ConnectorMotion& m, std::span<double> g) const {
  const double s = m.displacement - reference_;
  std::size_t j = 0;
  if (rebound_) {
    g[j++] = s - rebound_->gap;
    for (double p : rebound_->contact.knots()) g[j++] = s - (rebound_->gap + p);
  }
  if (bump_) {
    g[j++] = s + bump_->gap;
    for (double p : bump_->contact.knots()) g[j++] = s + (bump_->gap + p);
  }
}

}  // namespace railquake
