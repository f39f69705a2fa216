// The rails as a wheel sees them: the lateral and vertical displacement and velocity of one
// rail head at line position x and time t, in line coordinates (y to the left of the line's
// +x direction, z up). Prescribed motion for now (a shaken track, irregularities); the track
// model of a later issue replaces the prescribed part by rail beam DOFs under the wheel
// (the contact's local DOFs then include them, as MovingSpring does on a BeamLine).
#pragma once

#include <memory>
#include <vector>

#include "railquake/seismic/time_function.h"

namespace railquake {

enum class RailSide : int { left = 1, right = -1 };

struct RailPointMotion {
  double y = 0.0, z = 0.0;    // displacement [m]
  double vy = 0.0, vz = 0.0;  // velocity [m/s] (includes V de/dx for irregularities)
};

// A function of x along the line with its slope (a track irregularity).
class LineFunction {
 public:
  virtual ~LineFunction() = default;
  virtual double value(double x) const = 0;
  virtual double slope(double x) const = 0;
};
// a sin(2 pi x / wavelength + phase)
std::shared_ptr<const LineFunction> make_sine_irregularity(double amplitude, double wavelength,
                                                           double phase = 0.0);
// Piecewise linear through (x[i], value[i]); zero outside.
std::shared_ptr<const LineFunction> make_table_irregularity(std::vector<double> x,
                                                            std::vector<double> value);

class RailInput {
 public:
  virtual ~RailInput() = default;
  // Motion of the rail on `side` at line position x, time t; dx_dt is the wheel's speed
  // along x (for the convective part of irregularity rates).
  virtual RailPointMotion motion(RailSide side, double x, double t, double dx_dt) const = 0;
};

// Rigid track moved as a whole (a shake table or uniform ground input) plus per-rail
// irregularities: y = Y(t) + e_y(x), z = Z(t) + e_z(x); left and right may differ.
struct PrescribedRailsSpec {
  std::shared_ptr<const TimeFunction> lateral, vertical;            // null = still
  std::shared_ptr<const LineFunction> alignment_left, alignment_right;  // e_y, null = none
  std::shared_ptr<const LineFunction> level_left, level_right;          // e_z, null = none
};

class PrescribedRails final : public RailInput {
 public:
  explicit PrescribedRails(PrescribedRailsSpec spec) : spec_(std::move(spec)) {}
  RailPointMotion motion(RailSide side, double x, double t, double dx_dt) const override;

 private:
  PrescribedRailsSpec spec_;
};

}  // namespace railquake
