// The shake-table study engine: the same limits whatever the thread count (each case is
// independent and its result is stored by index), and the bisection brackets the limit.
#include <gtest/gtest.h>

#include "railquake/study/shake_table.h"

namespace railquake {
namespace {

ShakeTableStudy small_study() {
  ShakeTableStudy s;
  s.speeds_kmh = {0.0};
  s.frequencies_hz = {2.0, 2.5};
  s.cycles = 6.0;
  s.ramp_cycles = 1.0;
  s.settle_time = 0.5;
  s.amplitude_max = 0.12;
  s.sweep_points = 3;  // 0 (not run), 60 and 120 mm: the sweep's density is not what these tests are about
  s.resolution = 0.01;
  s.ida.rtol = 1e-4;
  s.ida.atol = 1e-7;
  s.ida.min_step = 1e-10;
  s.ida.max_steps = 400000;
  return s;
}

TEST(ShakeTable, SameLimitsOnOneAndTwoThreads) {
  const ShakeTableStudy s = small_study();
  const auto one = run_shake_table(s, 1), two = run_shake_table(s, 2);
  ASSERT_EQ(one.size(), two.size());
  for (std::size_t i = 0; i < one.size(); ++i) {
    EXPECT_EQ(one[i].status, two[i].status);
    EXPECT_EQ(one[i].limit_amplitude, two[i].limit_amplitude);  // bit-identical
    EXPECT_EQ(one[i].runs.size(), two[i].runs.size());
  }
}

TEST(ShakeTable, BisectionBracketsTheLimit) {
  const ShakeTableStudy s = small_study();
  const auto limits = run_shake_table(s, 2);
  for (const auto& l : limits) {
    ASSERT_EQ(l.status, ShakeTableLimit::Status::found) << l.message;
    EXPECT_LE(l.limit_amplitude - l.safe_amplitude, s.resolution + 1e-12);
    // The bracket's ends really are what they claim: rerun both.
    EXPECT_TRUE(run_shake_table_case(s, l.speed_kmh, l.frequency_hz, l.limit_amplitude).derailed);
    EXPECT_FALSE(run_shake_table_case(s, l.speed_kmh, l.frequency_hz, l.safe_amplitude).derailed);
  }
}

}  // namespace
}  // namespace railquake
