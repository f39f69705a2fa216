// Spectrum-compatible synthesis of the two shipped L2 targets (models/motions/
// l2_spectrum_{I,II}_g2.yaml) at their full size: 40.96 s (spectrum II) and 163.84 s
// (spectrum I) at 0.01 s, band 0.1-5 s, 200 control periods. For each wave:
//   - the synthesis says it converged, within the file's tolerance;
//   - independently of its own control periods, the exact 5 % spectrum at PEER's period list
//     in the band is within the tolerance of the target;
//   - the 5-95 % Arias interval follows the envelope (whose own t05/t95 are integrated
//     here), and the strong-motion duration is near parameters.md's;
//   - velocity and displacement end at ~0 (baseline correction);
//   - the PGA (printed) is physically near the standard wave's.
// And spectrum II seed 1 twice gives the same wave bit for bit.
// Each test synthesises its own waves (ctest runs every test in its own process).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "railquake/io/synthesis_file.h"
#include "railquake/seismic/motion_processing.h"
#include "railquake/seismic/response_spectrum.h"
#include "railquake/seismic/synthesis.h"

namespace railquake {
namespace {

SynthesisFile l2_file(const char* name) {
  return load_synthesis_file(std::string(RAILQUAKE_SOURCE_DIR) + "/models/motions/" + name);
}

// PEER's period list (the period_s column of one of its PSA tables) inside [lo, hi]: a
// check grid that has nothing to do with the synthesis's own log-spaced control periods.
std::vector<double> peer_periods(double lo, double hi) {
  const std::string path = std::string(RAILQUAKE_SOURCE_DIR) +
                           "/../shared/data/reference/peer_psa5_kobe_jma_1995_ns_rsn1106.csv";
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  std::vector<double> periods;
  std::string line;
  std::getline(in, line);  // header: period_s,psa_g
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const double t = std::stod(line.substr(0, line.find(',')));
    if (t >= lo * (1.0 - 1e-12) && t <= hi * (1.0 + 1e-12)) periods.push_back(t);
  }
  return periods;
}

struct Interval {
  double t05 = 0.0, t95 = 0.0;
};

// 5 % and 95 % of int_0^T E(t)^2 dt, by the trapezoidal rule on a 1 ms grid (E^2 is smooth
// but for kinks at tb and tc; the rule's error there is O(h^2) ~ 1e-6 s, far below the
// tolerances below), times interpolated linearly in the cumulative. This is what the wave's
// t05/t95 would be if the stationary signal had a constant mean square.
Interval envelope_interval(const Envelope& e, double duration) {
  const double h = 1e-3;
  const auto steps = static_cast<std::size_t>(std::llround(duration / h));
  std::vector<double> c(steps + 1, 0.0);
  double prev = e.value(0.0);
  prev *= prev;
  for (std::size_t i = 1; i <= steps; ++i) {
    double v = e.value(h * static_cast<double>(i));
    v *= v;
    c[i] = c[i - 1] + 0.5 * h * (prev + v);
    prev = v;
  }
  auto time_at = [&](double fraction) {
    const double target = fraction * c.back();
    std::size_t j = 1;
    while (c[j] < target) ++j;
    return h * (static_cast<double>(j - 1) + (target - c[j - 1]) / (c[j] - c[j - 1]));
  };
  return {time_at(0.05), time_at(0.95)};
}

struct Case {
  const char* file;
  std::uint64_t seed;
  // Expected strong-motion duration of the standard's wave (parameters.md, "Ground motion
  // (L2, surface ground G2)").
  double design_d5_95;
};

// All checks on one synthesised wave; returns it for the determinism check.
SynthesisResult check_l2(const Case& c) {
  const SynthesisFile f = l2_file(c.file);
  SynthesisOptions o = f.options;
  o.seed = c.seed;
  const SynthesisResult r = synthesise(f.target, o);
  const IntensityMeasures im = intensity_measures(r.motion);
  const Interval env = envelope_interval(o.envelope, o.duration);
  std::printf("[ L2      ] %s seed %llu: %d iterations, max dev %.4f at %.3f s; PGA %.1f gal "
              "(standard %.1f), PGV %.3f m/s, PGD %.3f m; t05 %.2f t95 %.2f D5-95 %.2f s "
              "(envelope %.2f %.2f)\n",
              f.name.c_str(), static_cast<unsigned long long>(c.seed), r.iterations,
              r.max_deviation, r.worst_period, 100.0 * im.pga,
              f.standard_pga ? 100.0 * *f.standard_pga : 0.0, im.pgv, im.pgd, im.t05, im.t95,
              im.d5_95(), env.t05, env.t95);
  ::testing::Test::RecordProperty("pga_gal", std::to_string(100.0 * im.pga));
  ::testing::Test::RecordProperty("d5_95_s", std::to_string(im.d5_95()));

  // 1. The synthesis's own verdict, over its 200 control periods in the band.
  EXPECT_TRUE(r.converged) << r.max_deviation << " at " << r.worst_period << " s";
  EXPECT_LE(r.max_deviation, o.tolerance);

  // 2. Independent check: the exact spectrum (default SpectrumOptions: Hermite peak, free
  // vibration) at PEER's 69 periods in [0.1, 5] s, which fall between the control periods.
  // Bound: the file's tolerance (10 %), the same that the standard's "spectrum-compatible"
  // means here. Measured: worst 4-8 % (spectrum II seeds 1-4), see the report below.
  const std::vector<double> periods = peer_periods(o.band_min, o.band_max);
  EXPECT_EQ(periods.size(), 69u);  // PEER's list between 0.1 and 5 s
  SpectrumOptions so;
  so.damping = f.target.damping;
  const std::vector<SpectrumPoint> s = response_spectrum(r.motion, periods, so);
  double worst = 0.0, worst_t = 0.0;
  for (std::size_t i = 0; i < periods.size(); ++i) {
    const double ratio = s[i].psa / f.target.value(periods[i]);
    EXPECT_NEAR(ratio, 1.0, o.tolerance) << "T = " << periods[i] << " s";
    if (std::abs(ratio - 1.0) > worst) worst = std::abs(ratio - 1.0), worst_t = periods[i];
  }
  std::printf("[ L2      ]   worst |PSA/target - 1| on PEER's periods: %.4f at %.3f s\n", worst, worst_t);

  // 3. Arias interval against the envelope's own. The stationary part has random phases and
  // the wavelets add energy where the peaks are, so the wave's cumulative a^2 wanders about
  // the envelope's E^2 one. Bounds, from the measured spread (see the report in the header
  // of this test's commit): spectrum II t05 9.7-10.3 s vs 10.2 s and t95 18-21 s vs 18.3 s
  // (seeds 1-4), so t05 within 1.5 s and t95 within 4 s; spectrum I (coda 0.04 1/s, much
  // longer) scales the t95 bound with the decay time, 4 s * 0.20 / 0.04 = 20 s, but the
  // measured offset is far smaller (printed above); kept at 0.15 of the interval.
  const double d_env = env.t95 - env.t05;
  EXPECT_NEAR(im.t05, env.t05, 0.15 * d_env) << "envelope t05 " << env.t05;
  EXPECT_NEAR(im.t95, env.t95, 0.5 * d_env) << "envelope t95 " << env.t95;
  // Loosely, parameters.md's strong-motion duration of the standard wave (its "about"
  // figure; its own from-to range is the envelope's, which the checks above follow).
  EXPECT_NEAR(im.d5_95(), c.design_d5_95, 0.3 * c.design_d5_95);

  // 4. Baseline correction: velocity and displacement end at ~0. Bound 1e-5 of the peaks
  // (what is left is the O(dt^2) integration of the polynomial between samples; measured
  // ~1e-8).
  const MotionIntegrals in = integrate(r.motion);
  EXPECT_LT(std::abs(in.velocity.back()), 1e-5 * im.pgv);
  EXPECT_LT(std::abs(in.displacement.back()), 1e-5 * im.pgd);

  // 5. PGA near the standard wave's: a spectrum-compatible wave's peak is not fixed by the
  // spectrum (Sa(0.02 s) = PGA only for a stiff oscillator; the peak of one realisation
  // varies by its phases), so the bound is broad: +-30 %. Measured 990-1120 gal vs 1029
  // (spectrum II seeds 1-4) and 988 gal vs 852 (spectrum I seed 1, +16 %).
  EXPECT_TRUE(f.standard_pga.has_value());
  if (f.standard_pga) EXPECT_NEAR(im.pga / *f.standard_pga, 1.0, 0.3);
  return r;
}

TEST(SynthesisL2, SpectrumIISeed1MatchesAndIsBitForBitRepeatable) {
  const Case c{"l2_spectrum_II_g2.yaml", 1, 10.0};
  const SynthesisResult a = check_l2(c);
  const SynthesisFile f = l2_file(c.file);
  SynthesisOptions o = f.options;
  o.seed = c.seed;
  const SynthesisResult b = synthesise(f.target, o);
  ASSERT_EQ(a.motion.acceleration.size(), b.motion.acceleration.size());
  for (std::size_t i = 0; i < a.motion.size(); ++i)
    ASSERT_EQ(a.motion.acceleration[i], b.motion.acceleration[i]) << i;  // exact, not near
  EXPECT_EQ(a.iterations, b.iterations);
}

TEST(SynthesisL2, SpectrumIISeed2Matches) { check_l2({"l2_spectrum_II_g2.yaml", 2, 10.0}); }

TEST(SynthesisL2, SpectrumISeed1Matches) { check_l2({"l2_spectrum_I_g2.yaml", 1, 36.0}); }

}  // namespace
}  // namespace railquake
