// The rail beams in the coupled run: a train at speed over a still viaduct on discrete
// fasteners (no spurious excitation at element boundaries), and how far the cheaper rails
// that follow the deck (the study default) are from the beams under an earthquake.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "railquake/seismic/motion_processing.h"
#include "railquake/study/coupled_run.h"
#include "../structure_support.h"

namespace railquake {
namespace {

GroundMotion burst(double amplitude, double f, double cycles, double t0, double duration) {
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

CoupledRunOptions options(RailModel rails) {
  CoupledRunOptions o;
  o.cars = 2;
  o.section_margin = 10.0;
  o.run_length = 50.0;
  o.rails = rails;
  o.post_derailment = false;
  return o;
}

TEST(CoupledRails, TrainAtSpeedOnRailBeamsStaysInEquilibrium) {
  // 75 m/s over JIS 60 rail beams on discrete fasteners (120 Hz passing), the rails and
  // wheels starting from the static equilibrium on the track: the wheel load varies with the
  // rail's deflection under a moving load (physical), but the wheels never unload below
  // 70 % of their static compression (a kick at element boundaries would lift them), and
  // the only lateral motion is the rails' outward deflection under the tread's lateral
  // component (gauge spreading, micrometres): bound 0.1 mm, 0.15 % of the 70 mm criterion.
  const Line line = testing::uniform_line(10, true);
  const GroundMotion still = burst(0.0, 1.0, 1.0, 1.0, 4.0);
  const double d0 = WheelRailParameters{}.hertz_G * std::pow(VehicleParameters{}.static_wheel_load(), 2.0 / 3.0);
  CoupledCase c;
  c.line = &line;
  c.ground = &still;
  c.dominance_time = 1.0;
  c.x_front_at_dominance = 150.0;
  CoupledRunOptions o = options(RailModel::beam);
  o.lead_time = 0.5;
  o.tail_time = 0.5;
  const CoupledRunResult r = run_coupled(c, o);
  ASSERT_TRUE(r.summary.ok()) << r.summary.report();
  for (const CarVerdict& v : r.cars) {
    std::printf("rail beams: max lateral %.3g m, max rise %.4f mm (static -%.4f mm), %ld steps, %d DOFs\n",
                v.max_lateral_displacement, 1e3 * v.max_rise, 1e3 * d0, static_cast<long>(r.summary.steps), r.dofs);
    EXPECT_LT(v.max_lateral_displacement, 1e-4);
    EXPECT_LT(v.max_rise, -0.7 * d0);
  }
}

TEST(CoupledRails, DeckRailsAgainstRailBeamsUnderAnEarthquake) {
  // The same 2-car train at 75 m/s through a 1.5 Hz burst (400 gal) on blocks with girders,
  // once on rails that follow the deck (smoothed over 3.4 m at joints) and once on the rail
  // beams. The maxima of wheel lateral displacement agree within 20 % + 1 mm; the measured
  // difference is printed (model.md asks for it).
  const Line line = testing::uniform_line(24, true);
  const GroundMotion g = burst(4.0, 1.5, 8.0, 0.5, 8.0);
  CoupledRunResult r[2];
  for (int k = 0; k < 2; ++k) {
    CoupledCase c;
    c.line = &line;
    c.ground = &g;
    c.dominance_time = 3.0;
    c.x_front_at_dominance = 400.0;
    CoupledRunOptions o = options(k == 0 ? RailModel::deck : RailModel::beam);
    o.lead_time = 1.0;
    o.tail_time = 0.5;
    r[k] = run_coupled(c, o);
    ASSERT_TRUE(r[k].summary.ok()) << r[k].summary.report();
  }
  for (std::size_t car = 0; car < 2; ++car) {
    const double a = r[0].cars[car].max_lateral_displacement, b = r[1].cars[car].max_lateral_displacement;
    std::printf("car %zu: deck rails %.2f mm (%d DOFs, %ld steps, %.1f s), rail beams %.2f mm (%d DOFs, %ld steps, %.1f s)\n",
                car + 1, 1e3 * a, r[0].dofs, static_cast<long>(r[0].summary.steps), r[0].summary.wall_seconds, 1e3 * b,
                r[1].dofs, static_cast<long>(r[1].summary.steps), r[1].summary.wall_seconds);
    EXPECT_NEAR(a, b, 0.2 * b + 1e-3);
  }
}

}  // namespace
}  // namespace railquake
