// Spectrum-compatible synthesis on a small problem (fast): the target table's interpolation
// and the envelope against their closed forms, the match within the band, determinism bit
// for bit, the baseline, and the synthesis target file's schema errors.
#include <gtest/gtest.h>

#include <cmath>

#include "railquake/io/synthesis_file.h"
#include "railquake/seismic/motion_processing.h"
#include "railquake/seismic/synthesis.h"
#include "options_support.h"

namespace railquake {
namespace {

TargetSpectrum small_target() {
  TargetSpectrum t;
  t.name = "test";
  t.periods = {0.05, 0.3, 0.6, 3.0};
  t.sa = {3.0, 8.0, 8.0, 1.6};  // m/s^2: ramp, plateau, 1/T
  return t;
}

// 20 s at 0.02 s, strong part 4-10 s; a narrower band and fewer control periods than the L2
// defaults keep this a unit test (the L2 targets are matched in tests/slow).
SynthesisOptions small_options(std::uint64_t seed) {
  SynthesisOptions o;
  o.duration = 20.48;
  o.dt = 0.02;
  o.envelope = {2.0, 4.0, 10.0, 0.3};
  o.seed = seed;
  o.band_min = 0.1;
  o.band_max = 2.0;
  o.control_min = 0.05;
  o.control_max = 4.0;
  o.control_points = 80;
  return o;
}

TEST(TargetSpectrum, LogLogInterpolationIsThePowerLawBetweenPoints) {
  const TargetSpectrum t = small_target();
  EXPECT_DOUBLE_EQ(t.value(0.01), 3.0);  // held below the first period
  EXPECT_NEAR(t.value(0.45), 8.0, 1e-14);
  // 1/T between 0.6 and 3 s: Sa(1.2) = 8 * 0.6 / 1.2.
  EXPECT_NEAR(t.value(1.2), 4.0, 1e-13);
  // Beyond the last point the 1/T law continues.
  EXPECT_NEAR(t.value(6.0), 0.8, 1e-13);
  // Ramp: Sa = 3 (T / 0.05)^(ln(8/3) / ln 6).
  EXPECT_NEAR(t.value(0.1), 3.0 * std::pow(2.0, std::log(8.0 / 3.0) / std::log(6.0)), 1e-13);
  TargetSpectrum bad = t;
  bad.periods = {0.1, 0.1, 0.6, 3.0};
  EXPECT_NE(problem(bad).find("strictly increasing"), std::string::npos);
  bad = t;
  bad.sa.pop_back();
  EXPECT_NE(problem(bad).find("equal count"), std::string::npos);
}

TEST(Envelope, JenningsShape) {
  const Envelope e{2.0, 4.0, 10.0, 0.3};
  EXPECT_EQ(e.value(1.0), 0.0);
  EXPECT_DOUBLE_EQ(e.value(3.0), 0.25);  // ((3 - 2) / 2)^2
  EXPECT_EQ(e.value(7.0), 1.0);
  EXPECT_DOUBLE_EQ(e.value(12.0), std::exp(-0.6));
  EXPECT_NE(problem(Envelope{3.0, 2.0, 4.0, 0.1}).find("t0 < tb <= tc"), std::string::npos);
  EXPECT_NE(problem(Envelope{0.0, 2.0, 4.0, 0.0}).find("decay"), std::string::npos);
}

TEST(Synthesis, MatchesTheTargetInTheBandAndIsBaselineCorrected) {
  const TargetSpectrum t = small_target();
  const SynthesisOptions o = small_options(7);
  const SynthesisResult r = synthesise(t, o);
  EXPECT_TRUE(r.converged) << r.max_deviation << " at " << r.worst_period;
  EXPECT_LE(r.max_deviation, o.tolerance);
  // Independently of the result's own numbers: the spectrum at other periods in the band.
  // Between control periods (ratio 1.06 here) the spectrum of a 6 s strong motion is rough:
  // 1.5 x the tolerance bounds what it can do there (measured: see the L2 tests).
  const std::vector<double> check = log_spaced_periods(0.1, 2.0, 37);
  const std::vector<SpectrumPoint> s = response_spectrum(r.motion, check, {});
  for (std::size_t i = 0; i < check.size(); ++i)
    EXPECT_NEAR(s[i].psa / t.value(check[i]), 1.0, 1.5 * o.tolerance) << "T = " << check[i];
  // Baseline-corrected inside the loop: velocity and displacement end at ~0 (bound: the
  // O(dt^2) integration of the polynomial's p'' between samples, measured ~1e-9 of the peaks).
  const MotionIntegrals in = integrate(r.motion);
  const IntensityMeasures im = intensity_measures(r.motion);
  EXPECT_LT(std::abs(in.velocity.back()), 1e-5 * im.pgv);
  EXPECT_LT(std::abs(in.displacement.back()), 1e-5 * im.pgd);
  // Nothing before the envelope starts but the baseline's polynomial (tiny).
  for (std::size_t i = 0; r.motion.time(i) < o.envelope.t0; ++i)
    EXPECT_LT(std::abs(r.motion.acceleration[i]), 0.02 * im.pga) << i;
  EXPECT_EQ(r.motion.format, "synthetic");
  EXPECT_EQ(r.motion.size(), 1024u);
  EXPECT_NE(r.motion.processing.front().find("seed 7"), std::string::npos);
}

TEST(Synthesis, SameSeedSameWaveBitForBitOtherSeedOtherWave) {
  const TargetSpectrum t = small_target();
  SynthesisOptions o = small_options(3);
  o.max_iterations = 6;  // determinism does not need convergence
  const SynthesisResult a = synthesise(t, o), b = synthesise(t, o);
  ASSERT_EQ(a.motion.acceleration.size(), b.motion.acceleration.size());
  for (std::size_t i = 0; i < a.motion.size(); ++i)
    ASSERT_EQ(a.motion.acceleration[i], b.motion.acceleration[i]) << i;  // exact, not near
  o.seed = 4;
  const SynthesisResult c = synthesise(t, o);
  double diff = 0.0;
  for (std::size_t i = 0; i < a.motion.size(); ++i)
    diff = std::max(diff, std::abs(a.motion.acceleration[i] - c.motion.acceleration[i]));
  EXPECT_GT(diff, 0.1);  // m/s^2: another realisation, not a perturbation
}

TEST(Synthesis, InvalidOptionsAreRefused) {
  SynthesisOptions o = small_options(1);
  EXPECT_EQ(problem(o), "");
  o.band_max = 5.0;  // outside the control range
  EXPECT_NE(problem(o).find("must cover the band"), std::string::npos);
  o = small_options(1);
  o.control_min = 0.03;  // below the Nyquist period 0.04 s
  EXPECT_NE(problem(o).find("control_min"), std::string::npos);
  EXPECT_THROW(synthesise(small_target(), o), std::invalid_argument);
}

// ---- the target file -------------------------------------------------------------------

const char* kGood = R"(name: t
target: {unit: gal, periods: [0.05, 0.3, 3.0], sa: [300, 800, 160]}
record: {duration: 20.48, dt: 0.02}
envelope: {t0: 2, tb: 4, tc: 10, decay: 0.3}
matching: {band: [0.1, 2.0], control_range: [0.05, 4.0], control_points: 80}
)";

TEST(SynthesisFile, ReadsTheShippedTargets) {
  for (const char* name : {"l2_spectrum_I_g2.yaml", "l2_spectrum_II_g2.yaml"}) {
    SCOPED_TRACE(name);
    const SynthesisFile f = load_synthesis_file(std::string(RAILQUAKE_SOURCE_DIR) + "/models/motions/" + name);
    EXPECT_EQ(f.target.periods.size(), 5u);
    EXPECT_NEAR(f.target.value(0.4), 26.0, 0.06);  // plateau 2605 / 2597 gal (parameters.md)
    EXPECT_DOUBLE_EQ(f.options.dt, 0.01);
    ASSERT_TRUE(f.standard_pga.has_value());
  }
  const SynthesisFile good = parse_synthesis_file(kGood, "good.yaml");
  EXPECT_DOUBLE_EQ(good.target.sa[1], 8.0);  // gal -> m/s^2
  EXPECT_EQ(good.options.control_points, 80);
}

TEST(SynthesisFile, BadFilesGiveOneLocatedError) {
  struct Bad {
    std::string text;
    int line;
    const char* rule;
  };
  const std::string g = kGood;
  auto replace = [&](const std::string& from, const std::string& to) {
    std::string s = g;
    s.replace(s.find(from), from.size(), to);
    return s;
  };
  const Bad bad[] = {
      {g + "seed: 3\n", 6, "unknown-key"},
      {replace("periods: [0.05, 0.3, 3.0]", "periods: [0.05, 0.03, 3.0]"), 2, "table"},
      {replace("sa: [300, 800, 160]", "sa: [300, 800]"), 2, "table"},
      {replace("unit: gal", "unit: ft/s2"), 2, "enum"},
      {replace("tb: 4", "tb: 1"), 4, "envelope"},
      {replace("dt: 0.02", "dt: -0.02"), 3, "positive"},
      {replace("band: [0.1, 2.0]", "band: [0.1, 9.0]"), 5, "synthesis-option"},
  };
  for (const Bad& b : bad) {
    SCOPED_TRACE(b.text);
    try {
      parse_synthesis_file(b.text, "t.yaml");
      ADD_FAILURE() << "no error";
    } catch (const ModelError& e) {
      EXPECT_EQ(e.rule, b.rule) << e.what();
      EXPECT_EQ(e.line, b.line) << e.what();
    }
  }
}

}  // namespace
}  // namespace railquake
