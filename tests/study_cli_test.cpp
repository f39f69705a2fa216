// `railquake study` for every kind (issue 17): a line-response study (two recorded motions,
// 2 s of the model line) through `study plan|run|status|report`, on one and two threads,
// resumed with nothing left to run, and through its alias `railquake line-response`: the
// same result files apart from the wall times. A file of no known kind, or an option of
// another kind, is one message and exit 2. (The fragility and shake-table kinds under kill
// -9 and MPI: tests/slow/study_engine_test.cpp.)
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include "cli_support.h"

namespace railquake {
namespace {

namespace fs = std::filesystem;
using testing::CliFixture;
using testing::read_file;

const std::string kSource = RAILQUAKE_SOURCE_DIR;

class StudyCli : public CliFixture {
 protected:
  std::string line_response_study() const {
    const auto path = dir_ / "lr.yaml";
    std::ofstream(path) << "study: line_response\nname: lr\nline: " << kSource << "/models/line_6300.csv\nmotions:\n"
                        << "  - {name: elcentro, record: " << kSource
                        << "/tests/data/records/elcentro_1940_ns_chopra.AT2, pga_gal: 400}\n"
                        << "  - {name: chinohills, record: " << kSource
                        << "/tests/data/records/chinohills_2008_rsn8883_360.AT2, pga_gal: 300}\n"
                        << "structure: {law: trilinear, yaw: true}\nt_end: 2.0\n";
    return path.string();
  }
  // The three result files without the wall and CPU times (they differ between runs).
  std::string results(const std::string& out) const {
    static const std::regex timing("\"(wall_seconds|cpu_seconds)\": ?[-+.0-9e]+");
    return read_file(dir_ / out / "line_response_blocks.csv") + read_file(dir_ / out / "line_response_joints.csv") +
           std::regex_replace(read_file(dir_ / out / "line_response.json"), timing, "");
  }
};

TEST_F(StudyCli, ALineResponseStudyRunsThroughTheEngineAndResumes) {
  const std::string file = line_response_study();
  const auto plan = run("study plan '" + file + "' --out '" + (dir_ / "one").string() + "'");
  ASSERT_EQ(plan.exit_code, 0) << plan.err;
  EXPECT_NE(plan.out.find("elcentro  "), std::string::npos) << plan.out;
  EXPECT_NE(plan.out.find("2 case(s)"), std::string::npos) << plan.out;

  const auto one = run("study run '" + file + "' --out '" + (dir_ / "one").string() + "' --jobs 1 --no-plot");
  ASSERT_EQ(one.exit_code, 0) << one.out << one.err;
  EXPECT_NE(one.out.find("ran 2 case(s)"), std::string::npos) << one.out;
  const std::string reference = results("one");
  EXPECT_NE(reference.find("elcentro"), std::string::npos);
  EXPECT_NE(reference.find("chinohills"), std::string::npos);

  const auto two = run("study run '" + file + "' --out '" + (dir_ / "two").string() + "' --jobs 2 --no-plot");
  ASSERT_EQ(two.exit_code, 0) << two.err;
  EXPECT_EQ(results("two"), reference);

  // Again into the same store: nothing run, the same files.
  const auto again = run("study run '" + file + "' --out '" + (dir_ / "one").string() + "' --jobs 2 --no-plot");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.out.find("ran 0 case(s)"), std::string::npos) << again.out;
  EXPECT_NE(again.out.find("2 from the store"), std::string::npos) << again.out;
  EXPECT_EQ(results("one"), reference);

  const auto status = run("study status '" + file + "' --out '" + (dir_ / "one").string() + "'");
  ASSERT_EQ(status.exit_code, 0) << status.err;
  EXPECT_NE(status.out.find("2 case(s): 2 done, 0 failed, 0 interrupted, 0 stale, 0 missing"), std::string::npos)
      << status.out;

  fs::remove(dir_ / "one" / "line_response.json");
  const auto report = run("study report '" + file + "' --out '" + (dir_ / "one").string() + "' --no-plot");
  ASSERT_EQ(report.exit_code, 0) << report.err;
  EXPECT_EQ(results("one"), reference) << "the report rewrote its files from the store";

  const auto alias = run("line-response '" + file + "' --out '" + (dir_ / "alias").string() + "' --no-plot");
  ASSERT_EQ(alias.exit_code, 0) << alias.err;
  EXPECT_EQ(results("alias"), reference);
}

TEST_F(StudyCli, AStudyOfAnotherKindOrAnUnknownKindIsRefused) {
  const std::string file = line_response_study();
  // One store, one kind: a shake-table study cannot fill a line-response study's store.
  ASSERT_EQ(run("study run '" + file + "' --out '" + (dir_ / "s").string() + "' --no-plot").exit_code, 0);
  std::ofstream(dir_ / "st.yaml") << "study: shake_table\nvehicle: " << kSource
                                  << "/models/vehicle_shinkansen.yaml\nspeeds_kmh: [0]\nfrequencies_hz: [2.0]\n";
  const auto mixed = run("study run '" + (dir_ / "st.yaml").string() + "' --out '" + (dir_ / "s").string() + "' --no-plot");
  EXPECT_EQ(mixed.exit_code, 1) << mixed.out << mixed.err;
  EXPECT_NE(mixed.err.find("holds a line_response study, not a shake_table study"), std::string::npos) << mixed.err;

  std::ofstream(dir_ / "bad.yaml") << "study: fragilty\nname: x\n";
  const auto bad = run("study plan '" + (dir_ / "bad.yaml").string() + "'");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("bad.yaml:1:8: error: 'study' must be one of fragility, shake_table, line_response, got "
                         "'fragilty' (did you mean 'fragility'?) [enum]"),
            std::string::npos)
      << bad.err;
  std::ofstream(dir_ / "none.yaml") << "name: x\n";
  const auto none = run("study run '" + (dir_ / "none.yaml").string() + "'");
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("'study' is required"), std::string::npos) << none.err;

  const auto sub = run("study run '" + file + "' --sub-cases 3 --out '" + (dir_ / "t").string() + "'");
  EXPECT_EQ(sub.exit_code, 2);
  EXPECT_NE(sub.err.find("--sub-cases: a line-response study has no sub cases"), std::string::npos) << sub.err;
}

}  // namespace
}  // namespace railquake
