// Static and modal analysis of an extracted section: under a uniform seismic coefficient
// equal to kh every block stands at its yield displacement (KINSOL on the skeleton); the
// track does not change a uniform section's statics (the rails move with the deck); each
// block's initial period is Teq sqrt(yield_secant_ratio); the shipped line's sections are
// well formed; `railquake line generate --seed 1` reproduces models/line_6300.csv.
#include <gtest/gtest.h>

#include <cmath>

#include "cli_support.h"
#include "structure_support.h"
#include "railquake/io/line_file.h"
#include "railquake/study/section_analysis.h"

namespace railquake {
namespace {

// kh 0.7, Teq 0.8 s, girders between the frames.
Line uniform(int n) { return testing::uniform_line(n, true, 0.7, 0.8); }

// KINSOL's residual tolerance (StaticOptions) on forces of ~4 MN: 1e-9 relative is loose.
TEST(SectionAnalysis, AtItsYieldCoefficientEveryBlockStandsAtItsYieldDisplacement) {
  SectionAnalysisOptions o;
  o.seismic_coefficient = 0.7;
  const SectionReport r = analyse_section(uniform(8), 60.0, 160.0, o);
  ASSERT_TRUE(r.statics.ok()) << r.statics.report();
  ASSERT_TRUE(r.modal_message.empty()) << r.modal_message;
  ASSERT_GE(r.blocks.size(), 4u);
  for (const auto& b : r.blocks) {
    SCOPED_TRACE(b.id);
    if (b.type != BlockType::rigid_frame) continue;
    // dy = kh g (Teq / 2 pi)^2 on the block's mass with its girder shares.
    const double dy = 0.7 * kStandardGravity * std::pow(0.8 / (2 * std::numbers::pi), 2);
    EXPECT_NEAR(b.static_displacement / dy, 1.0, 1e-9);
    EXPECT_NEAR(b.skeleton_displacement / dy, 1.0, 1e-12);
    // Initial (uncracked) period: Ky = 0.38 K1 -> T1 = Teq sqrt(0.38); eigenvalues to 1e-9.
    EXPECT_NEAR(b.period / (0.8 * std::sqrt(0.38)), 1.0, 1e-9);
  }
}

// A coefficient of 1e200 overflows the residual: KINSOL's line search evaluated it without
// end (issue 16). Now the statics fail, with the reason, in a bounded number of calls (a
// regression would hang here until ctest's timeout).
TEST(SectionAnalysis, AnOverflowingLoadFailsInsteadOfSpinning) {
  SectionAnalysisOptions o;
  o.seismic_coefficient = 1e200;
  const SectionReport r = analyse_section(uniform(8), 60.0, 160.0, o);
  EXPECT_EQ(r.statics.reason, TerminationReason::solver_failure) << r.statics.report();
  EXPECT_TRUE(r.statics.message.find("not finite") != std::string::npos ||
              r.statics.message.find("residual evaluations") != std::string::npos)
      << r.statics.message;
}

// With the rails on a uniform section, every deck point moves the same: the rails follow
// rigidly and add nothing; to KINSOL's tolerance (1e-6: the track adds 6000 DOFs whose
// residual round-off sums into the blocks' rows).
TEST(SectionAnalysis, TrackDoesNotChangeAUniformSectionsStatics) {
  SectionAnalysisOptions o;
  o.seismic_coefficient = 0.3;
  const SectionReport bare = analyse_section(uniform(6), 40.0, 120.0, o);
  o.track = true;
  const SectionReport with = analyse_section(uniform(6), 40.0, 120.0, o);
  ASSERT_TRUE(with.statics.ok()) << with.statics.report();
  EXPECT_GT(with.dofs, 1000);
  ASSERT_EQ(bare.blocks.size(), with.blocks.size());
  for (std::size_t i = 0; i < bare.blocks.size(); ++i) {
    if (bare.blocks[i].type != BlockType::rigid_frame) continue;
    EXPECT_NEAR(with.blocks[i].static_displacement / bare.blocks[i].static_displacement, 1.0, 1e-6) << i;
  }
}

TEST(SectionAnalysis, ShippedLineSectionsAreWellFormed) {
  const Line line = load_line(std::string(RAILQUAKE_SOURCE_DIR) + "/models/line_6300.csv");
  for (double x : {300.0, 1700.0, 3700.0, 6000.0}) {
    SCOPED_TRACE(x);
    const Line s = extract_section(line, x, x + 700.0);
    const auto problem = check_line(s);
    EXPECT_FALSE(problem.has_value()) << problem->row << ": " << problem->message;
    EXPECT_EQ(s.blocks.front().type, BlockType::pre_run);
    EXPECT_EQ(s.blocks.back().type, BlockType::post_run);
  }
}

class LineCli : public testing::CliFixture {};

TEST_F(LineCli, GenerateSeedOneReproducesTheShippedLine) {
  const auto out = dir_ / "line.csv";
  const testing::CliResult r = run("line generate --seed 1 --out '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(testing::read_file(out), testing::read_file(std::string(RAILQUAKE_SOURCE_DIR) + "/models/line_6300.csv"));
}

TEST_F(LineCli, SectionReportsBlocksAndABadLineExitsTwo) {
  testing::CliResult r = run(std::string("section --line '") + RAILQUAKE_SOURCE_DIR +
                             "/models/line_6300.csv' --from 1700 --to 1800 --seismic-coefficient 0.6");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("statics (KINSOL) under c = 0.6: completed"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("RF046"), std::string::npos);
  r = run("section --line '" + (dir_ / "none.csv").string() + "' --from 0 --to 10");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("[file-not-readable]"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace railquake
