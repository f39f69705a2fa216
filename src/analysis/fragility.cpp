// Lognormal fragility fits (analysis/fragility.h) with Ceres Solver 2.1.
//
// Parameters are (u, v) = (ln theta, ln beta); t_j = (ln x_j - u) / beta, P_j = Phi(t_j).
//   - maximum likelihood: ceres::GradientProblem (LBFGS) on -ln L with the analytic gradient;
//     ln L = sum_j [ln C(n_j, z_j) + z_j ln P_j + (n_j - z_j) ln(1 - P_j)] (the coefficients,
//     constant, are left out of the function minimised and added to the reported value). The covariance of (u, v) is the inverse of the exact
//     (analytic) Hessian of -ln L at the optimum, the observed information.
//   - least squares: ceres::Problem with residuals r_j = P_j - z_j / n_j (unweighted), its
//     covariance from ceres::Covariance ((J^T J)^-1) scaled by s^2 = SSR / (m - 2).
//   - 95 % intervals exp(u +- 1.96 sigma_u), exp(v +- 1.96 sigma_v).
//   - parametric bootstrap: counts redrawn from the fitted curve (n_j Bernoulli trials on
//     53-bit uniforms of std::mt19937_64(seed)), refitted by the same estimator; percentiles
//     2.5 / 97.5 of the sorted refits with linear interpolation between order statistics
//     (position p (B - 1), 0-based: R's type 7).
#include "railquake/analysis/fragility.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include <ceres/ceres.h>


namespace railquake {

namespace {

constexpr double kSqrt2 = 1.41421356237309504880;
constexpr double kInvSqrt2Pi = 0.39894228040143267794;
constexpr double kPMin = 1e-300;
constexpr double kQMin = 1e-16;  // P <= 1 - 1e-16
constexpr double kZ975 = 1.959963984540054;

double Phi(double x) { return 0.5 * std::erfc(-x / kSqrt2); }
double phi(double x) { return kInvSqrt2Pi * std::exp(-0.5 * x * x); }

// ln L of one curve (u = ln theta, v = ln beta) and its derivatives in (u, v).
struct Likelihood {
  double value = 0.0;
  std::array<double, 2> gradient{};                 // d lnL / d(u, v)
  std::array<double, 3> hessian{};                  // uu, uv, vv
};

Likelihood log_likelihood(const FragilityCounts& c, double u, double v, bool with_hessian) {
  Likelihood out;
  const double beta = std::exp(v);
  for (std::size_t j = 0; j < c.im.size(); ++j) {
    const double n = c.cases[j], z = c.failures[j];
    const double t = (std::log(c.im[j]) - u) / beta;
    const double p_raw = Phi(t), q_raw = Phi(-t);  // 1 - P without cancellation
    const bool p_clamped = p_raw < kPMin, q_clamped = q_raw < kQMin;
    const double p = p_clamped ? kPMin : p_raw;
    const double q = q_clamped ? kQMin : q_raw;
    out.value += z * std::log(p) + (n - z) * std::log(q);
    // d/dt of the clamped terms: zero where clamped (the clamped function is constant).
    const double d = phi(t);
    const double a = p_clamped ? 0.0 : d / p;   // d ln P / dt
    const double b = q_clamped ? 0.0 : d / q;   // -d ln Q / dt
    const double g = z * a - (n - z) * b;                        // d lnL_j / dt
    out.gradient[0] += g * (-1.0 / beta);                        // dt/du = -1/beta
    out.gradient[1] += g * (-t);                                 // dt/dv = -t
    if (with_hessian) {
      const double h = -z * a * (t + a) - (n - z) * b * (b - t);  // d2 lnL_j / dt2
      // d2t/du2 = 0, d2t/dudv = 1/beta, d2t/dv2 = t.
      out.hessian[0] += h / (beta * beta);
      out.hessian[1] += h * t / beta + g / beta;
      out.hessian[2] += h * t * t + g * t;
    }
  }
  return out;
}

// sum_j ln C(n_j, z_j): the binomial coefficients, a constant of the parameters, left out of
// the function minimised and added to the reported log-likelihood.
double log_binomial_coefficients(const FragilityCounts& c) {
  double s = 0.0;
  for (std::size_t j = 0; j < c.im.size(); ++j) {
    const double n = c.cases[j], z = c.failures[j];
    s += std::lgamma(n + 1.0) - std::lgamma(z + 1.0) - std::lgamma(n - z + 1.0);
  }
  return s;
}

// The binomial log-likelihood at (u, v), coefficients included.
double binomial_log_likelihood(const FragilityCounts& c, double u, double v) {
  return log_likelihood(c, u, v, false).value + log_binomial_coefficients(c);
}

std::vector<double> fractions(const FragilityCounts& c) {
  std::vector<double> f(c.im.size());
  for (std::size_t j = 0; j < f.size(); ++j) f[j] = double(c.failures[j]) / c.cases[j];
  return f;
}

// The IM where the fraction first reaches 0.5 (log-interpolated); the largest IM if never.
std::array<double, 2> starting_point(const FragilityCounts& c) {
  const std::vector<double> f = fractions(c);
  double theta = c.im.back();
  for (std::size_t j = 0; j < f.size(); ++j) {
    if (f[j] >= 0.5) {
      if (j == 0 || f[j] == f[j - 1]) {
        theta = c.im[j];
      } else {
        const double s = (0.5 - f[j - 1]) / (f[j] - f[j - 1]);
        theta = std::exp(std::log(c.im[j - 1]) + s * (std::log(c.im[j]) - std::log(c.im[j - 1])));
      }
      break;
    }
  }
  return {std::log(theta), std::log(0.5)};
}

double r_squared(const FragilityCounts& c, double theta, double beta) {
  const std::vector<double> f = fractions(c);
  double mean = 0.0;
  for (double x : f) mean += x;
  mean /= static_cast<double>(f.size());
  double ss_res = 0.0, ss_tot = 0.0;
  for (std::size_t j = 0; j < f.size(); ++j) {
    const double r = Phi((std::log(c.im[j]) - std::log(theta)) / beta) - f[j];  // no overflow of im / theta
    ss_res += r * r;
    ss_tot += (f[j] - mean) * (f[j] - mean);
  }
  return ss_tot > 0.0 ? 1.0 - ss_res / ss_tot : 0.0;
}

// Perfect separation: every level either all survived or all failed, and every
// all-failed level lies above every all-survived one (counts with no failure at all, or no
// survival at all, are the limiting cases and count as separated too). The likelihood then grows without
// bound as zeta -> 0 with the median anywhere in the gap: no finite fit exists, and an
// optimiser stopping somewhere on the way would report a meaningless "converged" zeta.
// Empty when the counts are not separated.
std::string separation(const FragilityCounts& c) {
  double highest_none = -std::numeric_limits<double>::infinity();
  double lowest_all = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < c.im.size(); ++j) {
    if (c.failures[j] > 0 && c.failures[j] < c.cases[j]) return "";
    if (c.failures[j] == 0) highest_none = std::max(highest_none, c.im[j]);
    else lowest_all = std::min(lowest_all, c.im[j]);
  }
  if (!(highest_none < lowest_all)) return "";
  std::ostringstream s;
  s.precision(6);
  s << "the counts are perfectly separated (no failure up to im " << highest_none << ", every case fails from im "
    << lowest_all << "): the likelihood has no maximum (zeta -> 0, the median anywhere between), so no finite fit "
    << "exists; more levels between them, or more cases, are needed";
  return s.str();
}

void validate(const FragilityCounts& c, const FragilityFitOptions& o, const char* who) {
  std::string error;
  if (!c.IsValid(&error)) throw std::invalid_argument(std::string(who) + ": " + error);
  if (!o.IsValid(&error)) throw std::invalid_argument(std::string(who) + ": " + error);
  if (c.im.size() < 2) {
    throw std::invalid_argument(std::string(who) + ": at least 2 intensity levels are needed for 2 parameters");
  }
  bool any_failure = false, any_survival = false;
  for (std::size_t j = 0; j < c.im.size(); ++j) {
    any_failure = any_failure || c.failures[j] > 0;
    any_survival = any_survival || c.failures[j] < c.cases[j];
  }
  if (!any_failure || !any_survival) {
    throw std::invalid_argument(std::string(who) +
                                ": the counts have no failures or no survivals: no finite fit exists");
  }
  if (const std::string why = separation(c); !why.empty()) throw std::invalid_argument(std::string(who) + ": " + why);
}

ceres::GradientProblemSolver::Options gradient_options() {
  ceres::GradientProblemSolver::Options opt;
  opt.line_search_direction_type = ceres::LBFGS;
  opt.max_num_iterations = 2000;
  opt.function_tolerance = 1e-15;
  opt.gradient_tolerance = 1e-12;
  opt.parameter_tolerance = 1e-14;
  opt.logging_type = ceres::SILENT;
  opt.minimizer_progress_to_stdout = false;
  return opt;
}

class NegativeLogLikelihood final : public ceres::FirstOrderFunction {
 public:
  explicit NegativeLogLikelihood(const FragilityCounts& c) : c_(c) {}
  bool Evaluate(const double* p, double* cost, double* gradient) const override {
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || std::abs(p[1]) > 700.0) return false;
    const Likelihood l = log_likelihood(c_, p[0], p[1], false);
    if (!std::isfinite(l.value)) return false;
    *cost = -l.value;
    if (gradient != nullptr) {
      gradient[0] = -l.gradient[0];
      gradient[1] = -l.gradient[1];
    }
    return true;
  }
  int NumParameters() const override { return 2; }

 private:
  const FragilityCounts& c_;
};

// 95 % intervals of theta, beta from a covariance of (u, v).
void set_intervals(LognormalFit& fit, double var_u, double var_v) {
  if (!(var_u > 0.0) || !(var_v > 0.0) || !std::isfinite(var_u) || !std::isfinite(var_v)) return;
  const double su = std::sqrt(var_u), sv = std::sqrt(var_v);
  fit.theta_low = fit.theta * std::exp(-kZ975 * su);
  fit.theta_high = fit.theta * std::exp(kZ975 * su);
  fit.beta_low = fit.beta * std::exp(-kZ975 * sv);
  fit.beta_high = fit.beta * std::exp(kZ975 * sv);
}

LognormalFit mle_core(const FragilityCounts& c, bool with_covariance) {
  std::array<double, 2> p = starting_point(c);
  ceres::GradientProblem problem(new NegativeLogLikelihood(c));
  ceres::GradientProblemSolver::Summary summary;
  ceres::Solve(gradient_options(), problem, p.data(), &summary);
  LognormalFit fit;
  fit.theta = std::exp(p[0]);
  fit.beta = std::exp(p[1]);
  const Likelihood l = log_likelihood(c, p[0], p[1], with_covariance);
  fit.log_likelihood = l.value + log_binomial_coefficients(c);
  fit.r_squared = r_squared(c, fit.theta, fit.beta);
  fit.iterations = static_cast<int>(summary.iterations.size()) - 1;
  fit.converged = summary.termination_type == ceres::CONVERGENCE;
  fit.message = summary.BriefReport();
  if (with_covariance) {
    // Covariance of (u, v) = inverse of the Hessian of -lnL (observed information).
    const double a = -l.hessian[0], b = -l.hessian[1], d = -l.hessian[2];
    const double det = a * d - b * b;
    if (a > 0.0 && det > 0.0) set_intervals(fit, d / det, a / det);
  }
  return fit;
}

// Residual P(x_j) - f_j with its analytic Jacobian in (u, v).
class FractionResidual final : public ceres::SizedCostFunction<1, 2> {
 public:
  FractionResidual(double log_x, double fraction) : log_x_(log_x), fraction_(fraction) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const double u = parameters[0][0], v = parameters[0][1];
    if (!std::isfinite(u) || !std::isfinite(v) || std::abs(v) > 700.0) return false;
    const double beta = std::exp(v);
    const double t = (log_x_ - u) / beta;
    residuals[0] = Phi(t) - fraction_;
    if (jacobians != nullptr && jacobians[0] != nullptr) {
      const double d = phi(t);
      jacobians[0][0] = -d / beta;
      jacobians[0][1] = -d * t;
    }
    return true;
  }

 private:
  double log_x_, fraction_;
};

LognormalFit lsq_core(const FragilityCounts& c, bool with_covariance) {
  std::array<double, 2> p = starting_point(c);
  const std::vector<double> f = fractions(c);
  ceres::Problem problem;
  for (std::size_t j = 0; j < f.size(); ++j) {
    problem.AddResidualBlock(new FractionResidual(std::log(c.im[j]), f[j]), nullptr, p.data());
  }
  ceres::Solver::Options opt;
  opt.linear_solver_type = ceres::DENSE_QR;
  opt.max_num_iterations = 500;
  opt.function_tolerance = 1e-15;
  opt.gradient_tolerance = 1e-15;
  opt.parameter_tolerance = 1e-14;
  opt.logging_type = ceres::SILENT;
  opt.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  ceres::Solve(opt, &problem, &summary);
  LognormalFit fit;
  fit.theta = std::exp(p[0]);
  fit.beta = std::exp(p[1]);
  fit.log_likelihood = binomial_log_likelihood(c, p[0], p[1]);
  fit.r_squared = r_squared(c, fit.theta, fit.beta);
  fit.iterations = static_cast<int>(summary.iterations.size()) - 1;
  fit.converged = summary.termination_type == ceres::CONVERGENCE;
  fit.message = summary.BriefReport();
  const int m = static_cast<int>(f.size());
  if (with_covariance && m > 2) {
    ceres::Covariance::Options copt;
    ceres::Covariance covariance(copt);
    std::vector<std::pair<const double*, const double*>> blocks = {{p.data(), p.data()}};
    double cov[4] = {0, 0, 0, 0};
    if (covariance.Compute(blocks, &problem) &&
        covariance.GetCovarianceBlock(p.data(), p.data(), cov)) {
      const double s2 = 2.0 * summary.final_cost / (m - 2);  // final_cost = SSR / 2
      set_intervals(fit, s2 * cov[0], s2 * cov[3]);
    }
  }
  return fit;
}

// Fits on standardised log-intensities, z = (ln im - centre) / scale with centre and scale
// the middle and the half-range of ln im, and maps the result back: theta = exp(centre +
// scale ln theta_z), zeta = scale zeta_z, the intervals alike. The likelihood is the same
// function in other coordinates, so the optimum is the same; but the optimiser starts and
// stops on a problem of unit size whatever the units of im (1e-300 or 1e300 would
// otherwise "converge" in 0 iterations at a meaningless point).
template <typename Core>
LognormalFit standardised(const FragilityCounts& c, bool with_covariance, Core core) {
  const double lo = std::log(c.im.front()), hi = std::log(c.im.back());
  const double centre = 0.5 * (lo + hi), scale = 0.5 * (hi - lo);  // > 0: im strictly increasing
  FragilityCounts z = c;
  for (std::size_t j = 0; j < c.im.size(); ++j) z.im[j] = std::exp((std::log(c.im[j]) - centre) / scale);
  LognormalFit f = core(z, with_covariance);
  auto theta_back = [&](double t) { return t > 0.0 ? std::exp(centre + scale * std::log(t)) : 0.0; };
  f.theta = theta_back(f.theta);
  f.theta_low = theta_back(f.theta_low);
  f.theta_high = theta_back(f.theta_high);
  f.beta *= scale;
  f.beta_low *= scale;
  f.beta_high *= scale;
  f.r_squared = r_squared(c, f.theta, f.beta);
  return f;
}

// Linear interpolation between order statistics, 0-based position p (B - 1).
double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const double h = p * static_cast<double>(v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(h));
  if (lo + 1 >= v.size()) return v.back();
  return v[lo] + (h - static_cast<double>(lo)) * (v[lo + 1] - v[lo]);
}

template <typename Refit>
void bootstrap(const FragilityCounts& c, const FragilityFitOptions& o, LognormalFit& fit,
               Refit refit) {
  if (o.bootstrap_samples <= 0) return;
  std::mt19937_64 rng(o.seed);
  std::vector<double> thetas, betas;
  FragilityCounts draw = c;
  for (int s = 0; s < o.bootstrap_samples; ++s) {
    for (std::size_t j = 0; j < c.im.size(); ++j) {
      // One binomial draw per level (libstdc++'s, deterministic for a seed): its cost does
      // not grow with n_j (a trial per case took minutes at n = 1e9).
      const double pj = std::clamp(fit.probability(c.im[j]), 0.0, 1.0);
      // long long: libstdc++'s int version overflows (n 32) inside for n near 1e9 (UBSan).
      draw.failures[j] = static_cast<int>(std::binomial_distribution<long long>(c.cases[j], pj)(rng));
    }
    // A draw with no finite fit (no failures, no survivals, perfectly separated) or whose
    // fit does not converge is left out, and counted.
    // (separation() also holds for a draw with no failure or no survival.)
    if (!separation(draw).empty()) {
      ++fit.bootstrap_dropped;
      continue;
    }
    const LognormalFit b = refit(draw);
    if (!b.converged || !std::isfinite(b.theta) || !std::isfinite(b.beta) || b.theta <= 0.0 || b.beta <= 0.0) {
      ++fit.bootstrap_dropped;
      continue;
    }
    thetas.push_back(b.theta);
    betas.push_back(b.beta);
  }
  fit.bootstrap_used = static_cast<int>(thetas.size());
  if (thetas.size() < 2) return;
  fit.theta_boot_low = percentile(thetas, 0.025);
  fit.theta_boot_high = percentile(thetas, 0.975);
  fit.beta_boot_low = percentile(betas, 0.025);
  fit.beta_boot_high = percentile(betas, 0.975);
}

}  // namespace

bool FragilityCounts::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error != nullptr) *error = m;
    return false;
  };
  if (im.empty()) return fail("no intensity levels");
  if (cases.size() != im.size() || failures.size() != im.size()) {
    return fail("im, cases and failures must have the same size (" + std::to_string(im.size()) + ", " +
                std::to_string(cases.size()) + ", " + std::to_string(failures.size()) + ")");
  }
  for (std::size_t j = 0; j < im.size(); ++j) {
    const std::string at = " at level " + std::to_string(j);
    if (!std::isfinite(im[j]) || im[j] <= 0.0) return fail("im must be finite and > 0" + at);
    if (j > 0 && !(im[j] > im[j - 1])) return fail("im must be strictly increasing" + at);
    if (cases[j] < 1) return fail("cases must be >= 1" + at);
    if (failures[j] < 0 || failures[j] > cases[j]) return fail("failures must be in [0, cases]" + at);
  }
  return true;
}

std::string fragility_counts_separation(const FragilityCounts& c) { return separation(c); }

bool FragilityFitOptions::IsValid(std::string* error) const {
  if (bootstrap_samples < 0 || bootstrap_samples == 1) {
    if (error != nullptr) *error = "bootstrap_samples must be 0 (none) or >= 2";
    return false;
  }
  return true;
}

double LognormalFit::probability(double x) const {
  if (!(x > 0.0)) return 0.0;
  return Phi((std::log(x) - std::log(theta)) / beta);
}

LognormalFit fit_maximum_likelihood(const FragilityCounts& c, const FragilityFitOptions& o) {
  validate(c, o, "fit_maximum_likelihood");
  LognormalFit fit = standardised(c, true, mle_core);
  bootstrap(c, o, fit, [](const FragilityCounts& d) { return standardised(d, false, mle_core); });
  return fit;
}

LognormalFit fit_least_squares(const FragilityCounts& c, const FragilityFitOptions& o) {
  validate(c, o, "fit_least_squares");
  LognormalFit fit = standardised(c, true, lsq_core);
  bootstrap(c, o, fit, [](const FragilityCounts& d) { return standardised(d, false, lsq_core); });
  return fit;
}

namespace {

// Joint -lnL over (u1, w = ln delta, v): u2 = u1 + ln(1 + delta).
class JointNegativeLogLikelihood final : public ceres::FirstOrderFunction {
 public:
  JointNegativeLogLikelihood(const FragilityCounts& a, const FragilityCounts& b) : a_(a), b_(b) {}
  bool Evaluate(const double* p, double* cost, double* gradient) const override {
    for (int i = 0; i < 3; ++i) {
      if (!std::isfinite(p[i])) return false;
    }
    if (std::abs(p[2]) > 700.0 || p[1] > 700.0) return false;
    const double delta = std::exp(p[1]);
    const double u2 = p[0] + std::log1p(delta);
    const Likelihood la = log_likelihood(a_, p[0], p[2], false);
    const Likelihood lb = log_likelihood(b_, u2, p[2], false);
    if (!std::isfinite(la.value) || !std::isfinite(lb.value)) return false;
    *cost = -(la.value + lb.value);
    if (gradient != nullptr) {
      gradient[0] = -(la.gradient[0] + lb.gradient[0]);
      gradient[1] = -lb.gradient[0] * delta / (1.0 + delta);
      gradient[2] = -(la.gradient[1] + lb.gradient[1]);
    }
    return true;
  }
  int NumParameters() const override { return 3; }

 private:
  const FragilityCounts& a_;
  const FragilityCounts& b_;
};

}  // namespace

JointFit fit_non_crossing(const FragilityCounts& lower, const FragilityCounts& upper) {
  validate(lower, {}, "fit_non_crossing (lower)");
  validate(upper, {}, "fit_non_crossing (upper)");
  // Start from the separate fits (common beta: their mean; delta >= 0.05).
  const LognormalFit sa = mle_core(lower, false), sb = mle_core(upper, false);
  const double theta1 = std::min(sa.theta, sb.theta);
  const double delta0 = std::max(sb.theta / theta1 - 1.0, 0.05);
  std::array<double, 3> p = {std::log(theta1), std::log(delta0), std::log(0.5 * (sa.beta + sb.beta))};
  JointNegativeLogLikelihood* f = new JointNegativeLogLikelihood(lower, upper);
  ceres::GradientProblem problem(f);
  ceres::GradientProblemSolver::Summary summary;
  ceres::Solve(gradient_options(), problem, p.data(), &summary);

  const double delta = std::exp(p[1]);
  const double u2 = p[0] + std::log1p(delta);
  JointFit out;
  auto fill = [&](LognormalFit& fit, const FragilityCounts& c, double u) {
    fit.theta = std::exp(u);
    fit.beta = std::exp(p[2]);
    fit.log_likelihood = binomial_log_likelihood(c, u, p[2]);
    fit.r_squared = r_squared(c, fit.theta, fit.beta);
    fit.iterations = static_cast<int>(summary.iterations.size()) - 1;
    fit.converged = summary.termination_type == ceres::CONVERGENCE;
    fit.message = summary.BriefReport();
  };
  fill(out.lower, lower, p[0]);
  fill(out.upper, upper, u2);

  // Covariance of (u1, w, v): inverse of the Hessian of -lnL, by central differences of the
  // analytic gradient (step 1e-5 in each log parameter), symmetrised.
  double H[3][3];
  bool ok = true;
  for (int i = 0; i < 3 && ok; ++i) {
    const double h = 1e-5;
    std::array<double, 3> pp = p, pm = p;
    pp[i] += h;
    pm[i] -= h;
    double cp = 0, cm = 0, gp[3], gm[3];
    ok = f->Evaluate(pp.data(), &cp, gp) && f->Evaluate(pm.data(), &cm, gm);
    for (int k = 0; k < 3; ++k) H[k][i] = (gp[k] - gm[k]) / (2.0 * h);
  }
  if (ok) {
    Eigen::Matrix3d m;
    for (int i = 0; i < 3; ++i) {
      for (int k = 0; k < 3; ++k) m(i, k) = 0.5 * (H[i][k] + H[k][i]);
    }
    Eigen::LDLT<Eigen::Matrix3d> ldlt(m);
    if (ldlt.info() == Eigen::Success && ldlt.isPositive() && (ldlt.vectorD().array() > 0.0).all()) {
      const Eigen::Matrix3d cov = ldlt.solve(Eigen::Matrix3d::Identity());
      // u2 = u1 + ln(1 + e^w): gradient (1, delta / (1 + delta), 0).
      const Eigen::Vector3d g2(1.0, delta / (1.0 + delta), 0.0);
      set_intervals(out.lower, cov(0, 0), cov(2, 2));
      set_intervals(out.upper, g2.dot(cov * g2), cov(2, 2));
    }
  }
  return out;
}

double expected_damaged_cars(double probability, double expected_running_cars) {
  if (!std::isfinite(probability) || probability < 0.0 || probability > 1.0) {
    throw std::invalid_argument("expected_damaged_cars: probability must be in [0, 1]");
  }
  if (!std::isfinite(expected_running_cars) || expected_running_cars < 0.0) {
    throw std::invalid_argument("expected_damaged_cars: expected_running_cars must be finite and >= 0");
  }
  return probability * expected_running_cars;
}

}  // namespace railquake
