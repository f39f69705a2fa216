// Wave passage (wave_passage.h): arrival delays along the line against the closed form
// x sin(phi) / Vs, the direction conventions, and the delayed time function.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "railquake/seismic/time_function.h"
#include "railquake/seismic/wave_passage.h"
#include "options_support.h"

namespace railquake {
namespace {

// sin(30 deg) evaluates to 0.49999999999999994 (1 ulp below 1/2), so the closed forms
// below hold to a few ulp: 1e-15 s on delays of ~0.1 s, 1e-18 s/m on the slowness.
constexpr double kDelayTol = 1e-15;

TEST(WavePassage, DefaultsGiveFourHundredthsBetweenBlocks32mApart) {
  const WavePassage w;
  EXPECT_EQ(problem(w), "");
  EXPECT_NEAR(w.slowness(), 0.5 / 400.0, 1e-18);
  // 24 m viaduct + 8 m girder: 32 * 0.5 / 400 = 0.04 s (model.md sec. 6).
  const std::vector<double> d = arrival_delays({0.0, 32.0, 64.0}, w);
  ASSERT_EQ(d.size(), 3u);
  EXPECT_EQ(d[0], 0.0);
  EXPECT_NEAR(d[1], 32.0 * 0.5 / 400.0, kDelayTol);
  EXPECT_NEAR(d[2], 0.08, kDelayTol);
}

TEST(WavePassage, DirectionSigns) {
  // Unordered positions, not starting at 0: the first-hit block is at 0 either way.
  const std::vector<double> x = {100.0, 36.0, 68.0, 132.0};
  WavePassage w;
  w.direction = WaveDirection::with_train;  // +x: the smallest x first
  const std::vector<double> with = arrival_delays(x, w);
  EXPECT_NEAR(with[0], 0.08, kDelayTol);
  EXPECT_EQ(with[1], 0.0);
  EXPECT_NEAR(with[2], 0.04, kDelayTol);
  EXPECT_NEAR(with[3], 0.12, kDelayTol);
  w.direction = WaveDirection::against_train;  // the largest x first
  const std::vector<double> against = arrival_delays(x, w);
  EXPECT_NEAR(against[0], 0.04, kDelayTol);
  EXPECT_NEAR(against[1], 0.12, kDelayTol);
  EXPECT_NEAR(against[2], 0.08, kDelayTol);
  EXPECT_EQ(against[3], 0.0);
  w.direction = WaveDirection::none;
  for (double d : arrival_delays(x, w)) EXPECT_EQ(d, 0.0);
  EXPECT_TRUE(arrival_delays({}, WavePassage{}).empty());
  EXPECT_EQ(arrival_delays({5.0}, WavePassage{}), std::vector<double>{0.0});
}

TEST(WavePassage, IncidenceLimits) {
  WavePassage w;
  w.incidence_deg = 0.0;  // vertical incidence: the whole line at once
  for (double d : arrival_delays({0.0, 50.0}, w)) EXPECT_EQ(d, 0.0);
  w.incidence_deg = 90.0;  // grazing: the wave's own speed, sin(pi/2) = 1 exactly
  w.vs = 250.0;
  EXPECT_EQ(w.slowness(), 1.0 / 250.0);
  EXPECT_NEAR(arrival_delays({0.0, 50.0}, w)[1], 0.2, kDelayTol);
}

TEST(WavePassage, InvalidParameters) {
  auto expect_bad = [](WavePassage w, const std::string& needle) {
    EXPECT_NE(problem(w).find(needle), std::string::npos) << problem(w);
    try {
      arrival_delays({0.0, 1.0}, w);
      ADD_FAILURE() << "no exception for " << needle;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  WavePassage w;
  w.vs = 0.0;
  expect_bad(w, "vs");
  w.vs = -400.0;
  expect_bad(w, "vs");
  w.vs = std::numeric_limits<double>::infinity();
  expect_bad(w, "vs");
  w = {};
  w.incidence_deg = -1.0;
  expect_bad(w, "incidence_deg");
  w.incidence_deg = 90.5;
  expect_bad(w, "incidence_deg");
  w.incidence_deg = std::nan("");
  expect_bad(w, "incidence_deg");
  w = {};
  w.direction = static_cast<WaveDirection>(7);
  expect_bad(w, "direction");
  EXPECT_THROW(arrival_delays({0.0, std::nan("")}, WavePassage{}), std::invalid_argument);
}

TEST(WavePassage, DirectionNames) {
  EXPECT_STREQ(to_string(WaveDirection::none), "none");
  EXPECT_STREQ(to_string(WaveDirection::with_train), "with_train");
  EXPECT_STREQ(to_string(WaveDirection::against_train), "against_train");
}

TEST(MakeDelayed, ShiftsValueAndRateByExactlyTheDelay) {
  // The delayed function evaluates f at t - delay, the same double the test computes, so
  // the results are bit-identical: EXPECT_EQ, no tolerance.
  const double d = 0.04;
  const std::vector<std::shared_ptr<const TimeFunction>> fs = {
      make_harmonic(0.3, 1.25, 0.2, 0.5),
      make_ramped_harmonic(1.0, 2.0, 8.0, 1.0),
      make_table({0.0, 0.5, 1.0, 3.0}, {0.0, 2.0, -1.0, 0.5}),
  };
  for (const auto& f : fs) {
    SCOPED_TRACE(f->describe());
    const auto g = make_delayed(f, d);
    for (int i = -100; i <= 500; ++i) {
      const double t = 0.0073 * i;
      ASSERT_EQ(g->value(t), f->value(t - d)) << t;
      ASSERT_EQ(g->rate(t), f->rate(t - d)) << t;
    }
    EXPECT_EQ(g->describe(), "delayed by 0.04 s: " + f->describe());
  }
  // A zero delay is the function itself.
  const auto same = make_delayed(fs[0], 0.0);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(same->value(0.01 * i), fs[0]->value(0.01 * i));
  // Harmonic starting at 0.5 s, delayed 0.04 s: still 0 just before 0.54 s.
  const auto h = make_delayed(make_harmonic(1.0, 1.0, 0.0, 0.5), d);
  EXPECT_EQ(h->value(0.539), 0.0);
  EXPECT_GT(h->value(0.6), 0.0);
}

TEST(MakeDelayed, RejectsNullAndNonFiniteDelay) {
  EXPECT_THROW(make_delayed(nullptr, 0.1), std::invalid_argument);
  const auto f = make_constant(1.0);
  EXPECT_THROW(make_delayed(f, std::nan("")), std::invalid_argument);
  EXPECT_THROW(make_delayed(f, std::numeric_limits<double>::infinity()), std::invalid_argument);
  try {
    make_delayed(f, -std::numeric_limits<double>::infinity());
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("delay"), std::string::npos);
  }
}

}  // namespace
}  // namespace railquake
