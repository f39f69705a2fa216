#include "railquake/seismic/synthesis.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <random>
#include <sstream>
#include <limits>
#include <numeric>
#include <stdexcept>

#include <Eigen/Dense>
#include <unsupported/Eigen/FFT>

namespace railquake {

bool TargetSpectrum::IsValid(std::string* error) const {
  const std::string problem = [&]() -> std::string {
    std::ostringstream s;
    if (!(damping >= 0.0 && damping < 1.0)) {
      s << "target spectrum '" << name << "': damping must be in [0, 1), got " << damping;
    } else if (periods.size() < 2 || periods.size() != sa.size()) {
      s << "target spectrum '" << name << "': needs >= 2 (period, Sa) points of equal count, got "
        << periods.size() << " periods and " << sa.size() << " values";
    } else {
      for (std::size_t i = 0; i < periods.size(); ++i) {
        if (!(periods[i] > 0.0) || !std::isfinite(periods[i]) || (i > 0 && !(periods[i] > periods[i - 1]))) {
          s << "target spectrum '" << name << "': periods must be > 0 and strictly increasing (point "
            << i + 1 << ": " << periods[i] << ")";
          break;
        }
        if (!(sa[i] > 0.0) || !std::isfinite(sa[i])) {
          s << "target spectrum '" << name << "': Sa must be > 0 (point " << i + 1 << ": " << sa[i] << ")";
          break;
        }
      }
    }
    return s.str();
  }();
  if (error != nullptr) *error = problem;
  return problem.empty();
}

double TargetSpectrum::value(double period) const {
  if (period <= periods.front()) return sa.front();
  std::size_t j = static_cast<std::size_t>(
      std::upper_bound(periods.begin(), periods.end(), period) - periods.begin());
  j = std::min(j, periods.size() - 1);  // beyond the end: the last segment continued
  const std::size_t i = j - 1;
  const double x = std::log(period / periods[i]) / std::log(periods[j] / periods[i]);
  return sa[i] * std::pow(sa[j] / sa[i], x);
}

bool Envelope::IsValid(std::string* error) const {
  const std::string problem = [&]() -> std::string {
    std::ostringstream s;
    if (!(t0 >= 0.0 && tb > t0 && tc >= tb) || !std::isfinite(tc)) {
      s << "envelope: needs 0 <= t0 < tb <= tc, got t0 " << t0 << ", tb " << tb << ", tc " << tc;
    } else if (!(decay > 0.0) || !std::isfinite(decay)) {
      s << "envelope: decay must be > 0 (1/s), got " << decay;
    }
    return s.str();
  }();
  if (error != nullptr) *error = problem;
  return problem.empty();
}

double Envelope::value(double t) const {
  if (t < t0) return 0.0;
  if (t < tb) {
    const double x = (t - t0) / (tb - t0);
    return x * x;
  }
  if (t <= tc) return 1.0;
  return std::exp(-decay * (t - tc));
}

bool SynthesisOptions::IsValid(std::string* error) const {
  const std::string problem = [&]() -> std::string {
    std::ostringstream s;
    if (!(dt > 0.0) || !std::isfinite(dt)) s << "dt must be > 0, got " << dt;
    else if (!(duration >= 10.0 * dt) || !std::isfinite(duration)) s << "duration must be >= 10 dt, got " << duration;
    else if (!(duration / dt <= static_cast<double>(kMaxMotionSamples)))
      s << "duration / dt = " << duration / dt << " samples is more than the " << kMaxMotionSamples
        << " a motion may hold (duration " << duration << " s, dt " << dt << " s)";
    else if (std::string e; !envelope.IsValid(&e)) s << e;
    else if (envelope.tb >= duration) s << "envelope: tb (" << envelope.tb << " s) must be inside the duration (" << duration << " s)";
    else if (!(band_min > 0.0 && band_max > band_min)) s << "band must be 0 < band_min < band_max, got " << band_min << ", " << band_max;
    else if (!(control_min > 0.0 && control_min <= band_min && control_max >= band_max))
      s << "control periods [" << control_min << ", " << control_max << "] must cover the band [" << band_min << ", " << band_max << "]";
    else if (!(control_min >= 2.0 * dt * (1.0 - 1e-12))) s << "control_min (" << control_min << " s) must be at least 2 dt (the Nyquist period, " << 2.0 * dt << " s)";
    else if (!(tolerance > 0.0 && tolerance < 1.0)) s << "tolerance must be in (0, 1), got " << tolerance;
    else if (!(match_tolerance > 0.0 && match_tolerance <= tolerance)) s << "match_tolerance must be in (0, tolerance], got " << match_tolerance;
    else if (control_points < 10 || control_points > 1000) s << "control_points must be in [10, 1000], got " << control_points;
    else if (max_iterations < 1 || max_iterations > 1000) s << "max_iterations must be in [1, 1000], got " << max_iterations;
    else if (!(peak_factor > 0.0)) s << "peak_factor must be > 0, got " << peak_factor;
    else if (std::string e; !baseline.IsValid(&e)) s << "baseline: " << e;
    else if (std::string e; !spectrum.IsValid(&e)) s << "spectrum: " << e;
    return s.str();
  }();
  if (error != nullptr) *error = problem;
  return problem.empty();
}

namespace {

// Phase in [0, 2 pi) from the top 53 bits of one draw: independent of the standard
// library's distributions (whose algorithms are implementation-defined).
double phase_of(std::uint64_t bits) {
  return 2.0 * std::numbers::pi * static_cast<double>(bits >> 11) * 0x1.0p-53;
}

// Linear interpolation of y(log T) at log T, held at the ends.
double interpolate_log(const std::vector<double>& log_t, const std::vector<double>& y, double lt) {
  if (lt <= log_t.front()) return y.front();
  if (lt >= log_t.back()) return y.back();
  const std::size_t j = static_cast<std::size_t>(std::upper_bound(log_t.begin(), log_t.end(), lt) - log_t.begin());
  const double x = (lt - log_t[j - 1]) / (log_t[j] - log_t[j - 1]);
  return y[j - 1] + x * (y[j] - y[j - 1]);
}

}  // namespace

namespace {

// One oscillator of the matching: its exact step on sub-steps of dt, and where its peak is.
struct Oscillator {
  double period = 0.0, omega = 0.0;
  int substeps = 1;  // per sample interval
  OscillatorStep step;
  // The response to its own wavelet peaks `lag` after the time the wavelet was aimed at
  // (about a period: the oscillator keeps gaining for a cycle); aiming earlier by it puts
  // the new peak where the old one was.
  double lag = 0.0;
};

struct Peak {
  double u = 0.0;           // signed displacement at the peak
  std::size_t sample = 0;   // the interval [sample, sample + 1] holding it
  int substep = 0;          // sub-steps into that interval (1..substeps)
};

// Advances [u, v] over one sub-step with ground acceleration a0 -> a1.
inline void advance(const OscillatorStep& s, double a0, double a1, double& u, double& v) {
  const double u1 = s.a[0] * u + s.a[1] * v + s.b[0] * a0 + s.b[1] * a1;
  const double v1 = s.a[2] * u + s.a[3] * v + s.b[2] * a0 + s.b[3] * a1;
  u = u1;
  v = v1;
}

// The peak of |u| on the sub-step grid (the exact spectrum is computed separately).
Peak find_peak(const Oscillator& o, const std::vector<double>& a) {
  Peak p;
  double u = 0.0, v = 0.0;
  const double m = o.substeps;
  for (std::size_t i = 0; i + 1 < a.size(); ++i) {
    for (int k = 1; k <= o.substeps; ++k) {
      const double a0 = a[i] + (a[i + 1] - a[i]) * (k - 1) / m;
      const double a1 = a[i] + (a[i + 1] - a[i]) * k / m;
      advance(o.step, a0, a1, u, v);
      if (std::abs(u) > std::abs(p.u)) p = {u, i, k};
    }
  }
  return p;
}

// u of the oscillator at the peak position `at`, driven by a[first..] from rest (a zero
// before `first`).
double response_at(const Oscillator& o, const std::vector<double>& a, std::size_t first, const Peak& at) {
  double u = 0.0, v = 0.0;
  const double m = o.substeps;
  for (std::size_t i = first; i <= at.sample && i + 1 < a.size(); ++i) {
    const int last = i == at.sample ? at.substep : o.substeps;
    for (int k = 1; k <= last; ++k) {
      const double a0 = a[i] + (a[i + 1] - a[i]) * (k - 1) / m;
      const double a1 = a[i] + (a[i + 1] - a[i]) * k / m;
      advance(o.step, a0, a1, u, v);
    }
  }
  return u;
}

// The corrected tapered cosine wavelet of Al Atik and Abrahamson (2010), Eq. 7-9: its
// velocity and displacement integrate to ~0 (exp(-(w' gamma / 2)^2) < 1e-5), so adding it
// does not drift the baseline; centred so that the oscillator's response to it peaks near t_peak.
struct Wavelet {
  std::size_t first = 0, last = 0;  // sample range where it is non-negligible
  std::vector<double> values;       // on [first, last]
};

Wavelet make_wavelet(double period, double zeta, double t_peak, double dt, std::size_t n) {
  const double f = 1.0 / period, omega = 2.0 * std::numbers::pi * f;
  const double root = std::sqrt(1.0 - zeta * zeta), omega_d = omega * root;
  const double gamma = 1.178 * std::pow(f, -0.93);
  const double shift = std::atan(root / std::max(zeta, 1e-12)) / omega_d;
  const double centre = t_peak - shift;
  Wavelet w;
  const double from = std::max(0.0, centre - 4.0 * gamma), to = centre + 4.0 * gamma;
  w.first = static_cast<std::size_t>(std::floor(from / dt));
  w.last = std::min(n - 1, static_cast<std::size_t>(std::ceil(std::max(to, 0.0) / dt)));
  if (w.first > w.last) w.first = w.last;
  for (std::size_t i = w.first; i <= w.last; ++i) {
    const double tau = dt * static_cast<double>(i) - centre;
    w.values.push_back(std::cos(omega_d * tau) * std::exp(-(tau / gamma) * (tau / gamma)));
  }
  return w;
}

// Periods corrected together in one wavelet iteration differ at least by this factor.
constexpr double kSpacing = 1.15;
// Rows of control periods already within the match tolerance weigh this much in the fit:
// enough to keep them there, not so much that they block the correction of the others.
constexpr double kSettledWeight = 0.3;

double deviation_in_band(const SynthesisOptions& options, const std::vector<double>& control,
                         const std::vector<SpectrumPoint>& spectrum, const std::vector<double>& target,
                         double* worst_period) {
  double worst = 0.0;
  for (std::size_t j = 0; j < control.size(); ++j) {
    if (control[j] < options.band_min * (1.0 - 1e-12) || control[j] > options.band_max * (1.0 + 1e-12)) continue;
    const double dev = std::abs(spectrum[j].psa / target[j] - 1.0);
    if (dev > worst) {
      worst = dev;
      *worst_period = control[j];
    }
  }
  return worst;
}

}  // namespace

SynthesisResult synthesise(const TargetSpectrum& target, const SynthesisOptions& options) {
  if (std::string e; !target.IsValid(&e)) throw std::invalid_argument(e);
  if (std::string e; !options.IsValid(&e)) throw std::invalid_argument("synthesis: " + e);

  const auto n = static_cast<std::size_t>(std::llround(options.duration / options.dt));
  std::size_t nfft = 1;
  while (nfft < n) nfft *= 2;  // the signal is one period of the FFT's, cut to n samples
  const double df = 1.0 / (static_cast<double>(nfft) * options.dt);
  const std::size_t kmax = nfft / 2;  // Nyquist excluded (its cosine has no phase)
  const double zeta = target.damping;

  // Phases: one draw per frequency, in frequency order.
  std::mt19937_64 rng(options.seed);
  std::vector<double> phase(kmax, 0.0), amplitude(kmax, 0.0), log_period(kmax, 0.0);
  const double dw = 2.0 * std::numbers::pi * df;
  for (std::size_t k = 1; k < kmax; ++k) {
    phase[k] = phase_of(rng());
    const double f = df * static_cast<double>(k);
    const double w = 2.0 * std::numbers::pi * f;
    const double sa = target.value(1.0 / f);
    // One-sided PSD of a stationary input giving the oscillator the peak r sigma = Sa/w^2 in
    // displacement (white noise near w: sigma^2 = pi G / (4 zeta w^3)).
    const double g = 4.0 * std::max(zeta, 0.01) * sa * sa /
                     (std::numbers::pi * w * options.peak_factor * options.peak_factor);
    amplitude[k] = std::sqrt(2.0 * g * dw);
    log_period[k] = -std::log(f);
  }

  SynthesisResult result;
  const std::vector<double> control = log_spaced_periods(options.control_min, options.control_max,
                                                         options.control_points);
  std::vector<double> log_control(control.size());
  result.target.resize(control.size());
  for (std::size_t j = 0; j < control.size(); ++j) {
    log_control[j] = std::log(control[j]);
    result.target[j] = target.value(control[j]);
  }
  SpectrumOptions spectrum_options = options.spectrum;
  spectrum_options.damping = zeta;

  std::vector<double> envelope(n);
  for (std::size_t i = 0; i < n; ++i) envelope[i] = options.envelope.value(options.dt * static_cast<double>(i));

  Eigen::FFT<double> fft;
  fft.SetFlag(Eigen::FFT<double>::Unscaled);
  std::vector<std::complex<double>> spectrum_in(nfft), signal(nfft);
  std::vector<double> log_ratio(control.size());

  GroundMotion current;
  current.name = "synthetic";
  current.format = "synthetic";
  current.dt = options.dt;
  current.acceleration.assign(n, 0.0);
  SynthesisResult best;
  best.max_deviation = std::numeric_limits<double>::infinity();
  int iteration = 0;
  auto evaluate = [&](const GroundMotion& m) {
    result.motion = m;
    result.spectrum = response_spectrum(m, control, spectrum_options);
    result.iterations = iteration;
    result.max_deviation = deviation_in_band(options, control, result.spectrum, result.target, &result.worst_period);
    result.converged = result.max_deviation <= options.tolerance;
    if (result.max_deviation < best.max_deviation) best = result;
    return result.max_deviation <= options.match_tolerance;
  };

  // Stage 1: random phases, Fourier amplitudes corrected by the spectral ratio.
  bool done = false;
  while (!done && iteration < std::min(options.fourier_iterations, options.max_iterations)) {
    ++iteration;
    std::fill(spectrum_in.begin(), spectrum_in.end(), std::complex<double>(0.0, 0.0));
    for (std::size_t k = 1; k < kmax; ++k) spectrum_in[k] = std::polar(amplitude[k], phase[k]);
    fft.inv(signal, spectrum_in);  // sum_k A_k e^{i phi_k} e^{2 pi i k m / nfft}
    GroundMotion raw = current;
    for (std::size_t i = 0; i < n; ++i) raw.acceleration[i] = envelope[i] * signal[i].real();
    current = baseline_correct(raw, options.baseline);
    current.processing.clear();
    done = evaluate(current);
    for (std::size_t j = 0; j < control.size(); ++j) log_ratio[j] = std::log(result.target[j] / result.spectrum[j].psa);
    for (std::size_t k = 1; k < kmax; ++k)
      amplitude[k] *= std::exp(interpolate_log(log_control, log_ratio, log_period[k]));
  }
  current = best.motion;

  // Stage 2: wavelets in the time domain (Lilhanand and Tseng 1988; Abrahamson 1992's
  // RspMatch, with the wavelet of Al Atik and Abrahamson 2010): for each control period j
  // the peak response u_j at time t_j should become Sa_j / w_j^2 with its sign; one wavelet
  // per period, amplitudes b from C b = du with C_ij = the response of oscillator i at t_i to
  // wavelet j (regularised normal equations: close periods make C nearly singular).
  std::vector<Oscillator> oscillators;
  std::vector<std::size_t> index;  // into control
  for (std::size_t j = 0; j < control.size(); ++j) {
    if (control[j] < 4.0 * options.dt) continue;  // wavelets need a few samples per cycle
    Oscillator o;
    o.period = control[j];
    o.omega = 2.0 * std::numbers::pi / control[j];
    o.substeps = std::max(1, static_cast<int>(std::ceil(options.dt * 20.0 / control[j])));
    o.step = oscillator_step(control[j], zeta, options.dt / o.substeps);
    {
      const double aim = 0.5 * options.duration;
      const Wavelet w = make_wavelet(o.period, zeta, aim, options.dt, n);
      std::vector<double> alone(n, 0.0);
      std::copy(w.values.begin(), w.values.end(), alone.begin() + static_cast<std::ptrdiff_t>(w.first));
      const Peak p = find_peak(o, alone);
      o.lag = options.dt * (static_cast<double>(p.sample) + static_cast<double>(p.substep) / o.substeps) - aim;
    }
    oscillators.push_back(o);
    index.push_back(j);
  }
  const std::size_t m = oscillators.size();
  std::vector<Peak> peaks(m);
  std::vector<double> scratch(n, 0.0);
  std::vector<std::size_t> order(m), chosen;
  std::vector<double> dev(m);
  std::vector<Wavelet> wavelets;
  while (!done && iteration < options.max_iterations) {
    ++iteration;
    for (std::size_t i = 0; i < m; ++i) {
      peaks[i] = find_peak(oscillators[i], current.acceleration);
      const double sd = result.target[index[i]] / (oscillators[i].omega * oscillators[i].omega);
      dev[i] = std::abs(peaks[i].u) / sd - 1.0;
    }
    // The worst periods first, each at least a factor kSpacing from those already taken, so
    // that their wavelets are distinct and C is well conditioned.
    std::iota(order.begin(), order.end(), std::size_t{0});
    // A total order (ties by index): deterministic like a stable sort, without its buffer.
    std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
      const double ax = std::abs(dev[x]), ay = std::abs(dev[y]);
      return ax > ay || (ax == ay && x < y);
    });
    chosen.clear();
    for (std::size_t i : order) {
      if (std::abs(dev[i]) < 0.5 * options.match_tolerance) break;
      bool apart = true;
      for (std::size_t j : chosen) {
        const double r = oscillators[i].period / oscillators[j].period;
        apart = apart && (r > kSpacing || r < 1.0 / kSpacing);
      }
      if (apart) chosen.push_back(i);
    }
    if (chosen.empty()) break;
    // Wavelets at the chosen periods; their amplitudes fit the wanted change at EVERY control
    // period in least squares (m x q), so a correction cannot spoil the neighbours unseen.
    const std::size_t q = chosen.size();
    Eigen::MatrixXd c(m, q);
    Eigen::VectorXd du(m);
    wavelets.clear();
    for (std::size_t i = 0; i < m; ++i)
      du(i) = -dev[i] * std::abs(peaks[i].u) / (1.0 + dev[i]) * (peaks[i].u >= 0.0 ? 1.0 : -1.0);
    for (std::size_t o : chosen) {
      const double t_peak = current.time(peaks[o].sample) + options.dt * peaks[o].substep / oscillators[o].substeps;
      wavelets.push_back(make_wavelet(oscillators[o].period, zeta, t_peak - oscillators[o].lag, options.dt, n));
      // Shaped by the envelope too, so that the wave keeps it (C below is of this shape).
      Wavelet& w = wavelets.back();
      for (std::size_t k = 0; k < w.values.size(); ++k) w.values[k] *= envelope[w.first + k];
    }
    for (std::size_t j = 0; j < q; ++j) {
      const Wavelet& w = wavelets[j];
      for (std::size_t k = 0; k < w.values.size(); ++k) scratch[w.first + k] = w.values[k];
      for (std::size_t i = 0; i < m; ++i) {
        const Oscillator& o = oscillators[i];
        const Peak& p = peaks[i];
        // Causal: no response before the wavelet; and none left once it has decayed by e^-20.
        const bool before = p.sample < w.first;
        const double since_end = options.dt * (static_cast<double>(p.sample) - static_cast<double>(w.last));
        const bool decayed = since_end > 0.0 && zeta * o.omega * since_end > 20.0;
        c(i, j) = before || decayed ? 0.0 : response_at(o, scratch, w.first, p);
      }
      for (std::size_t k = 0; k < w.values.size(); ++k) scratch[w.first + k] = 0.0;
    }
    // Relative errors count, not metres: each row scaled by its target displacement.
    for (std::size_t i = 0; i < m; ++i) {
      const double sd = result.target[index[i]] / (oscillators[i].omega * oscillators[i].omega);
      c.row(i) /= sd;
      du(i) /= sd;
    }
    for (std::size_t i = 0; i < m; ++i) {
      if (std::abs(dev[i]) < options.match_tolerance) {
        c.row(i) *= kSettledWeight;
        du(i) *= kSettledWeight;
      }
    }
    const Eigen::VectorXd b = c.colPivHouseholderQr().solve(du);
    GroundMotion next = current;
    for (std::size_t j = 0; j < q; ++j) {
      const Wavelet& w = wavelets[j];
      for (std::size_t k = 0; k < w.values.size(); ++k) next.acceleration[w.first + k] += b(j) * w.values[k];
    }
    current = baseline_correct(next, options.baseline);
    current.processing.clear();
    done = evaluate(current);
  }

  result = std::move(best);
  GroundMotion& out = result.motion;
  out.name = target.name + " seed " + std::to_string(options.seed);
  out.source = "synthesised (railquake: random phases, Fourier and wavelet spectral matching)";
  out.processing.clear();
  std::ostringstream note;
  note << "synthesised: target '" << target.name << "', seed " << options.seed << ", best of "
       << iteration << " iteration(s) is number " << result.iterations << ": max |Sa/target - 1| = "
       << result.max_deviation << " over " << options.band_min << "-" << options.band_max
       << " s (at " << result.worst_period << " s)"
       << (result.converged ? "" : ", NOT within the tolerance");
  out.processing.push_back(note.str());
  out.processing.push_back("baseline: polynomial degree " + std::to_string(options.baseline.degree) +
                           " on displacement after every iteration, end velocity and displacement 0");
  return result;
}

}  // namespace railquake
