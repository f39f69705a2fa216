// Dominance time (dominance.h): the centre of the strongest window of band-passed energy,
// on synthetic records whose strongest in-band burst is at a known time.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <random>
#include <string>

#include "railquake/seismic/dominance.h"
#include "railquake/seismic/ground_motion.h"
#include "options_support.h"

namespace railquake {
namespace {

constexpr double kPi = std::numbers::pi;

// Burst of frequency f with a Gaussian envelope (standard deviation `width`) centred at t0.
double burst(double t, double f, double amplitude, double t0, double width) {
  return amplitude * std::exp(-0.5 * std::pow((t - t0) / width, 2)) * std::sin(2.0 * kPi * f * (t - t0));
}

// 60 s at dt 0.01 s: white noise (sigma 0.1 m/s^2, flat to 50 Hz), a 1 Hz burst of
// 1 m/s^2 at t = 20 s and optionally a 10 Hz burst of 3 m/s^2 at 42 s (9x the 1 Hz burst's
// raw energy, but out of the default 0.4-2.5 Hz band).
GroundMotion record(unsigned seed, bool with_10hz) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> noise(0.0, 0.1);
  GroundMotion m;
  m.name = "synthetic";
  m.format = "synthetic";
  m.dt = 0.01;
  for (int i = 0; i <= 6000; ++i) {
    const double t = 0.01 * i;
    double a = noise(gen) + burst(t, 1.0, 1.0, 20.0, 1.5);
    if (with_10hz) a += burst(t, 10.0, 3.0, 42.0, 1.5);
    m.acceleration.push_back(a);
  }
  return m;
}

void expect_invalid(const std::function<void()>& f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no exception; expected one naming '" << needle << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos)
        << "message '" << e.what() << "' does not name '" << needle << "'";
  }
}

TEST(Dominance, FindsTheInBandBurst) {
  // The envelope is symmetric and the filter zero-phase, so without noise the best 4 s
  // window is centred on t0 = 20 s to within a sample. The in-band noise (about 4 % of its
  // power, ~0.02 m/s^2 rms against the burst's 1 m/s^2) tilts the energy curve, which is
  // flat near its top (the window is wider than the burst's energy, sigma 1.06 s): measured
  // times 20.00, 20.01, 20.00, 19.90, 19.99 s for seeds 1..5 (20.00 without noise). Bound
  // 0.25 s (2.5x the worst, 6 % of the window).
  for (unsigned seed = 1; seed <= 5; ++seed) {
    SCOPED_TRACE(seed);
    const DominanceResult r = dominance_time(record(seed, false));
    EXPECT_NEAR(r.time, 20.0, 0.25);
    // Window bookkeeping: 400 intervals of 0.01 s (round-off of i dt: 1e-12 s).
    EXPECT_NEAR(r.window_end - r.window_start, 4.0, 1e-12);
    EXPECT_NEAR(r.time, 0.5 * (r.window_start + r.window_end), 1e-12);
    // The burst dominates the band: measured share 0.923-0.935 (0.942 without noise: the
    // burst's own tails outside the window); bounds 0.85 and 1.
    EXPECT_GT(r.energy_share, 0.85);
    EXPECT_LE(r.energy_share, 1.0);
  }
}

TEST(Dominance, OutOfBandBurstDoesNotMoveIt) {
  // 10 Hz is far above 2.5 Hz: forward-backward order 4 passes (2.5/10)^8 = 1.5e-5 of its
  // amplitude, 2.3e-10 of its energy. Measured: the same sample as without it (seeds 1..3).
  // Bound: the same 0.25 s as above, and within 1e-3 s (a tenth of a sample) of the result
  // without the burst.
  for (unsigned seed = 1; seed <= 3; ++seed) {
    SCOPED_TRACE(seed);
    const DominanceResult with = dominance_time(record(seed, true));
    const DominanceResult without = dominance_time(record(seed, false));
    EXPECT_NEAR(with.time, 20.0, 0.25);
    EXPECT_NEAR(with.time, without.time, 1e-3);
  }
  // The band is what makes the difference: 0.4-20 Hz lets the 10 Hz burst (9x the energy)
  // win, centred on 42 s (measured 42.02 s; bound 0.25 s as above).
  DominanceOptions wide;
  wide.high_hz = 20.0;
  EXPECT_NEAR(dominance_time(record(1, true), wide).time, 42.0, 0.25);
}

TEST(Dominance, WindowOfTheWholeRecord) {
  // A window as long as the record: the only window, share 1 (round-off of the prefix
  // sums, bound 1e-12), centred on T / 2.
  DominanceOptions o;
  o.window = 60.0;
  const DominanceResult r = dominance_time(record(3, false), o);
  EXPECT_NEAR(r.energy_share, 1.0, 1e-12);
  EXPECT_NEAR(r.time, 30.0, 1e-12);
  EXPECT_NEAR(r.window_start, 0.0, 1e-12);
  EXPECT_NEAR(r.window_end, 60.0, 1e-12);
}

TEST(Dominance, InvalidOptions) {
  const GroundMotion m = record(1, false);  // 60 s, Nyquist 50 Hz
  DominanceOptions o;
  EXPECT_EQ(problem(o), "");
  o.window = 61.0;
  EXPECT_EQ(problem(o), "");  // needs the record
  expect_invalid([&] { dominance_time(m, o); }, "window");
  o.window = 0.0;
  EXPECT_NE(problem(o).find("window"), std::string::npos);
  expect_invalid([&] { dominance_time(m, o); }, "window");
  o.window = std::nan("");
  expect_invalid([&] { dominance_time(m, o); }, "window");
  o = {};
  o.high_hz = 50.0;
  expect_invalid([&] { dominance_time(m, o); }, "Nyquist");
  o.high_hz = 0.3;  // below low_hz
  EXPECT_NE(problem(o).find("high_hz"), std::string::npos);
  expect_invalid([&] { dominance_time(m, o); }, "high_hz");
  o = {};
  o.low_hz = -0.1;
  expect_invalid([&] { dominance_time(m, o); }, "low_hz");
  o = {};
  o.order = 0;
  expect_invalid([&] { dominance_time(m, o); }, "order");
  o.order = 9;
  expect_invalid([&] { dominance_time(m, o); }, "order");
  // A record with no energy has no dominance time.
  GroundMotion zero = m;
  for (double& a : zero.acceleration) a = 0.0;
  expect_invalid([&] { dominance_time(zero); }, "no energy");
}

}  // namespace
}  // namespace railquake
