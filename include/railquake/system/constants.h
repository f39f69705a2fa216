// Physical constants shared by the vehicle (gravity loads) and the ground motion (g units).
#pragma once

namespace railquake {

// Standard gravity (3rd CGPM 1901, exact), m/s^2.
inline constexpr double kStandardGravity = 9.80665;

}  // namespace railquake
