// One component of ground acceleration sampled at a constant step, in SI units, and what
// is known of where it came from. The samples are read as a piecewise-linear function of
// time (the same model the response spectrum, the integrals, resampling and the time
// functions use): a(t) = a_i + (t - t_i) / dt (a_{i+1} - a_i) on [t_i, t_{i+1}], t_i = i dt.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "railquake/system/constants.h"  // kStandardGravity: the factor of g units

namespace railquake {

class TimeFunction;

enum class AccelerationUnit { g, gal, m_per_s2 };
// Metres per second squared in one unit: 9.80665, 0.01, 1.
double metres_per_second2(AccelerationUnit unit);
const char* to_string(AccelerationUnit unit);  // "g", "gal", "m/s2"
// "g", "gal", "cm/s2", "cm/s^2", "m/s2", "m/s^2" (case-insensitive; "G" too); nullopt else.
std::optional<AccelerationUnit> parse_acceleration_unit(std::string_view text);

// The most samples one motion may hold (a record, a synthesis, a resampled copy): 160 MB
// of doubles, 5.5 h at 0.001 s. Readers and the synthesis refuse more with a message
// instead of running out of memory.
inline constexpr std::size_t kMaxMotionSamples = 20'000'000;

struct GroundMotion {
  std::string name;    // e.g. the file's stem
  std::string source;  // the file it was read from, or how it was made
  std::string format;  // "PEER AT2", "K-NET ASCII", "KiK-net ASCII", "two-column", "synthetic"
  AccelerationUnit source_unit = AccelerationUnit::m_per_s2;  // unit of the source's numbers
  double dt = 0.0;                    // s, > 0
  std::vector<double> acceleration;   // m/s^2; sample i at t = i dt
  std::optional<double> header_pga;   // m/s^2, where the source's header states a peak
  std::vector<std::string> header;    // the source's header lines, unchanged
  std::vector<std::string> processing;  // what was done to the numbers, in order

  std::size_t size() const { return acceleration.size(); }
  double duration() const {
    return acceleration.empty() ? 0.0 : dt * static_cast<double>(acceleration.size() - 1);
  }
  double time(std::size_t i) const { return dt * static_cast<double>(i); }
  // Throws std::invalid_argument unless dt > 0 and finite, at least 2 samples, all finite.
  void check() const;
};

// Velocity and displacement of the piecewise-linear acceleration from rest (v(0) = u(0) = 0),
// exact at the samples: v_{i+1} = v_i + dt (a_i + a_{i+1}) / 2,
//                      u_{i+1} = u_i + dt v_i + dt^2 (2 a_i + a_{i+1}) / 6.
struct MotionIntegrals {
  std::vector<double> velocity;      // m/s
  std::vector<double> displacement;  // m
};
MotionIntegrals integrate(const GroundMotion& motion);

enum class MotionQuantity { acceleration, velocity, displacement };
const char* to_string(MotionQuantity q);

// The motion as a time function of the chosen quantity, exact for the piecewise-linear
// acceleration: displacement is cubic between samples with rate() = the velocity, velocity
// quadratic with rate() = the acceleration, acceleration linear with rate() its slope.
// Before t = 0 everything is 0; after the last sample the acceleration is 0 and velocity and
// displacement continue (constant velocity) from their end values. `scale` multiplies all.
std::shared_ptr<const TimeFunction> make_motion_function(const GroundMotion& motion,
                                                         MotionQuantity quantity,
                                                         double scale = 1.0);

}  // namespace railquake
