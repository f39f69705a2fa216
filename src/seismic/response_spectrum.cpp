#include "railquake/seismic/response_spectrum.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <stdexcept>

#include "number_text.h"

namespace railquake {
namespace {

using seismic_detail::number_text;

// Below this w h the closed form loses digits to cancellation (its C, D terms are
// O(1/(w h)) and cancel to O((w h)^2): relative error ~ eps / (w h)^3, 1e-13 here), so the
// same exact map is summed as a power series instead.
constexpr double kSeriesBelowOmegaH = 0.1;

// Nigam & Jennings (1969); Chopra, Dynamics of Structures, sec. 5.2, Table 5.2.1, written
// as the homogeneous part Phi = exp(M h) plus the particular solution of p = p_n + s t:
//   x_p(t) = [(p_n + s t) / w^2 - 2 zeta s / w^3,  s / w^2],
//   x(h) = Phi (x_0 - x_p(0)) + x_p(h).
// Here p = -a_g, hence the minus signs on B.
OscillatorStep closed_form_step(double omega, double zeta, double h) {
  const double root = std::sqrt((1.0 - zeta) * (1.0 + zeta));  // no cancellation near 1
  const double omega_d = omega * root;
  const double decay = std::exp(-zeta * omega * h);
  const double c = std::cos(omega_d * h), s = std::sin(omega_d * h);
  const double phi11 = decay * (c + zeta / root * s);
  const double phi12 = decay * s / omega_d;
  const double phi21 = -decay * omega / root * s;
  const double phi22 = decay * (c - zeta / root * s);
  const double w2 = omega * omega;
  const double two_zeta_wh = 2.0 * zeta / (omega * h);
  // Coefficients of p_n and p_{n+1} in u_{n+1} and v_{n+1} (Chopra's C, D, C', D').
  const double c_u = (two_zeta_wh - phi11 * (1.0 + two_zeta_wh) + phi12 / h) / w2;
  const double d_u = (1.0 - two_zeta_wh + two_zeta_wh * phi11 - phi12 / h) / w2;
  const double c_v = (-phi21 * (1.0 + two_zeta_wh) + (phi22 - 1.0) / h) / w2;
  const double d_v = (1.0 - phi22 + 2.0 * zeta * phi21 / omega) / (w2 * h);
  return {{phi11, phi12, phi21, phi22}, {-c_u, -d_u, -c_v, -d_v}};
}

// The same exact map as exp of the augmented generator (Van Loan 1978, "Computing integrals
// involving the matrix exponential"): state [u, v, p, r] with u' = v, v' = -w^2 u - 2 zeta w v
// + p, p' = r / h, r' = 0 carries p from p_n to p_n + r over the step. With w h < 0.1 the
// norm of G h is < 0.3 and 20 terms leave a remainder below 1e-20 relative.
OscillatorStep series_step(double omega, double zeta, double h) {
  using Matrix4 = std::array<std::array<double, 4>, 4>;
  Matrix4 gh{};
  gh[0][1] = h;
  gh[1][0] = -omega * omega * h;
  gh[1][1] = -2.0 * zeta * omega * h;
  gh[1][2] = h;
  gh[2][3] = 1.0;
  Matrix4 sum{}, term{};
  for (int i = 0; i < 4; ++i) sum[i][i] = term[i][i] = 1.0;
  for (int k = 1; k <= 20; ++k) {
    Matrix4 next{};
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) {
        double acc = 0.0;
        for (int l = 0; l < 4; ++l) acc += term[i][l] * gh[l][j];
        next[i][j] = acc / k;
      }
    term = next;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) sum[i][j] += term[i][j];
  }
  // x(h) = E_xx x_0 + E_xp p_n + E_xr (p_{n+1} - p_n), and p = -a_g.
  return {{sum[0][0], sum[0][1], sum[1][0], sum[1][1]},
          {-(sum[0][2] - sum[0][3]), -sum[0][3], -(sum[1][2] - sum[1][3]), -sum[1][3]}};
}

// Largest |u| of the cubic Hermite interpolant of (u, u') on a step of length h where u'
// changes sign strictly: its derivative, a quadratic in s = t / h, has exactly one root in
// (0, 1). With H(s) = h00 u0 + h10 h v0 + h01 u1 + h11 h v1, dH/ds = qa s^2 + qb s + qc,
//   qa = 6 (u0 - u1) + 3 h (v0 + v1),  qb = 6 (u1 - u0) - h (4 v0 + 2 v1),  qc = h v0.
double hermite_interior_peak(double u0, double v0, double u1, double v1, double h) {
  const double qa = 6.0 * (u0 - u1) + 3.0 * h * (v0 + v1);
  const double qb = 6.0 * (u1 - u0) - h * (4.0 * v0 + 2.0 * v1);
  const double qc = h * v0;
  // Stable roots (Numerical Recipes 5.6): q = -(b + sgn(b) sqrt(b^2 - 4ac)) / 2, c/q, q/a.
  const double disc = std::max(0.0, qb * qb - 4.0 * qa * qc);
  const double q = -0.5 * (qb + std::copysign(std::sqrt(disc), qb));
  double s = qc / q;  // q != 0: qc != 0 because v0 != 0
  if (!(s > 0.0 && s < 1.0) && qa != 0.0) s = q / qa;
  s = std::clamp(s, 0.0, 1.0);
  const double s2 = s * s, s3 = s2 * s;
  const double value = (2.0 * s3 - 3.0 * s2 + 1.0) * u0 + (s3 - 2.0 * s2 + s) * h * v0 +
                       (-2.0 * s3 + 3.0 * s2) * u1 + (s3 - s2) * h * v1;
  return std::abs(value);
}

// Peak |u| of one oscillator driven by the motion, then freely for free_steps sub-steps.
double peak_displacement(const OscillatorStep& step, const std::vector<double>& acceleration,
                         std::int64_t substeps, double h, std::int64_t free_steps,
                         bool interpolate) {
  const double a00 = step.a[0], a01 = step.a[1], a10 = step.a[2], a11 = step.a[3];
  const double b00 = step.b[0], b01 = step.b[1], b10 = step.b[2], b11 = step.b[3];
  double u = 0.0, v = 0.0, peak = 0.0;
  auto advance = [&](double ground_start, double ground_end) {
    const double u1 = a00 * u + a01 * v + b00 * ground_start + b01 * ground_end;
    const double v1 = a10 * u + a11 * v + b10 * ground_start + b11 * ground_end;
    peak = std::max(peak, std::abs(u1));
    if (interpolate && v * v1 < 0.0) peak = std::max(peak, hermite_interior_peak(u, v, u1, v1, h));
    u = u1;
    v = v1;
  };
  const std::size_t n = acceleration.size();
  if (substeps == 1) {
    for (std::size_t i = 0; i + 1 < n; ++i) advance(acceleration[i], acceleration[i + 1]);
  } else {
    const double inverse = 1.0 / static_cast<double>(substeps);
    for (std::size_t i = 0; i + 1 < n; ++i) {
      const double start = acceleration[i], slope = acceleration[i + 1] - start;
      double ground_start = start;
      for (std::int64_t j = 1; j < substeps; ++j) {
        const double ground_end = start + slope * (static_cast<double>(j) * inverse);
        advance(ground_start, ground_end);
        ground_start = ground_end;
      }
      advance(ground_start, acceleration[i + 1]);
    }
  }
  // After the last sample the ground acceleration is zero (ground_motion.h).
  for (std::int64_t k = 0; k < free_steps; ++k) advance(0.0, 0.0);
  return peak;
}

}  // namespace

bool SpectrumOptions::IsValid(std::string* error) const {
  const std::string problem = [&]() -> std::string {
    if (!(damping >= 0.0 && damping < 1.0))
      return "damping must be in [0, 1), got " + number_text(damping);
    if (points_per_period < 8)
      return "points_per_period must be >= 8, got " + std::to_string(points_per_period);
    if (!(free_vibration_periods >= 0.0) || !std::isfinite(free_vibration_periods))
      return "free_vibration_periods must be finite and >= 0, got " +
             number_text(free_vibration_periods);
    return "";
  }();
  if (error != nullptr) *error = problem;
  return problem.empty();
}

SpectrumOptions peer_spectrum_options(double damping) {
  SpectrumOptions o;
  o.damping = damping;
  o.points_per_period = 10;
  o.interpolate_peak = false;
  o.free_vibration_periods = 0.0;
  return o;
}

OscillatorStep oscillator_step(double period, double damping, double h) {
  if (!(period > 0.0) || !std::isfinite(period))
    throw std::invalid_argument("oscillator_step: period must be > 0 and finite, got " +
                                number_text(period));
  if (!(damping >= 0.0 && damping < 1.0))
    throw std::invalid_argument("oscillator_step: damping must be in [0, 1), got " +
                                number_text(damping));
  if (!(h > 0.0) || !std::isfinite(h))
    throw std::invalid_argument("oscillator_step: h must be > 0 and finite, got " + number_text(h));
  const double omega = 2.0 * std::numbers::pi / period;
  return omega * h < kSeriesBelowOmegaH ? series_step(omega, damping, h)
                                        : closed_form_step(omega, damping, h);
}

std::vector<SpectrumPoint> response_spectrum(const GroundMotion& motion,
                                             const std::vector<double>& periods,
                                             const SpectrumOptions& options) {
  if (std::string why; !options.IsValid(&why))
    throw std::invalid_argument("response spectrum: " + why);
  motion.check();
  struct Plan {
    std::int64_t substeps;    // per sample interval
    std::int64_t free_steps;  // after the record
  };
  std::vector<Plan> plans(periods.size());
  for (std::size_t i = 0; i < periods.size(); ++i) {
    const double period = periods[i];
    const std::string which = "response spectrum: period[" + std::to_string(i) + "] = ";
    if (!(period > 0.0) || !std::isfinite(period))
      throw std::invalid_argument(which + number_text(period) + " must be > 0 and finite");
    // m sub-steps per sample interval: at least points_per_period per period, never > dt.
    const double substeps =
        std::max(1.0, std::ceil(motion.dt * options.points_per_period / period));
    const double free_steps =
        std::ceil(options.free_vibration_periods * period * substeps / motion.dt);
    // A bound on the work (and on the integer conversions below): 1e12 steps is hours.
    const double steps = substeps * static_cast<double>(motion.size() - 1) + free_steps;
    if (!(steps <= 1e12))
      throw std::invalid_argument(
          which + number_text(period) + " would need " + number_text(steps) +
          " oscillator steps (dt " + number_text(motion.dt) + ", points_per_period " +
          std::to_string(options.points_per_period) + ", free_vibration_periods " +
          number_text(options.free_vibration_periods) + ")");
    plans[i] = {static_cast<std::int64_t>(substeps), static_cast<std::int64_t>(free_steps)};
  }

  std::vector<SpectrumPoint> spectrum;
  spectrum.reserve(periods.size());
  for (std::size_t i = 0; i < periods.size(); ++i) {
    const double period = periods[i];
    const double h = motion.dt / static_cast<double>(plans[i].substeps);
    // The input is linear over every sub-step of equal length: one map serves them all.
    const OscillatorStep step = oscillator_step(period, options.damping, h);
    const double sd =
        peak_displacement(step, motion.acceleration, plans[i].substeps, h, plans[i].free_steps,
                          options.interpolate_peak);
    const double omega = 2.0 * std::numbers::pi / period;
    spectrum.push_back({period, sd, omega * sd, omega * omega * sd});
  }
  return spectrum;
}

std::vector<double> log_spaced_periods(double t_min, double t_max, int n) {
  if (n < 2)
    throw std::invalid_argument("log_spaced_periods: n must be >= 2, got " + std::to_string(n));
  if (!(t_min > 0.0) || !std::isfinite(t_min) || !(t_max > t_min) || !std::isfinite(t_max))
    throw std::invalid_argument("log_spaced_periods: need 0 < t_min < t_max (finite), got " +
                                number_text(t_min) + " and " + number_text(t_max));
  std::vector<double> periods(static_cast<std::size_t>(n));
  const double log_min = std::log(t_min), log_step = (std::log(t_max) - log_min) / (n - 1);
  for (int i = 0; i < n; ++i)
    periods[static_cast<std::size_t>(i)] = std::exp(log_min + i * log_step);
  periods.front() = t_min;  // exact ends, not exp(log(t))
  periods.back() = t_max;
  return periods;
}

}  // namespace railquake
