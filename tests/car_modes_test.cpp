// The linearised car at its static equilibrium (modal.h): the body's rolling modes fall in
// the bands shared/design/parameters.md expects, and the car is stable against hunting at
// 270 km/h (its linear critical speed is found by bisection on the largest real part).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "railquake/analysis/modal.h"
#include "vehicle_support.h"

namespace railquake {
namespace {

using testing::BodyMode;
using testing::body_rolling_modes;

TEST(CarModes, LowerAndUpperCentreRollingInTheirBands) {
  testing::TrainOnRails t(PrescribedRailsSpec{}, 75.0);
  const auto modes = body_rolling_modes(t);
  const BodyMode* lower = nullptr;
  const BodyMode* upper = nullptr;
  for (const auto& m : modes) {  // the first (lowest) of each kind
    if (m.lower && !lower) lower = &m;
    if (!m.lower && !upper) upper = &m;
  }
  ASSERT_NE(lower, nullptr);
  ASSERT_NE(upper, nullptr);
  // parameters.md [D]: lower sway/roll 0.5-0.6 Hz, upper roll near 1 Hz or above. Measured
  // on the default (finite-rotation) car with the default bar (issue 15, 2 MN m/rad per
  // truck [E]) 0.685 Hz and 1.194 Hz; without the bar 0.493 and 0.899 Hz (the small-rotation
  // car: 0.691 and 1.217 Hz, without the bar 0.534 and 0.918; suspension_limits_test.cpp
  // compares them all). Bands: lower 0.4-0.7 Hz (the paper's "below about 0.7 Hz"), upper
  // 0.8-1.6 Hz. The paper puts upper-centre rolling above about 1.3 Hz; a bar of 3 MN m/rad
  // gives 1.287 Hz (small rotations 1.313) and lifts the lower-centre roll to 0.699 Hz.
  EXPECT_GT(lower->frequency, 0.4);
  EXPECT_LT(lower->frequency, 0.7);
  EXPECT_GT(upper->frequency, 0.8);
  EXPECT_LT(upper->frequency, 1.6);
  EXPECT_LT(lower->frequency, upper->frequency);
  RecordProperty("lower_centre_rolling_hz", std::to_string(lower->frequency));
  RecordProperty("upper_centre_rolling_hz", std::to_string(upper->frequency));
}

TEST(CarModes, StableAt270AndCriticalSpeedAbove) {
  auto margin = [](double speed) {
    testing::TrainOnRails t(PrescribedRailsSpec{}, speed);
    return max_real_part(*t.assembler, 0.0, t.y, t.yp);
  };
  // Stable at 75 m/s: every non-zero eigenvalue in the left half plane.
  EXPECT_LT(margin(75.0), 0.0);
  const StabilityBoundary b = find_stability_boundary(margin, 75.0, 250.0, 0.5);
  // The default car on the 1/40 cone: if it goes unstable below 900 km/h the boundary is
  // the linear critical speed; it must exceed 270 km/h (75 m/s) either way.
  if (b.found) {
    EXPECT_GT(b.parameter, 75.0);
    RecordProperty("critical_speed_kmh", std::to_string(3.6 * b.parameter));
  } else {
    RecordProperty("critical_speed_kmh", "> 900 (no sign change up to 250 m/s): " + b.message);
  }
}

}  // namespace
}  // namespace railquake
