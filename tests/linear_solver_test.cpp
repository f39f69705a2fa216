// KLU and dense LU give the same run; the exact and the superset sparsity pattern give the
// same run; a moving contact's pattern changes are tracked (rebuild counts).
#include <gtest/gtest.h>

#include <cmath>

#include "railquake/elements/point_mass.h"
#include "railquake/elements/spring_damper.h"
#include "railquake/integrators/ida.h"
#include "railquake/integrators/newmark.h"
#include "railquake/track/beam_line.h"
#include "railquake/track/moving_load.h"
#include "test_support.h"

namespace railquake {
namespace {

// A sprung mass (1 t wheel under an 8 t body share) running at 30 m/s over a 10 m rail-type
// beam of 16 elements on discrete supports; it enters at x = 0.2 m.
struct Rider {
  System s;
  DofId wheel = -1, body = -1, midspan = -1;
  explicit Rider(int window) {
    BeamLine beam(s, "rail", 0.0, 0.625, 16, BeamSection{6.4e6, 60.8, 0.0, 2e-5}, {{0, 16}, {}});
    for (int node = 2; node < 16; node += 2)
      s.add<SpringDamper>(EndPoint::at(beam.deflection_dof(node)), EndPoint::fixed(), 6e7, 3e4);
    wheel = s.add_dof("wheel");
    body = s.add_dof("body");
    s.add<PointMass>(wheel, 1000.0, -9.80665);  // w positive downward: gravity along +w
    s.add<PointMass>(body, 8000.0, -9.80665);
    s.add<SpringDamper>(EndPoint::at(body), EndPoint::at(wheel), 1.2e6, 4.0e4);
    s.add<MovingSpring>(beam, MovingLoadPath{0.2, 30.0, window}, wheel, 1.3e9, 1.0e4);
    midspan = beam.deflection_dof(8);
  }
};

struct RiderRun {
  std::vector<double> wheel, rail;
  RunSummary summary;
};

RiderRun run_ida(int window, LinearSolverKind kind) {
  Rider r(window);
  Assembler a(r.s);
  testing::State st(a);
  IdaOptions o;
  o.t_end = 0.3;  // leaves the beam at 0.327 s
  o.output_interval = 1e-3;
  o.rtol = 1e-7;
  o.atol = 1e-10;
  o.linear_solver = kind;
  testing::Recorder rec({a.q_index(r.wheel), a.q_index(r.midspan)});
  RiderRun out;
  out.summary = IdaIntegrator(o).run(a, st.y, st.yp, &rec);
  for (auto& v : rec.values) {
    out.wheel.push_back(v[0]);
    out.rail.push_back(v[1]);
  }
  return out;
}

double max_difference(const std::vector<double>& a, const std::vector<double>& b) {
  EXPECT_EQ(a.size(), b.size());
  double d = 0.0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

double max_abs(const std::vector<double>& a) {
  double m = 0.0;
  for (double v : a) m = std::max(m, std::abs(v));
  return m;
}

TEST(LinearSolver, KluAndDenseGiveTheSameRun) {
  const RiderRun klu = run_ida(4, LinearSolverKind::klu);
  const RiderRun dense = run_ida(4, LinearSolverKind::dense);
  ASSERT_TRUE(klu.summary.ok()) << klu.summary.report();
  ASSERT_TRUE(dense.summary.ok()) << dense.summary.report();
  // The same Newton matrices solved two ways differ at round-off; IDA's step control may
  // amplify that into slightly different step sequences, whose results agree to the
  // integration tolerance: 1e-5 of the peak (rtol 1e-7).
  EXPECT_LT(max_difference(klu.rail, dense.rail), 1e-5 * max_abs(klu.rail));
  EXPECT_LT(max_difference(klu.wheel, dense.wheel), 1e-5 * max_abs(klu.wheel));
}

TEST(LinearSolver, ExactAndSupersetPatternsGiveTheSameRun) {
  const RiderRun exact = run_ida(2, LinearSolverKind::klu);
  const RiderRun superset = run_ida(8, LinearSolverKind::klu);
  ASSERT_TRUE(exact.summary.ok()) << exact.summary.report();
  ASSERT_TRUE(superset.summary.ok()) << superset.summary.report();
  // From x = 0.2 m to 9.2 m in 0.3 s: 14 node crossings (nodes every 0.625 m). Window 2
  // re-anchors at each (14 rebuilds); window 8 at elements 7 and 14 (2 rebuilds).
  EXPECT_EQ(exact.summary.pattern_rebuilds, 14) << exact.summary.report();
  EXPECT_EQ(superset.summary.pattern_rebuilds, 2) << superset.summary.report();
  EXPECT_LT(max_difference(exact.rail, superset.rail), 1e-5 * max_abs(exact.rail));
  EXPECT_LT(max_difference(exact.wheel, superset.wheel), 1e-5 * max_abs(exact.wheel));
}

}  // namespace
}  // namespace railquake
