// The wave cache (io/synthesis_cache.h) on a small synthesis target (a 6 s wave at 0.02 s,
// 20 control periods: a fraction of a second; the match is not what is tested here): a
// cached wave equals a fresh synthesis bit for bit in every field; the second call reads the
// file; the key changes with the seed and the target's bytes; a damaged file (a changed
// sample, a cut file, another key's contents, a non-finite sample with a matching checksum,
// a FIFO in its place) is refused and replaced; no directory means no cache; an unwritable
// directory costs only the synthesis; load_motion goes through it.
#include <gtest/gtest.h>

#include <sys/stat.h>  // mkfifo
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "railquake/base/hash.h"
#include "railquake/io/motion_spec.h"
#include "railquake/io/synthesis_cache.h"
#include "railquake/io/synthesis_file.h"
#include "railquake/seismic/synthesis.h"
#include "cli_support.h"

namespace railquake {
namespace {

const char* kTarget = R"(name: t
target: {unit: gal, periods: [0.05, 0.3, 3.0], sa: [300, 800, 160]}
record: {duration: 6.0, dt: 0.02}
envelope: {t0: 0.5, tb: 1, tc: 3, decay: 0.5}
matching: {band: [0.1, 1.0], control_range: [0.05, 2.0], control_points: 20}
)";

void spill(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << text;
}

// A scratch directory per test (testing::CliFixture's dir_), the target file in it.
class WaveCache : public testing::CliFixture {
 protected:
  void SetUp() override {
    CliFixture::SetUp();
    target_ = (dir_ / "target.yaml").string();
    spill(target_, kTarget);
    cache_ = (dir_ / "cache").string();
  }
  GroundMotion fresh(std::uint64_t seed) const {
    SynthesisFile f = load_synthesis_file(target_);
    f.options.seed = seed;
    return synthesise(f.target, f.options).motion;
  }
  std::string target_, cache_;
};

void expect_same(const GroundMotion& a, const GroundMotion& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.source, b.source);
  EXPECT_EQ(a.format, b.format);
  EXPECT_EQ(a.processing, b.processing);
  EXPECT_EQ(a.header, b.header);
  EXPECT_EQ(a.header_pga.has_value(), b.header_pga.has_value());
  EXPECT_EQ(a.source_unit, b.source_unit);
  EXPECT_EQ(a.dt, b.dt);
  ASSERT_EQ(a.acceleration.size(), b.acceleration.size());
  for (std::size_t i = 0; i < a.acceleration.size(); ++i) ASSERT_EQ(a.acceleration[i], b.acceleration[i]) << i;  // bit for bit
}

TEST_F(WaveCache, TheCachedWaveIsTheSynthesisBitForBit) {
  const GroundMotion want = fresh(3);
  const SynthesisFile f = load_synthesis_file(target_);
  const CachedWave first = synthesise_cached(f, 3, cache_);
  EXPECT_FALSE(first.from_cache);
  ASSERT_TRUE(std::filesystem::exists(first.file)) << first.file;
  expect_same(first.motion, want);
  const CachedWave second = synthesise_cached(f, 3, cache_);
  EXPECT_TRUE(second.from_cache);
  EXPECT_EQ(second.file, first.file);
  expect_same(second.motion, want);
  // Nothing but the one file is left in the directory (no temporary).
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(cache_)) {
    ++files;
    EXPECT_EQ(e.path().filename().string().rfind("wave-", 0), 0u) << e.path();
  }
  EXPECT_EQ(files, 1);
}

TEST_F(WaveCache, TheKeyFollowsTheSeedAndTheTargetsBytes) {
  SynthesisFile f = load_synthesis_file(target_);
  const std::string k1 = synthesis_cache_key(f, 1);
  EXPECT_EQ(k1, synthesis_cache_key(f, 1));
  EXPECT_NE(k1, synthesis_cache_key(f, 2));
  spill(target_, std::string(kTarget) + "# a comment changes the bytes\n");
  EXPECT_NE(k1, synthesis_cache_key(load_synthesis_file(target_), 1));
  // Another seed is another wave, never the cached one.
  const CachedWave a = synthesise_cached(f, 1, cache_);
  const CachedWave b = synthesise_cached(f, 2, cache_);
  EXPECT_FALSE(b.from_cache);
  EXPECT_NE(a.file, b.file);
  EXPECT_NE(a.motion.acceleration, b.motion.acceleration);
}

TEST_F(WaveCache, ADamagedFileIsRefusedAndReplaced) {
  const SynthesisFile f = load_synthesis_file(target_);
  const GroundMotion want = fresh(5);
  const CachedWave w = synthesise_cached(f, 5, cache_);
  const std::string good = testing::read_file(w.file);
  const std::size_t eol = good.find('\n');
  ASSERT_NE(eol, std::string::npos);
  // A non-finite sample behind a checksum that matches it: only the field checks catch it.
  std::string body = good.substr(eol + 1);
  const std::size_t last = body.rfind(' ', body.size() - 2);
  std::string nan_body = body.substr(0, last + 1) + "nan ";
  const std::string nan_file = "railquake wave cache 1 " + hash_hex(fnv1a64(nan_body)) + "\n" + nan_body;
  std::string flipped = good;
  flipped[good.size() - 3] = flipped[good.size() - 3] == '1' ? '2' : '1';  // one digit of the last sample
  struct Damage {
    const char* what;
    std::string text;
  };
  const Damage damages[] = {
      {"a changed digit", flipped},
      {"a cut file", good.substr(0, good.size() / 2)},
      {"an empty file", ""},
      {"another first line", "railquake wave cache 9 " + good.substr(23)},
      {"a NaN sample under a good checksum", nan_file},
  };
  for (const Damage& d : damages) {
    SCOPED_TRACE(d.what);
    spill(w.file, d.text);
    ::testing::internal::CaptureStderr();
    const CachedWave again = synthesise_cached(f, 5, cache_);
    const std::string err = ::testing::internal::GetCapturedStderr();
    EXPECT_FALSE(again.from_cache);
    expect_same(again.motion, want);
    EXPECT_NE(err.find("is not used"), std::string::npos) << err;
    EXPECT_EQ(testing::read_file(w.file), good);  // replaced by the good file
  }
  // The contents of another key's file under this key's name.
  const CachedWave other = synthesise_cached(f, 6, cache_);
  spill(w.file, testing::read_file(other.file));
  ::testing::internal::CaptureStderr();
  const CachedWave again = synthesise_cached(f, 5, cache_);
  EXPECT_NE(::testing::internal::GetCapturedStderr().find("another key"), std::string::npos);
  EXPECT_FALSE(again.from_cache);
  expect_same(again.motion, want);
  // A FIFO in the file's place: read, it would never end; refused as not a regular file.
  std::filesystem::remove(w.file);
  ASSERT_EQ(::mkfifo(w.file.c_str(), 0600), 0);
  ::testing::internal::CaptureStderr();
  const CachedWave fifo = synthesise_cached(f, 5, cache_);
  EXPECT_NE(::testing::internal::GetCapturedStderr().find("is not used"), std::string::npos);
  EXPECT_FALSE(fifo.from_cache);
  expect_same(fifo.motion, want);
  EXPECT_EQ(testing::read_file(w.file), good);
}

TEST_F(WaveCache, NoDirectoryNoCacheAndAnUnwritableOneCostsOnlyTheSynthesis) {
  const SynthesisFile f = load_synthesis_file(target_);
  const GroundMotion want = fresh(7);
  const CachedWave none = synthesise_cached(f, 7, std::nullopt);
  EXPECT_FALSE(none.from_cache);
  EXPECT_TRUE(none.file.empty());
  expect_same(none.motion, want);
  // A directory that cannot be made (its parent is a regular file: even root cannot).
  spill(dir_ / "plain", "a file\n");
  ::testing::internal::CaptureStderr();
  const CachedWave ro = synthesise_cached(f, 7, (dir_ / "plain" / "cache").string());
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("the wave is not cached: cannot make its directory"), std::string::npos) << err;
  EXPECT_FALSE(ro.from_cache);
  EXPECT_TRUE(ro.file.empty());
  expect_same(ro.motion, want);
}

TEST_F(WaveCache, TheDirectoryComesFromTheEnvironment) {
  const char* keep = std::getenv("RAILQUAKE_CACHE_DIR");
  const std::string kept = keep ? keep : "";
  ::setenv("RAILQUAKE_CACHE_DIR", cache_.c_str(), 1);
  EXPECT_EQ(synthesis_cache_directory(), cache_);
  ::setenv("RAILQUAKE_CACHE_DIR", "off", 1);
  EXPECT_FALSE(synthesis_cache_directory().has_value());
  ::unsetenv("RAILQUAKE_CACHE_DIR");
  const char* xdg = std::getenv("XDG_CACHE_HOME");
  const std::string kept_xdg = xdg ? xdg : "";
  ::setenv("XDG_CACHE_HOME", "/somewhere", 1);
  EXPECT_EQ(synthesis_cache_directory(), std::string("/somewhere/railquake"));
  if (xdg) ::setenv("XDG_CACHE_HOME", kept_xdg.c_str(), 1); else ::unsetenv("XDG_CACHE_HOME");
  if (keep) ::setenv("RAILQUAKE_CACHE_DIR", kept.c_str(), 1);
}

TEST_F(WaveCache, LoadMotionGoesThroughIt) {
  const char* keep = std::getenv("RAILQUAKE_CACHE_DIR");
  const std::string kept = keep ? keep : "";
  ::setenv("RAILQUAKE_CACHE_DIR", cache_.c_str(), 1);
  MotionSpec spec;
  spec.synthesis = target_;
  spec.seed = 4;
  const GroundMotion a = load_motion(spec);
  const std::string key = synthesis_cache_key(load_synthesis_file(target_), 4);
  EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(cache_) / ("wave-" + key + ".txt")));
  const GroundMotion b = load_motion(spec);  // from the file
  expect_same(a, b);
  if (keep) ::setenv("RAILQUAKE_CACHE_DIR", kept.c_str(), 1); else ::unsetenv("RAILQUAKE_CACHE_DIR");
}

}  // namespace
}  // namespace railquake
