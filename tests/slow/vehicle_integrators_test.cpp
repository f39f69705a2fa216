// IDA and Newmark on the same car shaken laterally (1 Hz, 50 mm ramped over half a cycle,
// 270 km/h, 2 s: flange contact every half cycle) agree on the maxima. Measured by this
// test (it prints them; 2026-12-24, the finite-rotation car of issue 15): max wheel lateral
// displacement 7.8065 mm (IDA rtol 1e-6) vs 7.8063 mm (Newmark h = 2e-4 s); max flange
// force 54.195 vs 54.186 kN. Bounds: 0.3 % on the displacement and 1 % on the flange force
// (a stiff 30 MN/m contact sampled by different steps; measured 0.003 % and 0.02 %).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "railquake/integrators/ida.h"
#include "railquake/integrators/newmark.h"
#include "../vehicle_support.h"

namespace railquake {
namespace {

struct Maxima { double lateral = 0.0, flange = 0.0; };

template <class Integrator, class Options>
Maxima run(Options o) {
  PrescribedRailsSpec spec;
  // Ramped from rest: a plain sine starts the rails at 0.31 m/s, and the static solve at
  // t = 0 would have to balance a creep force of ~40 kN from that rail velocity.
  spec.lateral = make_ramped_harmonic(0.05, 1.0, 3.0, 0.5);
  testing::TrainOnRails t(spec, 75.0);
  DerailmentMonitor m = t.monitor();
  o.t_end = 2.0;
  o.output_interval = 0.01;
  const RunSummary s = Integrator(o).run(*t.assembler, t.y, t.yp, &m);
  EXPECT_EQ(s.reason, TerminationReason::completed) << s.report();
  Maxima out;
  for (const auto& w : m.wheel_maxima()) {
    out.lateral = std::max(out.lateral, w.lateral_displacement);
    out.flange = std::max(out.flange, w.flange_force);
  }
  return out;
}

TEST(VehicleIntegrators, IdaAndNewmarkAgreeOnAShakenCar) {
  IdaOptions ida;
  ida.rtol = 1e-6;
  ida.atol = 1e-9;
  NewmarkOptions nm;
  nm.step = 2e-4;
  nm.force_tolerance = 1e-3;  // N, on 1e5 N forces
  nm.modified_newton = true;
  nm.max_halvings = 6;
  const Maxima a = run<IdaIntegrator>(ida), b = run<NewmarkIntegrator>(nm);
  // The values the README quotes are these lines' output.
  std::printf("IDA: lateral %.4f mm, flange %.3f kN; Newmark: lateral %.4f mm, flange %.3f kN\n", 1e3 * a.lateral,
              1e-3 * a.flange, 1e3 * b.lateral, 1e-3 * b.flange);
  EXPECT_GT(a.flange, 0.0);  // the flange was reached: the comparison covers the contact
  EXPECT_NEAR(a.lateral, b.lateral, 3e-3 * a.lateral);
  EXPECT_NEAR(a.flange, b.flange, 1e-2 * a.flange);
}

}  // namespace
}  // namespace railquake
