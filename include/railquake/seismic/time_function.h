// A scalar function of time with its derivative: prescribed support motion, forcing.
// value(t) and rate(t) are consistent (rate is the exact derivative; piecewise constant
// for a piecewise-linear table).
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace railquake {

class TimeFunction {
 public:
  virtual ~TimeFunction() = default;
  virtual double value(double t) const = 0;
  virtual double rate(double t) const = 0;
  virtual std::string describe() const = 0;
};

// f(t) = c
std::shared_ptr<const TimeFunction> make_constant(double c);
// f(t) = amplitude * sin(2 pi frequency_hz t + phase) for t >= start, 0 before.
std::shared_ptr<const TimeFunction> make_harmonic(double amplitude, double frequency_hz,
                                                  double phase = 0.0, double start = 0.0);
// A harmonic with cosine ramps, for shake-table runs:
//   f(t) = amplitude * w(t) * sin(2 pi frequency_hz t),  0 <= t <= T = cycles / frequency_hz,
// w rising as (1 - cos(pi t / T_r)) / 2 over the first ramp_cycles (T_r = ramp_cycles / f),
// 1 in between, falling symmetrically over the last ramp_cycles; 0 outside [0, T].
// Requires frequency_hz > 0, ramp_cycles >= 0 and cycles > 2 ramp_cycles.
std::shared_ptr<const TimeFunction> make_ramped_harmonic(double amplitude, double frequency_hz,
                                                         double cycles, double ramp_cycles);
// Piecewise linear through (times[i], values[i]); times strictly increasing; held constant
// outside. std::invalid_argument on bad tables.
std::shared_ptr<const TimeFunction> make_table(std::vector<double> times,
                                               std::vector<double> values);

}  // namespace railquake
