// Seismic fragility curves (studies.md "Fragility", paper Eq. 9): the probability that a
// damage state (derailment, deviation) occurs at intensity x (PGA, or PGV) is lognormal,
//   P(x) = Phi(ln(x / theta) / beta),  theta = the median, beta = zeta (log standard deviation),
// fitted with Ceres to counts: at each level x_j, n_j cases of which z_j failed.
//   - maximum likelihood (Baker 2015): maximise sum_j [z_j ln P_j + (n_j - z_j) ln(1 - P_j)]
//     (the binomial log-likelihood), parameters (ln theta, ln beta) unconstrained;
//   - least squares on the fractions z_j / n_j (the paper reports R^2 of this fit);
// with confidence intervals from the curvature at the optimum (maximum likelihood: the exact,
// analytic Hessian of -ln L inverted; least squares: ceres::Covariance, (J^T J)^-1 scaled by
// s^2 = SSR / (m - 2); joint fit: the Hessian by central differences of the analytic
// gradient), taken to theta and beta as exp(ln theta +- 1.96 sigma), and from a parametric
// bootstrap (counts redrawn from the fitted curve, n_j Bernoulli trials on 53-bit uniforms of
// std::mt19937_64(seed), refitted by the same estimator; draws with no failures or no
// survivals have no finite fit and are left out; 2.5 / 97.5 percentiles by linear
// interpolation between order statistics at p (B - 1), R's type 7). Start: theta where the
// fraction first reaches 0.5 (log-interpolated; the largest IM if never), beta = 0.5.
// Two damage states of increasing severity are fitted jointly with a common beta and
// theta_2 >= theta_1 so that their curves do not cross.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace railquake {

struct FragilityCounts {
  std::vector<double> im;        // intensity levels, > 0, strictly increasing
  std::vector<int> cases;        // n_j >= 1
  std::vector<int> failures;     // 0 <= z_j <= n_j
  bool IsValid(std::string* error) const;
};

struct LognormalFit {
  double theta = 0.0;  // median
  double beta = 0.0;   // log standard deviation (zeta)
  double log_likelihood = 0.0;  // binomial (ln C(n_j, z_j) included), at the fit (any method)
  double r_squared = 0.0;       // of the fractions against the fitted curve
  // 95 % intervals: from the covariance of (ln theta, ln beta) (exp of +-1.96 sigma), and
  // from the bootstrap (2.5 and 97.5 percentiles); 0 when not computed.
  double theta_low = 0.0, theta_high = 0.0, beta_low = 0.0, beta_high = 0.0;
  double theta_boot_low = 0.0, theta_boot_high = 0.0, beta_boot_low = 0.0, beta_boot_high = 0.0;
  // Parametric bootstrap: draws whose refit was used, and draws left out (no failure, no
  // survival, perfectly separated, or a refit that did not converge).
  int bootstrap_used = 0, bootstrap_dropped = 0;
  int iterations = 0;
  bool converged = false;
  std::string message;  // Ceres' report line
  double probability(double im) const;
};

struct FragilityFitOptions {
  int bootstrap_samples = 0;  // 0 = none, else >= 2
  std::uint64_t seed = 1;
  bool IsValid(std::string* error) const;
};

// Empty unless the counts are perfectly separated (each level all survived or all failed,
// every all-failed level above every all-survived one; no failure at all or no survival
// at all included), where no finite fit exists; then the reason, for a message.
std::string fragility_counts_separation(const FragilityCounts& c);

// std::invalid_argument for invalid counts/options, fewer than 2 levels, counts with no
// failures or no survivals, or perfectly separated counts (no finite fit). The fit runs on
// standardised ln im, so it does not depend on the units of im.
LognormalFit fit_maximum_likelihood(const FragilityCounts& c, const FragilityFitOptions& o = {});
LognormalFit fit_least_squares(const FragilityCounts& c, const FragilityFitOptions& o = {});

struct JointFit {
  LognormalFit lower, upper;  // common beta, upper.theta >= lower.theta
};
// Both states' counts at their own levels; maximum likelihood over (ln theta_1, ln delta,
// ln beta) with theta_2 = theta_1 (1 + delta): never crossing.
JointFit fit_non_crossing(const FragilityCounts& lower, const FragilityCounts& upper);

// The expected number of damaged cars: P(x) (in [0, 1], else std::invalid_argument) times the expected number of running cars on the
// line (parameters.md "Operation": 3.674 for 144 16-car trains a day at 75 m/s on 6.3 km).
double expected_damaged_cars(double probability, double expected_running_cars = 3.674);

}  // namespace railquake
