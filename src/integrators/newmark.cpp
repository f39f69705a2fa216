#include "railquake/integrators/newmark.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <vector>

#include "railquake/base/cpu_time.h"

#include "sundials_support.h"

namespace railquake {
namespace {

double inf_norm(std::span<const double> x) {
  double m = 0.0;
  for (double v : x) m = std::max(m, std::abs(v));
  return m;
}

}  // namespace

double NewmarkOptions::beta_value() const {
  if (beta) return *beta;
  return 0.25 * (1.0 - hht_alpha) * (1.0 - hht_alpha);
}
double NewmarkOptions::gamma_value() const {
  if (gamma) return *gamma;
  return 0.5 - hht_alpha;
}

bool NewmarkOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) { if (error) *error = m; return false; };
  auto finite = [](double x) { return std::isfinite(x); };
  if (!finite(t_start) || !finite(t_end)) return fail("t_start and t_end must be finite");
  if (!(t_end > t_start)) return fail("t_end (" + std::to_string(t_end) + ") must be > t_start (" + std::to_string(t_start) + ")");
  if (!(step > 0.0) || !finite(step)) return fail("step (" + std::to_string(step) + ") must be > 0");
  if (!(output_interval > 0.0) || !finite(output_interval)) return fail("output_interval (" + std::to_string(output_interval) + ") must be > 0");
  if (!(hht_alpha >= -1.0 / 3.0 && hht_alpha <= 0.0)) return fail("hht_alpha (" + std::to_string(hht_alpha) + ") must be in [-1/3, 0] (Hughes' sign convention)");
  const double b = beta_value(), g = gamma_value();
  if (!(b > 0.0 && b <= 0.5)) return fail("beta (" + std::to_string(b) + ") must be in (0, 1/2]");
  if (!(g >= 0.5 && g <= 1.0)) return fail("gamma (" + std::to_string(g) + ") must be in [1/2, 1]");
  if (!(force_tolerance > 0.0) || !finite(force_tolerance)) return fail("force_tolerance (" + std::to_string(force_tolerance) + ") must be > 0");
  if (!(displacement_tolerance >= 0.0) || !finite(displacement_tolerance)) return fail("displacement_tolerance (" + std::to_string(displacement_tolerance) + ") must be >= 0");
  if (max_iterations < 1) return fail("max_iterations (" + std::to_string(max_iterations) + ") must be >= 1");
  if (max_halvings < 0 || max_halvings > 30) return fail("max_halvings (" + std::to_string(max_halvings) + ") must be in 0..30");
  return true;
}

namespace {

enum class StepResult { converged, not_converged, nonfinite, recoverable, fatal, linear_failure };

class NewmarkDriver {
 public:
  NewmarkDriver(Assembler& a, const NewmarkOptions& o, RunSummary& sum)
      : a_(a), o_(o), sum_(sum), n_(a.size()), nd_(a.num_dofs()), red_(a),
        ls_(o.linear_solver, red_.size(), ctx_),
        full_(a.nnz()), rvals_(red_.col_ptr().empty() ? 0 : red_.row_index().size()),
        F_(n_), Fr_(red_.size()), du_(red_.size()), ya_(n_), ypa_(n_) {
    ls_.set_pattern(red_.col_ptr(), red_.row_index());
    a_.differential_mask(id_);
  }

  // Consistent a_0 (and z'_0, or algebraic z_0): F(t0, y0, [v0, a0, z'0]) = 0.
  StepResult initial_derivative(double t, std::vector<double>& y, std::vector<double>& yp) {
    for (DofId d = 0; d < nd_; ++d) yp[a_.q_index(d)] = y[a_.v_index(d)];
    for (int it = 0; it < o_.max_iterations; ++it) {
      const EvalStatus st = a_.residual(t, y, yp, F_);
      if (st != EvalStatus::ok) return st == EvalStatus::fatal ? StepResult::fatal : StepResult::recoverable;
      const double norm = reduce_rows(F_, Fr_);
      if (!std::isfinite(norm)) return StepResult::nonfinite;
      if (norm <= o_.force_tolerance) return StepResult::converged;
      // dF/dy' from J(cj=1) - J(cj=0); algebraic z columns take dF/dz instead.
      std::vector<double> j1(a_.nnz()), j0(a_.nnz());
      a_.jacobian(t, y, yp, 1.0, j1);
      a_.jacobian(t, y, yp, 0.0, j0);
      const auto& cp = a_.col_ptr();
      for (Assembler::Index j = 0; j < n_; ++j) {
        const bool algebraic_z = j >= 2 * nd_ && id_[j] == 0.0;
        const bool q_col = j < nd_;
        for (Assembler::Index k = cp[j]; k < cp[j + 1]; ++k)
          full_[k] = q_col ? 0.0 : (algebraic_z ? j0[k] : j1[k] - j0[k]);
      }
      if (!factor(1.0, 1.0)) return StepResult::linear_failure;
      for (auto& f : Fr_) f = -f;
      if (ls_.solve(Fr_, du_) != 0) return StepResult::linear_failure;
      for (Assembler::Index k = 0; k < nd_; ++k) yp[a_.v_index(k)] += du_[k];
      for (Assembler::Index k = nd_; k < red_.size(); ++k) {
        const auto idx = red_.full_unknown(k);
        (id_[idx] == 0.0 ? y : yp)[idx] += du_[k];
      }
    }
    return StepResult::not_converged;
  }

  // One step of size h from (y_n, yp_n) at t_n into (y1, yp1).
  StepResult step(double tn, double h, const std::vector<double>& yn,
                  const std::vector<double>& ypn, std::vector<double>& y1,
                  std::vector<double>& yp1) {
    const double beta = o_.beta_value(), gamma = o_.gamma_value(), alpha = o_.hht_alpha;
    const double t_eval = tn + (1.0 + alpha) * h;
    const double s = gamma / (beta * h), cj = 1.0 / ((1.0 + alpha) * gamma * h);
    // Predictor: constant acceleration and constant z'.
    for (DofId d = 0; d < nd_; ++d) {
      const auto q = a_.q_index(d), v = a_.v_index(d);
      y1[q] = yn[q] + h * yn[v] + 0.5 * h * h * ypn[v];
    }
    for (Assembler::Index k = 2 * nd_; k < n_; ++k) y1[k] = yn[k] + h * ypn[k];
    const bool refresh_each = !o_.modified_newton;
    bool need_jacobian = refresh_each || h != factored_h_ || !factored_;
    double previous_norm = 0.0;
    // Kinematics of the Newmark rule from the current q_{n+1}, z_{n+1}: a, v, z', q' = v.
    auto kinematics = [&] {
      for (DofId d = 0; d < nd_; ++d) {
        const auto q = a_.q_index(d), v = a_.v_index(d);
        const double acc = (y1[q] - yn[q] - h * yn[v] - h * h * (0.5 - beta) * ypn[v]) / (beta * h * h);
        yp1[v] = acc;
        y1[v] = yn[v] + h * ((1.0 - gamma) * ypn[v] + gamma * acc);
        yp1[q] = y1[v];
      }
      for (Assembler::Index k = 2 * nd_; k < n_; ++k)
        yp1[k] = (y1[k] - yn[k] - h * (1.0 - gamma) * ypn[k]) / (gamma * h);
    };
    for (int it = 0;; ++it) {
      kinematics();
      // HHT: state at t_{n+1+alpha}; the inertia (v') and rates at n+1.
      for (Assembler::Index k = 0; k < n_; ++k) ya_[k] = (1.0 + alpha) * y1[k] - alpha * yn[k];
      ypa_ = yp1;
      for (DofId d = 0; d < nd_; ++d) ypa_[a_.q_index(d)] = ya_[a_.v_index(d)];
      const EvalStatus st = a_.residual(t_eval, ya_, ypa_, F_);
      if (st == EvalStatus::fatal) return StepResult::fatal;
      if (st == EvalStatus::recoverable) return StepResult::recoverable;
      const double norm = reduce_rows(F_, Fr_);
      if (!std::isfinite(norm)) return StepResult::nonfinite;
      if (norm <= o_.force_tolerance) return StepResult::converged;
      if (it >= o_.max_iterations) return StepResult::not_converged;
      if (it > 0 && norm > 0.5 * previous_norm) need_jacobian = true;  // slow: refresh
      previous_norm = norm;
      if (need_jacobian) {
        if (a_.jacobian(t_eval, ya_, ypa_, cj, full_) == EvalStatus::fatal) return StepResult::fatal;
        if (!factor(s, 1.0 + alpha)) return StepResult::linear_failure;
        factored_h_ = h;
        need_jacobian = refresh_each;
      }
      for (auto& f : Fr_) f = -f;
      if (ls_.solve(Fr_, du_) != 0) return StepResult::linear_failure;
      ++sum_.nonlinear_iterations;
      for (Assembler::Index k = 0; k < red_.size(); ++k) y1[red_.full_unknown(k)] += du_[k];
      if (o_.displacement_tolerance > 0.0 && inf_norm(du_) <= o_.displacement_tolerance) {
        kinematics();  // converged on the correction: finish this iterate's kinematics
        return StepResult::converged;
      }
    }
  }

  void pattern_changed() {
    red_.rebuild(a_);
    ls_.set_pattern(red_.col_ptr(), red_.row_index());
    full_.assign(a_.nnz(), 0.0);
    rvals_.assign(red_.row_index().size(), 0.0);
    factored_ = false;
  }
  std::uint64_t reduced_generation() const { return red_.generation(); }
  void invalidate() { factored_ = false; }

 private:
  bool factor(double s, double weight) {
    red_.reduce(full_, s, weight, rvals_);
    ls_.set_values(rvals_);
    ++sum_.linear_setups;
    factored_ = ls_.setup() == 0;
    return factored_;
  }
  // Gathers the F_v and F_z rows into the reduced vector; returns its inf-norm, or NaN when
  // any row of F (gathered or not) is NaN or infinite: std::max would drop a NaN silently.
  double reduce_rows(const std::vector<double>& F, std::vector<double>& Fr) const {
    double m = 0.0;
    bool finite = true;
    for (Assembler::Index i = 0; i < n_; ++i) {
      finite = finite && std::isfinite(F[i]);
      const auto r = red_.reduced_row(i);
      if (r < 0) continue;
      Fr[r] = F[i];
      m = std::max(m, std::abs(F[i]));
    }
    return finite ? m : std::numeric_limits<double>::quiet_NaN();
  }

  Assembler& a_;
  const NewmarkOptions& o_;
  RunSummary& sum_;
  Assembler::Index n_;
  int nd_;
  detail::SunContext ctx_;
  detail::ReducedJacobian red_;
  detail::LinearSystem ls_;
  std::vector<double> full_, rvals_, F_, Fr_, du_, ya_, ypa_;
  std::vector<double> id_ = std::vector<double>(static_cast<std::size_t>(a_.size()));
  bool factored_ = false;
  double factored_h_ = 0.0;
};

bool all_finite(const std::vector<double>& y, const std::vector<double>& yp) {
  for (std::size_t k = 0; k < y.size(); ++k)
    if (!std::isfinite(y[k]) || !std::isfinite(yp[k])) return false;
  return true;
}

const char* describe(StepResult r) {
  switch (r) {
    case StepResult::converged: return "converged";
    case StepResult::not_converged: return "Newton iteration did not converge";
    case StepResult::nonfinite: return "the residual is not finite (NaN or infinity)";
    case StepResult::recoverable: return "a component rejected the state (recoverable)";
    case StepResult::fatal: return "a component failed (fatal)";
    case StepResult::linear_failure: return "the linear solver failed (singular matrix?)";
  }
  return "?";
}

}  // namespace

RunSummary NewmarkIntegrator::run(Assembler& a, std::span<double> y_io, std::span<double> yp_io,
                                  Observer* observer) const {
  const auto wall0 = std::chrono::steady_clock::now();
  const double cpu0 = thread_cpu_seconds();
  RunSummary sum;
  sum.integrator = options_.hht_alpha != 0.0 ? "newmark-hht" : "newmark";
  sum.t_start = sum.t_final = options_.t_start;
  const detail::AssemblerCounts counts0(a);
  auto finish = [&](TerminationReason r, std::string msg) {
    sum.reason = r;
    sum.message = std::move(msg);
    counts0.record(a, sum);
    sum.wall_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    sum.cpu_seconds = thread_cpu_seconds() - cpu0;
    return sum;
  };
  std::string why;
  if (!options_.IsValid(&why)) return finish(TerminationReason::invalid_options, why);
  const auto n = static_cast<std::size_t>(a.size());
  if (y_io.size() != n || yp_io.size() != n)
    return finish(TerminationReason::invalid_options, "state vectors have the wrong size");

  for (std::size_t k = 0; k < n; ++k)
    if (!std::isfinite(y_io[k]) || !std::isfinite(yp_io[k]))
      return finish(TerminationReason::solver_failure,
                    "the initial state is not finite (unknown " + std::to_string(k) + ")");
  a.reset_to_time(options_.t_start);
  NewmarkDriver driver(a, options_, sum);
  std::vector<double> yn(y_io.begin(), y_io.end()), ypn(yp_io.begin(), yp_io.end());
  std::vector<double> y1(n), yp1(n), yo(n), ypo(n);
  double t = options_.t_start;
  {
    StepResult r = driver.initial_derivative(t, yn, ypn);
    if (r == StepResult::converged && !all_finite(yn, ypn)) r = StepResult::nonfinite;
    if (r != StepResult::converged)
      return finish(TerminationReason::solver_failure,
                    std::string("initial acceleration: ") + describe(r));
  }
  const double dt_out = options_.output_interval;
  const double eps_t = 1e-12 * std::max(1.0, std::abs(options_.t_end));
  long out_index = 0;
  auto next_out = [&] { return options_.t_start + out_index * dt_out; };
  auto copy_out = [&] {
    std::copy(yn.begin(), yn.end(), y_io.begin());
    std::copy(ypn.begin(), ypn.end(), yp_io.begin());
    sum.t_final = t;
  };
  if (observer) {
    ++out_index;
    if (!observer->on_output(t, yn, ypn)) {
      copy_out();
      return finish(TerminationReason::stopped_by_observer, "observer stopped at start");
    }
  }
  while (t < options_.t_end - eps_t) {
    double h = std::min(options_.step, options_.t_end - t);
    int halvings = 0;
    StepResult r;
    while (true) {
      r = driver.step(t, h, yn, ypn, y1, yp1);
      if (r == StepResult::converged && !all_finite(y1, yp1)) r = StepResult::nonfinite;
      if (r == StepResult::converged) break;
      ++sum.nonlinear_failures;
      driver.invalidate();
      if (r == StepResult::fatal || halvings >= options_.max_halvings) {
        copy_out();
        return finish(TerminationReason::solver_failure,
                      std::string(describe(r)) +
                          ((r == StepResult::recoverable || r == StepResult::fatal) &&
                                   !a.last_rejecting_component().empty()
                               ? " (" + a.last_rejecting_component() + ")"
                               : std::string()) +
                          " at t = " + std::to_string(t) + ", step " + std::to_string(h) +
                          (options_.max_halvings > 0 ? " after " + std::to_string(halvings) + " halvings" : ""));
      }
      h *= 0.5;
      ++halvings;
      ++sum.step_halvings;
    }
    const double t1 = t + h;
    ++sum.steps;
    sum.last_step = h;
    bool stop = false;
    if (observer) {
      while (!stop && next_out() <= t1 + eps_t && next_out() <= options_.t_end + eps_t) {
        const double w = std::clamp((next_out() - t) / h, 0.0, 1.0);
        for (std::size_t k = 0; k < n; ++k) {
          yo[k] = yn[k] + w * (y1[k] - yn[k]);
          ypo[k] = ypn[k] + w * (yp1[k] - ypn[k]);
        }
        const double to = next_out();
        ++out_index;
        stop = !observer->on_output(to, yo, ypo);
      }
      if (!stop) stop = !observer->on_step(t1, y1);
    }
    yn.swap(y1);
    ypn.swap(yp1);
    t = t1;
    const auto couplings_before = a.coupling_changes();
    if (a.accept_step(t, yn, ypn) || a.pattern_generation() != driver.reduced_generation()) {
      driver.pattern_changed();
      ++sum.forced_setups;
    } else if (a.coupling_changes() != couplings_before) {
      driver.invalidate();  // same pattern, other couplings: the factorisation is stale
      ++sum.forced_setups;
    }
    if (a.take_restart_request()) {
      // A law switched (Component::request_restart): the stored acceleration belongs to the
      // old law; the predictor needs the new one, as at t_start.
      ++sum.restarts;
      StepResult r = driver.initial_derivative(t, yn, ypn);
      if (r == StepResult::converged && !all_finite(yn, ypn)) r = StepResult::nonfinite;
      if (r != StepResult::converged) {
        copy_out();
        return finish(TerminationReason::solver_failure,
                      "acceleration after a switch of law at t = " + std::to_string(t) + ": " + describe(r));
      }
    }
    if (stop) {
      copy_out();
      return finish(TerminationReason::stopped_by_observer, "");
    }
  }
  copy_out();
  return finish(TerminationReason::completed, "");
}

}  // namespace railquake
