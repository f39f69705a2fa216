// Fragility fits (analysis/fragility.h): Baker's (2015) published example by maximum
// likelihood and least squares; recovery of a known curve from synthetic counts, with its
// covariance and (deterministic) bootstrap intervals; the non-crossing joint fit of two
// damage states; every CSV error with its line:column and rule; the IsValid messages.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "railquake/analysis/fragility.h"
#include "railquake/io/model_file.h"
#include "railquake/io/fragility_counts_file.h"

namespace railquake {
namespace {

const std::string kBaker = std::string(RAILQUAKE_SOURCE_DIR) + "/tests/data/reference/baker2015_example.csv";

double Phi(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

// Expected counts (rounded) of a lognormal curve at the given levels, n cases each.
FragilityCounts expected_counts(double theta, double beta, const std::vector<double>& im, int n) {
  FragilityCounts c;
  for (double x : im) {
    c.im.push_back(x);
    c.cases.push_back(n);
    c.failures.push_back(static_cast<int>(std::lround(n * Phi(std::log(x / theta) / beta))));
  }
  return c;
}

std::vector<double> geometric_levels(double first, double last, int count) {
  std::vector<double> v;
  for (int k = 0; k < count; ++k) {
    v.push_back(first * std::pow(last / first, double(k) / (count - 1)));
  }
  return v;
}

// ---- 1. Baker (2015) -------------------------------------------------------------------

TEST(FragilityTest, BakerExampleMaximumLikelihood) {
  const FragilityCounts c = load_fragility_counts(kBaker);
  ASSERT_EQ(c.im.size(), 8u);
  const LognormalFit fit = fit_maximum_likelihood(c);
  EXPECT_TRUE(fit.converged) << fit.message;
  // README: theta = 1.0761, beta = 0.4292 (4 decimals, i.e. +-5e-5 of rounding); the issue
  // asks for 1e-3, far above the rounding and the solver's tolerance.
  EXPECT_NEAR(fit.theta, 1.0761, 1e-3);
  EXPECT_NEAR(fit.beta, 0.4292, 1e-3);
  // -ln L = 10.7977 with the binomial coefficients; same 1e-3 (the value is given to 4
  // decimals and is flat at the optimum, so the parameters' tolerance barely moves it).
  EXPECT_NEAR(-fit.log_likelihood, 10.7977, 1e-3);
  EXPECT_GT(fit.r_squared, 0.9);
  EXPECT_LT(fit.r_squared, 1.0);
  // Covariance interval around the estimate.
  EXPECT_LT(fit.theta_low, fit.theta);
  EXPECT_GT(fit.theta_high, fit.theta);
  EXPECT_LT(fit.beta_low, fit.beta);
  EXPECT_GT(fit.beta_high, fit.beta);
  EXPECT_EQ(fit.theta_boot_low, 0.0);  // no bootstrap asked
  std::printf("Baker MLE: theta %.6f beta %.6f -lnL %.6f R2 %.4f theta95 [%.4f, %.4f] beta95 [%.4f, %.4f]\n",
              fit.theta, fit.beta, -fit.log_likelihood, fit.r_squared, fit.theta_low, fit.theta_high,
              fit.beta_low, fit.beta_high);
}

TEST(FragilityTest, BakerExampleLeastSquares) {
  const FragilityCounts c = load_fragility_counts(kBaker);
  const LognormalFit fit = fit_least_squares(c);
  EXPECT_TRUE(fit.converged) << fit.message;
  // README: "about theta = 1.124, beta = 0.507" (3 decimals, so +-5e-4 of rounding); 5e-3
  // allows for the README's "about" (the fit is not pinned to more digits there).
  EXPECT_NEAR(fit.theta, 1.124, 5e-3);
  EXPECT_NEAR(fit.beta, 0.507, 5e-3);
  // Least squares maximises R^2 over the curves, so it beats the MLE's; its binomial
  // likelihood is lower than the maximum.
  const LognormalFit mle = fit_maximum_likelihood(c);
  EXPECT_GE(fit.r_squared, mle.r_squared);
  EXPECT_LT(fit.log_likelihood, mle.log_likelihood);
  EXPECT_GT(fit.theta_high, fit.theta);
  EXPECT_LT(fit.theta_low, fit.theta);
  std::printf("Baker LSQ: theta %.6f beta %.6f R2 %.4f (MLE R2 %.4f)\n", fit.theta, fit.beta,
              fit.r_squared, mle.r_squared);
}

// ---- 2. Recovery -----------------------------------------------------------------------

TEST(FragilityTest, RecoversKnownCurveWithIntervals) {
  const double theta = 0.8, beta = 0.35;
  const FragilityCounts c = expected_counts(theta, beta, geometric_levels(0.4, 1.6, 10), 2000);
  FragilityFitOptions o;
  o.bootstrap_samples = 200;
  o.seed = 12345;
  const LognormalFit fit = fit_maximum_likelihood(c, o);
  EXPECT_TRUE(fit.converged) << fit.message;
  // 1 %: with 20000 cases, real draws would scatter theta by about beta / sqrt(N_eff) ~ 0.4 %
  // and beta by ~1 % (N_eff ~ the few thousand informative cases), so 1 % is what a sampled
  // data set would meet; expected counts leave only the rounding (<= 0.5 / 2000 in each
  // fraction), which moves the fit by far less.
  EXPECT_NEAR(fit.theta / theta - 1.0, 0.0, 0.01);
  EXPECT_NEAR(fit.beta / beta - 1.0, 0.0, 0.01);
  EXPECT_LT(fit.theta_low, theta);
  EXPECT_GT(fit.theta_high, theta);
  EXPECT_LT(fit.beta_low, beta);
  EXPECT_GT(fit.beta_high, beta);
  // The bootstrap intervals bracket the fit and are of the covariance's size (within 2x).
  EXPECT_LT(fit.theta_boot_low, fit.theta);
  EXPECT_GT(fit.theta_boot_high, fit.theta);
  EXPECT_LT(fit.beta_boot_low, fit.beta);
  EXPECT_GT(fit.beta_boot_high, fit.beta);
  const double cov_width = fit.theta_high - fit.theta_low;
  const double boot_width = fit.theta_boot_high - fit.theta_boot_low;
  EXPECT_GT(boot_width, 0.5 * cov_width);
  EXPECT_LT(boot_width, 2.0 * cov_width);
  std::printf("Recovery: theta %.6f (err %.2e) beta %.6f (err %.2e)\n"
              "  cov theta [%.5f, %.5f] beta [%.5f, %.5f]; boot theta [%.5f, %.5f] beta [%.5f, %.5f]\n",
              fit.theta, fit.theta / theta - 1.0, fit.beta, fit.beta / beta - 1.0, fit.theta_low,
              fit.theta_high, fit.beta_low, fit.beta_high, fit.theta_boot_low, fit.theta_boot_high,
              fit.beta_boot_low, fit.beta_boot_high);

  // Deterministic: the same seed gives the same numbers, bit for bit; another seed differs.
  const LognormalFit again = fit_maximum_likelihood(c, o);
  EXPECT_EQ(again.theta_boot_low, fit.theta_boot_low);
  EXPECT_EQ(again.theta_boot_high, fit.theta_boot_high);
  EXPECT_EQ(again.beta_boot_low, fit.beta_boot_low);
  EXPECT_EQ(again.beta_boot_high, fit.beta_boot_high);
  FragilityFitOptions other = o;
  other.seed = 54321;
  const LognormalFit different = fit_maximum_likelihood(c, other);
  EXPECT_NE(different.theta_boot_low, fit.theta_boot_low);
  EXPECT_EQ(different.theta, fit.theta);  // the point fit does not depend on the seed
}

TEST(FragilityTest, LeastSquaresBootstrapAndRecovery) {
  const FragilityCounts c = expected_counts(0.8, 0.35, geometric_levels(0.4, 1.6, 10), 2000);
  FragilityFitOptions o;
  o.bootstrap_samples = 50;
  const LognormalFit fit = fit_least_squares(c, o);
  EXPECT_NEAR(fit.theta / 0.8 - 1.0, 0.0, 0.01);  // same reasoning as above
  EXPECT_NEAR(fit.beta / 0.35 - 1.0, 0.0, 0.01);
  EXPECT_GT(fit.r_squared, 0.9999);  // expected counts: only the rounding is left
  EXPECT_LT(fit.theta_boot_low, fit.theta);
  EXPECT_GT(fit.theta_boot_high, fit.theta);
}

// ---- 3. Non-crossing -------------------------------------------------------------------

TEST(FragilityTest, NonCrossingJointFit) {
  const std::vector<double> levels = geometric_levels(0.2, 2.5, 12);
  // Separate curves cross at x = 1.35 (different betas): above it P_upper > P_lower.
  const FragilityCounts lower = expected_counts(0.6, 0.6, levels, 100);
  const FragilityCounts upper = expected_counts(0.9, 0.3, levels, 100);
  const LognormalFit a = fit_maximum_likelihood(lower), b = fit_maximum_likelihood(upper);
  bool separate_cross = false;
  for (double x = 0.05; x <= 5.0; x *= 1.05) separate_cross = separate_cross || b.probability(x) > a.probability(x);
  EXPECT_TRUE(separate_cross);

  const JointFit j = fit_non_crossing(lower, upper);
  EXPECT_TRUE(j.lower.converged) << j.lower.message;
  EXPECT_EQ(j.lower.beta, j.upper.beta);
  EXPECT_GE(j.upper.theta, j.lower.theta);
  for (double x = 0.01; x <= 20.0; x *= 1.05) {
    EXPECT_LE(j.upper.probability(x), j.lower.probability(x)) << "x = " << x;
  }
  // Constrained: the joint likelihood cannot beat the separate ones.
  EXPECT_LE(j.lower.log_likelihood + j.upper.log_likelihood, a.log_likelihood + b.log_likelihood + 1e-9);
  EXPECT_LT(j.lower.theta_low, j.lower.theta);
  EXPECT_GT(j.upper.theta_high, j.upper.theta);
  // Data that want theta_2 < theta_1 (the states swapped): the joint fit sits on the
  // boundary theta_2 = theta_1 (delta -> 0); 1e-3 relative is where ln delta has stopped.
  const JointFit swapped = fit_non_crossing(upper, lower);
  EXPECT_GE(swapped.upper.theta, swapped.lower.theta);
  EXPECT_NEAR(swapped.upper.theta / swapped.lower.theta, 1.0, 1e-3);
  std::printf("Crossing data: separate (%.4f, %.4f) (%.4f, %.4f); joint theta %.4f %.4f beta %.4f lnL %.3f %.3f\n",
              a.theta, a.beta, b.theta, b.beta, j.lower.theta, j.upper.theta, j.lower.beta,
              j.lower.log_likelihood, j.upper.log_likelihood);
}

TEST(FragilityTest, NonCrossingMatchesSeparateFitsWhenOrdered) {
  const std::vector<double> levels = geometric_levels(0.2, 2.5, 12);
  const FragilityCounts lower = expected_counts(0.6, 0.4, levels, 2000);
  const FragilityCounts upper = expected_counts(1.0, 0.4, levels, 2000);
  const LognormalFit a = fit_maximum_likelihood(lower), b = fit_maximum_likelihood(upper);
  const JointFit j = fit_non_crossing(lower, upper);
  // The data share a beta and are ordered, so the constraint is not active: the joint fit
  // equals the separate ones up to the rounding of the counts (which gives the separate fits
  // slightly different betas); 0.5 % is well above that and far below the curves' spread.
  EXPECT_NEAR(j.lower.theta / a.theta - 1.0, 0.0, 5e-3);
  EXPECT_NEAR(j.upper.theta / b.theta - 1.0, 0.0, 5e-3);
  EXPECT_NEAR(j.lower.beta / a.beta - 1.0, 0.0, 5e-3);
  EXPECT_NEAR(j.upper.beta / b.beta - 1.0, 0.0, 5e-3);
  EXPECT_NEAR(j.lower.log_likelihood + j.upper.log_likelihood, a.log_likelihood + b.log_likelihood, 0.05);
  std::printf("Ordered data: separate (%.5f, %.5f) (%.5f, %.5f); joint theta %.5f %.5f beta %.5f\n",
              a.theta, a.beta, b.theta, b.beta, j.lower.theta, j.upper.theta, j.lower.beta);
}

// ---- 4. Input errors -------------------------------------------------------------------

ModelError parse_error(const std::string& text) {
  try {
    parse_fragility_counts(text, "c.csv");
  } catch (const ModelError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return ModelError("", 0, 0, "", "");
}

void expect_error(const std::string& text, int line, int column, const std::string& rule) {
  const ModelError e = parse_error(text);
  EXPECT_EQ(e.line, line) << e.what();
  EXPECT_EQ(e.column, column) << e.what();
  EXPECT_EQ(e.rule, rule) << e.what();
  EXPECT_EQ(e.file, "c.csv");
}

TEST(FragilityTest, ParsesCommentsBlankLinesAndCrLf) {
  const FragilityCounts c =
      parse_fragility_counts("# Baker\n\n im , n , failures\r\n0.5,10,1\n  # mid\n\n1.0, 10 ,+5\n", "c.csv");
  ASSERT_EQ(c.im.size(), 2u);
  EXPECT_EQ(c.im[1], 1.0);
  EXPECT_EQ(c.cases[1], 10);
  EXPECT_EQ(c.failures[1], 5);
  std::string error;
  EXPECT_TRUE(c.IsValid(&error)) << error;
}

TEST(FragilityTest, CsvErrorsCarryLineColumnAndRule) {
  expect_error("", 1, 1, "header");
  expect_error("# only a comment\n", 1, 1, "header");
  expect_error("n,im,failures\n", 1, 1, "header");
  expect_error("im,n,fails\n", 1, 6, "header");
  expect_error("im,n\n", 1, 5, "header");
  expect_error("im,n,failures,x\n", 1, 15, "header");
  expect_error("im,n,failures\n", 1, 1, "format");  // no data rows
  expect_error("im,n,failures\n0.5,10\n", 2, 7, "format");
  expect_error("im,n,failures\n0.5,10,1,2\n", 2, 10, "format");
  expect_error("im,n,failures\nabc,10,1\n", 2, 1, "number");
  expect_error("im,n,failures\n0.5,10.5,1\n", 2, 5, "number");
  expect_error("im,n,failures\n0.5,10,\n", 2, 8, "number");
  expect_error("im,n,failures\n0.5,10,+-1\n", 2, 8, "number");
  expect_error("im,n,failures\nnan,10,1\n", 2, 1, "number");
  expect_error("im,n,failures\n0.5,0,0\n", 2, 5, "range");
  expect_error("im,n,failures\n0.5,10,11\n", 2, 8, "range");
  expect_error("im,n,failures\n0.5,10,-1\n", 2, 8, "range");
  expect_error("im,n,failures\n0,10,1\n", 2, 1, "range");
  expect_error("im,n,failures\n0.5,10,1\n# c\n0.5,10,1\n", 4, 1, "range");
  expect_error("im,n,failures\n0.5,10,1\n 0.4,10,1\n", 3, 2, "range");
  const ModelError e = parse_error("im,n,failures\n0.5,10,11\n");
  EXPECT_EQ(std::string(e.what()).rfind("c.csv:2:8: error: ", 0), 0u) << e.what();
  EXPECT_NE(std::string(e.what()).find("[range]"), std::string::npos) << e.what();

  try {
    load_fragility_counts("/nonexistent/counts.csv");
    ADD_FAILURE() << "no error";
  } catch (const ModelError& m) {
    EXPECT_EQ(m.rule, "file-not-readable");
    EXPECT_EQ(m.line, 0);
  }
}

TEST(FragilityTest, IsValidMessagesAndFitArguments) {
  std::string error;
  FragilityCounts c{{0.5, 1.0}, {10, 10}, {1, 5}};
  EXPECT_TRUE(c.IsValid(&error));
  EXPECT_FALSE(FragilityCounts{}.IsValid(&error));
  EXPECT_NE(error.find("no intensity levels"), std::string::npos) << error;
  FragilityCounts bad = c;
  bad.cases.pop_back();
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("same size"), std::string::npos) << error;
  bad = c;
  bad.im[1] = 0.5;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("strictly increasing at level 1"), std::string::npos) << error;
  bad = c;
  bad.im[0] = -1.0;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("> 0 at level 0"), std::string::npos) << error;
  bad = c;
  bad.cases[0] = 0;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("cases must be >= 1"), std::string::npos) << error;
  bad = c;
  bad.failures[1] = 11;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("failures must be in [0, cases] at level 1"), std::string::npos) << error;
  EXPECT_THROW(fit_maximum_likelihood(bad), std::invalid_argument);
  EXPECT_THROW(fit_least_squares(bad), std::invalid_argument);
  EXPECT_THROW(fit_non_crossing(c, bad), std::invalid_argument);

  FragilityFitOptions o;
  EXPECT_TRUE(o.IsValid(&error));
  o.bootstrap_samples = -1;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("bootstrap_samples"), std::string::npos) << error;
  EXPECT_THROW(fit_maximum_likelihood(c, o), std::invalid_argument);

  // No failures at all: no finite fit exists. One level: two parameters are not identified.
  EXPECT_THROW(fit_maximum_likelihood(FragilityCounts{{0.5, 1.0}, {10, 10}, {0, 0}}), std::invalid_argument);
  EXPECT_THROW(fit_maximum_likelihood(FragilityCounts{{0.5}, {10}, {3}}), std::invalid_argument);

  EXPECT_DOUBLE_EQ(expected_damaged_cars(0.5), 0.5 * 3.674);
  EXPECT_DOUBLE_EQ(expected_damaged_cars(0.25, 8.0), 2.0);
  EXPECT_THROW(expected_damaged_cars(1.5), std::invalid_argument);
  EXPECT_THROW(expected_damaged_cars(-0.1), std::invalid_argument);
  EXPECT_THROW(expected_damaged_cars(std::nan("")), std::invalid_argument);
  EXPECT_THROW(expected_damaged_cars(0.5, -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace railquake

// ---- Issue 16: fits that must not be reported as converged, and units that must not matter

namespace railquake {
namespace issue16 {

bool throws_separated(const FragilityCounts& c) {
  try {
    fit_maximum_likelihood(c);
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    if (what.find("perfectly separated") == std::string::npos) return false;
    try {
      fit_least_squares(c);
    } catch (const std::invalid_argument& e2) {
      return std::string(e2.what()).find("perfectly separated") != std::string::npos;
    }
  }
  return false;
}

TEST(FragilityTest, PerfectlySeparatedCountsHaveNoFitAndSaySo) {
  // 0/10 then 10/10: the likelihood grows without bound as zeta -> 0. It "converged" with
  // zeta 0.043 before, and wrote inf into fit.json.
  const FragilityCounts sep{{1.0, 2.0, 3.0, 4.0}, {10, 10, 10, 10}, {0, 0, 10, 10}};
  EXPECT_TRUE(throws_separated(sep));
  EXPECT_FALSE(fragility_counts_separation(sep).empty());
  // No failure at all, or no survival at all: the limiting cases, separated too (the
  // bootstrap leaves such draws out through this one check).
  EXPECT_FALSE(fragility_counts_separation({{1.0, 2.0}, {10, 10}, {0, 0}}).empty());
  EXPECT_FALSE(fragility_counts_separation({{1.0, 2.0}, {10, 10}, {10, 10}}).empty());
  // One mixed level, or an all-failed level below an all-survived one: a finite maximum.
  const FragilityCounts mixed{{1.0, 2.0, 3.0, 4.0}, {10, 10, 10, 10}, {0, 3, 10, 10}};
  const FragilityCounts overlap{{1.0, 2.0, 3.0, 4.0}, {10, 10, 10, 10}, {0, 10, 0, 10}};
  EXPECT_TRUE(fragility_counts_separation(mixed).empty());
  EXPECT_TRUE(fragility_counts_separation(overlap).empty());
  EXPECT_TRUE(fit_maximum_likelihood(mixed).converged);
  EXPECT_TRUE(fit_maximum_likelihood(overlap).converged);
}

TEST(FragilityTest, TheFitDoesNotDependOnTheUnitsOfIm) {
  // The same counts with im scaled by 1e-300 and 1e300: the median scales by the same
  // factor and zeta is unchanged. Before, these "converged" in 0 iterations with R^2 = -31.
  const FragilityCounts base = expected_counts(1.0, 0.5, geometric_levels(0.3, 3.0, 8), 40);
  const LognormalFit ref = fit_maximum_likelihood(base);
  const LognormalFit ref_lsq = fit_least_squares(base);
  for (double factor : {1e-300, 1e300, 981.0}) {
    FragilityCounts c = base;
    for (double& x : c.im) x *= factor;
    const LognormalFit f = fit_maximum_likelihood(c);
    const LognormalFit g = fit_least_squares(c);
    ASSERT_TRUE(f.converged) << factor << ": " << f.message;
    ASSERT_TRUE(g.converged) << factor << ": " << g.message;
    // 1e-6 relative: the optimiser's stopping tolerances (1e-12 on the gradient, 1e-14 on
    // the parameters) on the standardised problem, far below the curvature interval.
    EXPECT_NEAR(f.theta / factor, ref.theta, 1e-6 * ref.theta) << factor;
    EXPECT_NEAR(f.beta, ref.beta, 1e-6 * ref.beta) << factor;
    EXPECT_NEAR(g.theta / factor, ref_lsq.theta, 1e-6 * ref_lsq.theta) << factor;
    EXPECT_NEAR(g.beta, ref_lsq.beta, 1e-6 * ref_lsq.beta) << factor;
    EXPECT_NEAR(f.log_likelihood, ref.log_likelihood, 1e-8 * std::abs(ref.log_likelihood)) << factor;
    EXPECT_NEAR(f.r_squared, ref.r_squared, 1e-8) << factor;
  }
}

TEST(FragilityTest, TheBootstrapCountsItsDrawsAndCostsNothingPerCase) {
  // n = 1e9 per level and 5 draws: a Bernoulli trial per case took minutes; one binomial
  // draw per level takes microseconds (a regression would time this test out).
  const FragilityCounts big{{1.0, 2.0, 3.0, 4.0}, {1000000000, 1000000000, 1000000000, 1000000000},
                            {100000000, 400000000, 700000000, 900000000}};
  FragilityFitOptions o;
  o.bootstrap_samples = 5;
  const LognormalFit f = fit_maximum_likelihood(big, o);
  EXPECT_EQ(f.bootstrap_used + f.bootstrap_dropped, 5);
  // Few cases near the edges: some draws have no failures and are left out, counted.
  const FragilityCounts thin{{1.0, 2.0, 3.0}, {2, 2, 2}, {0, 1, 2}};
  o.bootstrap_samples = 200;
  const LognormalFit t = fit_maximum_likelihood(thin, o);
  EXPECT_EQ(t.bootstrap_used + t.bootstrap_dropped, 200);
  EXPECT_GT(t.bootstrap_dropped, 0) << "2 cases per level: many draws are separated";
}

}  // namespace issue16
}  // namespace railquake
