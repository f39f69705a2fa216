// Elastic response spectrum (response_spectrum.h) against independent answers: the one-step
// map and the whole solver against a fine classical RK4, the closed-form response to a
// step, the free vibration after the record, and PEER's published 5%-damped spectra of two
// real records (with the procedure that reproduces them, and why the exact peak is above).
#include "railquake/seismic/response_spectrum.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "railquake/io/record_reader.h"
#include "options_support.h"

namespace railquake {
namespace {

constexpr double kPi = std::numbers::pi;

double omega_of(double period) { return 2.0 * kPi / period; }

// Uniform doubles in [lo, hi) from the raw words of std::mt19937, whose sequence the
// standard fixes (uniform_real_distribution's output is not), so the inputs are the same on
// every library.
class Uniform {
 public:
  explicit Uniform(unsigned seed) : bits_(seed) {}
  double operator()(double lo, double hi) {
    const std::uint64_t high = bits_();  // two statements: the call order is then fixed
    const std::uint64_t low = bits_();
    const std::uint64_t word = ((high << 32) | low) >> 11;  // 53 random bits
    return lo + (hi - lo) * (static_cast<double>(word) * 0x1p-53);
  }

 private:
  std::mt19937 bits_;
};

GroundMotion synthetic_motion(std::vector<double> acceleration, double dt) {
  GroundMotion m;
  m.name = "test";
  m.format = "synthetic";
  m.dt = dt;
  m.acceleration = std::move(acceleration);
  return m;
}

GroundMotion random_motion(int samples, double dt, double peak, unsigned seed) {
  Uniform uniform(seed);
  std::vector<double> a(static_cast<std::size_t>(samples));
  for (double& x : a) x = uniform(-peak, peak);
  return synthetic_motion(std::move(a), dt);
}

// Classical RK4 on u'' + 2 zeta w u' + w^2 u = -a_g(t), with a_g linear over the step.
// Its amplification matrix equals exp(M h) to O((w h)^5): the local error is about
// (w h)^5 / 120 of the state, so over a time t the error is about w t (w h)^4 / 120.
struct Rk4Oscillator {
  double omega = 0.0, zeta = 0.0;
  double u = 0.0, v = 0.0;

  double acceleration(double uu, double vv, double ground) const {
    return -2.0 * zeta * omega * vv - omega * omega * uu - ground;
  }
  void step(double ground_start, double ground_end, double h) {
    const double ground_mid = 0.5 * (ground_start + ground_end);
    const double k1u = v, k1v = acceleration(u, v, ground_start);
    const double k2u = v + 0.5 * h * k1v;
    const double k2v = acceleration(u + 0.5 * h * k1u, v + 0.5 * h * k1v, ground_mid);
    const double k3u = v + 0.5 * h * k2v;
    const double k3v = acceleration(u + 0.5 * h * k2u, v + 0.5 * h * k2v, ground_mid);
    const double k4u = v + h * k3v;
    const double k4v = acceleration(u + h * k3u, v + h * k3v, ground_end);
    u += h / 6.0 * (k1u + 2.0 * k2u + 2.0 * k3u + k4u);
    v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
  }
};

// RK4 steps per sample interval: at least 2000, and w h <= 1e-3 so that RK4's error is
// below w t 1e-12 / 120 (Rk4Oscillator) and reading the peak at its nodes costs at most
// (w h)^2 / 8 = 1.25e-7 of a sinusoid's peak.
int rk4_steps_per_interval(double omega, double dt) {
  return std::max(2000, static_cast<int>(std::ceil(omega * dt / 1e-3)));
}

// Max |u| over RK4's nodes: through the record, then free vibration (zero input) for
// free_vibration_periods periods, as response_spectrum defines it.
double rk4_peak(const GroundMotion& m, double period, double zeta, double free_vibration_periods) {
  Rk4Oscillator rk{omega_of(period), zeta};
  const int n = rk4_steps_per_interval(rk.omega, m.dt);
  const double h = m.dt / n;
  double peak = 0.0;
  for (std::size_t i = 0; i + 1 < m.size(); ++i) {
    const double a0 = m.acceleration[i], a1 = m.acceleration[i + 1];
    for (int j = 0; j < n; ++j) {
      rk.step(a0 + (a1 - a0) * j / n, a0 + (a1 - a0) * (j + 1) / n, h);
      peak = std::max(peak, std::abs(rk.u));
    }
  }
  const auto free_steps = static_cast<long>(std::ceil(free_vibration_periods * period / h));
  for (long k = 0; k < free_steps; ++k) {
    rk.step(0.0, 0.0, h);
    peak = std::max(peak, std::abs(rk.u));
  }
  return peak;
}

// [u, v] after one application of the map.
void apply(const OscillatorStep& s, double ground_start, double ground_end, double& u, double& v) {
  const double u1 = s.a[0] * u + s.a[1] * v + s.b[0] * ground_start + s.b[1] * ground_end;
  const double v1 = s.a[2] * u + s.a[3] * v + s.b[2] * ground_start + s.b[3] * ground_end;
  u = u1;
  v = v1;
}

// Max |u| read only at the nodes of `substeps` equal steps per sample interval (no peak
// interpolation between nodes, no free vibration). substeps = 1 reads the oscillator at the
// record's own samples only.
double node_peak(const GroundMotion& m, double period, double zeta, int substeps) {
  const OscillatorStep s = oscillator_step(period, zeta, m.dt / substeps);
  double u = 0.0, v = 0.0, peak = 0.0;
  for (std::size_t i = 0; i + 1 < m.size(); ++i) {
    const double a0 = m.acceleration[i], a1 = m.acceleration[i + 1];
    for (int j = 0; j < substeps; ++j) {
      apply(s, a0 + (a1 - a0) * j / substeps, a0 + (a1 - a0) * (j + 1) / substeps, u, v);
      peak = std::max(peak, std::abs(u));
    }
  }
  return peak;
}

// --- the one-step map -------------------------------------------------------------------

TEST(OscillatorStep, MatchesFineRk4OnPiecewiseLinearInput) {
  struct Case {
    double period, h;
  };
  // w h = 0.63 and 14.4 (h longer than the period, but not a multiple of it, where the
  // undamped v would return to 0 at every sample) use the closed form, 0.063 and 1.6e-3 the
  // series; 0.0999 and 0.1001 sit either side of the switch between the two, where the closed
  // form is least accurate.
  const double t_switch_low = 2.0 * kPi * 0.01 / 0.0999, t_switch_high = 2.0 * kPi * 0.01 / 0.1001;
  const std::vector<Case> cases = {{1.0, 0.1},    {0.0437, 0.1},        {1.0, 0.01},
                                   {20.0, 0.005}, {t_switch_low, 0.01}, {t_switch_high, 0.01}};
  Uniform uniform(20240601);
  for (const Case& c : cases) {
    for (const double zeta : {0.0, 0.05, 0.2}) {
      SCOPED_TRACE("T = " + std::to_string(c.period) + " h = " + std::to_string(c.h) +
                   " zeta = " + std::to_string(zeta));
      std::vector<double> ground(6);
      for (double& a : ground) a = uniform(-3.0, 3.0);
      const OscillatorStep s = oscillator_step(c.period, zeta, c.h);
      Rk4Oscillator rk{omega_of(c.period), zeta};
      const int n = rk4_steps_per_interval(rk.omega, c.h);
      double u = 0.0, v = 0.0;
      std::vector<double> us, vs, rk_us, rk_vs;
      for (std::size_t i = 0; i + 1 < ground.size(); ++i) {
        apply(s, ground[i], ground[i + 1], u, v);
        for (int j = 0; j < n; ++j)
          rk.step(ground[i] + (ground[i + 1] - ground[i]) * j / n,
                  ground[i] + (ground[i + 1] - ground[i]) * (j + 1) / n, c.h / n);
        us.push_back(u);
        vs.push_back(v);
        rk_us.push_back(rk.u);
        rk_vs.push_back(rk.v);
      }
      double u_scale = 0.0, v_scale = 0.0;
      for (std::size_t k = 0; k < us.size(); ++k) {
        u_scale = std::max(u_scale, std::abs(rk_us[k]));
        v_scale = std::max(v_scale, std::abs(rk_vs[k]));
      }
      // 1e-10 of the largest value: RK4's error is below w t 1e-12 / 120 <= 1e-12 here (w t
      // <= 72) plus its rounding over <= 7.2e4 steps (~1e-13); the exact map's own error is
      // ~1e-13 (closed form at w h = 0.1) or rounding (series).
      for (std::size_t k = 0; k < us.size(); ++k) {
        EXPECT_NEAR(us[k], rk_us[k], 1e-10 * u_scale) << "sample " << k + 1;
        EXPECT_NEAR(vs[k], rk_vs[k], 1e-10 * v_scale) << "sample " << k + 1;
      }
    }
  }
}

TEST(OscillatorStep, HomogeneousPartIsTheFreeVibration) {
  // A is exp(M h): its determinant is exp(trace(M) h) = exp(-2 zeta w h) (Liouville), and
  // for zeta = 0 it is the rotation [cos, sin / w; -w sin, cos]. 1e-14: a few roundings.
  for (const double h : {0.001, 0.02, 0.7}) {
    const double period = 0.5, w = omega_of(period);
    const OscillatorStep damped = oscillator_step(period, 0.1, h);
    EXPECT_NEAR(damped.a[0] * damped.a[3] - damped.a[1] * damped.a[2], std::exp(-2.0 * 0.1 * w * h),
                1e-14);
    const OscillatorStep undamped = oscillator_step(period, 0.0, h);
    EXPECT_NEAR(undamped.a[0], std::cos(w * h), 1e-14);
    EXPECT_NEAR(undamped.a[1] * w, std::sin(w * h), 1e-14);
    EXPECT_NEAR(undamped.a[2] / w, -std::sin(w * h), 1e-14);
    EXPECT_NEAR(undamped.a[3], std::cos(w * h), 1e-14);
  }
}

// --- the whole solver -------------------------------------------------------------------

TEST(ResponseSpectrum, PeakMatchesDenselySampledRk4) {
  const GroundMotion motion = random_motion(40, 0.02, 3.0, 7);
  // T = 0.5 dt and dt are where sub-stepping matters; 2 s is longer than the record (0.78 s),
  // so the peak may come in the free vibration.
  const std::vector<double> periods = {0.01, 0.02, 0.037, 0.1, 0.5, 2.0};
  for (const int points_per_period : {40, 80}) {
    for (const double zeta : {0.0, 0.05}) {
      SpectrumOptions options;
      options.damping = zeta;
      options.points_per_period = points_per_period;
      const std::vector<SpectrumPoint> spectrum = response_spectrum(motion, periods, options);
      ASSERT_EQ(spectrum.size(), periods.size());
      // The cubic Hermite interpolant of (u, u') misses a peak by at most
      // h^4 max|u''''| / 384 <= 2 (w h)^4 / 384 of it (u'''' ~ w^2 (a_g + w^2 u) is at most
      // ~2 w^4 SD), w h <= 2 pi / points_per_period: 3.2e-6 at 40, 2.0e-7 at 80; plus 1.25e-7
      // from reading RK4 at its nodes. At 80 points this is inside the 1e-6 asked for.
      const double tolerance =
          2.0 * std::pow(2.0 * kPi / points_per_period, 4) / 384.0 + 1.25e-7 + 1e-9;
      for (std::size_t i = 0; i < periods.size(); ++i) {
        SCOPED_TRACE("T = " + std::to_string(periods[i]) + " zeta = " + std::to_string(zeta) +
                     " points_per_period = " + std::to_string(points_per_period));
        const double reference = rk4_peak(motion, periods[i], zeta, options.free_vibration_periods);
        EXPECT_NEAR(spectrum[i].sd / reference, 1.0, tolerance);
        if (points_per_period == 80) {
          EXPECT_NEAR(spectrum[i].sd / reference, 1.0, 1e-6);
        }
        const double w = omega_of(periods[i]);
        EXPECT_EQ(spectrum[i].period, periods[i]);
        EXPECT_DOUBLE_EQ(spectrum[i].psv, w * spectrum[i].sd);
        EXPECT_DOUBLE_EQ(spectrum[i].psa, w * w * spectrum[i].sd);
      }
    }
  }
}

TEST(ResponseSpectrum, StepOfConstantGroundAccelerationHasTheClosedFormPeak) {
  // a_g = a0 from t = 0 (sample 0 is a0, so the input is a step at 0): u = -(a0 / w^2)
  // (1 - e^{-zeta w t} (cos w_d t + zeta / sqrt(1 - zeta^2) sin w_d t)) (Chopra sec. 4.3),
  // first and largest peak at t = pi / w_d: (a0 / w^2) (1 + exp(-zeta pi / sqrt(1 -
  // zeta^2))), = 2 a0 / w^2 undamped. The periods put that peak between sub-steps.
  const double a0 = 0.7, dt = 0.01;
  for (const double period : {0.0037, 0.3713, 1.234}) {
    // 10 periods: the record holds the first peak; afterwards every peak is lower, and so is
    // the free vibration after the end (its amplitude is at most the first peak).
    const int samples = static_cast<int>(std::ceil(10.0 * period / dt)) + 1;
    const GroundMotion step = synthetic_motion(std::vector<double>(samples, a0), dt);
    for (const double zeta : {0.0, 0.05, 0.2}) {
      SCOPED_TRACE("T = " + std::to_string(period) + " zeta = " + std::to_string(zeta));
      SpectrumOptions options;
      options.damping = zeta;
      const double w = omega_of(period);
      const double expected =
          a0 / (w * w) * (1.0 + std::exp(-zeta * kPi / std::sqrt(1.0 - zeta * zeta)));
      const double sd = response_spectrum(step, {period}, options)[0].sd;
      // The Hermite peak error (2 pi / 40)^4 / 384 = 1.6e-6 halves here (u'''' = w^4 times
      // half the peak); 2e-6 leaves room for the damped case's extra u''' term.
      EXPECT_NEAR(sd / expected, 1.0, 2e-6);
    }
  }
}

TEST(ResponseSpectrum, FreeVibrationAfterTheRecordCatchesALatePeak) {
  // A short triangular pulse (0.02 s) and an undamped 2 s oscillator: the peak comes about
  // T / 4 after the record ends, at the free vibration's amplitude sqrt(u^2 + (v / w)^2) of
  // the state at the end (found with the exact map, two steps).
  const GroundMotion pulse = synthetic_motion({0.0, 1.0, 0.0}, 0.01);
  const double period = 2.0, w = omega_of(period);
  const OscillatorStep s = oscillator_step(period, 0.0, 0.01);
  double u = 0.0, v = 0.0;
  apply(s, 0.0, 1.0, u, v);
  apply(s, 1.0, 0.0, u, v);
  const double amplitude = std::hypot(u, v / w);
  SpectrumOptions options;
  options.damping = 0.0;
  // 2e-6: the Hermite peak error (2 pi / 40)^4 / 384 = 1.6e-6 of a sinusoid.
  EXPECT_NEAR(response_spectrum(pulse, {period}, options)[0].sd / amplitude, 1.0, 2e-6);
  options.free_vibration_periods = 0.0;  // without it the peak is missed: |u| at 0.02 s only
  EXPECT_LT(response_spectrum(pulse, {period}, options)[0].sd, 0.1 * amplitude);
}

// --- PEER's published spectra -----------------------------------------------------------

struct PeerValue {
  double period = 0.0;
  double psa_g = 0.0;
  double rounding = 0.0;  // half a unit in the last printed digit, relative
};

std::vector<PeerValue> read_peer_csv(const std::string& path) {
  std::ifstream file(path);
  if (!file) throw std::runtime_error("cannot read " + path);
  std::vector<PeerValue> values;
  std::string line;
  std::getline(file, line);  // period_s,psa_g
  while (std::getline(file, line)) {
    if (line.empty()) continue;
    const std::size_t comma = line.find(',');
    const std::string psa_text = line.substr(comma + 1);
    PeerValue p;
    p.period = std::stod(line.substr(0, comma));
    p.psa_g = std::stod(psa_text);
    const std::size_t point = psa_text.find('.');
    const std::size_t end = psa_text.find_last_of("0123456789");
    const int decimals = point == std::string::npos ? 0 : static_cast<int>(end - point);
    p.rounding = 0.5 * std::pow(10.0, -decimals) / p.psa_g;
    values.push_back(p);
  }
  return values;
}

struct PeerRecord {
  const char* record;
  const char* reference;
};
const PeerRecord kPeerRecords[] = {
    {"elcentro_1940_ns_rsn6.AT2", "peer_psa5_elcentro_1940_ns_rsn6.csv"},
    {"kobe_jma_1995_ns_rsn1106.AT2", "peer_psa5_kobe_jma_1995_ns_rsn1106.csv"},
};

std::string data_path(const std::string& relative) {
  return std::string(RAILQUAKE_SOURCE_DIR) + "/tests/data/" + relative;
}

// PEER's procedure, identified by comparing with its published values: the exact map on
// sub-steps h = dt / ceil(10 dt / T) (at least 10 points per period) and the peak read at
// those nodes only. It reproduces both records' 111 values to their printed digits.
double peer_procedure_psa(const GroundMotion& m, double period, double zeta) {
  const int substeps = std::max(1, static_cast<int>(std::ceil(10.0 * m.dt / period)));
  const double w = omega_of(period);
  return w * w * node_peak(m, period, zeta, substeps);
}

TEST(ResponseSpectrumPeer, ExactMapWithPeersSamplingReproducesPublishedValues) {
  for (const PeerRecord& r : kPeerRecords) {
    SCOPED_TRACE(r.record);
    const GroundMotion motion = read_record(data_path(std::string("records/") + r.record));
    const std::vector<PeerValue> peer =
        read_peer_csv(data_path(std::string("reference/") + r.reference));
    ASSERT_EQ(peer.size(), 111u);
    std::vector<double> periods;
    for (const PeerValue& p : peer) periods.push_back(p.period);
    // The library's PEER mode, and the procedure rebuilt here from oscillator_step alone.
    const std::vector<SpectrumPoint> spectrum =
        response_spectrum(motion, periods, peer_spectrum_options(0.05));
    for (std::size_t i = 0; i < peer.size(); ++i) {
      const PeerValue& p = peer[i];
      // PEER prints 5-7 significant digits: the rounding of each value (up to 6e-6), plus
      // 1e-6 for the reader's and PEER's arithmetic. This is far inside the 0.1% asked for.
      EXPECT_NEAR(spectrum[i].psa / kStandardGravity / p.psa_g, 1.0, p.rounding + 1e-6)
          << "T = " << p.period;
      EXPECT_NEAR(peer_procedure_psa(motion, p.period, 0.05) / spectrum[i].psa, 1.0, 1e-12)
          << "T = " << p.period;
    }
  }
}

TEST(ResponseSpectrumPeer, ExactPeakIsAbovePeerByAtMostItsNodeSamplingError) {
  // PEER reads the same exact response at nodes at most T / 10 apart, so it can only miss the
  // peak, never exceed it: ours (the peak between nodes, to < 1e-5) >= PEER. Its shortfall
  // is bounded: at the peak t* u' = 0, the nearest node is within h / 2, so it is at most
  // max|u''| h^2 / 8 below, with |u''| <= (max|a_g| + w^2 SD) / (1 - zeta w h). This bound
  // is tight at long periods (Kobe, 8.5 s: bound 1.79e-3, actual 1.69e-3) and loose at
  // short ones. Measured, ours minus PEER reaches +2.3% (El Centro, 0.10 s) and +2.1% (Kobe,
  // 0.24 s), so the 0.1% agreement holds for PEER's procedure (test above), not for the
  // exact peak.
  for (const PeerRecord& r : kPeerRecords) {
    SCOPED_TRACE(r.record);
    const GroundMotion motion = read_record(data_path(std::string("records/") + r.record));
    const std::vector<PeerValue> peer =
        read_peer_csv(data_path(std::string("reference/") + r.reference));
    std::vector<double> periods;
    for (const PeerValue& p : peer) periods.push_back(p.period);
    const std::vector<SpectrumPoint> spectrum = response_spectrum(motion, periods);
    double pga = 0.0;
    for (const double a : motion.acceleration) pga = std::max(pga, std::abs(a));
    double largest_excess = 0.0;
    for (std::size_t i = 0; i < peer.size(); ++i) {
      const double w = omega_of(periods[i]), zeta = 0.05;
      const double h = motion.dt / std::max(1.0, std::ceil(10.0 * motion.dt / periods[i]));
      const double peer_sd = peer[i].psa_g * kStandardGravity / (w * w);
      const double node_bound =
          (pga + w * w * spectrum[i].sd) * h * h / (8.0 * (1.0 - zeta * w * h)) / peer_sd;
      const double excess = spectrum[i].psa / kStandardGravity / peer[i].psa_g - 1.0;
      // Below: PEER's rounding and our 1e-5 interpolation error. Above: the node bound too.
      EXPECT_GE(excess, -(peer[i].rounding + 1e-5)) << "T = " << periods[i];
      EXPECT_LE(excess, node_bound + peer[i].rounding + 1e-5) << "T = " << periods[i];
      largest_excess = std::max(largest_excess, excess);
    }
    // PEER's node sampling is visible: more than 1% at some short period on both records.
    EXPECT_GT(largest_excess, 0.01);
  }
}

TEST(ResponseSpectrumPeer, ReadingOnlyTheRecordsSamplesIsSeveralPercentLow) {
  // Without sub-steps (the oscillator read at the record's own samples) short periods lose
  // up to (w dt)^2 / 8 of the peak; on these records that is over 1% below both the exact
  // peak and PEER at some period (measured: 2.3% below both on each record): sub-stepping
  // matters.
  for (const PeerRecord& r : kPeerRecords) {
    SCOPED_TRACE(r.record);
    const GroundMotion motion = read_record(data_path(std::string("records/") + r.record));
    const std::vector<PeerValue> peer =
        read_peer_csv(data_path(std::string("reference/") + r.reference));
    std::vector<double> periods;
    for (const PeerValue& p : peer) periods.push_back(p.period);
    const std::vector<SpectrumPoint> spectrum = response_spectrum(motion, periods);
    double worst_vs_exact = 0.0, worst_vs_peer = 0.0;
    for (std::size_t i = 0; i < peer.size(); ++i) {
      const double w = omega_of(periods[i]);
      const double sample_only_psa = w * w * node_peak(motion, periods[i], 0.05, 1);
      worst_vs_exact = std::min(worst_vs_exact, sample_only_psa / spectrum[i].psa - 1.0);
      worst_vs_peer =
          std::min(worst_vs_peer, sample_only_psa / kStandardGravity / peer[i].psa_g - 1.0);
      // Never above the exact peak: the samples are a subset of the times (1e-5: ours).
      EXPECT_LE(sample_only_psa, spectrum[i].psa * (1.0 + 1e-5)) << "T = " << periods[i];
    }
    EXPECT_LT(worst_vs_exact, -0.01);
    EXPECT_LT(worst_vs_peer, -0.01);
  }
}

// --- periods, options and input checks --------------------------------------------------

TEST(LogSpacedPeriods, ExactEndsAndConstantRatio) {
  const std::vector<double> periods = log_spaced_periods(0.01, 20.0, 111);
  ASSERT_EQ(periods.size(), 111u);
  EXPECT_EQ(periods.front(), 0.01);
  EXPECT_EQ(periods.back(), 20.0);
  const double ratio = std::pow(20.0 / 0.01, 1.0 / 110.0);
  for (std::size_t i = 1; i < periods.size(); ++i)
    EXPECT_NEAR(periods[i] / periods[i - 1], ratio, 1e-13);  // a few roundings of exp / log
  EXPECT_EQ(log_spaced_periods(0.5, 2.0, 2), (std::vector<double>{0.5, 2.0}));
}

TEST(LogSpacedPeriods, RejectsBadArguments) {
  EXPECT_THROW(log_spaced_periods(0.1, 1.0, 1), std::invalid_argument);
  EXPECT_THROW(log_spaced_periods(0.0, 1.0, 10), std::invalid_argument);
  EXPECT_THROW(log_spaced_periods(-0.1, 1.0, 10), std::invalid_argument);
  EXPECT_THROW(log_spaced_periods(1.0, 1.0, 10), std::invalid_argument);
  EXPECT_THROW(log_spaced_periods(2.0, 1.0, 10), std::invalid_argument);
  EXPECT_THROW(log_spaced_periods(0.1, std::numeric_limits<double>::infinity(), 10),
               std::invalid_argument);
  EXPECT_THROW(log_spaced_periods(std::nan(""), 1.0, 10), std::invalid_argument);
}

TEST(SpectrumOptions, IsValidNamesTheOptionAndTheValue) {
  EXPECT_EQ(problem(SpectrumOptions{}), "");
  SpectrumOptions o;
  o.damping = 1.2;
  EXPECT_EQ(problem(o), "damping must be in [0, 1), got 1.2");
  o.damping = 1.0;
  EXPECT_EQ(problem(o), "damping must be in [0, 1), got 1");
  o.damping = -0.01;
  EXPECT_EQ(problem(o), "damping must be in [0, 1), got -0.01");
  o.damping = std::nan("");
  EXPECT_NE(problem(o).find("damping"), std::string::npos);
  o.damping = 0.0;
  EXPECT_EQ(problem(o), "");
  o.points_per_period = 7;
  EXPECT_EQ(problem(o), "points_per_period must be >= 8, got 7");
  o.points_per_period = 8;
  EXPECT_EQ(problem(o), "");
  o.free_vibration_periods = -1.0;
  EXPECT_EQ(problem(o), "free_vibration_periods must be finite and >= 0, got -1");
  o.free_vibration_periods = std::numeric_limits<double>::infinity();
  EXPECT_NE(problem(o).find("free_vibration_periods"), std::string::npos);
  o.free_vibration_periods = std::nan("");
  EXPECT_NE(problem(o).find("free_vibration_periods"), std::string::npos);
  o.free_vibration_periods = 0.0;
  EXPECT_EQ(problem(o), "");
}

// The message of the std::invalid_argument thrown by f, or "" if it threw none.
template <class F>
std::string invalid_argument_message(F f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(ResponseSpectrum, RejectsInvalidOptionsPeriodsAndMotions) {
  const GroundMotion motion = random_motion(20, 0.01, 1.0, 3);
  SpectrumOptions bad;
  bad.damping = 1.2;
  EXPECT_NE(invalid_argument_message([&] {
              response_spectrum(motion, {1.0}, bad);
            }).find("damping must be in [0, 1), got 1.2"),
            std::string::npos);
  bad = {};
  bad.points_per_period = 4;
  EXPECT_NE(invalid_argument_message([&] {
              response_spectrum(motion, {1.0}, bad);
            }).find("points_per_period"),
            std::string::npos);

  for (const double period : {0.0, -1.0, std::nan(""), std::numeric_limits<double>::infinity()})
    EXPECT_NE(invalid_argument_message([&] {
                response_spectrum(motion, {0.5, period});
              }).find("period[1]"),
              std::string::npos)
        << period;

  // A period so short that the sub-steps would take hours is refused, not attempted.
  EXPECT_NE(invalid_argument_message([&] {
              response_spectrum(motion, {1e-12});
            }).find("oscillator steps"),
            std::string::npos);

  GroundMotion no_step = motion;
  no_step.dt = 0.0;
  EXPECT_THROW(response_spectrum(no_step, {1.0}), std::invalid_argument);
  GroundMotion one_sample = motion;
  one_sample.acceleration.resize(1);
  EXPECT_THROW(response_spectrum(one_sample, {1.0}), std::invalid_argument);
  GroundMotion not_finite = motion;
  not_finite.acceleration[5] = std::nan("");
  EXPECT_THROW(response_spectrum(not_finite, {1.0}), std::invalid_argument);

  EXPECT_TRUE(response_spectrum(motion, {}).empty());
}

TEST(OscillatorStep, RejectsInvalidArguments) {
  EXPECT_THROW(oscillator_step(0.0, 0.05, 0.01), std::invalid_argument);
  EXPECT_THROW(oscillator_step(-1.0, 0.05, 0.01), std::invalid_argument);
  EXPECT_THROW(oscillator_step(1.0, 1.0, 0.01), std::invalid_argument);
  EXPECT_THROW(oscillator_step(1.0, -0.1, 0.01), std::invalid_argument);
  EXPECT_THROW(oscillator_step(1.0, 0.05, 0.0), std::invalid_argument);
  EXPECT_THROW(oscillator_step(1.0, 0.05, std::nan("")), std::invalid_argument);
  EXPECT_NO_THROW(oscillator_step(1.0, 0.999, 0.01));
}

}  // namespace
}  // namespace railquake
