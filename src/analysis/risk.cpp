// Seismic risk (analysis/risk.h): the risk integral per power-law piece in closed form, the
// event tree and the per-unit frequencies (the files are read in io/risk_file.cpp).
//
// Numerics. A piece's integral is
//   lambda(u_a) Phi(t_a) - lambda(u_b) Phi(t_b) + exp(ln lambda(mu) + k^2 beta^2 / 2
//                                                     + ln[Phi(b) - Phi(a)]),
// a = t_a + k beta, b = t_b + k beta: every product of a large and a small factor is formed as
// the exponential of a sum of logarithms, the boundary terms vanish at u = +-infinity (their
// limits: Phi decays like exp(-t^2 / 2), lambda like exp(-k u)), and the difference of Phi is
// taken in the tail where it does not cancel (lower tail for b <= 0, upper for a >= 0, erf
// across 0). The boundary terms of neighbouring pieces cancel; each is at most of the size of
// the result (lambda Phi peaks at e^{k^2 beta^2 / 2} lambda(theta)), so the rounding error
// stays a few ulps of the result per piece.
#include "railquake/analysis/risk.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string_view>
#include <utility>


namespace railquake {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kSqrt2 = 1.41421356237309504880;
constexpr double kLogSqrt2Pi = 0.91893853320467274178;  // ln sqrt(2 pi)

double Phi(double t) { return 0.5 * std::erfc(-t / kSqrt2); }

// ln Phi(t) for every t: erfc above t = -30 (Phi(-30) ~ 5e-198, full relative accuracy),
// below it the asymptotic series Phi(t) = phi(t) / |t| sum_n (-1)^n (2n - 1)!! / t^2n
// (Abramowitz and Stegun 26.2.12), whose terms past the 9th are below 1e-17 there.
double log_Phi(double t) {
  if (t == -kInf) return -kInf;
  if (t > 0.0) return std::log1p(-0.5 * std::erfc(t / kSqrt2));
  if (t > -30.0) return std::log(0.5 * std::erfc(-t / kSqrt2));
  const double z = 1.0 / (t * t);
  double term = 1.0, series = 1.0;
  for (int n = 1; n <= 8; ++n) {
    term *= -(2.0 * n - 1.0) * z;
    series += term;
  }
  return -0.5 * t * t - std::log(-t) - kLogSqrt2Pi + std::log(series);
}

// ln(1 - e^x), x <= 0 (Maechler 2012: expm1 near 0, log1p further out).
double log1m_exp(double x) {
  if (!(x < 0.0)) return -kInf;
  return x > -0.6931471805599453 ? std::log(-std::expm1(x)) : std::log1p(-std::exp(x));
}

// ln(Phi(b) - Phi(a)), a <= b (either may be infinite); -infinity when it is 0.
double log_Phi_difference(double a, double b) {
  if (!(b > a)) return -kInf;
  if (b <= 0.0) {  // both in the lower tail
    const double lb = log_Phi(b);
    return a == -kInf ? lb : lb + log1m_exp(log_Phi(a) - lb);
  }
  if (a >= 0.0) {  // both in the upper tail: Phi(-a) - Phi(-b)
    const double la = log_Phi(-a);
    return b == kInf ? la : la + log1m_exp(log_Phi(-b) - la);
  }
  // a < 0 < b: the two erf have opposite signs, nothing cancels.
  const double ea = a == -kInf ? -1.0 : std::erf(a / kSqrt2);
  const double eb = b == kInf ? 1.0 : std::erf(b / kSqrt2);
  return std::log(0.5 * (eb - ea));
}

// One power-law piece in u = ln x: ln lambda = log_lambda0 - k (u - u0) on [ua, ub]
// (ua may be -infinity, ub +infinity).
struct Piece {
  double u0 = 0.0, log_lambda0 = 0.0, k = 0.0, ua = 0.0, ub = 0.0;
  double log_lambda(double u) const { return log_lambda0 - k * (u - u0); }
};

// integral over the piece of Phi((u - mu) / beta) (-d lambda / du) du (risk.h).
double piece_integral(const Piece& p, double mu, double beta) {
  auto boundary = [&](double u) {  // lambda(u) Phi(t(u)); its limit 0 at +-infinity
    return std::isinf(u) ? 0.0 : std::exp(p.log_lambda(u) + log_Phi((u - mu) / beta));
  };
  const double s = p.k * beta;
  const double a = p.ua == -kInf ? -kInf : (p.ua - mu) / beta + s;
  const double b = p.ub == kInf ? kInf : (p.ub - mu) / beta + s;
  const double gauss = std::exp(p.log_lambda(mu) + 0.5 * s * s + log_Phi_difference(a, b));
  return boundary(p.ua) - boundary(p.ub) + gauss;
}

// A representative point of (ua, ub), for choosing the lower curve on it.
double inner_point(double ua, double ub) {
  if (std::isinf(ua) && std::isinf(ub)) return 0.0;
  if (std::isinf(ua)) return ub - 1.0;
  if (std::isinf(ub)) return ua + 1.0;
  return 0.5 * (ua + ub);
}

// integral over the piece of Phi(min(t_1, t_2)) d(-lambda), i.e. of min(F_1, F_2) (F_1 alone
// when f2 is null): split where the curves cross, the lower one on each part.
double piece_integral_lower(const Piece& p, const LognormalFragility& f1, const LognormalFragility* f2) {
  const double mu1 = std::log(f1.theta);
  if (f2 == nullptr) return piece_integral(p, mu1, f1.beta);
  const double mu2 = std::log(f2->theta);
  std::array<double, 3> cuts = {p.ua, p.ub, p.ub};
  int count = 2;
  if (f1.beta != f2->beta) {
    const double crossing = (f2->beta * mu1 - f1.beta * mu2) / (f2->beta - f1.beta);
    if (crossing > p.ua && crossing < p.ub) {
      cuts = {p.ua, crossing, p.ub};
      count = 3;
    }
  }
  double sum = 0.0;
  for (int j = 0; j + 1 < count; ++j) {
    Piece part = p;
    part.ua = cuts[j];
    part.ub = cuts[j + 1];
    const double r = inner_point(part.ua, part.ub);
    const bool first_lower = (r - mu1) / f1.beta <= (r - mu2) / f2->beta;
    sum += first_lower ? piece_integral(part, mu1, f1.beta) : piece_integral(part, mu2, f2->beta);
  }
  return sum;
}

double lower_probability(double x, const LognormalFragility& f1, const LognormalFragility* f2) {
  const double p1 = f1.probability(x);
  return f2 == nullptr ? p1 : std::min(p1, f2->probability(x));
}

void check_curve(const HazardCurve& h, const char* who) {
  std::string error;
  if (!h.IsValid(&error)) throw std::invalid_argument(std::string(who) + ": hazard curve: " + error);
}

void check_fragility(const LognormalFragility& f, const char* who, const char* which) {
  std::string error;
  if (!f.IsValid(&error)) throw std::invalid_argument(std::string(who) + ": " + which + " fragility: " + error);
}

// The pieces of the hazard: the table's segments, and with extrapolation the end segments'
// laws below x_1 (`below`) and above x_n.
struct Pieces {
  std::optional<Piece> below;
  std::vector<Piece> table;
};

Pieces pieces_of(const HazardCurve& h, bool extrapolate) {
  const std::size_t n = h.pga.size();
  std::vector<double> u(n), l(n);
  for (std::size_t i = 0; i < n; ++i) {
    u[i] = std::log(h.pga[i]);
    l[i] = std::log(h.annual_frequency[i]);
  }
  Pieces out;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double k = (l[i] - l[i + 1]) / (u[i + 1] - u[i]);
    out.table.push_back({u[i], l[i], k, u[i], u[i + 1]});
  }
  if (extrapolate) {
    out.below = Piece{u[0], l[0], out.table.front().k, -kInf, u[0]};
    out.table.push_back({u[n - 1], l[n - 1], out.table.back().k, u[n - 1], kInf});
  }
  return out;
}

// The frequency of min(F_1, F_2) (F_1 when f2 is null): below x_1, and from x_1 up
// (truncated: the mass above x_n at x_n's probability).
struct Split {
  double below = 0.0, table = 0.0;
  double total() const { return below + table; }
};

Split integrate(const HazardCurve& h, const LognormalFragility& f1, const LognormalFragility* f2,
                bool extrapolate) {
  const Pieces ps = pieces_of(h, extrapolate);
  Split s;
  if (ps.below) s.below = piece_integral_lower(*ps.below, f1, f2);
  for (const Piece& p : ps.table) s.table += piece_integral_lower(p, f1, f2);
  if (!extrapolate) s.table += lower_probability(h.pga.back(), f1, f2) * h.annual_frequency.back();
  // Each part is an integral of a non-negative function: a negative sum is round-off only.
  s.below = std::max(s.below, 0.0);
  s.table = std::max(s.table, 0.0);
  return s;
}

PatternRisk pattern(double frequency, double cost, const RiskOptions& o) {
  PatternRisk p;
  p.frequency = frequency;
  p.probability = -std::expm1(-frequency);
  p.expected_cars = frequency * o.expected_running_cars;
  p.expected_loss = p.expected_cars * cost;
  return p;
}

}  // namespace

// ---- Curves and options -------------------------------------------------------------------

bool HazardCurve::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error != nullptr) *error = m;
    return false;
  };
  if (pga.size() != annual_frequency.size()) {
    return fail("pga and annual_frequency must have the same size (" + std::to_string(pga.size()) + ", " +
                std::to_string(annual_frequency.size()) + ")");
  }
  if (pga.size() < 2) return fail("at least 2 points are needed, got " + std::to_string(pga.size()));
  for (std::size_t i = 0; i < pga.size(); ++i) {
    const std::string at = " at point " + std::to_string(i);
    if (!std::isfinite(pga[i]) || !(pga[i] > 0.0)) return fail("pga must be finite and > 0" + at);
    if (i > 0 && !(pga[i] > pga[i - 1])) return fail("pga must be strictly increasing" + at);
    if (!std::isfinite(annual_frequency[i]) || !(annual_frequency[i] > 0.0)) {
      return fail("annual_frequency must be finite and > 0" + at);
    }
    if (i > 0 && !(annual_frequency[i] < annual_frequency[i - 1])) {
      return fail("annual_frequency must be strictly decreasing" + at);
    }
  }
  return true;
}

double HazardCurve::frequency(double x, bool extrapolate) const {
  check_curve(*this, "HazardCurve::frequency");
  if (std::isnan(x)) throw std::invalid_argument("HazardCurve::frequency: pga is NaN");
  if (x == kInf) return 0.0;
  const std::size_t n = pga.size();
  if (!extrapolate) {
    if (x <= pga.front()) return annual_frequency.front();
    if (x > pga.back()) return 0.0;
  } else if (!(x > 0.0)) {
    return kInf;
  }
  // The segment i with pga[i] <= x < pga[i + 1], the end segments outside the table.
  const auto it = std::upper_bound(pga.begin(), pga.end(), x);
  const std::size_t j = static_cast<std::size_t>(it - pga.begin());  // first point > x
  if (j > 0 && pga[j - 1] == x) return annual_frequency[j - 1];
  const std::size_t i = std::clamp<std::size_t>(j == 0 ? 0 : j - 1, 0, n - 2);
  const double k = std::log(annual_frequency[i] / annual_frequency[i + 1]) / std::log(pga[i + 1] / pga[i]);
  return annual_frequency[i] * std::exp(-k * std::log(x / pga[i]));
}

bool LognormalFragility::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error != nullptr) *error = m;
    return false;
  };
  if (!std::isfinite(theta) || !(theta > 0.0)) return fail("theta (median) must be finite and > 0, got " + std::to_string(theta));
  if (!std::isfinite(beta) || !(beta > 0.0)) return fail("beta (zeta) must be finite and > 0, got " + std::to_string(beta));
  return true;
}

double LognormalFragility::probability(double x) const {
  if (!(x > 0.0)) return 0.0;
  return Phi(std::log(x / theta) / beta);
}

bool PatternCosts::IsValid(std::string* error) const {
  const std::array<std::pair<const char*, double>, 3> costs = {
      {{"safe", safe}, {"derailment", derailment}, {"deviation", deviation}}};
  for (const auto& [name, value] : costs) {
    if (!std::isfinite(value) || value < 0.0) {
      if (error != nullptr) *error = std::string("the cost of ") + name + " must be finite and >= 0";
      return false;
    }
  }
  return true;
}

bool RiskOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error != nullptr) *error = m;
    return false;
  };
  if (!std::isfinite(expected_running_cars) || expected_running_cars < 0.0) {
    return fail("expected_running_cars must be finite and >= 0, got " + std::to_string(expected_running_cars));
  }
  if (!std::isfinite(existing_probability) || existing_probability < 0.0 || existing_probability > 1.0) {
    return fail("existing_probability must be in [0, 1], got " + std::to_string(existing_probability));
  }
  std::string why;
  if (!costs.IsValid(&why)) return fail("costs: " + why);
  return true;
}

// ---- Risk ---------------------------------------------------------------------------------

double damage_frequency(const HazardCurve& hazard, const LognormalFragility& fragility, bool extrapolate) {
  check_curve(hazard, "damage_frequency");
  check_fragility(fragility, "damage_frequency", "the");
  return integrate(hazard, fragility, nullptr, extrapolate).total();
}

EventTreeRisk event_tree_risk(const HazardCurve& hazard, const LognormalFragility& derailment,
                              const std::optional<LognormalFragility>& deviation, const RiskOptions& o) {
  const char* who = "event_tree_risk";
  check_curve(hazard, who);
  check_fragility(derailment, who, "the derailment");
  if (deviation) {
    check_fragility(*deviation, who, "the deviation");
    if (deviation->theta < derailment.theta) {
      throw std::invalid_argument(std::string(who) + ": the deviation median (" + std::to_string(deviation->theta) +
                                  ") is below the derailment median (" + std::to_string(derailment.theta) +
                                  "): deviation is the more severe state");
    }
  }
  std::string error;
  if (!o.IsValid(&error)) throw std::invalid_argument(std::string(who) + ": " + error);

  const Split f1 = integrate(hazard, derailment, nullptr, o.extrapolate);
  EventTreeRisk r;
  r.earthquake_frequency = hazard.annual_frequency.front();
  r.below_table_frequency = f1.below;
  // max: F_1 <= 1, so only round-off can make it negative (F_1 ~ 1 over the whole table).
  r.safe = pattern(std::max(r.earthquake_frequency - f1.table, 0.0), o.costs.safe, o);
  r.derailment = pattern(f1.total(), 0.0, o);
  if (deviation) {
    const double f2 = integrate(hazard, derailment, &*deviation, o.extrapolate).total();
    r.deviation = pattern(f2, o.costs.deviation, o);
    // min(F_1, F_2) <= F_1 pointwise: a negative difference is round-off only.
    r.derailment_only = pattern(std::max(f1.total() - f2, 0.0), o.costs.derailment, o);
    r.derailment.expected_loss = r.derailment_only->expected_loss + r.deviation->expected_loss;
    r.expected_annual_loss = r.safe.expected_loss + r.derailment.expected_loss;
  }
  return r;
}

std::vector<UnitRisk> unit_risks(const HazardCurve& hazard, const std::vector<RiskUnit>& units,
                                 const RiskOptions& o) {
  check_curve(hazard, "unit_risks");
  std::string error;
  if (!o.IsValid(&error)) throw std::invalid_argument("unit_risks: " + error);
  std::vector<UnitRisk> out;
  out.reserve(units.size());
  for (const RiskUnit& u : units) {
    const std::string at = "unit_risks: unit " + std::to_string(u.unit) + ": ";
    for (const auto& [name, value] : {std::pair{"derailment", u.pga_derailment}, std::pair{"deviation", u.pga_deviation}}) {
      if (std::isnan(value) || !(value > 0.0)) {
        throw std::invalid_argument(at + "the " + name + " limit must be > 0 (or infinity: none), got " +
                                    std::to_string(value));
      }
    }
    if (u.pga_deviation < u.pga_derailment) {
      throw std::invalid_argument(at + "the deviation limit " + std::to_string(u.pga_deviation) +
                                  " is below the derailment limit " + std::to_string(u.pga_derailment));
    }
    UnitRisk r;
    r.unit = u.unit;
    r.x = u.x;
    r.derailment_frequency = hazard.frequency(u.pga_derailment, o.extrapolate);
    r.deviation_frequency = hazard.frequency(u.pga_deviation, o.extrapolate);
    r.expected_derailed_cars = r.derailment_frequency * o.existing_probability;
    r.expected_deviated_cars = r.deviation_frequency * o.existing_probability;
    out.push_back(r);
  }
  return out;
}

LineRisk line_total(const std::vector<UnitRisk>& units) {
  LineRisk t;
  for (const UnitRisk& u : units) {
    ++t.units;
    t.expected_derailed_cars += u.expected_derailed_cars;
    t.expected_deviated_cars += u.expected_deviated_cars;
  }
  return t;
}

}  // namespace railquake
