// PGA_L by the paper's stepwise increase and by the bracketing search (study/pga_limit.h):
// on a test case the two agree to within the step, and bracketing needs fewer runs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "railquake/seismic/motion_processing.h"
#include "railquake/study/pga_limit.h"
#include "../structure_support.h"

namespace railquake {
namespace {

using testing::burst;

TEST(PgaLimit, StepwiseAndBracketingAgreeWithinTheStep) {
  // One car standing on a stiff viaduct (kh 1.5, Teq 0.3 s), a 2 Hz burst of 6 cycles,
  // levels 100-1500 gal every 100 gal: the standing car's 2 Hz limit is near 580 gal on
  // the shake table. Derailment and deviation PGA_L from both searches within one step.
  const Line line = testing::uniform_line(3, false, 1.5, 0.3);
  const GroundMotion g = burst(1.0, 2.0, 6.0, 0.5, 6.0);
  CoupledRunOptions run;
  run.cars = 1;
  run.speed = 0.0;
  run.section_margin = 10.0;
  run.run_length = 50.0;
  run.lead_time = 1.5;
  run.tail_time = 2.5;
  run.post.guide = GuideDevice::none;  // so that deviation has a limit on the grid
  const std::vector<SubCase> plan = plan_sub_cases(line, 25.0, 1, 1);
  const SubCase& sc = plan[1];  // the middle block's unit
  PgaSearchOptions s;
  s.pga_min = 1.0;
  s.pga_max = 15.0;
  s.step = 1.0;
  SubCaseResult r[2];
  for (int k = 0; k < 2; ++k) {
    s.method = k == 0 ? PgaSearch::stepwise : PgaSearch::bracketing;
    r[k] = search_pga_limit(line, g, 2.0, sc, run, s);
    ASSERT_TRUE(r[k].failure.empty()) << r[k].failure;
    ASSERT_EQ(r[k].units.size(), 1u);
    std::printf("%s: derailment %.0f gal, deviation %.0f gal, %zu runs, %.1f s\n", to_string(s.method),
                100 * r[k].units[0].pga_derailment, 100 * r[k].units[0].pga_deviation, r[k].runs.size(),
                r[k].wall_seconds);
  }
  const UnitLimit &a = r[0].units[0], &b = r[1].units[0];
  ASSERT_FALSE(std::isinf(a.pga_derailment));
  EXPECT_NEAR(a.pga_derailment, b.pga_derailment, s.step + 1e-9);
  EXPECT_NEAR(a.pga_deviation, b.pga_deviation, s.step + 1e-9);
  EXPECT_GE(a.pga_deviation, a.pga_derailment);
  EXPECT_LT(r[1].runs.size(), r[0].runs.size());
  // Stepwise: every level below the limit was run and did not derail.
  for (const SearchRun& run_k : r[0].runs)
    if (run_k.pga < a.pga_derailment - 1e-9) EXPECT_EQ(run_k.derailed, 0);
}

}  // namespace
}  // namespace railquake
