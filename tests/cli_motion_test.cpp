// railquake motion info | spectrum | synth, run as a user would: outputs, exit codes, the
// message of a bad record or target, and a synthesised wave that reads back exactly.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "cli_support.h"
#include "railquake/io/record_reader.h"

namespace railquake {
namespace {

namespace fs = std::filesystem;
using testing::CliFixture;
using testing::CliResult;
using testing::read_file;

std::string record(const std::string& name) {
  return std::string(RAILQUAKE_SOURCE_DIR) + "/tests/data/records/" + name;
}

class CliMotion : public CliFixture {
 protected:
  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p;
  }
};

TEST_F(CliMotion, InfoWritesTheMeasuresAndTheDominanceTime) {
  const fs::path out = dir_ / "out";
  const CliResult r = run("motion info '" + record("knet_AOM0081801241951.NS") + "' --out '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("header peak 36.185 gal; as read 36.1851 gal"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("dominance time"), std::string::npos);
  const std::string json = read_file(out / "knet_AOM0081801241951_info.json");
  EXPECT_NE(json.find("\"format\": \"K-NET ASCII\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"dominance\": {\"time_s\": "), std::string::npos);
  EXPECT_NE(json.find("\"header_pga_m_s2\": 0.36185"), std::string::npos);
}

TEST_F(CliMotion, BadRecordExitsTwoWithTheLocatedMessageAndWritesNothing) {
  const fs::path bad = write("cut.AT2", "a\nb\nc\nNPTS= 5, DT= .01 SEC\n1 2 3\n");
  const fs::path out = dir_ / "out";
  CliResult r = run("motion info '" + bad.string() + "' --out '" + out.string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, bad.string() + ":5:6: error: PEER AT2: truncated: 3 values, but NPTS = 5 (line 4) [truncated]\n");
  EXPECT_FALSE(fs::exists(out));
  // A two-column file needs its unit: no guess.
  r = run("motion spectrum '" + record("northridge_1994_sylmar_2col_mps2.dat") + "' --out '" + out.string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unit is not stated"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("[units]"), std::string::npos);
  EXPECT_FALSE(fs::exists(out));
  r = run("motion spectrum '" + record("elcentro_1940_ns_rsn6.AT2") + "' --t-min 2 --t-max 1 --out '" + out.string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  r = run("motion spectrum '" + record("elcentro_1940_ns_rsn6.AT2") + "' --damping 1.5");
  EXPECT_EQ(r.exit_code, 2);
}

TEST_F(CliMotion, SpectrumCsvHasOneRowPerPeriod) {
  const fs::path out = dir_ / "out";
  const CliResult r = run("motion spectrum '" + record("northridge_1994_sylmar_2col_mps2.dat") +
                          "' --units m/s2 --points 20 --no-plot --out '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream csv(out / "northridge_1994_sylmar_2col_mps2_spectrum.csv");
  std::string line;
  int rows = 0;
  std::getline(csv, line);
  EXPECT_EQ(line, "period_s,sd_m,psv_m_s,psa_m_s2,psa_g");
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 20);
}

// A small target (fast); the shipped L2 targets are synthesised in tests/slow.
const char* kTarget = R"(name: small
target: {unit: gal, periods: [0.05, 0.3, 0.6, 3.0], sa: [300, 800, 800, 160]}
record: {duration: 20.48, dt: 0.02}
envelope: {t0: 2, tb: 4, tc: 10, decay: 0.3}
matching: {band: [0.1, 2.0], control_range: [0.05, 4.0], control_points: 80}
)";

TEST_F(CliMotion, SynthWritesAWaveThatReadsBackExactlyAndIsTheSameForTheSameSeed) {
  const fs::path target = write("target.yaml", kTarget);
  const fs::path a = dir_ / "a" / "wave.csv", b = dir_ / "b" / "wave.csv";
  CliResult r = run("motion synth '" + target.string() + "' --seed 5 --no-plot --out '" + a.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("within the tolerance"), std::string::npos) << r.out;
  r = run("motion synth '" + target.string() + "' --seed 5 --no-plot --out '" + b.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_file(a), read_file(b));  // byte for byte
  EXPECT_TRUE(fs::exists(dir_ / "a" / "wave_spectrum.csv"));
  const std::string json = read_file(dir_ / "a" / "wave.json");
  EXPECT_NE(json.find("\"seed\": 5"), std::string::npos);
  EXPECT_NE(json.find("\"within_tolerance\": true"), std::string::npos);
  // The wave file is a two-column record with its unit in the header.
  const GroundMotion g = read_record(a.string());
  EXPECT_EQ(g.size(), 1024u);
  EXPECT_NEAR(g.dt, 0.02, 1e-15);
  EXPECT_EQ(g.source_unit, AccelerationUnit::m_per_s2);
}

TEST_F(CliMotion, SynthNeedsASeedAndAValidTarget) {
  const fs::path target = write("target.yaml", kTarget);
  CliResult r = run("motion synth '" + target.string() + "' --out '" + (dir_ / "w.csv").string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--seed"), std::string::npos) << r.err;
  std::string text = kTarget;
  text.replace(text.find("decay: 0.3"), 10, "decay: 0");
  const fs::path bad = write("bad.yaml", text);
  r = run("motion synth '" + bad.string() + "' --seed 1 --out '" + (dir_ / "w.csv").string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(bad.string() + ":4:"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "w.csv"));
}

}  // namespace
}  // namespace railquake
