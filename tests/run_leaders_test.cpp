// IdaOptions::count_leaders: the summary names the entries of y that set IDA's steps (the
// largest weighted local-error estimate on each accepted step) and those that failed its
// Newton iterations (the largest weighted correction of each failing iteration), and the
// run is the same to the bit. Judged on models whose answer is known by construction.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "railquake/elements/external_force.h"
#include "railquake/elements/gap_spring.h"
#include "railquake/elements/point_mass.h"
#include "railquake/elements/spring_damper.h"
#include "railquake/integrators/ida.h"
#include "test_support.h"
#include "two_oscillators.h"

namespace railquake {
namespace {

constexpr double kPi = std::numbers::pi;

std::int64_t total(const std::vector<LeaderCount>& l) {
  std::int64_t n = 0;
  for (const LeaderCount& x : l) n += x.count;
  return n;
}

std::int64_t count_of(const std::vector<LeaderCount>& l, const std::string& entry) {
  for (const LeaderCount& x : l)
    if (x.entry == entry) return x.count;
  return 0;
}

// IDA from t = 0 to t_end on the system (its initial state); the final y in y_end.
RunSummary run_ida(System& s, double t_end, double rtol, double atol, bool count_leaders,
                   std::vector<double>* y_end = nullptr) {
  Assembler a(s);
  testing::State st(a);
  IdaOptions o;
  o.t_end = t_end;
  o.rtol = rtol;
  o.atol = atol;
  o.count_leaders = count_leaders;
  const RunSummary r = IdaIntegrator(o).run(a, st.y, st.yp);
  if (y_end) *y_end = st.y;
  return r;
}

// The two oscillators of tests/two_oscillators.h, 1 Hz ("slow") and 400 Hz driven at 300 Hz
// ("fast"): resolved to rtol, the fast one's local error is the larger on every step (the
// ErrorTestScope test measures the steps it forces: 184 855 against 1 260).
RunSummary oscillators(bool fast_in_test, bool count, std::vector<double>* y_end = nullptr) {
  testing::TwoOscillators m(true);
  if (!fast_in_test) m.s.exclude_from_error_test(m.fast);
  return run_ida(m.s, 0.5, 1e-6, 1e-9, count, y_end);
}

TEST(RunLeaders, TheFastOscillatorSetsTheStepsInTheTestAndNeverOutOfIt) {
  std::vector<double> y_plain, y_counted;
  const RunSummary plain = oscillators(true, false, &y_plain);
  const RunSummary tested = oscillators(true, true, &y_counted);
  const RunSummary excluded = oscillators(false, true);
  ASSERT_TRUE(plain.ok()) << plain.report();
  ASSERT_TRUE(tested.ok()) << tested.report();
  ASSERT_TRUE(excluded.ok()) << excluded.report();
  std::printf("fast in the test: %ld steps, %ld led by fast; out of it: %ld steps, %ld led by slow\n",
              static_cast<long>(tested.steps), static_cast<long>(count_of(tested.step_leaders, "fast")),
              static_cast<long>(excluded.steps), static_cast<long>(count_of(excluded.step_leaders, "slow")));
  // Off by default, and counting changes nothing: the same steps and the same final state
  // to the bit.
  EXPECT_TRUE(plain.step_leaders.empty());
  EXPECT_TRUE(plain.newton_failure_leaders.empty());
  EXPECT_EQ(plain.steps, tested.steps);
  ASSERT_EQ(y_plain.size(), y_counted.size());
  for (std::size_t i = 0; i < y_plain.size(); ++i) EXPECT_EQ(y_plain[i], y_counted[i]) << "entry " << i;
  // Every accepted step has exactly one leader.
  EXPECT_EQ(total(tested.step_leaders), tested.steps);
  EXPECT_EQ(total(excluded.step_leaders), excluded.steps);
  // The default scope tests displacements only, so velocities never lead.
  for (const RunSummary* r : {&tested, &excluded})
    for (const LeaderCount& l : r->step_leaders) EXPECT_EQ(l.entry.find('\''), std::string::npos) << l.entry;
  // In the test, the fast one sets the steps: all but the first few (IDA's start-up at order
  // 1 from a tiny step, where both errors are near zero) -- 99 % bounds that with margin
  // (measured: 46 295 of 46 296).
  EXPECT_GT(count_of(tested.step_leaders, "fast"), 0.99 * static_cast<double>(tested.steps)) << tested.report();
  // Out of it, it cannot lead a single step: the slow one leads them all (exact).
  EXPECT_EQ(count_of(excluded.step_leaders, "fast"), 0);
  EXPECT_EQ(count_of(excluded.step_leaders, "slow"), excluded.steps);
  EXPECT_NE(tested.report().find("step set by     fast"), std::string::npos) << tested.report();
}

// A 1 kg ball dropped from 50 mm onto a stiff floor (a gap spring of 1e7 N/m, no kink
// location): each landing and each lift-off leaves IDA with the Jacobian of the other side
// of the kink, and Newton fails on it. Beside it, uncoupled, a smooth linear 1 Hz oscillator,
// on which Newton converges (linear, its rate set only by IDA's bounded cj ratio).
RunSummary bouncing() {
  System s;
  const DofId ball = s.add_dof("ball", 0.05);
  s.add<PointMass>(ball, 1.0, 0.0);
  s.add<ExternalForce>(ball, make_constant(-9.81));
  s.add<GapSpring>(EndPoint::at(ball), EndPoint::fixed(), 0.0, 0.0, 1e7, GapSide::negative, 300.0);
  const DofId calm = s.add_dof("calm", 0.01);
  s.add<PointMass>(calm, 1.0, 0.0);
  s.add<SpringDamper>(EndPoint::at(calm), EndPoint::fixed(), std::pow(2.0 * kPi, 2), 0.0);
  return run_ida(s, 2.0, 1e-5, 1e-8, true);
}

TEST(RunLeaders, NewtonFailuresAreLedByTheBouncingBallNotTheSmoothOscillator) {
  const RunSummary r = bouncing();
  ASSERT_TRUE(r.ok()) << r.report();
  ASSERT_GT(r.nonlinear_failures, 0) << r.report();  // the model's point: it must fail somewhere
  std::printf("%ld steps, %ld Newton failures: %ld led by ball, %ld by ball'\n", static_cast<long>(r.steps),
              static_cast<long>(r.nonlinear_failures), static_cast<long>(count_of(r.newton_failure_leaders, "ball")),
              static_cast<long>(count_of(r.newton_failure_leaders, "ball'")));
  // Each failure has one leader: the count equals SUNDIALS' (which also counts failures of a
  // rejected residual, none here).
  EXPECT_EQ(r.rejected_residuals, 0);
  EXPECT_EQ(total(r.newton_failure_leaders), r.nonlinear_failures) << r.report();
  // The leaders are the ball's entries (a wrong index would name the oscillator's); measured:
  // 69 failures, 66 led by the ball's velocity, 3 by its displacement.
  EXPECT_EQ(count_of(r.newton_failure_leaders, "ball") + count_of(r.newton_failure_leaders, "ball'"),
            r.nonlinear_failures)
      << r.report();
  EXPECT_NE(r.report().find("failures led by ball"), std::string::npos) << r.report();
  // The JSON summary carries both lists.
  const std::string j = r.to_json();
  EXPECT_NE(j.find("\"step_leaders\":[{\"entry\":"), std::string::npos) << j;
  EXPECT_NE(j.find("\"newton_failure_leaders\":[{\"entry\":\"ball"), std::string::npos) << j;
}

TEST(RunLeaders, GroupingSumsNamesThatDifferInTheirDigits) {
  const std::vector<LeaderCount> g = group_leaders(
      {{"rail.L.y.r193'", 4}, {"car3.ws2.roll", 5}, {"slow", 1}, {"car1.ws4.roll", 7}, {"car12.ws1.z'", 4}});
  ASSERT_EQ(g.size(), 4u);
  EXPECT_EQ(g[0].entry, "car#.ws#.roll");
  EXPECT_EQ(g[0].count, 12);
  // Ties by name, whatever the input order: "car#.ws#.z'" before "rail.L.y.r#'".
  EXPECT_EQ(g[1].entry, "car#.ws#.z'");
  EXPECT_EQ(g[2].entry, "rail.L.y.r#'");
  EXPECT_EQ(g[3].entry, "slow");
}

}  // namespace
}  // namespace railquake
