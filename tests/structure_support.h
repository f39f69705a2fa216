// A uniform line for the structure tests: n identical rigid frames (24 m, 11 m high, 500 t,
// kh, Teq), with 8 m, 120 t adjustment girders between them when `girders`.
#pragma once

#include <cmath>
#include <string>

#include "railquake/seismic/ground_motion.h"
#include "railquake/seismic/motion_processing.h"
#include "railquake/structure/line.h"

namespace railquake::testing {

inline Line uniform_line(int blocks, bool girders, double kh = 0.6, double teq = 0.7) {
  Line l;
  l.name = "uniform";
  double x = 0.0;
  for (int i = 0; i < blocks; ++i) {
    if (girders && i > 0) {
      StructureBlock g;
      g.id = "AG" + std::to_string(i);
      g.type = BlockType::adjustment_girder;
      g.x_start = x;
      g.length = 8.0;
      g.height = 11.0;
      g.mass = 120e3;
      l.blocks.push_back(g);
      x += 8.0;
    }
    StructureBlock b;
    b.id = "RF" + std::to_string(i);
    b.x_start = x;
    b.length = 24.0;
    b.height = 11.0;
    b.mass = 500e3;
    b.kh = kh;
    b.teq = teq;
    l.blocks.push_back(b);
    x += 24.0;
  }
  return l;
}

// A sine burst of `cycles` cycles at f Hz under a raised-cosine window, starting at t0, of
// peak `amplitude` [m/s2], sampled at 5 ms up to `duration` and baseline-corrected: the
// ground motion of the coupled-run tests.
inline GroundMotion burst(double amplitude, double f, double cycles, double t0 = 1.0, double duration = 12.0) {
  GroundMotion g;
  g.name = "burst";
  g.format = "synthetic";
  g.dt = 0.005;
  const double T = cycles / f;
  for (double t = 0.0; t <= duration + 1e-9; t += g.dt) {
    const double s = t - t0;
    const double w = (s > 0.0 && s < T) ? 0.5 * (1.0 - std::cos(2.0 * M_PI * s / T)) : 0.0;
    g.acceleration.push_back(amplitude * w * std::sin(2.0 * M_PI * f * s));
  }
  return baseline_correct(g);
}

}  // namespace railquake::testing
