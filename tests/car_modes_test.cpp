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

struct BodyMode { double frequency = 0.0; double share = 0.0; bool lower = false; };

// Oscillatory modes below 3 Hz in which body lateral + roll hold at least 80 % of the
// kinetic energy; lower-centre rolling when y and roll are in opposite phase (this code's
// signs: a centre below the CG moves the CG by y = -roll d), upper-centre when in phase.
// The 80 % (as suspension_limits_test.cpp) leaves out the body's yaw-sway-roll mode near
// 1.07 Hz (16 % body yaw, 0.70 y + roll, y-roll phase set by its 6 % y share), which at the
// former 50 % read as the upper-centre roll of the finite-rotation car with the bar; the
// two sway-roll modes hold 0.98-1.00.
std::vector<BodyMode> body_rolling_modes(testing::TrainOnRails& t) {
  ModalOptions o;
  o.max_frequency_hz = 3.0;
  const ModalResult r = modal_analysis(*t.assembler, 0.0, t.y, t.yp, o);
  EXPECT_TRUE(r.status == ModalStatus::completed) << r.message;
  const DofId y = *t.system.find_dof("car1.body.y"), roll = *t.system.find_dof("car1.body.roll");
  int iy = -1, ir = -1;
  for (std::size_t k = 0; k < r.dofs->ids.size(); ++k) {
    if (r.dofs->ids[k] == y) iy = static_cast<int>(k);
    if (r.dofs->ids[k] == roll) ir = static_cast<int>(k);
  }
  std::vector<BodyMode> out;
  for (const Mode& m : r.modes) {
    if (m.kind != ModeKind::oscillatory) continue;
    const double share = m.participation[iy] + m.participation[ir];
    if (share < 0.8) continue;
    out.push_back({m.frequency_hz, share, std::real(m.shape[iy] * std::conj(m.shape[ir])) < 0.0});
  }
  return out;
}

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
