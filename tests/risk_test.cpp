// Seismic risk (analysis/risk.h): the segment-exact risk integral against the closed form of
// a single power law (Cornell et al. 2002) and against brute-force quadrature on a curved
// table, crossing curves and truncation; the event tree's invariants; the per-unit
// frequencies; every hazard / units CSV error with its line:column and rule; the risk file
// and the fragility study's JSON (studies/risk.yaml).
#include <gtest/gtest.h>

#include <cstdlib>

#include <sstream>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <stdexcept>
#include <utility>
#include <string>
#include <vector>

#include "railquake/analysis/risk.h"
#include "railquake/io/model_file.h"
#include "railquake/io/risk_file.h"

namespace railquake {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double relative_error(double value, double reference) { return std::abs(value - reference) / std::abs(reference); }

std::vector<double> geometric(double first, double last, int count) {
  std::vector<double> v;
  for (int k = 0; k < count; ++k) v.push_back(first * std::pow(last / first, double(k) / (count - 1)));
  return v;
}

// lambda = k0 x^-k tabulated at xs.
HazardCurve power_law(double k0, double k, const std::vector<double>& xs) {
  HazardCurve h;
  for (double x : xs) {
    h.pga.push_back(x);
    h.annual_frequency.push_back(k0 * std::pow(x, -k));
  }
  return h;
}

// ---- (a) one power law: the closed form ---------------------------------------------------

// Tolerance 1e-12: the table holds the power law rounded to doubles, so each segment's slope
// differs from k by ~1e-16 / ln(x_i+1 / x_i); the closed form's terms are each at most of the
// size of the result and telescope, so the error is a few tens of ulps (observed: 2.3e-15
// worst of 24 cases); 1e-12 leaves room for the libm functions (erfc, exp, log: ~1 ulp each) while any
// slip in the derivation (a missing factor, a sign) shows at 1e-3 or more.
TEST(Risk, SinglePowerLawMatchesTheClosedForm) {
  struct Case {
    double k, beta, theta;
  };
  // theta inside the table, near its ends, and outside it both ways (then the extrapolated
  // end segments carry most of the integral); k beta up to 2.
  const std::vector<Case> cases = {{2.5, 0.32, 7.1}, {1.0, 0.6, 3.0}, {4.0, 0.25, 20.0}, {3.0, 0.5, 0.3},
                                   {2.0, 1.0, 10.0}, {1.5, 0.2, 0.55}, {2.0, 0.3, 60.0}, {0.7, 0.8, 1.0}};
  const std::vector<std::vector<double>> tables = {
      geometric(0.5, 30.0, 18),                              // 50-3000 gal
      {0.5, 0.7, 1.0, 1.6, 2.0, 3.3, 5.0, 7.0, 7.5, 12.0, 30.0},  // irregular
      {1.0, 10.0}};                                          // one segment
  double worst = 0.0;
  for (const auto& xs : tables) {
    for (const Case& c : cases) {
      const double k0 = 2e-3;
      const HazardCurve h = power_law(k0, c.k, xs);
      const double exact = k0 * std::pow(c.theta, -c.k) * std::exp(0.5 * c.k * c.k * c.beta * c.beta);
      const double got = damage_frequency(h, {c.theta, c.beta});
      const double e = relative_error(got, exact);
      worst = std::max(worst, e);
      EXPECT_LT(e, 1e-12) << "k " << c.k << " beta " << c.beta << " theta " << c.theta << " points " << xs.size()
                          << ": " << got << " vs " << exact;
    }
  }
  std::printf("single power law: worst relative error %.2e (tolerance 1e-12)\n", worst);
}

// The interpolation is the power law itself, inside and outside the table (6 ulps).
TEST(Risk, FrequencyIsLogLogInterpolation) {
  const HazardCurve h = power_law(2e-3, 2.5, geometric(0.5, 30.0, 7));
  for (double x : {0.01, 0.5, 0.61, 1.0, 4.4, 29.9, 30.0, 100.0}) {
    EXPECT_LT(relative_error(h.frequency(x), 2e-3 * std::pow(x, -2.5)), 1e-14) << x;
  }
  EXPECT_EQ(h.frequency(kInf), 0.0);
  EXPECT_EQ(h.frequency(0.0), kInf);
  // Truncated: lambda(x_1) below, 0 above x_n, the table's own value at x_n.
  EXPECT_EQ(h.frequency(0.1, false), h.annual_frequency.front());
  EXPECT_EQ(h.frequency(30.0, false), h.annual_frequency.back());
  EXPECT_EQ(h.frequency(30.0001, false), 0.0);
  EXPECT_THROW(h.frequency(std::nan("")), std::invalid_argument);
}

// ---- (b) brute-force quadrature ------------------------------------------------------------

// A curved (concave in log-log, as hazard curves are) table: ln lambda = ln 1e-4 - 2.2 s
// - 0.35 s^2, s = ln(x / 4 m/s^2).
HazardCurve curved_table() {
  HazardCurve h;
  for (double x : geometric(0.5, 30.0, 15)) {
    const double s = std::log(x / 4.0);
    h.pga.push_back(x);
    h.annual_frequency.push_back(1e-4 * std::exp(-2.2 * s - 0.35 * s * s));
  }
  return h;
}

// integral of p(x) |d lambda| over the hazard as risk.h reads it (log-log linear between
// points, the end segments' laws beyond), by composite Simpson in u = ln x on each power-law
// piece separately (the integrand is smooth there, not across the table's points; `cuts`
// split pieces further), `per_piece` intervals each, lambda from the table itself (not from
// HazardCurve::frequency). Extrapolated: from lower_u to upper_u (the tails beyond are
// negligible by the choice of the bounds); truncated: [x_1, x_n] plus lambda(x_n) p(x_n).
double quadrature(const HazardCurve& h, const std::function<double(double)>& p, bool extrapolate,
                  double lower_u, double upper_u, int per_piece, const std::vector<double>& cuts = {}) {
  struct Law {
    double a, b;            // the piece [a, b] in u
    double u0, lambda0, k;  // lambda = lambda0 exp(-k (u - u0))
  };
  const std::size_t n = h.pga.size();
  std::vector<Law> laws;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double u0 = std::log(h.pga[i]), u1 = std::log(h.pga[i + 1]);
    laws.push_back({u0, u1, u0, h.annual_frequency[i],
                    std::log(h.annual_frequency[i] / h.annual_frequency[i + 1]) / (u1 - u0)});
  }
  if (extrapolate) {
    Law front = laws.front(), back = laws.back();
    front.a = lower_u;
    front.b = laws.front().a;
    back.a = laws.back().b;
    back.b = upper_u;
    laws.insert(laws.begin(), front);
    laws.push_back(back);
  }
  for (double c : cuts) {
    for (std::size_t j = 0; j < laws.size(); ++j) {
      if (c > laws[j].a && c < laws[j].b) {
        Law right = laws[j];
        right.a = c;
        laws[j].b = c;
        laws.insert(laws.begin() + static_cast<long>(j) + 1, right);
        break;
      }
    }
  }
  double sum = 0.0;
  for (const Law& l : laws) {
    const double step = (l.b - l.a) / per_piece;
    // -d lambda / du = k lambda(u).
    auto f = [&](double u) { return p(std::exp(u)) * l.k * l.lambda0 * std::exp(-l.k * (u - l.u0)); };
    double s = f(l.a) + f(l.b);
    for (int i = 1; i < per_piece; ++i) s += (i % 2 ? 4.0 : 2.0) * f(l.a + i * step);
    sum += s * step / 3.0;
  }
  if (!extrapolate) sum += p(h.pga.back()) * h.annual_frequency.back();
  return sum;
}

// Tolerance 1e-10: Simpson's error on a smooth piece is (h^4 / 180) max|f''''| (b - a),
// about (h / w)^4 / 180 relative for an integrand varying on a scale w in ln x (beta for the
// fragility, 1 / k for the hazard's exp(-k u)); with 20000 intervals per piece (16 pieces,
// ~3e5 points) the steps are 3e-5 to 7.5e-4 and h / w <= 3e-3, so below 1e-12; the cut
// tails, 45 beta below theta and 15 in ln x above x_n (e^-15k, k > 3 there), are below
// 1e-20. The brief asked for ~1e-6; 1e-10 still leaves a margin of 100 over the quadrature's
// own error, while a wrong closed form (a sign, a missing k beta shift in the Phi arguments)
// is off by 1e-2 or more.
TEST(Risk, CurvedTableMatchesBruteForceQuadrature) {
  const HazardCurve h = curved_table();
  double worst = 0.0;
  for (const LognormalFragility f : {LognormalFragility{7.1, 0.32}, LognormalFragility{2.0, 0.6},
                                     LognormalFragility{25.0, 0.27}, LognormalFragility{0.8, 0.45}}) {
    const double mu = std::log(f.theta);
    for (bool extrapolate : {true, false}) {
      const double got = damage_frequency(h, f, extrapolate);
      const double reference = quadrature(h, [&](double x) { return f.probability(x); }, extrapolate,
                                          mu - 45.0 * f.beta, std::log(30.0) + 15.0, 20000);
      const double e = relative_error(got, reference);
      worst = std::max(worst, e);
      EXPECT_LT(e, 1e-10) << "theta " << f.theta << " beta " << f.beta << (extrapolate ? "" : " truncated") << ": "
                         << got << " vs " << reference;
    }
  }
  std::printf("curved table vs Simpson: worst relative error %.2e (tolerance 1e-10)\n", worst);
}

// Crossing curves (separate fits with different betas): deviation = integral min(F_1, F_2),
// split exactly where they cross; the quadrature is cut there too (min() has a kink there,
// which would cost Simpson its h^4), so the same 1e-10 holds. One pair crosses inside the
// table, one above it (in the extrapolated tail).
TEST(Risk, CrossingCurvesIntegrateTheLowerOne) {
  const HazardCurve h = curved_table();
  for (const auto& [f1, f2] : {std::pair{LognormalFragility{6.3, 0.45}, LognormalFragility{14.5, 0.20}},
                               std::pair{LognormalFragility{6.3, 0.35}, LognormalFragility{14.5, 0.20}}}) {
    const double u_cross = (f2.beta * std::log(f1.theta) - f1.beta * std::log(f2.theta)) / (f2.beta - f1.beta);
    const EventTreeRisk r = event_tree_risk(h, f1, f2, {});
    auto lower = [&](double x) { return std::min(f1.probability(x), f2.probability(x)); };
    const double reference = quadrature(h, lower, true, std::log(f1.theta) - 45.0 * f1.beta,
                                        std::log(30.0) + 15.0, 20000, {u_cross});
    ASSERT_TRUE(r.deviation.has_value());
    const double e = relative_error(r.deviation->frequency, reference);
    EXPECT_LT(e, 1e-10) << "crossing at " << std::exp(u_cross) << ": " << r.deviation->frequency << " vs " << reference;
    std::printf("crossing at %.1f m/s^2: relative error %.2e (tolerance 1e-10)\n", std::exp(u_cross), e);
    // F_2 alone exceeds F_1 above the crossing: min() gives strictly less.
    EXPECT_LT(r.deviation->frequency, damage_frequency(h, f2));
    EXPECT_LE(r.deviation->frequency, r.derailment.frequency);
  }
}

// ---- (c) the event tree ---------------------------------------------------------------------

TEST(Risk, EventTreePatternsSumToTheTableEarthquakes) {
  const HazardCurve h = curved_table();
  const LognormalFragility f1{7.1, 0.32}, f2{21.2, 0.32};  // the joint fits' shape (spectrum I)
  for (bool extrapolate : {true, false}) {
    RiskOptions o;
    o.extrapolate = extrapolate;
    o.costs = {0.5, 1.0, 10.0};
    const EventTreeRisk r = event_tree_risk(h, f1, f2, o);
    ASSERT_TRUE(r.derailment_only && r.deviation && r.expected_annual_loss);
    EXPECT_EQ(r.earthquake_frequency, h.annual_frequency.front());
    if (extrapolate) {
      EXPECT_GT(r.below_table_frequency, 0.0);
    } else {
      EXPECT_EQ(r.below_table_frequency, 0.0);
    }
    const double sum = r.safe.frequency + r.derailment_only->frequency + r.deviation->frequency;
    // Sums of a few doubles of the size of lambda(x_1): a few ulps.
    EXPECT_LT(relative_error(sum, r.earthquake_frequency + r.below_table_frequency), 1e-14);
    EXPECT_LT(relative_error(r.derailment_only->frequency + r.deviation->frequency, r.derailment.frequency), 1e-14);
    EXPECT_LE(r.deviation->frequency, r.derailment.frequency);
    EXPECT_GT(r.deviation->frequency, 0.0);
    for (const PatternRisk* p : {&r.safe, &*r.derailment_only, &*r.deviation, &r.derailment}) {
      EXPECT_DOUBLE_EQ(p->probability, -std::expm1(-p->frequency));  // 1 - exp(-lambda), without cancellation
      EXPECT_DOUBLE_EQ(p->expected_cars, p->frequency * 3.674);
    }
    EXPECT_DOUBLE_EQ(r.deviation->expected_loss, 10.0 * r.deviation->expected_cars);
    EXPECT_DOUBLE_EQ(r.safe.expected_loss, 0.5 * r.safe.expected_cars);
    EXPECT_DOUBLE_EQ(*r.expected_annual_loss,
                     r.safe.expected_loss + r.derailment_only->expected_loss + r.deviation->expected_loss);
    // The derailment frequency is damage_frequency of F_1.
    EXPECT_DOUBLE_EQ(r.derailment.frequency, damage_frequency(h, f1, extrapolate));
  }
  // Truncation counts less (the tails' damage) than extrapolation, here.
  RiskOptions truncated;
  truncated.extrapolate = false;
  EXPECT_LT(event_tree_risk(h, f1, f2, truncated).derailment.frequency, event_tree_risk(h, f1, f2).derailment.frequency);
  // Without the deviation curve: the safe and all-derailment numbers, no loss.
  const EventTreeRisk partial = event_tree_risk(h, f1, std::nullopt);
  EXPECT_FALSE(partial.deviation || partial.derailment_only || partial.expected_annual_loss);
  EXPECT_DOUBLE_EQ(partial.derailment.frequency, event_tree_risk(h, f1, f2).derailment.frequency);
}

// ---- (d) evaluation units -------------------------------------------------------------------

TEST(Risk, UnitFrequenciesAreTheHazardAtTheirLimits) {
  const HazardCurve h = curved_table();
  const std::vector<RiskUnit> units = {
      {0, 12.5, h.pga[4], h.pga[9]},  // at table points: the table's values exactly
      {1, 37.5, 6.0, kInf},           // no deviation up to the top: 0
      {2, 62.5, kInf, kInf},          // none at all
      {3, 87.5, 0.2, 45.0}};          // outside the table: the end segments' power laws
  const std::vector<UnitRisk> r = unit_risks(h, units);
  ASSERT_EQ(r.size(), 4u);
  EXPECT_EQ(r[0].derailment_frequency, h.annual_frequency[4]);
  EXPECT_EQ(r[0].deviation_frequency, h.annual_frequency[9]);
  EXPECT_DOUBLE_EQ(r[0].expected_derailed_cars, h.annual_frequency[4] * 0.0148);
  EXPECT_EQ(r[1].derailment_frequency, h.frequency(6.0));
  EXPECT_EQ(r[1].deviation_frequency, 0.0);
  EXPECT_EQ(r[2].derailment_frequency, 0.0);
  EXPECT_EQ(r[2].expected_deviated_cars, 0.0);
  const double k_last = std::log(h.annual_frequency[13] / h.annual_frequency[14]) / std::log(h.pga[14] / h.pga[13]);
  EXPECT_LT(relative_error(r[3].deviation_frequency, h.annual_frequency[14] * std::pow(45.0 / 30.0, -k_last)), 1e-14);
  EXPECT_EQ(r[3].unit, 3);
  EXPECT_EQ(r[3].x, 87.5);
  const LineRisk total = line_total(r);
  EXPECT_EQ(total.units, 4);
  EXPECT_DOUBLE_EQ(total.expected_derailed_cars,
                   r[0].expected_derailed_cars + r[1].expected_derailed_cars + r[3].expected_derailed_cars);
  // Truncated: below x_1 every tabulated earthquake, above x_n none.
  RiskOptions t;
  t.extrapolate = false;
  const std::vector<UnitRisk> rt = unit_risks(h, units, t);
  EXPECT_EQ(rt[3].derailment_frequency, h.annual_frequency.front());
  EXPECT_EQ(rt[3].deviation_frequency, 0.0);
  // A step fragility at the unit's limit gives the same frequency by the event tree's rules:
  // lambda(x_L) = integral 1{x >= x_L} |d lambda| (a steep lognormal tends to it).
  const double steep = damage_frequency(h, {6.0, 1e-7});
  EXPECT_LT(relative_error(steep, r[1].derailment_frequency), 1e-6);

  EXPECT_THROW(unit_risks(h, {{0, 0.0, 5.0, 4.0}}), std::invalid_argument);  // deviation below derailment
  EXPECT_THROW(unit_risks(h, {{0, 0.0, 0.0, kInf}}), std::invalid_argument);
  EXPECT_THROW(unit_risks(h, {{0, 0.0, std::nan(""), kInf}}), std::invalid_argument);
}

// ---- (e) bad input ----------------------------------------------------------------------------

ModelError hazard_error(const std::string& text) {
  try {
    parse_hazard_curve(text, "h.csv");
  } catch (const ModelError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return ModelError("", 0, 0, "", "");
}

void expect_hazard_error(const std::string& text, int line, int column, const std::string& rule) {
  const ModelError e = hazard_error(text);
  EXPECT_EQ(e.file, "h.csv");
  EXPECT_EQ(e.line, line) << e.what();
  EXPECT_EQ(e.column, column) << e.what();
  EXPECT_EQ(e.rule, rule) << e.what();
}

TEST(Risk, HazardCsvReadsGalWithCommentsAndCrLf) {
  const HazardCurve h = parse_hazard_curve("# site X\n\npga_gal, annual_frequency\r\n50,1e-2\n  # mid\n400 , +1e-4\n", "h.csv");
  ASSERT_EQ(h.pga.size(), 2u);
  EXPECT_DOUBLE_EQ(h.pga[0], 0.5);
  EXPECT_DOUBLE_EQ(h.pga[1], 4.0);
  EXPECT_EQ(h.annual_frequency[1], 1e-4);
  const HazardCurve example = load_hazard_curve(std::string(RAILQUAKE_SOURCE_DIR) + "/models/hazard/example_hazard.csv");
  EXPECT_EQ(example.pga.size(), 18u);
  EXPECT_LT(relative_error(example.frequency(4.0), 1e-4), 1e-12);
}

TEST(Risk, HazardCsvErrorsCarryLineColumnAndRule) {
  expect_hazard_error("", 1, 1, "header");
  expect_hazard_error("# only a comment\n", 1, 1, "header");
  expect_hazard_error("pga,annual_frequency\n", 1, 1, "header");
  expect_hazard_error("pga_gal,frequency\n", 1, 9, "header");
  expect_hazard_error("pga_gal\n", 1, 8, "header");
  expect_hazard_error("pga_gal,annual_frequency,x\n", 1, 26, "header");
  expect_hazard_error("pga_gal,annual_frequency\n", 1, 1, "format");                 // no rows
  expect_hazard_error("pga_gal,annual_frequency\n50,1e-2\n", 2, 1, "format");        // one row
  expect_hazard_error("pga_gal,annual_frequency\n50,1e-2\n# end\n", 3, 1, "format");
  expect_hazard_error("pga_gal,annual_frequency\n50\n", 2, 3, "format");
  expect_hazard_error("pga_gal,annual_frequency\n50,1e-2,3\n", 2, 9, "format");
  expect_hazard_error("pga_gal,annual_frequency\nfifty,1e-2\n", 2, 1, "number");
  expect_hazard_error("pga_gal,annual_frequency\n50,\n", 2, 4, "number");
  expect_hazard_error("pga_gal,annual_frequency\n50,nan\n", 2, 4, "number");
  expect_hazard_error("pga_gal,annual_frequency\n0,1e-2\n", 2, 1, "range");
  expect_hazard_error("pga_gal,annual_frequency\n50,0\n", 2, 4, "range");
  expect_hazard_error("pga_gal,annual_frequency\n50,1e-2\n 50,1e-3\n", 3, 2, "range");  // pga not increasing
  expect_hazard_error("pga_gal,annual_frequency\n50,1e-2\n40,1e-3\n", 3, 1, "range");
  expect_hazard_error("pga_gal,annual_frequency\n50,1e-2\n100,1e-2\n", 3, 5, "range");  // frequency not decreasing
  expect_hazard_error("pga_gal,annual_frequency\n50,1e-2\n100,2e-2\n", 3, 5, "range");
  const ModelError e = hazard_error("pga_gal,annual_frequency\n50,1e-2\n100,2e-2\n");
  EXPECT_EQ(std::string(e.what()).rfind("h.csv:3:5: error: ", 0), 0u) << e.what();
  EXPECT_NE(std::string(e.what()).find("strictly decreasing"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("[range]"), std::string::npos) << e.what();
  try {
    load_hazard_curve("/nonexistent/hazard.csv");
    ADD_FAILURE() << "no error";
  } catch (const ModelError& m) {
    EXPECT_EQ(m.rule, "file-not-readable");
  }
}

TEST(Risk, InvalidCurvesAndOptionsThrow) {
  const HazardCurve h = curved_table();
  EXPECT_THROW(damage_frequency(h, {0.0, 0.3}), std::invalid_argument);
  EXPECT_THROW(damage_frequency(h, {-1.0, 0.3}), std::invalid_argument);
  EXPECT_THROW(damage_frequency(h, {5.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(damage_frequency(h, {5.0, std::nan("")}), std::invalid_argument);
  EXPECT_THROW(event_tree_risk(h, {5.0, 0.3}, LognormalFragility{4.0, 0.3}), std::invalid_argument);  // theta_2 < theta_1
  EXPECT_THROW(event_tree_risk(h, {5.0, 0.3}, LognormalFragility{6.0, -0.3}), std::invalid_argument);
  try {
    event_tree_risk(h, {5.0, 0.3}, LognormalFragility{4.0, 0.3});
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("deviation median"), std::string::npos) << e.what();
  }
  HazardCurve bad = h;
  bad.annual_frequency[3] = bad.annual_frequency[2];
  std::string why;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("strictly decreasing at point 3"), std::string::npos) << why;
  EXPECT_THROW(damage_frequency(bad, {5.0, 0.3}), std::invalid_argument);
  EXPECT_THROW(damage_frequency(HazardCurve{{1.0}, {1e-3}}, {5.0, 0.3}), std::invalid_argument);
  RiskOptions o;
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.existing_probability = 1.5;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("existing_probability"), std::string::npos) << why;
  EXPECT_THROW(event_tree_risk(h, {5.0, 0.3}, std::nullopt, o), std::invalid_argument);
  o = {};
  o.costs.deviation = -1.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("deviation"), std::string::npos) << why;
}

// Extreme but valid curves stay finite (log space): a steep hazard, a wide fragility, a
// median far outside the table.
TEST(Risk, ExtremeCurvesStayFinite) {
  const HazardCurve h = power_law(1e-3, 8.0, geometric(0.5, 30.0, 10));
  const double exact = 1e-3 * std::pow(1e3, -8.0) * std::exp(0.5 * 64.0 * 9.0);  // k beta = 24
  EXPECT_LT(relative_error(damage_frequency(h, {1e3, 3.0}), exact), 1e-11);
  const double tiny = damage_frequency(h, {1e-3, 0.05});  // everything damages: lambda ~ 1e-3 * 1e24
  EXPECT_TRUE(std::isfinite(tiny));
  EXPECT_LT(relative_error(tiny, 1e-3 * std::pow(1e-3, -8.0) * std::exp(0.5 * 64.0 * 0.0025)), 1e-11);
  RiskOptions t;
  t.extrapolate = false;
  const EventTreeRisk r = event_tree_risk(h, {1e6, 0.1}, LognormalFragility{2e6, 0.1}, t);
  EXPECT_GE(r.derailment.frequency, 0.0);
  EXPECT_LT(r.derailment.frequency, 1e-300);
  EXPECT_DOUBLE_EQ(r.safe.frequency, h.annual_frequency.front());
}

// ---- Units CSV, risk file, fragility JSON ---------------------------------------------------

const std::string kUnitsHeader =
    "motion,unit,x_centre_m,pga_l_derailment_gal,pga_l_deviation_gal,safe_derailment_gal,mode,max_surface_force_kn,failed\n";

TEST(Risk, UnitsCsvWithAndWithoutVariant) {
  const std::vector<UnitLimitRow> rows =
      parse_unit_limits(kUnitsHeader + "sI,0,12.5,600,,500,upper_centre_rolling,0,0\nsI,1,37.5,,,0,none,0,1\n"
                                       "sI,2,62.5,300,1500,200,m,1.5,0\n", "u.csv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].variant, "");
  EXPECT_EQ(rows[0].motion, "sI");
  EXPECT_DOUBLE_EQ(rows[0].limits.pga_derailment, 6.0);
  EXPECT_EQ(rows[0].limits.pga_deviation, kInf);
  EXPECT_TRUE(rows[1].failed);
  EXPECT_DOUBLE_EQ(rows[2].limits.pga_deviation, 15.0);
  const std::vector<UnitLimitRow> v = parse_unit_limits("variant," + kUnitsHeader + "fwd,sI,3,87.5,700,,600,m,0,0\n", "u.csv");
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].variant, "fwd");
  EXPECT_EQ(v[0].limits.unit, 3);
  auto error = [](const std::string& text) {
    try {
      parse_unit_limits(text, "u.csv");
    } catch (const ModelError& e) {
      return e;
    }
    ADD_FAILURE() << "no error for:\n" << text;
    return ModelError("", 0, 0, "", "");
  };
  EXPECT_EQ(error("motion,unit\n").rule, "header");
  EXPECT_EQ(error(kUnitsHeader).rule, "format");
  const ModelError below = error(kUnitsHeader + "sI,0,12.5,600,500,500,m,0,0\n");
  EXPECT_EQ(below.rule, "range");
  EXPECT_EQ(below.line, 2);
  EXPECT_EQ(below.column, 15);
  EXPECT_EQ(error(kUnitsHeader + "sI,0,12.5,6x0,,500,m,0,0\n").column, 11);
  EXPECT_EQ(error(kUnitsHeader + "sI,0,12.5,600,,500,m,0,3\n").rule, "range");
  // 2: a derailment limit without a deviation one: left out, as a unit without a result.
  EXPECT_TRUE(parse_unit_limits(kUnitsHeader + "sI,0,12.5,600,,500,m,0,2\n", "u.csv")[0].failed);
  EXPECT_EQ(error(kUnitsHeader + ",0,12.5,600,,500,m,0,0\n").rule, "empty");
  EXPECT_EQ(error(kUnitsHeader + "sI,0,12.5,600,,500,m,0\n").rule, "format");
}

// A scratch directory for the file tests.
struct Scratch {
  std::filesystem::path dir;
  Scratch() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir = std::filesystem::temp_directory_path() / ("railquake_risk_" + std::to_string(::getpid()) + "_" + info->name());
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
  }
  ~Scratch() { std::filesystem::remove_all(dir); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  }
};

TEST(Risk, StudyFileReadsTheFragilityStudysJson) {
  const RiskStudy st = load_risk_study(std::string(RAILQUAKE_SOURCE_DIR) + "/studies/risk.yaml");
  EXPECT_EQ(st.hazard.pga.size(), 18u);
  ASSERT_EQ(st.curves.size(), 2u);
  EXPECT_EQ(st.curves[0].motion, "spectrum_I");
  EXPECT_EQ(st.curves[0].variant, "");
  EXPECT_EQ(st.curves[0].fit, "joint");
  // The values the reader must find, taken from the committed fragility.json by a plain
  // text search (no YAML/JSON parser, and no number copied into this test, so that a re-run
  // of the study does not break it): spectrum_I's derailment and deviation "joint_gal".
  std::ifstream in(std::string(RAILQUAKE_SOURCE_DIR) + "/studies/results/fragility/fragility.json");
  std::stringstream text;
  text << in.rdbuf();
  const std::string json = text.str();
  auto after = [&](std::size_t from, const std::string& key) {
    const std::size_t at = json.find(key, from);
    EXPECT_NE(at, std::string::npos) << key;
    return at == std::string::npos ? json.size() : at + key.size();
  };
  const std::size_t motion = after(0, "\"name\": \"spectrum_I\"");
  const std::size_t joint_d = after(after(motion, "\"state\": \"derailment\""), "\"joint_gal\": {\"median\": ");
  const std::size_t joint_v = after(after(motion, "\"state\": \"deviation\""), "\"joint_gal\": {\"median\": ");
  const double median_d = std::strtod(json.c_str() + joint_d, nullptr);
  const double zeta_d = std::strtod(json.c_str() + after(joint_d, "\"zeta\": "), nullptr);
  const double median_v = std::strtod(json.c_str() + joint_v, nullptr);
  ASSERT_GT(median_d, 0.0);
  // The JSON's 10 significant digits bound the comparison (gal -> m/s2 is exact x 0.01).
  EXPECT_NEAR(st.curves[0].derailment.theta, median_d / 100.0, 1e-9 * median_d);
  ASSERT_TRUE(st.curves[0].deviation.has_value());
  EXPECT_NEAR(st.curves[0].deviation->theta, median_v / 100.0, 1e-9 * median_v);
  EXPECT_NEAR(st.curves[0].derailment.beta, zeta_d, 1e-9);
  EXPECT_EQ(st.curves[0].derailment.beta, st.curves[0].deviation->beta);
  EXPECT_EQ(st.units.size(), 502u);
  EXPECT_DOUBLE_EQ(st.options.costs.deviation, 10.0);
  EXPECT_TRUE(st.options.extrapolate);
  // The whole chain runs on it.
  const EventTreeRisk r = event_tree_risk(st.hazard, st.curves[0].derailment, st.curves[0].deviation, st.options);
  EXPECT_GT(r.derailment.frequency, r.deviation->frequency);
}

TEST(Risk, StudyFileErrorsAreLocated) {
  Scratch s;
  s.write("h.csv", "pga_gal,annual_frequency\n50,1e-2\n400,1e-4\n3000,1e-6\n");
  auto error = [&](const std::string& yaml) {
    const std::string path = s.write("risk.yaml", yaml);
    try {
      load_risk_study(path);
    } catch (const ModelError& e) {
      return e;
    }
    ADD_FAILURE() << "no error for:\n" << yaml;
    return ModelError("", 0, 0, "", "");
  };
  const std::string curves = "curves: [{name: a, derailment: {median_gal: 700, zeta: 0.3}, deviation: {median_gal: 2000, zeta: 0.3}}]\n";
  const RiskStudy ok = load_risk_study(s.write("ok.yaml", "risk: line\nhazard: h.csv\n" + curves + "extrapolate: false\n"));
  ASSERT_EQ(ok.curves.size(), 1u);
  EXPECT_EQ(ok.curves[0].fit, "given");
  EXPECT_DOUBLE_EQ(ok.curves[0].derailment.theta, 7.0);
  EXPECT_FALSE(ok.options.extrapolate);

  ModelError e = error("risk: line\nhazard: h.csv\n" + curves + "extrapolat: true\n");
  EXPECT_EQ(e.rule, "unknown-key");
  EXPECT_EQ(e.line, 4);
  e = error("risk: line\nhazard: missing.csv\n" + curves);
  EXPECT_EQ(e.rule, "file-not-readable");
  EXPECT_EQ(e.line, 2);
  EXPECT_EQ(e.column, 9);
  e = error("risk: line\nhazard: h.csv\n");
  EXPECT_EQ(e.rule, "required");
  e = error("risk: line\nhazard: h.csv\nfragility: f.json\n" + curves);
  EXPECT_EQ(e.rule, "conflict");
  e = error("risk: line\nhazard: h.csv\ncurves: [{name: a, derailment: {median_gal: 700, zeta: 0.3}, deviation: {median_gal: 600, zeta: 0.3}}]\n");
  EXPECT_EQ(e.rule, "order");
  EXPECT_EQ(e.line, 3);
  e = error("risk: line\nhazard: h.csv\n" + curves + "existing_probability: 2\n");
  EXPECT_EQ(e.rule, "risk-option");
  EXPECT_EQ(e.line, 4);
  e = error("risk: line\nhazard: h.csv\n" + curves + "costs: {deviation: -1}\n");
  EXPECT_EQ(e.rule, "non-negative");
  // The hazard's own errors are located in the hazard file.
  s.write("bad.csv", "pga_gal,annual_frequency\n50,1e-2\n40,1e-3\n");
  e = error("risk: line\nhazard: bad.csv\n" + curves);
  EXPECT_EQ(e.file, (s.dir / "bad.csv").string());
  EXPECT_EQ(e.line, 3);

  // The fragility JSON: a variant at the top, one per motion, an unfitted deviation, and
  // errors located in the JSON.
  s.write("f.json", R"({"variant": "base", "motions": [
  {"name": "m1", "derailment": {"fitted": true, "mle_gal": {"median": 700, "zeta": 0.3}},
                 "deviation": {"fitted": false, "message": "no unit fails at any level"}},
  {"name": "m1", "variant": "reverse", "derailment": {"fitted": true, "mle_gal": {"median": 650, "zeta": 0.3},
     "joint_gal": {"median": 660, "zeta": 0.31}}, "deviation": {"fitted": true, "mle_gal": {"median": 1500, "zeta": 0.2},
     "joint_gal": {"median": 1550, "zeta": 0.31}}},
  {"name": "m2", "derailment": {"fitted": false, "message": "no unit fails at any level"}, "deviation": {"fitted": false}}
]}
)");
  const RiskStudy j = load_risk_study(s.write("j.yaml", "risk: line\nhazard: h.csv\nfragility: f.json\n"));
  ASSERT_EQ(j.curves.size(), 3u);
  EXPECT_EQ(j.curves[0].variant, "base");
  EXPECT_EQ(j.curves[0].fit, "mle");
  EXPECT_FALSE(j.curves[0].deviation.has_value());
  EXPECT_NE(j.curves[0].message.find("no unit fails"), std::string::npos) << j.curves[0].message;
  EXPECT_EQ(j.curves[1].variant, "reverse");
  EXPECT_EQ(j.curves[1].fit, "joint");
  EXPECT_DOUBLE_EQ(j.curves[1].deviation->theta, 15.5);
  EXPECT_FALSE(j.curves[2].derailment_fitted);

  s.write("g.json", "{\"motions\": [{\"name\": \"m\", \"derailment\": {\"fitted\": true,\n \"mle_gal\": {\"median\": \"700\", \"zeta\": 0.3}}}]}\n");
  e = error("risk: line\nhazard: h.csv\nfragility: g.json\n");
  EXPECT_EQ(e.file, (s.dir / "g.json").string());
  EXPECT_EQ(e.rule, "type");
  EXPECT_EQ(e.line, 2);
  s.write("o.json", "{\"motions\": [{\"name\": \"m\", \"derailment\": {\"fitted\": true, \"mle_gal\": {\"median\": 700, \"zeta\": 0.3}},\n"
                    " \"deviation\": {\"fitted\": true, \"mle_gal\": {\"median\": 600, \"zeta\": 0.3}}}]}\n");
  e = error("risk: line\nhazard: h.csv\nfragility: o.json\n");
  EXPECT_EQ(e.rule, "order");
  EXPECT_EQ(e.line, 2);
}

}  // namespace
}  // namespace railquake
