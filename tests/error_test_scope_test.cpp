// A DOF taken out of IDA's local error test (System::exclude_from_error_test) no longer
// drives the step size; the DOFs left in the test keep their accuracy.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "railquake/integrators/ida.h"
#include "test_support.h"
#include "two_oscillators.h"

namespace railquake {
namespace {

constexpr double kPi = std::numbers::pi;

using testing::TwoOscillators;  // tests/two_oscillators.h

struct ScopeRun {
  RunSummary summary;
  double max_slow_error = 0.0;
};

ScopeRun run(bool with_fast, bool fast_in_test) {
  TwoOscillators m(with_fast);
  if (with_fast && !fast_in_test) m.s.exclude_from_error_test(m.fast);
  Assembler a(m.s);
  testing::State st(a);
  IdaOptions o;
  o.t_end = 2.0;
  o.output_interval = 1e-3;
  o.rtol = 1e-6;
  o.atol = 1e-9;
  testing::Recorder rec({a.q_index(m.slow)});
  ScopeRun out;
  out.summary = IdaIntegrator(o).run(a, st.y, st.yp, &rec);
  const double w = 2.0 * kPi, zeta = 0.02, wd = w * std::sqrt(1.0 - zeta * zeta);
  for (std::size_t i = 0; i < rec.values.size(); ++i) {
    const double t = rec.times[i];
    const double exact = 0.01 * std::exp(-zeta * w * t) * (std::cos(wd * t) + zeta * w / wd * std::sin(wd * t));
    out.max_slow_error = std::max(out.max_slow_error, std::abs(rec.values[i][0] - exact));
  }
  return out;
}

TEST(ErrorTestScope, AnExcludedDofNoLongerDrivesTheStepAndTheTestedOnesKeepTheirAccuracy) {
  EXPECT_TRUE(TwoOscillators(true).s.in_error_test(1));  // every DOF is in the test by default
  const ScopeRun alone = run(false, false), tested = run(true, true), excluded = run(true, false);
  ASSERT_TRUE(alone.summary.ok()) << alone.summary.report();
  ASSERT_TRUE(tested.summary.ok()) << tested.summary.report();
  ASSERT_TRUE(excluded.summary.ok()) << excluded.summary.report();
  std::printf("steps: slow alone %ld, fast in the test %ld, fast out of it %ld; slow error %.3g / %.3g / %.3g m\n",
              static_cast<long>(alone.summary.steps), static_cast<long>(tested.summary.steps),
              static_cast<long>(excluded.summary.steps), alone.max_slow_error, tested.max_slow_error,
              excluded.max_slow_error);
  // The fast DOF in the test forces its steps (measured: see the failure message).
  EXPECT_GT(tested.summary.steps, 4 * excluded.summary.steps)
      << tested.summary.steps << " tested, " << excluded.summary.steps << " excluded";
  // Out of the test, the run takes about the slow one's own steps: IDA's masked norm still
  // divides by both components (a factor sqrt(2) on the slow one's weight), so not the same
  // number; 1.5x and a few dozen bound that (the measured counts are in the message).
  EXPECT_LT(excluded.summary.steps, 1.5 * alone.summary.steps + 30)
      << excluded.summary.steps << " excluded, " << alone.summary.steps << " alone";
  // The slow one stays as accurate as alone. IDA bounds the local error; the global error
  // of its 2 s (mostly phase) is 6.3e-6 m alone (measured), 6e-4 of the 10 mm amplitude.
  // Out of the test beside the fast one: within 1.5x that (the sqrt(2) above loosens its
  // effective tolerance), and nowhere near the amplitude a wrong exclusion would give.
  EXPECT_LT(alone.max_slow_error, 1e-3 * 0.01) << alone.max_slow_error;
  EXPECT_LT(excluded.max_slow_error, 1.5 * alone.max_slow_error)
      << excluded.max_slow_error << " excluded, " << alone.max_slow_error << " alone, " << tested.max_slow_error
      << " with the fast one in the test";
}

}  // namespace
}  // namespace railquake
