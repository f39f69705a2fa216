// Ground-motion processing (motion_processing.h): baseline correction on real records and
// against exact linearity; the zero-phase Butterworth band-pass against the closed-form
// |H|^2 of the bilinear design; scaling; resampling; intensity measures against closed forms
// and, for a real record, an independent fine trapezoid.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "railquake/io/record_reader.h"
#include "railquake/seismic/ground_motion.h"
#include "railquake/seismic/motion_processing.h"
#include "options_support.h"

namespace railquake {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kEps = std::numeric_limits<double>::epsilon();

std::string record_path(const std::string& file) {
  return std::string(RAILQUAKE_SOURCE_DIR) + "/tests/data/records/" + file;
}

GroundMotion synthetic(double dt, std::size_t n, const std::function<double(double)>& a) {
  GroundMotion m;
  m.name = "synthetic";
  m.source = "test";
  m.format = "synthetic";
  m.dt = dt;
  for (std::size_t i = 0; i < n; ++i) m.acceleration.push_back(a(dt * static_cast<double>(i)));
  return m;
}

// Samples of A sin(2 pi f t) over [0, T].
GroundMotion sine(double f, double dt, double T, double A = 1.0) {
  return synthetic(dt, static_cast<std::size_t>(std::llround(T / dt)) + 1,
                   [=](double t) { return A * std::sin(2.0 * kPi * f * t); });
}

double peak(const std::vector<double>& x) {
  double p = 0.0;
  for (double v : x) p = std::max(p, std::abs(v));
  return p;
}

// Amplitude of the frequency-f component over [t0, t1] by least squares on sin and cos.
double amplitude(const GroundMotion& m, double f, double t0, double t1) {
  double ss = 0, cc = 0, sc = 0, ys = 0, yc = 0;
  const auto i0 = static_cast<std::size_t>(std::llround(t0 / m.dt));
  const auto i1 = static_cast<std::size_t>(std::llround(t1 / m.dt));
  for (std::size_t i = i0; i <= i1; ++i) {
    const double w = 2.0 * kPi * f * m.time(i), s = std::sin(w), c = std::cos(w);
    const double y = m.acceleration[i];
    ss += s * s, cc += c * c, sc += s * c, ys += y * s, yc += y * c;
  }
  const double det = ss * cc - sc * sc;
  return std::hypot((ys * cc - yc * sc) / det, (yc * ss - ys * sc) / det);
}

// Runs f, expects std::invalid_argument whose message contains `needle`.
void expect_invalid(const std::function<void()>& f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no exception; expected one naming '" << needle << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos)
        << "message '" << e.what() << "' does not name '" << needle << "'";
  }
}

// ---------------------------------------------------------------------------------------
// Baseline correction
// ---------------------------------------------------------------------------------------

TEST(BaselineCorrect, EndVelocityAndDisplacementOfRealRecordsNearZero) {
  // Measured (degree 6, mean removed) |u(T)|/PGD and |v(T)|/PGV after correction:
  //   elcentro_1940_ns_rsn6.AT2      1.0e-7, 1.1e-9
  //   knet_AOM0081801241951.NS       1.2e-6, 7.6e-9
  //   kiknet_AICH040010061330.NS2    4.2e-8, 1.0e-9
  // What is left is the header's O(dt^2 p'''') quadrature of p'' between samples (degree 3,
  // where p'' is linear and integrated exactly, leaves only round-off, 1e-14). Bounds 1e-5
  // and 1e-7: about 10x above the worst measured, far below the raw drift (the K-NET
  // records end at |u(T)| ~ PGD before correction, checked below).
  for (const char* file : {"elcentro_1940_ns_rsn6.AT2", "knet_AOM0081801241951.NS",
                           "kiknet_AICH040010061330.NS2"}) {
    SCOPED_TRACE(file);
    const GroundMotion raw = read_record(record_path(file));
    const GroundMotion corrected = baseline_correct(raw);
    const MotionIntegrals in = integrate(corrected);
    const IntensityMeasures im = intensity_measures(corrected);
    EXPECT_LT(std::abs(in.displacement.back()), 1e-5 * im.pgd);
    EXPECT_LT(std::abs(in.velocity.back()), 1e-7 * im.pgv);
    EXPECT_EQ(corrected.size(), raw.size());
    EXPECT_EQ(corrected.dt, raw.dt);
    ASSERT_EQ(corrected.processing.size(), raw.processing.size() + 1);
    EXPECT_EQ(corrected.processing.back(),
              "baseline: mean removed, polynomial degree 6 on displacement, end velocity and "
              "displacement constrained to 0");
  }
}

TEST(BaselineCorrect, KnetRawDriftIsLargeAndRemoved) {
  // The test above means something only if the raw record drifts: measured raw
  // |u(T)|/PGD = 0.997 for AOM008 (0.0586 m at the end). 0.5 leaves wide margin.
  const GroundMotion raw = read_record(record_path("knet_AOM0081801241951.NS"));
  const MotionIntegrals in = integrate(raw);
  EXPECT_GT(std::abs(in.displacement.back()), 0.5 * intensity_measures(raw).pgd);
  // The correction changes the acceleration little: measured PGA change -0.003 % (a drift of
  // 0.06 m over 138 s needs only ~1e-5 m/s^2 of p''). Bound 1 % of PGA.
  const GroundMotion corrected = baseline_correct(raw);
  EXPECT_NEAR(peak(corrected.acceleration), peak(raw.acceleration), 0.01 * peak(raw.acceleration));
}

TEST(BaselineCorrect, AlreadyCorrectedRecordBarelyChanges) {
  // elcentro_1940_ns_rsn6 is PEER-processed (raw u(T) = -4.9e-5 m against PGD 0.087 m):
  // the correction should move PGV and PGD little. Measured: PGV -0.026 %, PGD -0.38 %.
  // Bound 2 %.
  const GroundMotion raw = read_record(record_path("elcentro_1940_ns_rsn6.AT2"));
  const IntensityMeasures before = intensity_measures(raw);
  const IntensityMeasures after = intensity_measures(baseline_correct(raw));
  EXPECT_NEAR(after.pgv, before.pgv, 0.02 * before.pgv);
  EXPECT_NEAR(after.pgd, before.pgd, 0.02 * before.pgd);
}

// A drift-free-ish test signal: a noisy burst, not a polynomial, of amplitude ~1 m/s^2.
GroundMotion noisy_burst(double dt = 0.01, std::size_t n = 3001) {
  std::mt19937 gen(7);
  std::normal_distribution<double> noise(0.0, 0.3);
  return synthetic(dt, n, [&](double t) {
    return std::exp(-0.5 * std::pow((t - 12.0) / 3.0, 2)) * std::sin(2.0 * kPi * 1.3 * t) +
           noise(gen);
  });
}

TEST(BaselineCorrect, ConstantAccelerationOffsetRemovedExactly) {
  // A constant offset c is a quadratic drift c t^2 / 2 in displacement, which integrate()
  // reproduces exactly at the samples; p = (c T^2 / 2) tau^2 fits it with zero residual and
  // meets both end conditions, so the correction is linear in a and removes c exactly:
  // correct(g + c) = correct(g) + correct(c) = correct(g). Without the mean removal, so the
  // polynomial alone does it. Round-off: measured max difference 7.8e-16, 1.3e-14 and
  // 7.3e-13 m/s^2 for degrees 3, 6, 10 (peak 1.57 m/s^2; it grows with the conditioning of
  // the monomial basis, cond(R) ~ 1e6 at degree 10); bound 1e-11 of the peak.
  const GroundMotion g = noisy_burst();
  const double c = 0.0731;
  GroundMotion shifted = g;
  for (double& a : shifted.acceleration) a += c;
  for (int degree : {3, 6, 10}) {
    SCOPED_TRACE(degree);
    BaselineOptions o;
    o.degree = degree;
    o.remove_mean = false;
    const GroundMotion a = baseline_correct(g, o), b = baseline_correct(shifted, o);
    double diff = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i)
      diff = std::max(diff, std::abs(a.acceleration[i] - b.acceleration[i]));
    EXPECT_LT(diff, 1e-11 * peak(g.acceleration));
    EXPECT_EQ(b.processing.back(),
              "baseline: polynomial degree " + std::to_string(degree) +
                  " on displacement, end velocity and displacement constrained to 0");
  }
  // The offset alone is corrected to zero (same argument; measured 5e-15 m/s^2 at degree 6,
  // 7e-14 of c; bound 1e-11 of c).
  GroundMotion constant = synthetic(0.01, 1001, [&](double) { return c; });
  BaselineOptions o;
  o.remove_mean = false;
  EXPECT_LT(peak(baseline_correct(constant, o).acceleration), 1e-11 * c);
}

TEST(BaselineCorrect, MeanRemoval) {
  // The mean is subtracted first; since the polynomial itself contains the constant
  // acceleration 2 c_2 / T^2, it changes the result only by round-off (measured 8e-16 m/s^2
  // at the default degree 6; bound 1e-12 of the peak), and the line says whether it was done.
  const GroundMotion g = noisy_burst();
  BaselineOptions with, without;
  without.remove_mean = false;
  const GroundMotion a = baseline_correct(g, with), b = baseline_correct(g, without);
  for (std::size_t i = 0; i < a.size(); ++i)
    ASSERT_NEAR(a.acceleration[i], b.acceleration[i], 1e-12 * peak(g.acceleration)) << i;
  EXPECT_NE(a.processing.back().find("mean removed"), std::string::npos);
  EXPECT_EQ(b.processing.back().find("mean removed"), std::string::npos);
  // And the input is unchanged.
  EXPECT_EQ(g.acceleration, noisy_burst().acceleration);
  EXPECT_TRUE(g.processing.empty());
}

TEST(BaselineCorrect, InvalidOptionsAndMotion) {
  BaselineOptions o;
  EXPECT_EQ(problem(o), "");
  for (int bad : {2, 11, -1}) {
    o.degree = bad;
    EXPECT_NE(problem(o).find("degree"), std::string::npos);
    expect_invalid([&] { baseline_correct(noisy_burst(), o); }, "degree");
  }
  GroundMotion one = synthetic(0.01, 1, [](double) { return 1.0; });
  EXPECT_THROW(baseline_correct(one), std::invalid_argument);  // GroundMotion::check
}

// ---------------------------------------------------------------------------------------
// Band-pass filter
// ---------------------------------------------------------------------------------------

TEST(BandPass, PassbandSinusoidUnchanged) {
  // 2 Hz inside 0.1-25 Hz, order 4, dt 0.005 s: |H|^2 = 1 - 1.1e-9 (the low-pass edge,
  // (tan(pi 2 dt) / tan(pi 25 dt))^8). Measured over 60-140 s of 200 s, away from the
  // start/end transients (they decay within ~20 s for the 0.1 Hz poles): -1.1e-9.
  BandPassOptions o;
  o.low_hz = 0.1;
  o.high_hz = 25.0;
  const GroundMotion out = band_pass(sine(2.0, 0.005, 200.0), o);
  EXPECT_NEAR(amplitude(out, 2.0, 60.0, 140.0), 1.0, 1e-3);  // the brief's bound
  EXPECT_NEAR(amplitude(out, 2.0, 60.0, 140.0), 1.0, 1e-8);  // and the design's
}

TEST(BandPass, CornerAmplitudeIsOneHalfForEveryOrder) {
  // Pre-warping puts |H|^2 = 1/2 exactly at the corner; forward-backward squares |H|, so
  // the amplitude is 1/2. Measured deviations <= 1e-14 for orders 1..8, odd orders (the
  // first-order section) included; bound 1e-9 (round-off in the 20000-sample cascade and
  // the fit, with margin).
  for (int order : {1, 2, 3, 4, 5, 8}) {
    SCOPED_TRACE(order);
    BandPassOptions lp;
    lp.high_hz = 5.0;
    lp.order = order;
    EXPECT_NEAR(amplitude(band_pass(sine(5.0, 0.005, 100.0), lp), 5.0, 30.0, 70.0), 0.5, 1e-9);
    BandPassOptions hp;
    hp.low_hz = 1.0;
    hp.order = order;
    EXPECT_NEAR(amplitude(band_pass(sine(1.0, 0.005, 200.0), hp), 1.0, 60.0, 140.0), 0.5, 1e-9);
  }
}

TEST(BandPass, StopbandFollowsButterworthClosedForm) {
  // Forward-backward amplitude = |H|^2. The bilinear design's exact response is
  //   1 / (1 + (tan(pi f dt) / tan(pi fc dt))^(2n))    (low-pass; high-pass with the ratio
  // inverted); measured relative deviation <= 1e-11 (at 10 Hz the output is 2.4e-6, so the
  // round-off is relatively larger): bound 1e-9. The analogue prototype's
  // 1 / (1 + (f / fc)^(2n)) differs by the frequency warping, which grows with f dt:
  // measured -0.78 % at 4 Hz (fc 2 Hz, dt 0.005 s), -0.05 % and -0.06 % at 0.5 and 0.25 Hz
  // (high-pass, fc 1 Hz); bounds 1 % and 0.1 %.
  const double dt = 0.005;
  auto warped = [&](double f) { return std::tan(kPi * f * dt); };
  BandPassOptions lp;
  lp.high_hz = 2.0;
  lp.order = 4;
  for (double f : {4.0, 6.0, 10.0}) {
    SCOPED_TRACE(f);
    const double a = amplitude(band_pass(sine(f, dt, 100.0), lp), f, 30.0, 70.0);
    const double exact = 1.0 / (1.0 + std::pow(warped(f) / warped(2.0), 8));
    EXPECT_NEAR(a / exact, 1.0, 1e-9);
  }
  EXPECT_NEAR(amplitude(band_pass(sine(4.0, dt, 100.0), lp), 4.0, 30.0, 70.0) /
                  (1.0 / (1.0 + std::pow(4.0 / 2.0, 8))),
              1.0, 1e-2);

  BandPassOptions hp;
  hp.low_hz = 1.0;
  hp.order = 4;
  for (double f : {0.5, 0.25}) {
    SCOPED_TRACE(f);
    const double a = amplitude(band_pass(sine(f, dt, 400.0), hp), f, 120.0, 280.0);
    const double exact = 1.0 / (1.0 + std::pow(warped(1.0) / warped(f), 8));
    EXPECT_NEAR(a / exact, 1.0, 1e-9);
    EXPECT_NEAR(a / (1.0 / (1.0 + std::pow(1.0 / f, 8))), 1.0, 1e-3);
  }
}

TEST(BandPass, ZeroPhaseKeepsSymmetricPulsePeak) {
  // A Ricker-like symmetric pulse at t = 10.00 s (sample 1000): a causal filter would delay
  // its peak by ~1/(4 fc) or more; forward-backward keeps it at the same sample, and the
  // output stays symmetric about it. Symmetry measured to <= 5e-14 of the peak (the pulse
  // is 0 to round-off near the ends, where forward-backward and backward-forward would
  // differ); bound 1e-10.
  const double t0 = 10.0, dt = 0.01;
  const GroundMotion pulse = synthetic(dt, 2001, [&](double t) {
    const double x = kPi * 1.5 * (t - t0);
    return (1.0 - 2.0 * x * x) * std::exp(-x * x);
  });
  for (const auto& [low, high] : {std::pair{0.5, 3.0}, std::pair{0.0, 1.0}, std::pair{2.0, 0.0}}) {
    SCOPED_TRACE(low);
    BandPassOptions o;
    o.low_hz = low;
    o.high_hz = high;
    const GroundMotion out = band_pass(pulse, o);
    const auto& a = out.acceleration;
    const auto imax = static_cast<std::size_t>(
        std::max_element(a.begin(), a.end(), [](double x, double y) { return std::abs(x) < std::abs(y); }) -
        a.begin());
    EXPECT_EQ(imax, 1000u);
    for (std::size_t k = 1; k < 1000; ++k)
      ASSERT_NEAR(a[1000 - k], a[1000 + k], 1e-10 * std::abs(a[1000])) << k;
  }
}

TEST(BandPass, ProcessingLineAndArgumentUnchanged) {
  const GroundMotion in = sine(1.0, 0.01, 20.0);
  BandPassOptions o;
  o.low_hz = 0.1;
  o.high_hz = 20.0;
  const GroundMotion out = band_pass(in, o);
  EXPECT_EQ(in.acceleration, sine(1.0, 0.01, 20.0).acceleration);
  ASSERT_EQ(out.processing.size(), 1u);
  // Default padding 1.5 n / low_hz = 60 s.
  EXPECT_EQ(out.processing[0],
            "band-pass: zero-phase Butterworth order 4 per edge (forward-backward), high-pass 0.1 "
            "Hz, low-pass 20 Hz, zero padding 60 s at each end");
  o.padding = 5.0;
  EXPECT_NE(band_pass(in, o).processing[0].find("zero padding 5 s"), std::string::npos);
}

TEST(BandPass, InvalidOptions) {
  const GroundMotion m = sine(1.0, 0.01, 10.0);  // Nyquist 50 Hz
  auto bad = [&](BandPassOptions o, const std::string& needle) {
    if (problem(o).empty()) {
      expect_invalid([&] { band_pass(m, o); }, needle);  // needs the record (Nyquist)
    } else {
      EXPECT_NE(problem(o).find(needle), std::string::npos) << problem(o);
      expect_invalid([&] { band_pass(m, o); }, needle);
    }
  };
  BandPassOptions o;
  bad(o, "at least one corner");
  o.high_hz = 50.0;
  bad(o, "high_hz");  // at Nyquist
  o.high_hz = 60.0;
  bad(o, "Nyquist");
  o = {};
  o.low_hz = 50.0;
  bad(o, "low_hz");
  o = {};
  o.low_hz = 2.0;
  o.high_hz = 1.0;
  bad(o, "low_hz");
  o.low_hz = -1.0;
  o.high_hz = 5.0;
  bad(o, "low_hz");
  o.low_hz = std::nan("");
  bad(o, "low_hz");
  o = {};
  o.high_hz = 5.0;
  o.order = 0;
  bad(o, "order");
  o.order = 9;
  bad(o, "order");
  o.order = 4;
  o.padding = std::numeric_limits<double>::infinity();
  bad(o, "padding");
  o.padding = -1.0;
  EXPECT_EQ(problem(o), "");
}

// ---------------------------------------------------------------------------------------
// Scaling and resampling
// ---------------------------------------------------------------------------------------

TEST(Scaling, ScaleToPgaHitsTargetToRoundOff) {
  const GroundMotion g = noisy_burst();
  for (double target : {0.1, 3.0, 9.80665}) {
    const GroundMotion s = scale_to_pga(g, target);
    // factor = target / peak and peak * factor: two roundings, <= 2 eps relative.
    EXPECT_NEAR(peak(s.acceleration), target, 2.0 * kEps * target);
    // The shape is kept: each sample times the same factor (one rounding each).
    const double factor = target / peak(g.acceleration);
    for (std::size_t i = 0; i < g.size(); ++i)
      ASSERT_EQ(s.acceleration[i], g.acceleration[i] * factor);
    EXPECT_NE(s.processing.back().find("to PGA"), std::string::npos);
  }
  expect_invalid([&] { scale_to_pga(g, 0.0); }, "pga");
  expect_invalid([&] { scale_to_pga(g, -1.0); }, "pga");
  expect_invalid([&] { scale_to_pga(g, std::nan("")); }, "pga");
  expect_invalid([&] { scale_to_pga(synthetic(0.01, 10, [](double) { return 0.0; }), 1.0); },
                 "zero");
}

TEST(Scaling, ScaleMultiplies) {
  const GroundMotion g = noisy_burst();
  const GroundMotion s = scale(g, -2.5);
  for (std::size_t i = 0; i < g.size(); ++i) ASSERT_EQ(s.acceleration[i], -2.5 * g.acceleration[i]);
  EXPECT_EQ(s.processing.back(), "scaled by -2.5");
  expect_invalid([&] { scale(g, std::numeric_limits<double>::infinity()); }, "factor");
}

TEST(Resample, OriginalSamplesUnchangedAndMidpointsAverage) {
  const GroundMotion g = noisy_burst(0.01, 501);
  for (int k : {2, 4, 5, 10}) {
    SCOPED_TRACE(k);
    const GroundMotion r = resample(g, g.dt / k);
    ASSERT_EQ(r.size(), (g.size() - 1) * static_cast<std::size_t>(k) + 1);
    EXPECT_EQ(r.dt, g.dt / k);
    // The old sample times are snapped, so their values are copied bit for bit.
    for (std::size_t i = 0; i < g.size(); ++i)
      ASSERT_EQ(r.acceleration[i * k], g.acceleration[i]) << i;
    if (k % 2 == 0) {
      // a_i + (a_{i+1} - a_i) / 2 against (a_i + a_{i+1}) / 2: a few roundings of values
      // <= peak, so 4 eps of the peak.
      for (std::size_t i = 0; i + 1 < g.size(); ++i)
        ASSERT_NEAR(r.acceleration[i * k + k / 2], 0.5 * (g.acceleration[i] + g.acceleration[i + 1]),
                    4.0 * kEps * peak(g.acceleration))
            << i;
    }
  }
  EXPECT_EQ(resample(g, g.dt).acceleration, g.acceleration);
}

TEST(Resample, SampleCountAndErrors) {
  const GroundMotion g = noisy_burst(0.01, 101);  // duration 1 s
  // floor(1 / 0.003 + 1e-9) + 1 = 334, the last at 0.999 s <= 1 s.
  const GroundMotion r = resample(g, 0.003);
  EXPECT_EQ(r.size(), 334u);
  EXPECT_LE(r.duration(), g.duration());
  // Values between samples are the linear interpolant (round-off bound as above).
  const double t = 0.003 * 7;  // between samples 2 and 3
  const double x = t / 0.01 - 2.0;
  EXPECT_NEAR(r.acceleration[7], g.acceleration[2] + x * (g.acceleration[3] - g.acceleration[2]),
              4.0 * kEps * peak(g.acceleration));
  EXPECT_NE(r.processing.back().find("resampled"), std::string::npos);
  expect_invalid([&] { resample(g, 0.02); }, "dt_new");
  expect_invalid([&] { resample(g, 0.0); }, "dt_new");
  expect_invalid([&] { resample(g, -0.001); }, "dt_new");
  expect_invalid([&] { resample(g, std::nan("")); }, "dt_new");
}

TEST(Resample, KeepsTheIntensityMeasures) {
  // The same piecewise-linear function, so PGA (every old sample kept, none larger between),
  // Arias (the same integral) and t05/t95 agree to round-off: measured relative <= 3e-15;
  // bound 1e-10. (PGV/PGD do not: max |v| over the finer samples finds peaks between the
  // old ones, +0.4 % here.)
  const GroundMotion g = noisy_burst();
  const IntensityMeasures a = intensity_measures(g), b = intensity_measures(resample(g, g.dt / 4));
  EXPECT_EQ(a.pga, b.pga);
  EXPECT_NEAR(b.arias, a.arias, 1e-10 * a.arias);
  EXPECT_NEAR(b.t05, a.t05, 1e-10 * g.duration());
  EXPECT_NEAR(b.t95, a.t95, 1e-10 * g.duration());
}

// ---------------------------------------------------------------------------------------
// Intensity measures
// ---------------------------------------------------------------------------------------

TEST(IntensityMeasures, AriasOfSineClosedForm) {
  // A sin(w t) over an integer number of cycles. Continuous: pi / (2 g) A^2 T / 2. The
  // piecewise-linear samples (theta = w dt): sum a_i^2 = A^2 N / 2, sum a_i a_{i+1} =
  // A^2 N cos(theta) / 2 over N = T / dt intervals, so the exact value of the model is
  // pi / (2 g) A^2 T / 2 (2 + cos theta) / 3, i.e. 1 - theta^2 / 6 of the continuous one.
  const double A = 2.5, f = 1.0, dt = 0.001, T = 10.0, theta = 2.0 * kPi * f * dt;
  const IntensityMeasures im = intensity_measures(sine(f, dt, T, A));
  const double continuous = kPi / (2.0 * kStandardGravity) * A * A * T / 2.0;
  // Round-off of a 10000-term sum (measured 1.7e-14): bound 1e-12 relative.
  EXPECT_NEAR(im.arias, continuous * (2.0 + std::cos(theta)) / 3.0, 1e-12 * continuous);
  // theta^2 / 6 = 6.58e-6 (measured): the interpolation error; bound 1e-5.
  EXPECT_NEAR(im.arias, continuous, 1e-5 * continuous);
  // The significant duration of a steady sine: 5 % and 95 % fall within a quarter period
  // of 0.05 T and 0.95 T (the cumulative is t/2 - sin(2wt)/(4w), wobbling by 1/(4w)).
  EXPECT_NEAR(im.t05, 0.05 * T, 0.25 / f);
  EXPECT_NEAR(im.t95, 0.95 * T, 0.25 / f);
}

TEST(IntensityMeasures, SignificantDurationOfConstantAmplitude) {
  // a = A: the cumulative is linear, t05 = 0.05 T and t95 = 0.95 T exactly; round-off in a
  // 1000-term sum (measured 7e-15 s): bound 1e-12 T.
  const double T = 10.0;
  const IntensityMeasures im = intensity_measures(synthetic(0.01, 1001, [](double) { return -0.7; }));
  EXPECT_NEAR(im.t05, 0.05 * T, 1e-12 * T);
  EXPECT_NEAR(im.t95, 0.95 * T, 1e-12 * T);
  EXPECT_NEAR(im.d5_95(), 0.9 * T, 2e-12 * T);
  EXPECT_NEAR(im.arias, kPi / (2.0 * kStandardGravity) * 0.49 * T, 1e-12 * im.arias);
}

TEST(IntensityMeasures, SignificantDurationInvertsTheCubicExactly) {
  // a = k t is linear, so the piecewise-linear model is exact even on 5 intervals; the
  // cumulative k^2 t^3 / 3 gives t_p = T p^(1/3). Linear interpolation of the cumulative
  // between samples would be off by 0.018 s at 5 % here; the cubic inversion: round-off
  // (measured 0; bound 1e-12 T).
  const double T = 1.0;
  const IntensityMeasures im = intensity_measures(synthetic(0.2, 6, [](double t) { return 3.0 * t; }));
  EXPECT_NEAR(im.t05, T * std::cbrt(0.05), 1e-12 * T);
  EXPECT_NEAR(im.t95, T * std::cbrt(0.95), 1e-12 * T);
}

TEST(IntensityMeasures, PeaksOfCosineBurst) {
  // u = U (1 - cos w t) from rest: v = U w sin w t, a = U w^2 cos w t over 3 cycles.
  // PGV = U w, PGD = 2 U, PGA = U w^2 at t = 0 (first maximum). The integration of the
  // sampled (piecewise-linear) acceleration errs by O(theta^2) relative (theta = w dt =
  // 0.0126; trapezoid on the cosine: theta^2 / 12 = 1.316e-5); measured -1.316e-5 for both;
  // bound 5e-5.
  const double U = 0.04, f = 2.0, w = 2.0 * kPi * f, dt = 0.001;
  const GroundMotion m = synthetic(dt, 1501, [&](double t) { return U * w * w * std::cos(w * t); });
  const IntensityMeasures im = intensity_measures(m);
  EXPECT_DOUBLE_EQ(im.pga, U * w * w);
  EXPECT_EQ(im.pga_time, 0.0);
  EXPECT_NEAR(im.pgv, U * w, 5e-5 * U * w);
  EXPECT_NEAR(im.pgd, 2.0 * U, 5e-5 * 2.0 * U);
}

TEST(IntensityMeasures, PgaTimeAndZeroRecord) {
  GroundMotion m = synthetic(0.02, 100, [](double) { return 0.0; });
  m.acceleration[37] = -4.0;
  m.acceleration[60] = 3.0;
  const IntensityMeasures im = intensity_measures(m);
  EXPECT_EQ(im.pga, 4.0);
  EXPECT_DOUBLE_EQ(im.pga_time, 37 * 0.02);
  // No energy at all: every measure 0 (t05/t95 are undefined and left at 0).
  const IntensityMeasures zero = intensity_measures(synthetic(0.01, 10, [](double) { return 0.0; }));
  EXPECT_EQ(zero.pga, 0.0);
  EXPECT_EQ(zero.arias, 0.0);
  EXPECT_EQ(zero.t05, 0.0);
  EXPECT_EQ(zero.t95, 0.0);
}

TEST(IntensityMeasures, AriasOfRealRecordByIndependentTrapezoid) {
  // Independent check: resample to h = dt / 10 and apply the plain trapezoid to a^2. On
  // each original interval a^2 is a quadratic with second derivative 2 s^2 (s = slope), so
  // the trapezoid exceeds the exact integral by exactly h^2 / 6 * sum (Delta a)^2 / dt
  // (composite trapezoid error (b - a) h^2 f'' / 12). Subtracting it leaves round-off:
  // bound 1e-10 relative (measured 1.3e-15). Without the subtraction the two differ by that
  // bias, measured 9.0e-5 relative for this record (bound 3e-4).
  const GroundMotion m = read_record(record_path("elcentro_1940_ns_rsn6.AT2"));
  const int k = 10;
  const GroundMotion fine = resample(m, m.dt / k);
  const double h = fine.dt;
  double trap = 0.0;
  for (std::size_t i = 0; i + 1 < fine.size(); ++i)
    trap += 0.5 * h * (fine.acceleration[i] * fine.acceleration[i] +
                       fine.acceleration[i + 1] * fine.acceleration[i + 1]);
  double bias = 0.0;
  for (std::size_t i = 0; i + 1 < m.size(); ++i)
    bias += std::pow(m.acceleration[i + 1] - m.acceleration[i], 2) / m.dt;
  bias *= h * h / 6.0;
  const double c = kPi / (2.0 * kStandardGravity);
  const IntensityMeasures im = intensity_measures(m);
  EXPECT_NEAR(im.arias, c * (trap - bias), 1e-10 * im.arias);
  EXPECT_NEAR(im.arias, c * trap, 3e-4 * im.arias);
  EXPECT_GT(im.t95, im.t05);
}

}  // namespace
}  // namespace railquake
