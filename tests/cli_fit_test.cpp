// railquake fit COUNTS.csv as a user runs it: Baker's example, the JSON, a bad file.
#include <gtest/gtest.h>

#include <fstream>

#include "cli_support.h"

namespace railquake {
namespace {

class CliFit : public testing::CliFixture {};

TEST_F(CliFit, BakersExamplePrintsTheFitAndWritesJson) {
  const std::string counts = std::string(RAILQUAKE_SOURCE_DIR) + "/tests/data/reference/baker2015_example.csv";
  const testing::CliResult r = run("fit '" + counts + "' --bootstrap 50 --seed 3 --out '" + (dir_ / "out").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  // theta 1.0761, beta 0.4292 (the reference README; the library test holds them to 1e-3).
  EXPECT_NE(r.out.find("maximum likelihood (binomial): median 1.07"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("zeta 0.42"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("95% (bootstrap)"), std::string::npos) << r.out;
  const std::string json = testing::read_file(dir_ / "out" / "fit.json");
  EXPECT_NE(json.find("\"maximum_likelihood\": {\"median\": 1.07"), std::string::npos) << json;
  EXPECT_NE(json.find("\"least_squares\""), std::string::npos);
}

TEST_F(CliFit, BadCountsExitTwoWithTheLocatedMessage) {
  const auto bad = dir_ / "bad.csv";
  std::ofstream(bad) << "im,n,failures\n0.2,40,0\n0.3,40,41\n";
  const testing::CliResult r = run("fit '" + bad.string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(bad.string() + ":3:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("[range]"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace railquake
