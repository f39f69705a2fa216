// The record readers on every file of tests/data/records (shared/data/records) (npts, dt, units, the header's peak
// where it states one, literal first values) and on bad files (one ModelError each, with
// line, column and rule).
#include <gtest/gtest.h>

#include <vector>

#include <fstream>

#include <cmath>
#include <string>

#include "railquake/io/record_reader.h"

namespace railquake {
namespace {

std::string record(const std::string& name) {
  return std::string(RAILQUAKE_SOURCE_DIR) + "/tests/data/records/" + name;
}

double peak(const GroundMotion& g) {
  double p = 0.0;
  for (double a : g.acceleration) p = std::max(p, std::abs(a));
  return p;
}

struct Expected {
  const char* file;
  const char* format;
  std::size_t npts;
  double dt;
  double first_in_source_unit;  // the file's first value, as written (after any unit scale)
};

// npts and dt from each file's header (README table); first values copied from the files.
const Expected kRecords[] = {
    {"elcentro_1940_ns_rsn6.AT2", "PEER AT2", 5372, 0.01, .9984852E-03},
    {"elcentro_1940_ns_chopra.AT2", "PEER AT2", 1559, 0.02, 0.00630},
    {"kobe_jma_1995_ns_rsn1106.AT2", "PEER AT2", 7500, 0.02, -.1416764E-03},
    {"kobe_jma_1995_ew_rsn1106.AT2", "PEER AT2", 7500, 0.02, .6511412E-04},
    {"chinohills_2008_rsn8883_360.AT2", "PEER AT2", 16396, 0.005, -4.2537755E-07},
    {"northridge_1994_arleta_360.AT2", "PEER AT2", 2000, 0.02, .1297983E-02},
    {"chichi_1999_wgk_n.AT2", "PEER AT2", 11800, 0.005, .5824566E-04},
};

TEST(RecordReader, At2FilesInAllSpellingsOfTheNptsLine) {
  for (const Expected& e : kRecords) {
    SCOPED_TRACE(e.file);
    const GroundMotion g = read_record(record(e.file));
    EXPECT_EQ(g.format, e.format);
    EXPECT_EQ(g.size(), e.npts);
    EXPECT_DOUBLE_EQ(g.dt, e.dt);
    EXPECT_EQ(g.source_unit, AccelerationUnit::g);
    // from_chars is correctly rounded, times the exact g: one rounding, <= 1 ulp.
    EXPECT_DOUBLE_EQ(g.acceleration.front(), e.first_in_source_unit * kStandardGravity);
    EXPECT_FALSE(g.header_pga.has_value());  // AT2 headers state no peak
    EXPECT_EQ(g.header.size(), 4u);
  }
}

// K-NET / KiK-net: counts x scale, mean removed; the peak then equals the header's
// "Max. Acc. (gal)" to the 3 decimals it is written with (half a unit of the last digit).
TEST(RecordReader, KnetAndKiknetMatchTheirHeaderPeak) {
  struct K {
    const char* file;
    const char* format;
    std::size_t npts;
    double dt, header_gal;
  };
  const K files[] = {
      {"knet_AOM0081801241951.NS", "K-NET ASCII", 13800, 0.01, 36.185},
      {"knet_AOM0170806140843.NS", "K-NET ASCII", 11500, 0.01, 20.557},
      {"kiknet_AICH040010061330.NS2", "KiK-net ASCII", 28600, 0.005, 5.605},
  };
  for (const K& k : files) {
    SCOPED_TRACE(k.file);
    const GroundMotion g = read_record(record(k.file));
    EXPECT_EQ(g.format, k.format);
    EXPECT_EQ(g.size(), k.npts);
    EXPECT_DOUBLE_EQ(g.dt, k.dt);
    ASSERT_TRUE(g.header_pga.has_value());
    EXPECT_DOUBLE_EQ(*g.header_pga, k.header_gal * 0.01);
    EXPECT_NEAR(peak(g) * 100.0, k.header_gal, 0.0005);
    double mean = 0.0;
    for (double a : g.acceleration) mean += a;
    EXPECT_NEAR(mean / static_cast<double>(g.size()), 0.0, 1e-12);  // removed (round-off)
    ASSERT_EQ(g.processing.size(), 1u);
    EXPECT_NE(g.processing[0].find("mean"), std::string::npos);
  }
}

// Without the mean removal the peak would not match: the test above can fail.
TEST(RecordReader, KnetPeakNeedsTheMeanRemoved) {
  const GroundMotion g = read_record(record("knet_AOM0170806140843.NS"));
  // The raw counts read here from the file itself (the 17 header lines, then integers),
  // times the header's scale 3920/6182761 gal: the record as it is, with its offset.
  std::ifstream in(record("knet_AOM0170806140843.NS"));
  std::string line;
  for (int i = 0; i < 17 && std::getline(in, line); ++i) {
  }
  std::vector<double> raw;
  for (long long count = 0; in >> count;) raw.push_back(static_cast<double>(count) * 3920.0 / 6182761.0);
  ASSERT_EQ(raw.size(), g.size());
  double mean = 0.0, raw_peak = 0.0, demeaned_peak = 0.0;
  for (double a : raw) mean += a / static_cast<double>(raw.size());
  for (double a : raw) {
    raw_peak = std::max(raw_peak, std::abs(a));
    demeaned_peak = std::max(demeaned_peak, std::abs(a - mean));
  }
  // The offset is about 11.7 gal against the header's peak of 20.557 gal: without the mean
  // removal the peak would be off by far more than the 0.0005 gal the test above allows.
  EXPECT_GT(std::abs(raw_peak - 20.557), 1.0);
  EXPECT_NEAR(demeaned_peak, 20.557, 0.0005);
  // And the reader's samples are exactly the counts less their mean (round-off only).
  for (std::size_t i = 0; i < raw.size(); i += 997) EXPECT_NEAR(g.acceleration[i] * 100.0, raw[i] - mean, 1e-9) << i;
}

// The same digitisation (Chopra's El Centro) in three formats: the CSV has a leading zero at
// t = 0, the .dat file is the CSV times 9.81 in m/s^2.
TEST(RecordReader, TwoColumnFilesAgreeWithTheAt2OfTheSameDigitisation) {
  const GroundMotion at2 = read_record(record("elcentro_1940_ns_chopra.AT2"));
  const GroundMotion csv = read_record(record("elcentro_1940_ns_chopra_2col.csv"));  // "acc (g)"
  RecordReadOptions mps2;
  mps2.unit = AccelerationUnit::m_per_s2;
  const GroundMotion dat = read_record(record("elcentro_1940_ns_chopra_2col_mps2.dat"), mps2);
  EXPECT_EQ(csv.format, "two-column");
  EXPECT_EQ(csv.source_unit, AccelerationUnit::g);  // from the header
  EXPECT_EQ(dat.source_unit, AccelerationUnit::m_per_s2);
  ASSERT_EQ(csv.size(), at2.size() + 1);
  ASSERT_EQ(dat.size(), csv.size());
  EXPECT_DOUBLE_EQ(csv.dt, 0.02);
  EXPECT_NEAR(dat.dt, 0.02, 1e-15);
  EXPECT_EQ(csv.acceleration[0], 0.0);
  for (std::size_t i = 0; i < at2.size(); ++i) {
    ASSERT_DOUBLE_EQ(csv.acceleration[i + 1], at2.acceleration[i]) << i;
    // 9.81 against 9.80665: relative 3.4e-4; the .dat prints 15 digits.
    ASSERT_NEAR(dat.acceleration[i + 1], at2.acceleration[i] * 9.81 / kStandardGravity, 1e-12) << i;
  }
}

TEST(RecordReader, SylmarTwoColumnInMetresPerSecondSquared) {
  RecordReadOptions o;
  o.unit = AccelerationUnit::m_per_s2;
  const GroundMotion g = read_record(record("northridge_1994_sylmar_2col_mps2.dat"), o);
  EXPECT_EQ(g.size(), 3000u);
  EXPECT_NEAR(g.dt, 0.02, 1e-15);
  EXPECT_DOUBLE_EQ(g.acceleration[0], 6.1130000e-02);
}

TEST(RecordReader, DetectsFormatsByContent) {
  EXPECT_EQ(detect_record_format("x\ny\nz\nNPTS= 3, DT= .01 SEC\n1 2 3\n"), RecordFormat::at2);
  EXPECT_EQ(detect_record_format("h\nh\nh\n   3 0.0100 NPTS, DT\n1 2 3\n"), RecordFormat::at2);
  EXPECT_EQ(detect_record_format("t,a\n0,1\n0.1,2\n"), RecordFormat::two_column);
  EXPECT_EQ(detect_record_format("Scale Factor 1(gal)/1\nSampling Freq(Hz) 100Hz\n"), RecordFormat::knet);
  EXPECT_EQ(detect_record_format("hello\nworld\n"), std::nullopt);
}

TEST(RecordReader, OldAt2SpellingAndGalUnits) {
  const GroundMotion g = parse_record(
      "OLD FILE\nACCELERATION IN CM/SEC/SEC\nx\n    4 0.0100 NPTS, DT\n 1.0 2.0\n 3.0 -4.0\n", "old.at2");
  EXPECT_EQ(g.size(), 4u);
  EXPECT_DOUBLE_EQ(g.dt, 0.01);
  EXPECT_EQ(g.source_unit, AccelerationUnit::gal);
  EXPECT_DOUBLE_EQ(g.acceleration[3], -0.04);
}

// ---- bad files: one ModelError each, pinned position and rule -----------------------------

struct Bad {
  const char* what;
  const char* text;
  RecordFormat format;
  std::optional<AccelerationUnit> unit;
  int line, column;
  const char* rule;
  const char* says;  // a piece of the message
};

const Bad kBad[] = {
    {"at2 truncated", "a\nb\nc\nNPTS= 5, DT= .01 SEC\n1 2 3\n4\n", RecordFormat::automatic, {}, 6, 2, "truncated", "4 values, but NPTS = 5"},
    {"at2 extra", "a\nb\nc\nNPTS= 2, DT= .01 SEC\n1 2 3\n", RecordFormat::automatic, {}, 5, 5, "extra-values", "more values than NPTS = 2"},
    {"at2 not a number", "a\nb\nc\nNPTS= 3, DT= .01 SEC\n1 2..5 3\n", RecordFormat::automatic, {}, 5, 3, "number", "'2..5' is not a number"},
    {"at2 zero dt", "a\nb\nc\nNPTS= 3, DT= 0.0 SEC\n1 2 3\n", RecordFormat::automatic, {}, 4, 14, "dt", "DT must be a number > 0"},
    {"at2 negative dt", "a\nb\nc\nNPTS= 3, DT= -.01 SEC\n1 2 3\n", RecordFormat::automatic, {}, 4, 14, "dt", "DT must be a number > 0"},
    {"at2 npts", "a\nb\nc\nNPTS= 1.5, DT= .01 SEC\n1 2 3\n", RecordFormat::automatic, {}, 4, 7, "npts-dt", "NPTS must be an integer"},
    {"at2 no npts line", "a\nb\nc\n1 2 3\n", RecordFormat::at2, {}, 1, 1, "npts-dt", "no 'NPTS=..., DT=...' line"},
    {"unknown format", "hello\nworld\n", RecordFormat::automatic, {}, 1, 1, "format", "not a recognised record"},
    {"unit for an at2", "a\nb\nc\nNPTS= 2, DT= .01 SEC\n1 2\n", RecordFormat::automatic, AccelerationUnit::gal, 0, 0, "units", "only for two-column"},
    {"two-column no unit", "0 1\n0.01 2\n", RecordFormat::automatic, {}, 1, 1, "units", "unit is not stated"},
    {"two-column unit conflict", "t (s), a (gal)\n0 1\n0.01 2\n", RecordFormat::automatic, AccelerationUnit::g, 1, 1, "units", "states the unit 'gal' but 'g'"},
    {"two-column non-uniform", "t,a (g)\n0,1\n0.01,2\n0.03,3\n0.04,4\n", RecordFormat::automatic, {}, 3, 1, "uniform-time", "not uniformly spaced"},
    {"two-column time decreases", "t,a (g)\n0,1\n0.01,2\n0.01,3\n", RecordFormat::automatic, {}, 4, 1, "dt", "times must increase"},
    {"two-column negative start", "t,a (g)\n-0.01,1\n0,2\n", RecordFormat::automatic, {}, 2, 1, "dt", "first time must be >= 0"},
    {"two-column three values", "t,a (g)\n0,1\n0.01,2,7\n", RecordFormat::automatic, {}, 3, 8, "format", "expected 2 values"},
    {"two-column not a number", "t,a (g)\n0,1\n0.01,x\n", RecordFormat::automatic, {}, 3, 6, "number", "acceleration 'x' is not a number"},
    {"two-column one sample", "t,a (g)\n0,1\n", RecordFormat::two_column, {}, 2, 1, "too-short", "at least 2 samples"},
    {"knet truncated", "Scale Factor      1(gal)/2\nSampling Freq(Hz) 100Hz\nDuration Time(s)  1\nMemo.\n1 2 3 4 5 6 7 8\n1 2\n", RecordFormat::automatic, {}, 6, 1, "truncated", "10 values, but Duration Time 1 s at 100Hz needs 100"},
    {"knet short middle line", "Scale Factor      1(gal)/2\nSampling Freq(Hz) 100Hz\nDuration Time(s)  1\nMemo.\n1 2 3\n1 2\n", RecordFormat::automatic, {}, 5, 1, "truncated", "data line has 3 values"},
    {"knet bad scale", "Scale Factor      1(gal)\nSampling Freq(Hz) 100Hz\nDuration Time(s)  1\nMemo.\n1 2\n", RecordFormat::automatic, {}, 1, 19, "header", "Scale Factor must read"},
    {"knet zero frequency", "Scale Factor      1(gal)/2\nSampling Freq(Hz) 0Hz\nDuration Time(s)  1\nMemo.\n1 2\n", RecordFormat::automatic, {}, 2, 19, "dt", "sampling frequency must be a number > 0"},
    {"knet non-integer", "Scale Factor      1(gal)/2\nSampling Freq(Hz) 100Hz\nDuration Time(s)  1\nMemo.\n1 2 3 4 5 6 7 8.5\n", RecordFormat::automatic, {}, 5, 15, "number", "'8.5' is not an integer count"},
    {"knet missing memo", "Scale Factor      1(gal)/2\nSampling Freq(Hz) 100Hz\nDuration Time(s)  1\n1 2\n", RecordFormat::automatic, {}, 1, 1, "header", "no 'Memo.' line"},
};

TEST(RecordReader, BadFilesGiveOneLocatedError) {
  for (const Bad& b : kBad) {
    SCOPED_TRACE(b.what);
    RecordReadOptions o;
    o.format = b.format;
    o.unit = b.unit;
    try {
      parse_record(b.text, "bad.txt", o);
      ADD_FAILURE() << "no error";
    } catch (const ModelError& e) {
      EXPECT_EQ(e.file, "bad.txt");
      EXPECT_EQ(e.rule, b.rule) << e.what();
      EXPECT_EQ(e.line, b.line) << e.what();
      EXPECT_EQ(e.column, b.column) << e.what();
      EXPECT_NE(e.message.find(b.says), std::string::npos) << e.what();
    }
  }
}

TEST(RecordReader, MissingFileIsAModelError) {
  try {
    read_record("/nonexistent/record.AT2");
    ADD_FAILURE() << "no error";
  } catch (const ModelError& e) {
    EXPECT_EQ(e.rule, "file-not-readable");
  }
}

TEST(RecordReader, UnitsAndFormatNames) {
  EXPECT_EQ(parse_acceleration_unit("G"), AccelerationUnit::g);
  EXPECT_EQ(parse_acceleration_unit("cm/s^2"), AccelerationUnit::gal);
  EXPECT_EQ(parse_acceleration_unit(" m/s2 "), AccelerationUnit::m_per_s2);
  EXPECT_EQ(parse_acceleration_unit("ft/s2"), std::nullopt);
  EXPECT_DOUBLE_EQ(metres_per_second2(AccelerationUnit::g), 9.80665);
  EXPECT_EQ(parse_record_format("at2"), RecordFormat::at2);
  EXPECT_EQ(parse_record_format("knet"), RecordFormat::knet);
  EXPECT_EQ(parse_record_format("xyz"), std::nullopt);
}

}  // namespace
}  // namespace railquake
