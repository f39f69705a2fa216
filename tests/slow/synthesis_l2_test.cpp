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
// Each test synthesises its own waves (ctest runs every test in its own process), so the
// determinism check is inside the spectrum II seed 1 test rather than a fourth synthesis.
// About 80 s in all at -O0 (spectrum I alone ~40 s).
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <fstream>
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
                           "/tests/data/reference/peer_psa5_kobe_jma_1995_ns_rsn1106.csv";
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
  // The wave's t05 within +-t05_tol of the envelope's, its t95 within [-t95_early, +t95_late]
  // of the envelope's (s); see the measurements at the cases below.
  double t05_tol, t95_early, t95_late;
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
  // vibration) at PEER's 69 periods in [0.1, 5] s, a grid unrelated to the control periods.
  // Bound: the file's tolerance (10 %). Measured worst: spectrum II seed 1 4.0 %, seed 2
  // 7.6 %, spectrum I seed 1 8.3 %. Between control periods (ratio 1.032) the spectrum can
  // exceed the control periods' deviation by a few points: over spectrum II seeds 1-10 the
  // worst is 4-9 % but seed 7 reaches 12.2 % (control periods 8.7 %), and spectrum I seed 2
  // 9.9 %; so this holds for the seeds tested here, not for every seed.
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
  std::printf("[ L2      ]   worst |PSA/target - 1| on PEER's periods: %.4f at %.3f s\n", worst,
              worst_t);

  // 3. Arias interval against the envelope's own. The stationary part has random phases and
  // the wavelets add energy where the oscillators peak, so the wave's cumulative a^2 wanders
  // about the envelope's E^2 one: t05 either side, t95 LATER on every seed measured (the
  // matched coda carries more of the energy than E^2 alone gives). Bounds per case, below.
  EXPECT_NEAR(im.t05, env.t05, c.t05_tol) << "envelope t05 " << env.t05;
  EXPECT_GE(im.t95, env.t95 - c.t95_early) << "envelope t95 " << env.t95;
  EXPECT_LE(im.t95, env.t95 + c.t95_late) << "envelope t95 " << env.t95;
  // Loosely, parameters.md's "about" strong-motion duration of the standard wave: within
  // 30 % (measured D5-95: spectrum II 8.2-11.2 s vs 10 s, seeds 1-10, at most 18 % off;
  // spectrum I 38.2-43.5 s vs 36 s, seeds 1-5, +6 to +21 %). parameters.md's from-to
  // range is the envelope's own, which the checks above follow more tightly.
  EXPECT_NEAR(im.d5_95(), c.design_d5_95, 0.3 * c.design_d5_95);

  // 4. Baseline correction: velocity and displacement end at ~0. Bound 1e-5 of the peaks
  // (what is left is the O(dt^2) integration of the polynomial between samples). Measured
  // relative end displacement: spectrum II seed 1 4.5e-8, seed 2 2.4e-8, spectrum I seed 1
  // 1.3e-10 (velocity smaller still); the worst of spectrum II seeds 1-10 is 6e-6 (seed 5).
  const MotionIntegrals in = integrate(r.motion);
  EXPECT_LT(std::abs(in.velocity.back()), 1e-5 * im.pgv);
  EXPECT_LT(std::abs(in.displacement.back()), 1e-5 * im.pgd);

  // 5. PGA near the standard wave's: a spectrum-compatible wave's peak is not fixed by the
  // spectrum (Sa(0.02 s) = PGA only for a stiff oscillator; the peak of one realisation
  // varies by its phases), so the bound is broad: +-30 %. Measured: spectrum II seeds 1-10
  // 952-1214 gal vs 1029 (-7 to +18 %); spectrum I seed 1 988 gal vs 852 (+16 %), and
  // seeds 1-5 974-1126 gal (+14 to +32 %): spectrum I's waves are systematically above the
  // standard's peak (their Sa(0.02 s), outside the matched band, is ~1.2 x the target's
  // first point), so +-30 % holds for seed 1 only with 14 points to spare.
  EXPECT_TRUE(f.standard_pga.has_value());
  if (f.standard_pga) {
    EXPECT_NEAR(im.pga / *f.standard_pga, 1.0, 0.3);
  }
  return r;
}

// Spectrum II: envelope t05 10.18 s, t95 18.26 s. Measured over seeds 1-10: t05 9.72-10.25 s
// (|diff| <= 0.46 s), t95 18.44-21.14 s (+0.18 to +2.88 s). Bounds about 1.5-2 x those:
// t05 +-1 s, t95 from -1 s to +4 s.
constexpr double kIIt05 = 1.0, kIIt95Early = 1.0, kIIt95Late = 4.0;
// Spectrum I: envelope t05 16.63 s, t95 54.31 s. Measured over seeds 1-5: t05 15.68-17.58 s
// (|diff| <= 0.95 s), t95 55.77-59.91 s (+1.5 to +5.6 s). Bounds: t05 +-2 s, t95 -2 to +8 s.
constexpr double kIt05 = 2.0, kIt95Early = 2.0, kIt95Late = 8.0;

// The integration above against the closed form: int E^2 = (tb - t0)/5 over the rise,
// tc - tb on the plateau, (1 - exp(-2 d (T - tc))) / (2 d) in the decay; 5 % falls in the
// rise and 95 % in the decay for both L2 envelopes. Bound 1e-4 s: the trapezoidal rule on
// 1 ms and the linear interpolation are O(h^2) (~1e-6 s).
TEST(SynthesisL2, EnvelopeIntervalMatchesTheClosedForm) {
  for (const char* name : {"l2_spectrum_I_g2.yaml", "l2_spectrum_II_g2.yaml"}) {
    SCOPED_TRACE(name);
    const SynthesisOptions o = l2_file(name).options;
    const Envelope& e = o.envelope;
    const double rise = (e.tb - e.t0) / 5.0, hold = e.tc - e.tb;
    const double coda = (1.0 - std::exp(-2.0 * e.decay * (o.duration - e.tc))) / (2.0 * e.decay);
    const double total = rise + hold + coda;
    ASSERT_LT(0.05 * total, rise);
    ASSERT_GT(0.95 * total, rise + hold);
    const double t05 = e.t0 + (e.tb - e.t0) * std::pow(0.05 * total / rise, 0.2);
    const double t95 =
        e.tc - std::log(1.0 - 2.0 * e.decay * (0.95 * total - rise - hold)) / (2.0 * e.decay);
    const Interval env = envelope_interval(e, o.duration);
    EXPECT_NEAR(env.t05, t05, 1e-4);
    EXPECT_NEAR(env.t95, t95, 1e-4);
    std::printf("[ L2      ] %s envelope: t05 %.3f s, t95 %.3f s, D5-95 %.2f s\n", name, t05,
                t95, t95 - t05);
  }
}

TEST(SynthesisL2, SpectrumIISeed1MatchesAndIsBitForBitRepeatable) {
  const Case c{"l2_spectrum_II_g2.yaml", 1, 10.0, kIIt05, kIIt95Early, kIIt95Late};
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

TEST(SynthesisL2, SpectrumIISeed2Matches) {
  check_l2({"l2_spectrum_II_g2.yaml", 2, 10.0, kIIt05, kIIt95Early, kIIt95Late});
}

TEST(SynthesisL2, SpectrumISeed1Matches) {
  check_l2({"l2_spectrum_I_g2.yaml", 1, 36.0, kIt05, kIt95Early, kIt95Late});
}

}  // namespace
}  // namespace railquake
