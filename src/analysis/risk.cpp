// Seismic risk (analysis/risk.h): the risk integral per power-law piece in closed form, the
// event tree, the per-unit frequencies, and the hazard, units and risk file readers.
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

#include "../io/text_fields.h"
#include "../io/yaml_schema.h"
#include "railquake/io/model_file.h"

namespace railquake {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kSqrt2 = 1.41421356237309504880;
constexpr double kLogSqrt2Pi = 0.91893853320467274178;  // ln sqrt(2 pi)
constexpr double kGal = 0.01;                             // m/s^2 per gal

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

// ---- CSV ----------------------------------------------------------------------------------

namespace {

using io_detail::Field;
using io_detail::parse_int;
using io_detail::parse_number;
using io_detail::split_fields;
using io_detail::trim;

std::string quoted(std::string_view s) { return "'" + std::string(s) + "'"; }

struct CsvLine {
  int number = 0;
  std::string_view text;
  std::vector<Field> fields;
};

// The lines that are neither blank nor '#' comments, with their fields; `last` = the
// number of the file's last line (1 for an empty file).
std::vector<CsvLine> data_lines(const std::string& text, int* last) {
  std::vector<CsvLine> out;
  *last = 1;
  for (const io_detail::TextLine& line : io_detail::split_lines(text)) {
    *last = line.number;
    const std::string_view content = trim(line.text);
    if (content.empty() || content.front() == '#') continue;
    out.push_back({line.number, line.text, split_fields(line.text)});
  }
  return out;
}

std::string joined(const std::vector<std::string_view>& names) {
  std::string s;
  for (std::string_view n : names) s += (s.empty() ? "" : ",") + std::string(n);
  return s;
}

// The header must be `names` exactly, in order.
template <typename Fail>
void check_header(const CsvLine& line, const std::vector<std::string_view>& names, Fail fail) {
  const std::string expected = "the header must be '" + joined(names) + "'";
  const std::vector<Field>& f = line.fields;
  for (std::size_t k = 0; k < std::max(f.size(), names.size()); ++k) {
    if (k >= f.size()) {
      fail(line.number, static_cast<int>(line.text.size()) + 1, expected + ": missing column " + quoted(names[k]),
           "header");
    }
    if (k >= names.size()) fail(line.number, f[k].column, expected + ": extra column " + quoted(f[k].text), "header");
    if (f[k].text != names[k]) {
      fail(line.number, f[k].column, expected + ": column " + std::to_string(k + 1) + " is " + quoted(f[k].text) +
           ", expected " + quoted(names[k]), "header");
    }
  }
}

}  // namespace

HazardCurve parse_hazard_curve(const std::string& text, const std::string& file) {
  auto fail = [&](int line, int column, const std::string& message, const std::string& rule) {
    throw ModelError(file, line, column, message, rule);
  };
  int last = 1;
  const std::vector<CsvLine> lines = data_lines(text, &last);
  if (lines.empty()) fail(last, 1, "no header line 'pga_gal,annual_frequency'", "header");
  check_header(lines.front(), {"pga_gal", "annual_frequency"}, fail);
  HazardCurve h;
  for (std::size_t r = 1; r < lines.size(); ++r) {
    const CsvLine& l = lines[r];
    const std::vector<Field>& f = l.fields;
    if (f.size() != 2) {
      const int col = f.size() > 2 ? f[2].column : static_cast<int>(l.text.size()) + 1;
      fail(l.number, col, "a row must have 2 fields (pga_gal,annual_frequency), got " + std::to_string(f.size()),
           "format");
    }
    const std::optional<double> pga = parse_number(f[0].text);
    if (!pga) fail(l.number, f[0].column, "pga_gal must be a finite number, got " + quoted(f[0].text), "number");
    const std::optional<double> freq = parse_number(f[1].text);
    if (!freq) {
      fail(l.number, f[1].column, "annual_frequency must be a finite number, got " + quoted(f[1].text), "number");
    }
    if (!(*pga > 0.0)) fail(l.number, f[0].column, "pga_gal must be > 0, got " + std::string(f[0].text), "range");
    if (!h.pga.empty() && !(*pga * kGal > h.pga.back())) {
      fail(l.number, f[0].column, "pga_gal must be strictly increasing, got " + std::string(f[0].text) +
           " after the previous row's value", "range");
    }
    if (!(*freq > 0.0)) {
      fail(l.number, f[1].column, "annual_frequency must be > 0, got " + std::string(f[1].text), "range");
    }
    // An exceedance frequency above 1000 per year (about 3 a day) is no seismic hazard
    // curve; 1e300 overflowed the integration into nan cars per year.
    if (*freq > 1000.0) {
      fail(l.number, f[1].column, "annual_frequency must be at most 1000 per year, got " + std::string(f[1].text),
           "range");
    }
    if (!(*pga <= 1.0e5)) {
      fail(l.number, f[0].column, "pga_gal must be at most 100000 (100 g), got " + std::string(f[0].text), "range");
    }
    if (!h.annual_frequency.empty() && !(*freq < h.annual_frequency.back())) {
      fail(l.number, f[1].column, "annual_frequency must be strictly decreasing (an exceedance frequency), got " +
           std::string(f[1].text) + " after the previous row's value", "range");
    }
    h.pga.push_back(*pga * kGal);
    h.annual_frequency.push_back(*freq);
  }
  if (h.pga.size() < 2) {
    fail(last, 1, "a hazard curve needs at least 2 rows after the header, got " + std::to_string(h.pga.size()),
         "format");
  }
  return h;
}

HazardCurve load_hazard_curve(const std::string& path) {
  return parse_hazard_curve(io_detail::read_file_bytes(path, "hazard file"), path);
}

std::vector<UnitLimitRow> parse_unit_limits(const std::string& text, const std::string& file) {
  auto fail = [&](int line, int column, const std::string& message, const std::string& rule) {
    throw ModelError(file, line, column, message, rule);
  };
  std::vector<std::string_view> names = {"motion", "unit", "x_centre_m", "pga_l_derailment_gal",
                                         "pga_l_deviation_gal", "safe_derailment_gal", "mode",
                                         "max_surface_force_kn", "failed"};
  int last = 1;
  const std::vector<CsvLine> lines = data_lines(text, &last);
  if (lines.empty()) fail(last, 1, "no header line '" + joined(names) + "'", "header");
  const bool with_variant = !lines.front().fields.empty() && lines.front().fields.front().text == "variant";
  if (with_variant) names.insert(names.begin(), "variant");
  check_header(lines.front(), names, fail);
  const std::size_t o = with_variant ? 1 : 0;  // offset of the motion column
  std::vector<UnitLimitRow> rows;
  for (std::size_t r = 1; r < lines.size(); ++r) {
    const CsvLine& l = lines[r];
    const std::vector<Field>& f = l.fields;
    if (f.size() != names.size()) {
      const int col = f.size() > names.size() ? f[names.size()].column : static_cast<int>(l.text.size()) + 1;
      fail(l.number, col, "a row must have " + std::to_string(names.size()) + " fields (" + joined(names) +
           "), got " + std::to_string(f.size()), "format");
    }
    auto number = [&](std::size_t k) {
      const std::optional<double> x = parse_number(f[k].text);
      if (!x) fail(l.number, f[k].column, std::string(names[k]) + " must be a finite number, got " + quoted(f[k].text), "number");
      return *x;
    };
    // An empty limit is none (infinity); a limit is in gal, > 0.
    auto limit = [&](std::size_t k) {
      if (f[k].text.empty()) return kInf;
      const double x = number(k);
      if (!(x > 0.0)) fail(l.number, f[k].column, std::string(names[k]) + " must be > 0 (or empty: none), got " + std::string(f[k].text), "range");
      return x * kGal;
    };
    UnitLimitRow row;
    if (with_variant) row.variant = std::string(f[0].text);
    row.motion = std::string(f[o].text);
    if (row.motion.empty()) fail(l.number, f[o].column, "motion must not be empty", "empty");
    const std::optional<int> unit = parse_int(f[o + 1].text);
    if (!unit) fail(l.number, f[o + 1].column, "unit must be an integer, got " + quoted(f[o + 1].text), "number");
    if (*unit < 0) fail(l.number, f[o + 1].column, "unit must be >= 0, got " + std::to_string(*unit), "range");
    row.limits.unit = *unit;
    row.limits.x = number(o + 2);
    for (std::size_t k : {o + 5, o + 7}) {  // not used here, but a malformed number is refused
      if (!f[k].text.empty()) number(k);
    }
    const std::optional<int> failed = parse_int(f[o + 8].text);
    if (!failed) fail(l.number, f[o + 8].column, "failed must be 0, 1 or 2, got " + quoted(f[o + 8].text), "number");
    if (*failed < 0 || *failed > 2) {
      fail(l.number, f[o + 8].column, "failed must be 0, 1 or 2, got " + std::to_string(*failed), "range");
    }
    // 1: no result; 2: a derailment limit without a deviation one, which the event tree needs.
    row.failed = *failed != 0;
    if (!row.failed) {
      row.limits.pga_derailment = limit(o + 3);
      row.limits.pga_deviation = limit(o + 4);
      if (row.limits.pga_deviation < row.limits.pga_derailment) {
        fail(l.number, f[o + 4].column, "pga_l_deviation_gal " + std::string(f[o + 4].text) +
             " is below pga_l_derailment_gal " + std::string(f[o + 3].text) + " (a deviated car has derailed)",
             "range");
      }
    }
    rows.push_back(std::move(row));
  }
  if (rows.empty()) fail(last, 1, "no data rows after the header", "format");
  return rows;
}

std::vector<UnitLimitRow> load_unit_limits(const std::string& path) {
  return parse_unit_limits(io_detail::read_file_bytes(path, "units file"), path);
}

// ---- The risk file ------------------------------------------------------------------------

namespace {

using io_detail::Bound;
using io_detail::location_of;
using io_detail::MapReader;
using io_detail::SchemaContext;

std::string resolve(const SchemaContext& ctx, const std::string& path) {
  std::filesystem::path p(path);
  if (p.is_relative()) p = std::filesystem::path(ctx.file()).parent_path() / p;
  return p.lexically_normal().string();
}

std::string motion_label(const std::string& variant, const std::string& motion) {
  return "motion '" + motion + "'" + (variant.empty() ? std::string() : " of variant '" + variant + "'");
}

// A fragility study's JSON, read without a fixed key list (it holds far more than is used
// here, and grows); the keys used are required and typed.
class ResultsReader {
 public:
  explicit ResultsReader(const std::string& path) : ctx_(path) {}
  const SchemaContext& context() const { return ctx_; }

  // The value of `key` in the object `map` (`what` names it); required.
  YAML::Node member(const YAML::Node& map, const std::string& key, const std::string& what) const {
    const auto kv = io_detail::peek_key(map, key);
    if (!kv) ctx_.fail(map, "missing key '" + key + "' in " + what, "required");
    return kv->second;
  }
  std::optional<YAML::Node> optional_member(const YAML::Node& map, const std::string& key) const {
    const auto kv = io_detail::peek_key(map, key);
    if (!kv) return std::nullopt;
    return kv->second;
  }
  void require_map(const YAML::Node& node, const std::string& what) const {
    if (!node.IsMap()) ctx_.fail(node, what + " must be a JSON object, got " + io_detail::describe_node(node), "type");
  }
  std::string text(const YAML::Node& node, const std::string& field) const {
    if (!node.IsScalar()) ctx_.fail(node, field + " must be a string, got " + io_detail::describe_node(node), "type");
    return node.Scalar();
  }
  // {"median" (gal), "zeta"} as m/s^2.
  LognormalFragility fit(const YAML::Node& node, const std::string& what) const {
    require_map(node, what);
    LognormalFragility f;
    const YAML::Node median = member(node, "median", what), zeta = member(node, "zeta", what);
    f.theta = io_detail::read_number(ctx_, median, "'median' in " + what, Bound::positive, location_of(median)) * kGal;
    f.beta = io_detail::read_number(ctx_, zeta, "'zeta' in " + what, Bound::positive, location_of(zeta));
    return f;
  }

 private:
  SchemaContext ctx_;
};

struct StateFits {
  bool fitted = false;
  std::string message;
  LognormalFragility mle;
  std::optional<LognormalFragility> joint;
  YAML::Node node;
};

StateFits read_state(const ResultsReader& rr, const YAML::Node& motion, const std::string& key,
                     const std::string& what) {
  StateFits s;
  const std::optional<YAML::Node> node = rr.optional_member(motion, key);
  if (!node) {
    s.message = "no " + key + " curve in the file";
    s.node = motion;
    return s;
  }
  s.node = *node;
  const std::string here = "the " + key + " of " + what;
  rr.require_map(*node, here);
  const YAML::Node fitted = rr.member(*node, "fitted", here);
  s.fitted = io_detail::read_bool(rr.context(), fitted, "'fitted' in " + here, location_of(fitted));
  if (const auto m = rr.optional_member(*node, "message")) s.message = rr.text(*m, "'message' in " + here);
  if (!s.fitted) return s;
  s.mle = rr.fit(rr.member(*node, "mle_gal", here), "'mle_gal' in " + here);
  if (const auto j = rr.optional_member(*node, "joint_gal")) s.joint = rr.fit(*j, "'joint_gal' in " + here);
  return s;
}

std::vector<RiskCurves> read_fragility_results(const std::string& path, const SchemaContext& parent, SourceLocation at) {
  const std::string bytes = io_detail::read_file_bytes(path, "fragility results file '" + path + "'", &parent, at);
  const ResultsReader rr(path);
  const SchemaContext& ctx = rr.context();
  const YAML::Node doc = io_detail::load_single_document(ctx, bytes, "fragility results file");
  rr.require_map(doc, "the fragility results file");
  std::string top_variant;
  if (const auto v = rr.optional_member(doc, "variant")) top_variant = rr.text(*v, "'variant'");
  const YAML::Node motions = rr.member(doc, "motions", "the fragility results file");
  if (!motions.IsSequence()) {
    ctx.fail(motions, "'motions' must be a list, got " + io_detail::describe_node(motions), "type");
  }
  if (motions.size() == 0) ctx.fail(motions, "'motions' is empty: no curves to use", "empty-list");
  std::vector<RiskCurves> out;
  for (std::size_t i = 0; i < motions.size(); ++i) {
    const YAML::Node m = motions[i];
    const std::string what = "motions[" + std::to_string(i) + "]";
    rr.require_map(m, what);
    const YAML::Node name = rr.member(m, "name", what);
    RiskCurves c;
    c.motion = io_detail::read_string(ctx, name, "'name' in " + what, location_of(name));
    c.variant = top_variant;
    if (const auto v = rr.optional_member(m, "variant")) c.variant = rr.text(*v, "'variant' in " + what);
    for (const RiskCurves& o : out) {
      if (o.variant == c.variant && o.motion == c.motion) {
        ctx.fail(name, motion_label(c.variant, c.motion) + " appears twice", "duplicate");
      }
    }
    const std::string label = what + " (" + motion_label(c.variant, c.motion) + ")";
    const StateFits d1 = read_state(rr, m, "derailment", label);
    const StateFits d2 = read_state(rr, m, "deviation", label);
    c.derailment_fitted = d1.fitted;
    const bool joint = d1.fitted && d2.fitted && d1.joint && d2.joint;
    c.fit = joint ? "joint" : "mle";
    if (d1.fitted) c.derailment = joint ? *d1.joint : d1.mle;
    if (d2.fitted) c.deviation = joint ? *d2.joint : d2.mle;
    if (!d1.fitted) c.message = "derailment not fitted" + (d1.message.empty() ? "" : ": " + d1.message);
    else if (!d2.fitted) c.message = "deviation not fitted" + (d2.message.empty() ? "" : ": " + d2.message);
    if (d1.fitted && c.deviation && c.deviation->theta < c.derailment.theta) {
      ctx.fail(d2.node, label + ": the deviation median " + std::to_string(c.deviation->theta / kGal) +
               " gal is below the derailment median " + std::to_string(c.derailment.theta / kGal) + " gal (" +
               c.fit + " fits)", "order");
    }
    out.push_back(std::move(c));
  }
  return out;
}

LognormalFragility read_given_curve(const MapReader& item, const std::string& key, const std::string& what) {
  const MapReader m = item.open(key, "the " + key + " curve of " + what, {"median_gal", "zeta"});
  LognormalFragility f;
  f.theta = m.number("median_gal", Bound::positive) * kGal;
  f.beta = m.number("zeta", Bound::positive);
  return f;
}

std::vector<RiskCurves> read_given_curves(const MapReader& top) {
  const SchemaContext& ctx = top.context();
  const std::vector<YAML::Node> items = top.sequence("curves");
  if (items.empty()) top.fail("curves", "'curves' in the risk file must not be empty", "empty-list");
  std::vector<RiskCurves> out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const std::string what = "curves[" + std::to_string(i) + "]";
    const MapReader m(ctx, items[i], what, {"name", "variant", "derailment", "deviation"},
                      top.item_location("curves", items[i]));
    RiskCurves c;
    c.motion = m.string("name");
    c.variant = m.string_or("variant", "");
    for (const RiskCurves& o : out) {
      if (o.variant == c.variant && o.motion == c.motion) {
        m.fail("name", motion_label(c.variant, c.motion) + " appears twice in 'curves'", "duplicate");
      }
    }
    c.fit = "given";
    c.derailment = read_given_curve(m, "derailment", what);
    if (m.has("deviation")) {
      c.deviation = read_given_curve(m, "deviation", what);
      if (c.deviation->theta < c.derailment.theta) {
        const MapReader d = m.open("deviation", "the deviation curve of " + what, {"median_gal", "zeta"});
        d.fail("median_gal", "the deviation median_gal of " + what + " is below its derailment median_gal " +
               "(deviation is the more severe state)", "order");
      }
    } else {
      c.message = "no deviation curve given";
    }
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace

RiskStudy parse_risk_study(const std::string& text, const std::string& file) {
  const SchemaContext ctx(file);
  const YAML::Node doc = io_detail::load_single_document(ctx, text, "risk file");
  const MapReader top(ctx, doc, "the risk file",
                      {"risk", "description", "hazard", "fragility", "curves", "expected_running_cars",
                       "existing_probability", "units", "costs", "extrapolate"});
  top.choice("risk", {"line"});
  RiskStudy st;
  st.file = file;
  st.description = top.string_or("description", "");

  st.hazard_file = resolve(ctx, top.string("hazard"));
  st.hazard = parse_hazard_curve(io_detail::read_file_bytes(st.hazard_file, "hazard file '" + st.hazard_file + "'",
                                                            &ctx, top.value_location("hazard")),
                                 st.hazard_file);

  if (top.has("fragility") && top.has("curves")) {
    top.fail("curves", "the risk file must have exactly one of fragility, curves (both given; fragility at line " +
             std::to_string(top.key_location("fragility").line) + ")", "conflict");
  }
  if (!top.has("fragility") && !top.has("curves")) {
    ctx.fail(top.location(), "missing required key 'fragility' or 'curves' in the risk file", "required");
  }
  if (top.has("fragility")) {
    st.fragility_file = resolve(ctx, top.string("fragility"));
    st.curves = read_fragility_results(st.fragility_file, ctx, top.value_location("fragility"));
  } else {
    st.curves = read_given_curves(top);
  }

  RiskOptions& o = st.options;
  io_detail::KeyLocations keys;
  top.number_into("expected_running_cars", o.expected_running_cars, Bound::non_negative);
  top.number_into("existing_probability", o.existing_probability, Bound::non_negative);
  top.boolean_into("extrapolate", o.extrapolate);
  io_detail::add_written_keys(top, {"expected_running_cars", "existing_probability"}, keys);
  if (top.has("costs")) {
    const MapReader c = top.open("costs", "the costs section", {"safe", "derailment", "deviation"});
    c.number_into("safe", o.costs.safe, Bound::non_negative);
    c.number_into("derailment", o.costs.derailment, Bound::non_negative);
    c.number_into("deviation", o.costs.deviation, Bound::non_negative);
  }
  if (std::string why; !o.IsValid(&why)) {
    ctx.fail(io_detail::locate_option(why, keys, top.location()), "invalid risk options: " + why, "risk-option");
  }

  if (top.has("units")) {
    st.units_file = resolve(ctx, top.string("units"));
    st.units = parse_unit_limits(io_detail::read_file_bytes(st.units_file, "units file '" + st.units_file + "'",
                                                            &ctx, top.value_location("units")),
                                 st.units_file);
  }
  return st;
}

RiskStudy load_risk_study(const std::string& path) {
  return parse_risk_study(io_detail::read_file_bytes(path, "risk file"), path);
}

}  // namespace railquake
