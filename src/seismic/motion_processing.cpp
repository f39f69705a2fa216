#include "railquake/seismic/motion_processing.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include "number_text.h"

namespace railquake {
namespace {

using seismic_detail::number_text;

[[noreturn]] void invalid(const std::string& what) { throw std::invalid_argument(what); }

// ---------------------------------------------------------------------------------------
// Butterworth second-order sections (and one first-order section for odd order).
//
// Analogue prototype (Butterworth, cutoff 1 rad/s): poles p_k = exp(i pi (2k + n + 1) / (2n)),
// k = 0..n-1, on the unit circle in the left half plane. A conjugate pair gives
// s^2 - 2 Re(p_k) s + 1, the real pole of odd n gives s + 1. Low-pass to cutoff W:
// s -> s / W; high-pass: s -> W / s. Digital via the bilinear transform
// s = (1 - z^-1) / (1 + z^-1) (the 2/dt factor folded into W), with the cutoff pre-warped,
// W = tan(pi f_c dt), so that |H| = 1/sqrt(2) exactly at f_c (e.g. Oppenheim & Schafer,
// Discrete-Time Signal Processing, sec. 7.1). The digital magnitude is then
// |H(f)|^2 = 1 / (1 + (tan(pi f dt) / tan(pi f_c dt))^(2n)).
struct Section {
  double b0 = 1.0, b1 = 0.0, b2 = 0.0;  // numerator, z^0..z^-2
  double a1 = 0.0, a2 = 0.0;            // denominator (a0 = 1)
};

void add_butterworth(std::vector<Section>& sections, int order, double fc, double dt,
                     bool high_pass) {
  const double W = std::tan(std::numbers::pi * fc * dt);
  const double W2 = W * W;
  for (int k = 0; k < order / 2; ++k) {
    // -2 Re(p_k) = 2 sin(pi (2k + 1) / (2n)): the damping term of the k-th pair.
    const double re = std::cos(std::numbers::pi * (2.0 * k + order + 1.0) / (2.0 * order));
    const double twoaW = -2.0 * re * W;
    // Denominator for both LP (W^2 / (s^2 + 2aW s + W^2)) and HP (s^2 / (same)):
    // (1 + 2aW + W^2) + 2 (W^2 - 1) z^-1 + (1 - 2aW + W^2) z^-2.
    const double a0 = 1.0 + twoaW + W2;
    Section s;
    s.a1 = 2.0 * (W2 - 1.0) / a0;
    s.a2 = (1.0 - twoaW + W2) / a0;
    if (high_pass) {
      s.b0 = 1.0 / a0;  // (1 - z^-1)^2 / a0
      s.b1 = -2.0 / a0;
      s.b2 = 1.0 / a0;
    } else {
      s.b0 = W2 / a0;  // W^2 (1 + z^-1)^2 / a0
      s.b1 = 2.0 * W2 / a0;
      s.b2 = W2 / a0;
    }
    sections.push_back(s);
  }
  if (order % 2 == 1) {
    // Real pole: LP W / (s + W), HP s / (s + W); denominator (1 + W) + (W - 1) z^-1.
    const double a0 = 1.0 + W;
    Section s;
    s.a1 = (W - 1.0) / a0;
    if (high_pass) {
      s.b0 = 1.0 / a0;
      s.b1 = -1.0 / a0;
    } else {
      s.b0 = W / a0;
      s.b1 = W / a0;
    }
    sections.push_back(s);
  }
}

// One causal pass of the cascade, from rest (direct form II transposed).
void filter_forward(const std::vector<Section>& sections, std::vector<double>& x) {
  for (const Section& s : sections) {
    double z1 = 0.0, z2 = 0.0;
    for (double& v : x) {
      const double in = v;
      const double out = s.b0 * in + z1;
      z1 = s.b1 * in - s.a1 * out + z2;
      z2 = s.b2 * in - s.a2 * out;
      v = out;
    }
  }
}

// Exact integral of a^2 over [t_i, t_{i+1}] for the piecewise-linear acceleration.
double interval_square_integral(double a0, double a1, double dt) {
  return dt / 3.0 * (a0 * a0 + a0 * a1 + a1 * a1);
}

// Time in [t_i, t_i + dt] where C_i + int_{t_i}^{t} a^2 reaches `target` (C_i < target <=
// C_{i+1}). Within the interval the cumulative is the cubic
//   F(s) = a_i^2 s + a_i d s^2 / dt + d^2 s^3 / (3 dt^2),  d = a_{i+1} - a_i,
// non-decreasing, so Newton safeguarded by bisection converges to the unique root.
double invert_cumulative(double ai, double aj, double dt, double need) {
  const double d = aj - ai;
  auto F = [&](double s) {
    return ai * ai * s + ai * d * s * s / dt + d * d * s * s * s / (3.0 * dt * dt);
  };
  auto dF = [&](double s) {
    const double a = ai + d * s / dt;
    return a * a;
  };
  double lo = 0.0, hi = dt;
  const double total = F(dt);
  double s = total > 0.0 ? dt * std::clamp(need / total, 0.0, 1.0) : 0.0;  // linear guess
  for (int it = 0; it < 100; ++it) {
    const double r = F(s) - need;
    if (r == 0.0) return s;
    if (r > 0.0) hi = s; else lo = s;
    const double slope = dF(s);
    double next = slope > 0.0 ? s - r / slope : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - s) <= 1e-15 * dt) return next;
    s = next;
  }
  return s;
}

GroundMotion checked_copy(const GroundMotion& motion) {
  motion.check();
  return motion;
}

}  // namespace

// =======================================================================================
// Baseline correction
// =======================================================================================

bool BaselineOptions::IsValid(std::string* error) const {
  const std::string problem = [&]() -> std::string {
    if (degree < 3 || degree > 10)
      return "baseline degree must be in 3..10, got " + std::to_string(degree);
    return "";
  }();
  if (error != nullptr) *error = problem;
  return problem.empty();
}

GroundMotion baseline_correct(const GroundMotion& motion, const BaselineOptions& options) {
  if (std::string e; !options.IsValid(&e)) invalid(e);
  GroundMotion out = checked_copy(motion);
  std::vector<double>& a = out.acceleration;
  const std::size_t n = a.size();

  if (options.remove_mean) {
    double mean = 0.0;
    for (double x : a) mean += x;
    mean /= static_cast<double>(n);
    for (double& x : a) x -= mean;
  }

  const MotionIntegrals in = integrate(out);
  const double T = out.duration();
  const double uT = in.displacement.back(), vT = in.velocity.back();

  // Constrained least squares (the polynomial displacement-fit baseline, reviewed in
  // Boore & Bommer 2005, Soil Dyn. Earthq. Eng. 25, here with end conditions): minimise ||A c - u||^2 over p = sum_{k=2..degree}
  // c_k tau^k, tau = t/T, A_ik = tau_i^k, subject to p(T) = u(T) and p'(T) = v(T), which in
  // tau read sum c_k = u(T) and sum k c_k = T v(T) (d/dt = (1/T) d/dtau): C c = d.
  // The monomial Gram matrix A^T A is Hilbert-like (condition ~1e12 at degree 10), so the
  // normal equations are not formed: with the thin QR A = Q R and c = R^-1 y, the KKT
  // system becomes
  //   [ I  D^T ] [ y      ]   [ Q^T u ]
  //   [ D  0   ] [ lambda ] = [ d     ],   D = C R^-1,
  // whose conditioning is that of D alone (Golub & Van Loan, Matrix Computations, 6.2).
  const int m = options.degree - 1;  // c_2 .. c_degree
  const auto rows = static_cast<Eigen::Index>(n);
  Eigen::MatrixXd A(rows, m);
  Eigen::VectorXd u(rows);
  for (Eigen::Index i = 0; i < rows; ++i) {
    const double tau = static_cast<double>(i) / static_cast<double>(n - 1);
    double p = tau * tau;
    for (int k = 0; k < m; ++k) {
      A(i, k) = p;
      p *= tau;
    }
    u[i] = in.displacement[static_cast<std::size_t>(i)];
  }
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(A);
  const Eigen::MatrixXd R = qr.matrixQR().topRows(m).triangularView<Eigen::Upper>();
  const Eigen::VectorXd Qtu = (qr.householderQ().transpose() * u).head(m);
  Eigen::MatrixXd C(2, m);
  for (int k = 0; k < m; ++k) {
    C(0, k) = 1.0;      // p(1) = sum c_k
    C(1, k) = k + 2.0;  // dp/dtau(1) = sum k c_k
  }
  // D = C R^-1, i.e. R^T D^T = C^T.
  const Eigen::MatrixXd D =
      R.triangularView<Eigen::Upper>().transpose().solve(C.transpose()).transpose();
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(m + 2, m + 2);
  K.topLeftCorner(m, m).setIdentity();
  K.topRightCorner(m, 2) = D.transpose();
  K.bottomLeftCorner(2, m) = D;
  Eigen::VectorXd rhs(m + 2);
  rhs << Qtu, uT, T * vT;
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(K);
  Eigen::VectorXd yl = lu.solve(rhs);
  yl += lu.solve(rhs - K * yl);  // one step of iterative refinement
  const Eigen::VectorXd x = R.triangularView<Eigen::Upper>().solve(yl.head(m));

  // a -= p''(t) = (1/T^2) sum k (k-1) c_k tau^(k-2).
  const double inv_T2 = 1.0 / (T * T);
  for (std::size_t i = 0; i < n; ++i) {
    const double tau = static_cast<double>(i) / static_cast<double>(n - 1);
    double pp = 0.0, tp = 1.0;
    for (int j = 0; j < m; ++j) {
      const double k = j + 2.0;
      pp += k * (k - 1.0) * x[j] * tp;
      tp *= tau;
    }
    a[i] -= pp * inv_T2;
  }

  out.processing.push_back(std::string("baseline: ") +
                           (options.remove_mean ? "mean removed, " : "") + "polynomial degree " +
                           std::to_string(options.degree) +
                           " on displacement, end velocity and displacement constrained to 0");
  return out;
}

// =======================================================================================
// Band-pass filter
// =======================================================================================

bool BandPassOptions::IsValid(std::string* error) const {
  const std::string problem = [&]() -> std::string {
    if (!std::isfinite(low_hz) || low_hz < 0.0)
      return "band-pass low_hz must be >= 0 (0 = no high-pass), got " + number_text(low_hz);
    if (!std::isfinite(high_hz) || high_hz < 0.0)
      return "band-pass high_hz must be >= 0 (0 = no low-pass), got " + number_text(high_hz);
    if (low_hz == 0.0 && high_hz == 0.0)
      return "band-pass needs at least one corner: low_hz and high_hz are both 0";
    if (low_hz > 0.0 && high_hz > 0.0 && !(low_hz < high_hz))
      return "band-pass low_hz (" + number_text(low_hz) + ") must be below high_hz (" + number_text(high_hz) + ")";
    if (order < 1 || order > 8) return "band-pass order must be in 1..8, got " + std::to_string(order);
    if (!std::isfinite(padding)) return "band-pass padding must be finite, got " + number_text(padding);
    return "";
  }();
  if (error != nullptr) *error = problem;
  return problem.empty();
}

GroundMotion band_pass(const GroundMotion& motion, const BandPassOptions& options) {
  if (std::string e; !options.IsValid(&e)) invalid(e);
  GroundMotion out = checked_copy(motion);
  const double nyquist = 0.5 / out.dt;
  if (options.high_hz > 0.0 && !(options.high_hz < nyquist))
    invalid("band-pass high_hz (" + number_text(options.high_hz) + ") must be below the Nyquist frequency " +
            number_text(nyquist) + " Hz");
  if (options.low_hz > 0.0 && !(options.low_hz < nyquist))
    invalid("band-pass low_hz (" + number_text(options.low_hz) + ") must be below the Nyquist frequency " +
            number_text(nyquist) + " Hz");

  std::vector<Section> sections;
  if (options.low_hz > 0.0) add_butterworth(sections, options.order, options.low_hz, out.dt, true);
  if (options.high_hz > 0.0)
    add_butterworth(sections, options.order, options.high_hz, out.dt, false);

  // Zero pads long enough for the filter's transient to die out (Converse & Brady 1992,
  // Boore 2005: T_pad = 1.5 n / f_c for the lowest corner).
  const double padding =
      options.padding >= 0.0
          ? options.padding
          : 1.5 * options.order / (options.low_hz > 0.0 ? options.low_hz : options.high_hz);
  const auto npad = static_cast<std::size_t>(std::llround(padding / out.dt));
  const std::size_t n = out.size();
  std::vector<double> x(n + 2 * npad, 0.0);
  std::copy(out.acceleration.begin(), out.acceleration.end(),
            x.begin() + static_cast<std::ptrdiff_t>(npad));

  // Forward then backward: the phases cancel, the magnitudes multiply (|H|^2).
  filter_forward(sections, x);
  std::reverse(x.begin(), x.end());
  filter_forward(sections, x);
  std::reverse(x.begin(), x.end());
  std::copy(x.begin() + static_cast<std::ptrdiff_t>(npad),
            x.begin() + static_cast<std::ptrdiff_t>(npad + n), out.acceleration.begin());

  std::string line = "band-pass: zero-phase Butterworth order " + std::to_string(options.order) +
                     " per edge (forward-backward)";
  if (options.low_hz > 0.0) line += ", high-pass " + number_text(options.low_hz) + " Hz";
  if (options.high_hz > 0.0) line += ", low-pass " + number_text(options.high_hz) + " Hz";
  line += ", zero padding " + number_text(static_cast<double>(npad) * out.dt) + " s at each end";
  out.processing.push_back(line);
  return out;
}

// =======================================================================================
// Scaling and resampling
// =======================================================================================

GroundMotion scale_to_pga(const GroundMotion& motion, double pga) {
  if (!std::isfinite(pga) || !(pga > 0.0))
    invalid("scale_to_pga: target pga must be > 0 and finite, got " + number_text(pga));
  GroundMotion out = checked_copy(motion);
  double peak = 0.0;
  for (double x : out.acceleration) peak = std::max(peak, std::abs(x));
  if (peak == 0.0) invalid("scale_to_pga: the record '" + out.name + "' is zero everywhere");
  const double factor = pga / peak;
  for (double& x : out.acceleration) x *= factor;
  out.processing.push_back("scaled by " + number_text(factor) + " to PGA " + number_text(pga) + " m/s^2");
  return out;
}

GroundMotion scale(const GroundMotion& motion, double factor) {
  if (!std::isfinite(factor)) invalid("scale: factor must be finite, got " + number_text(factor));
  GroundMotion out = checked_copy(motion);
  for (double& x : out.acceleration) x *= factor;
  out.processing.push_back("scaled by " + number_text(factor));
  return out;
}

GroundMotion resample(const GroundMotion& motion, double dt_new) {
  motion.check();
  if (!std::isfinite(dt_new) || !(dt_new > 0.0))
    invalid("resample: dt_new must be > 0 and finite, got " + number_text(dt_new));
  if (dt_new > motion.dt)
    invalid("resample: dt_new (" + number_text(dt_new) + " s) must not exceed the record's dt (" +
            number_text(motion.dt) + " s); only refining is supported");
  GroundMotion out = motion;
  const std::vector<double>& a = motion.acceleration;
  const std::size_t n_old = a.size();
  // The 1e-9 keeps a last sample that lands on the end up to round-off.
  const auto n_new =
      static_cast<std::size_t>(std::floor(motion.duration() / dt_new + 1e-9)) + 1;
  out.acceleration.assign(n_new, 0.0);
  const double ratio = dt_new / motion.dt;
  for (std::size_t j = 0; j < n_new; ++j) {
    double x = static_cast<double>(j) * ratio;  // position in old samples
    // Snap to an old sample when within round-off, so those values are copied unchanged.
    const double nearest = std::round(x);
    if (std::abs(x - nearest) <= 1e-9 * std::max(1.0, x)) x = nearest;
    auto i = static_cast<std::size_t>(std::floor(x));
    if (i >= n_old - 1) {
      out.acceleration[j] = a[n_old - 1];
      continue;
    }
    const double r = x - static_cast<double>(i);
    out.acceleration[j] = r == 0.0 ? a[i] : a[i] + r * (a[i + 1] - a[i]);
  }
  out.dt = dt_new;
  out.processing.push_back("resampled from dt " + number_text(motion.dt) + " s to " + number_text(dt_new) +
                           " s (piecewise-linear)");
  return out;
}

// =======================================================================================
// Intensity measures
// =======================================================================================

IntensityMeasures intensity_measures(const GroundMotion& motion) {
  motion.check();
  IntensityMeasures im;
  const std::vector<double>& a = motion.acceleration;
  const std::size_t n = a.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (std::abs(a[i]) > im.pga) {
      im.pga = std::abs(a[i]);
      im.pga_time = motion.time(i);
    }
  }
  const MotionIntegrals in = integrate(motion);
  for (double v : in.velocity) im.pgv = std::max(im.pgv, std::abs(v));
  for (double u : in.displacement) im.pgd = std::max(im.pgd, std::abs(u));

  // Arias (1970): I_A = pi / (2 g) int a^2 dt, exact for the linear pieces.
  std::vector<double> cumulative(n, 0.0);  // int_0^{t_i} a^2 dt
  for (std::size_t i = 0; i + 1 < n; ++i)
    cumulative[i + 1] = cumulative[i] + interval_square_integral(a[i], a[i + 1], motion.dt);
  const double total = cumulative.back();
  im.arias = std::numbers::pi / (2.0 * kStandardGravity) * total;

  // Trifunac & Brady (1975) significant duration: times at 5 % and 95 % of the total,
  // exact inversion of the cubic cumulative. A zero record has neither: both stay 0.
  if (total > 0.0) {
    auto time_at = [&](double fraction) {
      const double target = fraction * total;
      const auto it = std::lower_bound(cumulative.begin() + 1, cumulative.end(), target);
      const auto j = static_cast<std::size_t>(it - cumulative.begin());  // C_{j-1} < target <= C_j
      const std::size_t i = j - 1;
      return motion.time(i) + invert_cumulative(a[i], a[j], motion.dt, target - cumulative[i]);
    };
    im.t05 = time_at(0.05);
    im.t95 = time_at(0.95);
  }
  return im;
}

}  // namespace railquake
