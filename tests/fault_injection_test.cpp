// Fault injection (issue 16): a full disk under each command that writes results. The
// temporary file a command writes before it renames it into place (write_text_whole's
// "<file>.tmp", ResultsWriter's "<file>.partial") is made a symbolic link to /dev/full,
// where every write fails with ENOSPC, as on a full disk. Each command must exit non-zero
// with one message naming the file, leave no result file (whole or not at all) and no
// temporary file, and write its results when run again on a disk with room. The study
// store on a full disk is tested in tests/slow/study_engine_test.cpp (RLIMIT_FSIZE).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "cli_support.h"
#include "../src/cli/cli_support.h"  // write_texts (the CLI's own helper of that name)

namespace railquake {
namespace {

namespace fs = std::filesystem;
using testing::CliFixture;
using testing::CliResult;

const std::string kSource = RAILQUAKE_SOURCE_DIR;

class FullDisk : public CliFixture {
 public:
  // Runs `args` with `victim` (a temporary file name in `out`) on /dev/full, then again
  // with room; `results` are the files the command writes.
  void check(const std::string& args, const fs::path& out, const std::string& victim,
             const std::vector<std::string>& results) {
    fs::create_directories(out);
    fs::create_symlink("/dev/full", out / victim);
    const CliResult full = run(args);
    EXPECT_NE(full.exit_code, 0) << args << "\n" << full.out << full.err;
    EXPECT_NE(full.exit_code, -1) << "a crash";
    EXPECT_NE(full.err.find("railquake: error:"), std::string::npos) << full.err;
    EXPECT_NE(full.err.find(victim), std::string::npos) << "the message names the file: " << full.err;
    for (const std::string& r : results) EXPECT_FALSE(fs::exists(out / r)) << r << " written on a full disk";
    EXPECT_FALSE(fs::is_symlink(out / victim)) << "the temporary file is left behind";
    for (const auto& e : fs::directory_iterator(out)) {
      const std::string name = e.path().filename().string();
      EXPECT_TRUE(name.find(".tmp") == std::string::npos && name.find(".partial") == std::string::npos)
          << "left behind: " << name;
    }
    // Room again: the same command writes every result.
    const CliResult again = run(args);
    EXPECT_EQ(again.exit_code, 0) << again.err;
    for (const std::string& r : results) EXPECT_TRUE(fs::exists(out / r)) << r;
  }
};

TEST_F(FullDisk, FitLeavesNoFitJson) {
  std::ofstream(dir_ / "c.csv") << "im,n,failures\n1.0,10,1\n2.0,10,5\n3.0,10,9\n";
  check("fit '" + (dir_ / "c.csv").string() + "' --out '" + (dir_ / "fit").string() + "'", dir_ / "fit",
        "fit.json.tmp", {"fit.json"});
}

TEST_F(FullDisk, RiskLeavesNoRiskJson) {
  check("risk '" + kSource + "/studies/risk.yaml' --out '" + (dir_ / "risk").string() + "'", dir_ / "risk",
        "risk.json.tmp", {"risk.json"});
}

TEST_F(FullDisk, RunLeavesNoHistoryAndNoSummary) {
  check("run '" + kSource + "/models/verification.yaml' --out '" + (dir_ / "run").string() + "'", dir_ / "run",
        "history.csv.partial", {"history.csv", "summary.json"});
}

// One standing car at 2 Hz, two sweep amplitudes of 10 and 20 mm: a few runs; `victim` is
// the temporary file on the full disk.
void shake_table_on_full_disk(FullDisk& t, const fs::path& dir, const std::string& victim) {
  std::ofstream(dir / "t.yaml") << "study: shake_table\nvehicle: " << kSource
                                << "/models/vehicle_shinkansen.yaml\nspeeds_kmh: [0]\nfrequencies_hz: [2.0]\n"
                                   "input: {cycles: 3, ramp_cycles: 1, settle_time: 0.2}\n"
                                   "search: {amplitude_min: 0.01, amplitude_max: 0.02, sweep_points: 2}\n";
  t.check("shake-table '" + (dir / "t.yaml").string() + "' --out '" + (dir / "st").string() + "' --no-plot",
          dir / "st", victim, {"shake_table.csv", "shake_table.json", "shake_table_runs.csv"});
}

TEST_F(FullDisk, ShakeTableLeavesNoLimits) { shake_table_on_full_disk(*this, dir_, "shake_table.csv.tmp"); }

// The last of the three files on the full disk: none of the three may be renamed into
// place (written one by one, the first two would have been).
TEST_F(FullDisk, ShakeTableWritesItsThreeFilesAsASet) { shake_table_on_full_disk(*this, dir_, "shake_table.json.tmp"); }

// write_texts itself: an old set on disk, the third new file's write fails; the old set is
// left byte for byte, and no temporary file stays.
TEST(WriteTexts, AFailedWriteLeavesThePreviousSetAsItWas) {
  const fs::path d = fs::temp_directory_path() / ("rq_write_texts_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  for (const char* n : {"a.csv", "b.csv", "c.json"}) std::ofstream(d / n) << "old " << n;
  fs::create_symlink("/dev/full", d / "c.json.tmp");
  EXPECT_FALSE(cli::write_texts({{d / "a.csv", "new a"}, {d / "b.csv", "new b"}, {d / "c.json", "new c"}}));
  for (const char* n : {"a.csv", "b.csv", "c.json"}) {
    std::ifstream in(d / n);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(text, std::string("old ") + n);
  }
  for (const auto& e : fs::directory_iterator(d))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  EXPECT_TRUE(cli::write_texts({{d / "a.csv", "new a"}, {d / "b.csv", "new b"}, {d / "c.json", "new c"}}));
  std::ifstream in(d / "c.json");
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()), "new c");
  fs::remove_all(d);
}

}  // namespace
}  // namespace railquake
