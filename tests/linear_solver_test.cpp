// KLU and dense LU give the same run; KLU on the Newton matrix with its kinematic rows
// eliminated (IdaOptions::reduced_newton_system) gives the same run as on the whole matrix,
// with internal variables and with pattern changes; the exact and the superset sparsity
// pattern give the same run; a moving contact's pattern changes are tracked (rebuild counts).
#include <gtest/gtest.h>

#include <cmath>

#include "railquake/elements/external_force.h"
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

// IDA at rtol 1e-7 from rest to t_end, recording the displacements of two DOFs.
RiderRun integrate(System& s, double t_end, DofId first, DofId second, LinearSolverKind kind, bool reduced,
                   bool fresh_jacobian = true) {
  Assembler a(s);
  testing::State st(a);
  IdaOptions o;
  o.t_end = t_end;
  o.output_interval = 1e-3;
  o.rtol = 1e-7;
  o.atol = 1e-10;
  o.linear_solver = kind;
  o.reduced_newton_system = reduced;
  o.fresh_jacobian_after_coupling_change = fresh_jacobian;
  testing::Recorder rec({a.q_index(first), a.q_index(second)});
  RiderRun out;
  out.summary = IdaIntegrator(o).run(a, st.y, st.yp, &rec);
  for (auto& v : rec.values) {
    out.wheel.push_back(v[0]);
    out.rail.push_back(v[1]);
  }
  return out;
}

RiderRun run_ida(int window, LinearSolverKind kind, bool reduced = true, bool fresh_jacobian = true) {
  Rider r(window);
  // it leaves the beam at 0.327 s
  return integrate(r.s, 0.3, r.wheel, r.midspan, kind, reduced, fresh_jacobian);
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

TEST(LinearSolver, ReducedAndWholeNewtonMatricesGiveTheSameRunAcrossPatternChanges) {
  // Window 2: 14 pattern rebuilds in the run, each a new symbolic analysis of the reduced
  // matrix. The two factorise different matrices of the same Newton step (the elimination of
  // dv = cj dq - b_q is exact), so they differ at round-off; the criterion is the one of
  // the KLU / dense comparison above.
  const RiderRun reduced = run_ida(2, LinearSolverKind::klu, true);
  const RiderRun whole = run_ida(2, LinearSolverKind::klu, false);
  ASSERT_TRUE(reduced.summary.ok()) << reduced.summary.report();
  ASSERT_TRUE(whole.summary.ok()) << whole.summary.report();
  EXPECT_EQ(reduced.summary.pattern_rebuilds, 14);
  EXPECT_LT(max_difference(reduced.rail, whole.rail), 1e-5 * max_abs(whole.rail));
  EXPECT_LT(max_difference(reduced.wheel, whole.wheel), 1e-5 * max_abs(whole.wheel));
  // Not a cheaper run by failing more: the same Newton work within a few steps.
  EXPECT_NEAR(static_cast<double>(reduced.summary.steps), static_cast<double>(whole.summary.steps),
              0.02 * static_cast<double>(whole.summary.steps) + 2.0);
  // Without a fresh Jacobian after a coupling change, IDA goes on iterating on the matrix
  // of the old pattern after the assembler's has changed: the solve must read the
  // factorised matrix's own pattern.
  const RiderRun stale = run_ida(2, LinearSolverKind::klu, true, false);
  const RiderRun stale_whole = run_ida(2, LinearSolverKind::klu, false, false);
  ASSERT_TRUE(stale.summary.ok()) << stale.summary.report();
  ASSERT_TRUE(stale_whole.summary.ok()) << stale_whole.summary.report();
  EXPECT_LT(max_difference(stale.rail, stale_whole.rail), 1e-5 * max_abs(whole.rail));
  EXPECT_LT(max_difference(stale.wheel, stale_whole.wheel), 1e-5 * max_abs(whole.wheel));
}

// A Maxwell element between DOFs a and b: spring k from a to its inner node z (an internal
// variable), dashpot c from z to b; the node is massless (F_z: the two forces equal). Its
// rows carry z' (cj terms in the F_v rows too), so the reduced matrix's z rows and columns
// and the right-hand side's J[:, v] b_q term are all exercised.
class Maxwell final : public Component {
 public:
  Maxwell(DofId a, DofId b, double k, double c) : Component({a, b}, 1), k_(k), c_(c) {}
  std::string_view type_name() const override { return "maxwell"; }

 protected:
  EvalStatus DoResidual(const LocalState& s, LocalVector r) const override {
    const double fs = k_ * (s.q[0] - s.z[0]), fd = c_ * (s.zp[0] - s.v[1]);
    r[0] = fs;
    r[1] = -fd;
    r[2] = fd - fs;
    return EvalStatus::ok;
  }
  EvalStatus DoJacobian(const LocalState&, double cj, LocalMatrix J) const override {
    // columns [q_a, q_b, v_a, v_b, z]
    J(0, 0) = k_;
    J(0, 4) = -k_;
    J(1, 3) = c_;
    J(1, 4) = -c_ * cj;
    J(2, 0) = -k_;
    J(2, 3) = -c_;
    J(2, 4) = c_ * cj + k_;
    return EvalStatus::ok;
  }

 private:
  double k_, c_;
};

// Two masses on springs, coupled by the Maxwell element, under gravity and a 12 Hz force on
// the second. Linear and smooth: with a stopper (GapSpring) beside it and no event location,
// SUNDIALS' KLU and dense LU themselves end 1e-3 of the peak apart (the kinks turn round-off
// into other step sequences), too far apart to judge a solver by.
RiderRun run_maxwell(LinearSolverKind kind, bool reduced) {
  System s;
  const DofId a = s.add_dof("a"), b = s.add_dof("b");
  s.add<PointMass>(a, 200.0, -9.80665);
  s.add<PointMass>(b, 50.0, 0.0);
  s.add<SpringDamper>(EndPoint::at(a), EndPoint::fixed(), 2e5, 50.0);
  s.add<SpringDamper>(EndPoint::at(b), EndPoint::fixed(), 5e4, 10.0);
  s.add<Maxwell>(a, b, 3e5, 2e3);
  s.add<ExternalForce>(b, make_harmonic(300.0, 12.0));
  return integrate(s, 1.0, a, b, kind, reduced);  // wheel: a, rail: b
}

TEST(LinearSolver, ReducedNewtonMatrixWithInternalVariablesGivesTheDenseRun) {
  const RiderRun reduced = run_maxwell(LinearSolverKind::klu, true);
  const RiderRun dense = run_maxwell(LinearSolverKind::dense, false);

  ASSERT_TRUE(reduced.summary.ok()) << reduced.summary.report();
  ASSERT_TRUE(dense.summary.ok()) << dense.summary.report();
  // Both masses move: a sags under gravity (about 200 g / 5e5 = 3.9 mm with the link), b
  // is driven.
  EXPECT_GT(max_abs(dense.wheel), 1e-3);
  EXPECT_GT(max_abs(dense.rail), 1e-4);
  EXPECT_LT(max_difference(reduced.wheel, dense.wheel), 1e-5 * max_abs(dense.wheel));
  EXPECT_LT(max_difference(reduced.rail, dense.rail), 1e-5 * max_abs(dense.rail));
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
