// Replays every saved fuzz input (tests/fuzz/regressions/<target>/) through its reader
// under the normal build: each must parse or be refused with the reader's documented error
// (ModelError, std::invalid_argument), never anything else. With the ASan/UBSan preset the
// same replay also catches memory errors. The shipped seed files go through too, so the
// test runs every reader even while no regression input has been saved.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "fuzz/fuzz_targets.h"

namespace railquake {
namespace {

namespace fs = std::filesystem;

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(FuzzRegression, EverySavedInputParsesOrIsRefusedWithTheDocumentedError) {
  const fs::path root = fs::path(RAILQUAKE_SOURCE_DIR) / "tests" / "fuzz" / "regressions";
  int replayed = 0;
  for (const char* target : fuzz::kTargets) {
    const fs::path dir = root / target;
    if (!fs::is_directory(dir)) continue;
    for (const auto& entry : fs::directory_iterator(dir)) {
      if (!entry.is_regular_file()) continue;
      SCOPED_TRACE(entry.path().string());
      EXPECT_NO_THROW(fuzz::parse(target, bytes_of(entry.path())));
      ++replayed;
    }
  }
  std::printf("replayed %d saved fuzz input(s)\n", replayed);
}

TEST(FuzzRegression, TheShippedFilesOfEachKindParse) {
  // The seeds of run-fuzzers that hold no relative path: each must parse, so that a reader
  // broken for valid input cannot hide behind "refused with a message".
  const fs::path src = RAILQUAKE_SOURCE_DIR;
  const std::vector<std::pair<const char*, fs::path>> seeds = {
      {"at2", src / "tests/data/records/elcentro_1940_ns_rsn6.AT2"},
      {"knet", src / "tests/data/records/knet_AOM0081801241951.NS"},
      {"two_column", src / "tests/data/records/elcentro_1940_ns_chopra_2col.csv"},
      {"line", src / "models/line_6300.csv"},
      {"vehicle", src / "models/vehicle_shinkansen.yaml"},
      {"hazard", src / "models/hazard/example_hazard.csv"},
      {"counts", src / "tests/data/reference/baker2015_example.csv"},
      {"synthesis", src / "models/motions/l2_spectrum_II_g2.yaml"},
  };
  for (const auto& [target, path] : seeds) {
    SCOPED_TRACE(path.string());
    EXPECT_TRUE(fuzz::parse(target, bytes_of(path)));
  }
}

}  // namespace
}  // namespace railquake
