// Every reader opens its file through one function (io/yaml_schema.h read_file_bytes), so
// these cases hold for records, lines, models, vehicles, studies, counts and hazards
// alike (issue 16): a named pipe or a device is refused instead of hanging, a file over the
// size limit is refused before it is read, a UTF-8 byte order mark is dropped for CSV as
// for YAML, a NUL byte is refused at its line and column, and a symlink loop is not called
// "no such file".
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "railquake/analysis/fragility.h"
#include "railquake/io/line_file.h"
#include "railquake/io/model_file.h"
#include "railquake/io/record_reader.h"
#include "railquake/io/fragility_counts_file.h"

namespace railquake {
namespace {

namespace fs = std::filesystem;

struct Dir {
  fs::path dir = fs::temp_directory_path() / ("railquake_input_" + std::to_string(::getpid()));
  Dir() { fs::create_directories(dir); }
  ~Dir() {
    std::error_code ignored;
    fs::remove_all(dir, ignored);
  }
  std::string write(const std::string& name, const std::string& bytes) const {
    std::ofstream(dir / name, std::ios::binary) << bytes;
    return (dir / name).string();
  }
};

// The rule and the message of the ModelError that f throws.
template <class F>
ModelError error_of(F&& f) {
  try {
    f();
  } catch (const ModelError& e) {
    return e;
  }
  ADD_FAILURE() << "no ModelError";
  return ModelError("", 0, 0, "", "");
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

const std::string kCounts = "im,n,failures\n1.0,10,1\n2.0,10,5\n3.0,10,9\n";

TEST(InputFile, ANamedPipeIsRefusedWithoutBlocking) {
  const Dir d;
  const std::string fifo = (d.dir / "pipe.csv").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // Nobody writes to the pipe: an open() for reading without O_NONBLOCK would block here
  // for ever, and the test would time out instead of failing.
  const ModelError e = error_of([&] { load_fragility_counts(fifo); });
  EXPECT_EQ(e.rule, "file-not-readable");
  EXPECT_TRUE(contains(e.what(), "not a regular file")) << e.what();
  const ModelError r = error_of([&] { read_record(fifo); });
  EXPECT_EQ(r.rule, "file-not-readable") << r.what();
}

TEST(InputFile, ADeviceIsRefused) {
  // /dev/zero never ends: reading it would exhaust memory.
  const ModelError e = error_of([] { read_record("/dev/zero"); });
  EXPECT_EQ(e.rule, "file-not-readable");
  EXPECT_TRUE(contains(e.what(), "/dev/zero")) << e.what();
}

TEST(InputFile, AFileOverTheLimitIsRefusedBeforeItIsRead) {
  const Dir d;
  const std::string big = d.write("big.csv", "");
  fs::resize_file(big, 300ull << 20);  // sparse: costs no disk
  const ModelError e = error_of([&] { load_line(big); });
  EXPECT_EQ(e.rule, "file-too-large") << e.what();
}

TEST(InputFile, AByteOrderMarkIsDroppedForCsvAsForYaml) {
  const Dir d;
  const std::string with_bom = d.write("bom.csv", "\xEF\xBB\xBF" + kCounts);
  const std::string without = d.write("plain.csv", kCounts);
  const FragilityCounts a = load_fragility_counts(with_bom);
  const FragilityCounts b = load_fragility_counts(without);
  EXPECT_EQ(a.im, b.im);
  EXPECT_EQ(a.cases, b.cases);
  EXPECT_EQ(a.failures, b.failures);
}

TEST(InputFile, ANulByteIsRefusedAtItsLineAndColumn) {
  const Dir d;
  std::string bytes = kCounts;
  bytes.insert(bytes.find("2.0") + 2, 1, '\0');  // line 3, column 3
  const std::string path = d.write("nul.csv", bytes);
  const ModelError e = error_of([&] { load_fragility_counts(path); });
  EXPECT_EQ(e.rule, "binary-file");
  EXPECT_EQ(e.line, 3);
  EXPECT_EQ(e.column, 3);
  EXPECT_TRUE(contains(e.what(), "NUL byte")) << e.what();
}

TEST(InputFile, ASymlinkLoopAndAMissingFileSayWhatTheyAre) {
  const Dir d;
  fs::create_symlink(d.dir / "b.csv", d.dir / "a.csv");
  fs::create_symlink(d.dir / "a.csv", d.dir / "b.csv");
  const ModelError loop = error_of([&] { load_fragility_counts((d.dir / "a.csv").string()); });
  EXPECT_TRUE(contains(loop.what(), "symbolic links")) << loop.what();
  const ModelError missing = error_of([&] { load_fragility_counts((d.dir / "none.csv").string()); });
  EXPECT_TRUE(contains(missing.what(), "no such file")) << missing.what();
  EXPECT_FALSE(contains(loop.what(), "no such file")) << loop.what();
}

TEST(InputFile, AFolderWithoutPermissionIsNotCalledMissing) {
  if (::geteuid() == 0) GTEST_SKIP() << "root reads every folder";
  const Dir d;
  fs::create_directories(d.dir / "locked");
  const std::string path = d.write("locked/c.csv", kCounts);
  fs::permissions(d.dir / "locked", fs::perms::none);
  const ModelError e = error_of([&] { load_fragility_counts(path); });
  fs::permissions(d.dir / "locked", fs::perms::owner_all);
  EXPECT_TRUE(contains(e.what(), "Permission denied")) << e.what();
}

}  // namespace
}  // namespace railquake
