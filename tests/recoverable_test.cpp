// The three-way callback return: a component that reports a recoverable failure (here a
// Hertz spring compressed past its physical limit) makes IDA retry with a shorter step and
// Newmark halve its step; a limit the true solution itself violates ends the run with
// solver_failure and a message, never a crash or a silently accepted state.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "railquake/contact/hertz_spring.h"
#include "railquake/elements/point_mass.h"
#include "railquake/integrators/ida.h"
#include "railquake/integrators/newmark.h"
#include "test_support.h"

namespace railquake {
namespace {

constexpr double kG = 4.42e-8, kMass = 2000.0, kSpeed = 0.5;  // wheelset landing at 0.5 m/s

// Maximum compression of an undamped Hertz impact (energy balance):
// 1/2 m v^2 = (2/5) d^(5/2) / G^(3/2)  ->  d = (5/4 m v^2 G^(3/2))^(2/5)
double max_compression() { return std::pow(1.25 * kMass * kSpeed * kSpeed * std::pow(kG, 1.5), 0.4); }

System landing(double limit) {
  System s;
  const DofId w = s.add_dof("wheel", 1e-4, -kSpeed);  // 0.1 mm above the rail, falling
  s.add<PointMass>(w, kMass);
  s.add<HertzSpring>(EndPoint::at(w), EndPoint::fixed(), kG, 0.0, limit);
  return s;
}

// IDA on the landing with the spring's limit at `limit`; the final state in y_end.
RunSummary ida_landing(double limit, const IdaOptions& o, std::vector<double>* y_end = nullptr) {
  System s = landing(limit);
  Assembler a(s);
  testing::State st(a);
  const RunSummary sum = IdaIntegrator(o).run(a, st.y, st.yp);
  if (y_end) *y_end = st.y;
  return sum;
}

struct Peak final : Observer {
  double min_q = 0.0;
  bool on_output(double, std::span<const double> y, std::span<const double>) override {
    min_q = std::min(min_q, y[0]);
    return true;
  }
};

TEST(Recoverable, IdaRetriesShorterStepsNearTheLimit) {
  const double dmax = max_compression();  // 0.51 mm
  System s = landing(1.02 * dmax);        // the limit is 2 % above the true peak
  Assembler a(s);
  testing::State st(a);
  IdaOptions o;
  o.t_end = 2e-3;
  o.output_interval = 1e-6;
  o.rtol = 1e-8;
  o.atol = 1e-12;
  o.max_order = 5;
  o.error_test = ErrorTestScope::all;
  // A first try as long as the whole impact: its predictor q0 + h v0 = 0.1 - 1.0 mm is
  // 0.9 mm into the spring, past the 0.52 mm limit, so the spring rejects it and IDA must
  // cut the step (a first try of 0.1 mm / 0.5 m/s = 0.2 ms or less never reaches the limit:
  // with 1e-4 s this test once passed without a single rejection).
  o.initial_step = 2e-3;
  Peak peak;
  const RunSummary sum = IdaIntegrator(o).run(a, st.y, st.yp, &peak);
  ASSERT_TRUE(sum.ok()) << sum.report();
  // The spring did reject states (recoverable), and IDA went on past them to the end.
  EXPECT_GT(sum.rejected_residuals, 0) << sum.report();
  EXPECT_GT(sum.nonlinear_failures + sum.error_test_failures, 0) << sum.report();
  EXPECT_DOUBLE_EQ(sum.t_final, o.t_end);
  // The closed form of the energy balance: rtol 1e-8 gives 1e-6 relative on the peak.
  EXPECT_NEAR(-peak.min_q, dmax, 1e-6 * dmax);
}

TEST(Recoverable, NewmarkHalvesOnRecoverableFailure) {
  const double dmax = max_compression();
  System s = landing(1.02 * dmax);
  Assembler a(s);
  testing::State st(a);
  NewmarkOptions o;
  o.t_end = 8e-3;
  o.step = 2e-3;  // the predictor q + h v compresses 0.9 mm, past the 0.52 mm limit: halve
  o.max_halvings = 12;
  o.force_tolerance = 1e-3;
  const RunSummary sum = NewmarkIntegrator(o).run(a, st.y, st.yp);
  ASSERT_TRUE(sum.ok()) << sum.report();
  EXPECT_GT(sum.rejected_residuals, 0) << sum.report();
  EXPECT_GT(sum.step_halvings, 0) << sum.report();
}

TEST(Recoverable, ALimitBelowThePhysicalPeakFailsCleanly) {
  System s = landing(0.5 * max_compression());
  Assembler a(s);
  testing::State st(a);
  IdaOptions o;
  o.t_end = 2e-3;
  o.min_step = 1e-9;  // else IDA creeps towards the limit with ever shorter steps
  const RunSummary ida = IdaIntegrator(o).run(a, st.y, st.yp);
  EXPECT_EQ(ida.reason, TerminationReason::solver_failure);
  EXPECT_NE(ida.message.find("IDA_"), std::string::npos) << ida.message;

  System s2 = landing(0.5 * max_compression());
  Assembler a2(s2);
  testing::State st2(a2);
  NewmarkOptions n;
  n.t_end = 2e-3;
  n.step = 1e-5;
  n.max_halvings = 4;
  const RunSummary nm = NewmarkIntegrator(n).run(a2, st2.y, st2.yp);
  EXPECT_EQ(nm.reason, TerminationReason::solver_failure);
  EXPECT_NE(nm.message.find("recoverable"), std::string::npos) << nm.message;
  // The failure names the component that rejected the state, with its index in the system.
  EXPECT_NE(nm.message.find("(hertz_spring #"), std::string::npos) << nm.message;
}

// Without min_step, IDA creeps towards the limit that the true solution violates; the stall
// check ends it once a block of stall_steps steps has advanced less than stall_advance, at a
// step count that is a multiple of stall_steps, with a message that says so.
TEST(Recoverable, AStallEndsACreepingRun) {
  const double limit = 0.5 * max_compression();
  IdaOptions o;
  o.t_end = 2e-3;
  o.max_steps = 200'000;
  const RunSummary creep = ida_landing(limit, o);
  ASSERT_EQ(creep.reason, TerminationReason::solver_failure) << creep.report();
  // The creep itself: far more steps than the stall block below before IDA gives up.
  ASSERT_GT(creep.steps, 2000) << creep.report();

  o.stall_steps = 500;
  o.stall_advance = 1e-5;  // the impact takes ~1 ms: 500 steps that advance < 10 us are a crawl
  const RunSummary stalled = ida_landing(limit, o);
  ASSERT_EQ(stalled.reason, TerminationReason::solver_failure) << stalled.report();
  EXPECT_NE(stalled.message.find("stalled"), std::string::npos) << stalled.message;
  EXPECT_EQ(stalled.steps % o.stall_steps, 0) << stalled.report();
  EXPECT_LT(stalled.steps, creep.steps) << stalled.report();
  std::printf("creeping: %ld steps (%s); with the stall check: %ld steps (%s)\n", static_cast<long>(creep.steps),
              creep.message.c_str(), static_cast<long>(stalled.steps), stalled.message.c_str());
  EXPECT_TRUE(std::isfinite(stalled.t_final));
}

// A run that does not stall is the same to the bit with the check on (it only reads t).
TEST(Recoverable, TheStallCheckLeavesARunThatProgressesUnchanged) {
  auto run = [](long stall_steps, std::vector<double>& y_end) {
    IdaOptions o;
    o.t_end = 2e-3;
    o.rtol = 1e-8;
    o.atol = 1e-12;
    o.stall_steps = stall_steps;
    o.stall_advance = stall_steps > 0 ? 1e-14 : 0.0;  // IDA starts at steps of ~1e-12 s: never fires
    return ida_landing(1.02 * max_compression(), o, &y_end);
  };
  std::vector<double> y0, y1;
  const RunSummary off = run(0, y0), on = run(3, y1);
  ASSERT_TRUE(off.ok()) << off.report();
  ASSERT_TRUE(on.ok()) << on.report();
  EXPECT_GT(off.steps, 3 * 3);  // the check ran a few times
  EXPECT_EQ(off.steps, on.steps);
  EXPECT_EQ(off.residual_evaluations, on.residual_evaluations);
  EXPECT_EQ(y0, y1);
}

TEST(Recoverable, TheStallOptionsValidate) {
  IdaOptions o;
  std::string why;
  o.stall_steps = -1;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("stall_steps"), std::string::npos) << why;
  o.stall_steps = 100;
  o.stall_advance = 0.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("stall_advance must be > 0"), std::string::npos) << why;
  o.stall_advance = std::nan("");
  EXPECT_FALSE(o.IsValid(&why));
  o.stall_advance = 1e-3;
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.stall_steps = 0;
  o.stall_advance = 0.0;
  EXPECT_TRUE(o.IsValid(&why)) << why;
}

}  // namespace
}  // namespace railquake
