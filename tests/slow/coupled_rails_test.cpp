// The rail beams in the coupled run: a train at speed over a still viaduct on discrete
// fasteners (no spurious excitation at element boundaries). How far the cheaper rails that
// follow the deck (the study default) are from the beams under an earthquake is measured in
// benchmarks/bench_coupled.cpp (Coupled/deck/ida_short against Coupled/beam/ida_short): a
// Debug run of that comparison takes too long for a CI test.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "railquake/seismic/motion_processing.h"
#include "railquake/study/coupled_run.h"
#include "../structure_support.h"

namespace railquake {
namespace {

using testing::burst;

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

}  // namespace
}  // namespace railquake
