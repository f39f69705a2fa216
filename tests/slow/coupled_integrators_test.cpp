// IDA+KLU against Newmark on the same assembled coupled residual (issue 6 test 1): one car
// standing on the middle block of three (a strong, stiff viaduct, so that the deck carries
// the ground's 2 Hz shaking to the car), at an amplitude it survives and one it derails at.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "railquake/seismic/motion_processing.h"
#include "railquake/study/coupled_run.h"
#include "../structure_support.h"

namespace railquake {
namespace {

using testing::burst;

TEST(CoupledIntegrators, OneCarOnOneBlockIdaAndNewmarkAgree) {
  // kh 1.5, Teq 0.3 s: the block stays elastic and nearly rigid at 2 Hz. The shake-table
  // study puts the standing car's 2 Hz limit near 580 gal: 300 gal is safe, 1000 gal derails.
  // IDA at rtol 1e-5 against average-acceleration Newmark at h = 2e-4 s on the same residual:
  // the maxima of wheel lateral displacement agree within 2 % + 0.5 mm (each method's own
  // error on the car alone is near 0.1 % at these settings, tests/slow/vehicle_integrators;
  // flange impacts make the maxima more sensitive), the verdict is the same.
  const Line line = testing::uniform_line(3, false, 1.5, 0.3);
  for (double amplitude : {3.0, 10.0}) {
    const GroundMotion g = burst(amplitude, 2.0, 6.0, 0.5, 6.0);
    CoupledCase c;
    c.line = &line;
    c.ground = &g;
    c.dominance_time = 2.0;
    c.x_front_at_dominance = line.blocks[1].x_centre();
    CoupledRunOptions o;
    o.cars = 1;
    o.speed = 0.0;
    o.section_margin = 10.0;
    o.run_length = 50.0;
    o.lead_time = 1.0;
    o.tail_time = 1.5;
    o.post_derailment = false;
    o.ida.rtol = 1e-5;
    o.ida.atol = 1e-8;
    o.newmark.step = 2e-4;
    CoupledRunResult r[2];
    for (int k = 0; k < 2; ++k) {
      o.integrator = k == 0 ? CoupledIntegrator::ida : CoupledIntegrator::newmark;
      r[k] = run_coupled(c, o);
      ASSERT_TRUE(r[k].summary.ok()) << r[k].summary.report();
    }
    const CarVerdict &a = r[0].cars[0], &b = r[1].cars[0];
    std::printf("amplitude %.1f m/s2: IDA %.3f mm (%ld steps, %.1f s), Newmark %.3f mm (%.1f s); derailed %d %d at %.3f %.3f s\n",
                amplitude, 1e3 * a.max_lateral_displacement, static_cast<long>(r[0].summary.steps),
                r[0].summary.wall_seconds, 1e3 * b.max_lateral_displacement, r[1].summary.wall_seconds, a.derailed,
                b.derailed, a.derailed_at, b.derailed_at);
    EXPECT_EQ(a.derailed, b.derailed);
    EXPECT_EQ(a.derailed, amplitude > 5.0);
    if (!a.derailed) {
      EXPECT_NEAR(a.max_lateral_displacement, b.max_lateral_displacement, 0.02 * a.max_lateral_displacement + 5e-4);
    } else {
      // Past 70 mm the wheel is off its rail (no post-derailment model here): compare the
      // time of derailment instead, within 20 ms (a tenth of the 2 Hz half period... of its
      // last swing).
      EXPECT_NEAR(a.derailed_at, b.derailed_at, 0.02);
    }
  }
}

}  // namespace
}  // namespace railquake
