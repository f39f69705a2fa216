// The line database (structure/line.h, io/line_file.h): the shipped model line is what
// generate_line(seed 1) makes and has the stated properties; the generator is deterministic;
// the CSV round trip is exact; block_at at joints and ends; every check_line rule and every
// CSV error, each with its row or its line:column and rule.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "railquake/io/line_file.h"
#include "railquake/structure/line.h"

namespace railquake {
namespace {

const std::string kShipped = std::string(RAILQUAKE_SOURCE_DIR) + "/models/line_6300.csv";

std::string file_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

int count_type(const Line& line, BlockType t) {
  int n = 0;
  for (const StructureBlock& b : line.blocks) n += b.type == t ? 1 : 0;
  return n;
}

TEST(Line, BlockTypeNamesRoundTrip) {
  for (BlockType t : {BlockType::rigid_frame, BlockType::adjustment_girder, BlockType::over_bridge,
                      BlockType::river_bridge, BlockType::pre_run, BlockType::post_run}) {
    ASSERT_TRUE(parse_block_type(to_string(t)).has_value()) << to_string(t);
    EXPECT_EQ(*parse_block_type(to_string(t)), t);
  }
  EXPECT_STREQ(to_string(BlockType::adjustment_girder), "adjustment_girder");
  EXPECT_FALSE(parse_block_type("viaduct").has_value());
  EXPECT_FALSE(parse_block_type("Rigid_Frame").has_value());  // names are case-sensitive
  EXPECT_FALSE(parse_block_type("").has_value());
}

// ---- the shipped model line ----------------------------------------------------------------

TEST(ShippedLine, IsExactlyWhatTheGeneratorMakesWithSeed1) {
  const Line shipped = load_line(kShipped);  // load_line runs check_line
  EXPECT_FALSE(check_line(shipped).has_value());
  const Line generated = generate_line(LineGeneratorOptions{});
  EXPECT_EQ(shipped, generated);  // every field, exactly: 17 digits round trip
  // And the file byte for byte, comments included (what `railquake line generate --seed 1`
  // writes).
  EXPECT_EQ(file_text(kShipped), generated_line_csv(LineGeneratorOptions{}));
  EXPECT_EQ(shipped.name, "model line");
}

TEST(ShippedLine, HasTheModelLinesLayout) {
  const Line line = load_line(kShipped);
  ASSERT_GE(line.blocks.size(), 3u);
  EXPECT_EQ(line.blocks.front().type, BlockType::pre_run);
  EXPECT_EQ(line.blocks.front().id, "PRE");
  EXPECT_EQ(line.blocks.back().type, BlockType::post_run);
  EXPECT_EQ(line.blocks.back().id, "POST");
  EXPECT_EQ(line.x_start(), 0.0);
  EXPECT_EQ(line.blocks.front().length, 200.0);
  EXPECT_EQ(line.blocks.back().length, 200.0);
  EXPECT_EQ(count_type(line, BlockType::river_bridge), 4);
  EXPECT_EQ(count_type(line, BlockType::over_bridge), 4);
  // Between the runs: 6300 m to within one 32 m unit (the unit count is rounded to the
  // nearest, so the generator is within 16 m; the brief's bound is one unit).
  const double inner = line.blocks.back().x_start - line.blocks.front().x_end();
  EXPECT_NEAR(inner, 6300.0, 32.0);
  // Every block with DOFs is followed by a girder, except the pre-run and the last unit's
  // girder before the post-run: units of (block, girder).
  for (std::size_t i = 1; i + 1 < line.blocks.size(); i += 2) {
    SCOPED_TRACE(line.blocks[i].id);
    EXPECT_NE(line.blocks[i].type, BlockType::adjustment_girder);
    EXPECT_EQ(line.blocks[i + 1].type, BlockType::adjustment_girder);
  }
  // The bridges alternate river, over, ... and are spread: one in each eighth of the line.
  std::vector<const StructureBlock*> bridges;
  for (const StructureBlock& b : line.blocks) {
    if (b.type == BlockType::river_bridge || b.type == BlockType::over_bridge) bridges.push_back(&b);
  }
  ASSERT_EQ(bridges.size(), 8u);
  for (std::size_t k = 0; k < bridges.size(); ++k) {
    SCOPED_TRACE(bridges[k]->id);
    EXPECT_EQ(bridges[k]->type, k % 2 == 0 ? BlockType::river_bridge : BlockType::over_bridge);
    const double fraction = (bridges[k]->x_centre() - line.blocks.front().x_end()) / inner;
    EXPECT_GT(fraction, static_cast<double>(k) / 8.0);
    EXPECT_LT(fraction, static_cast<double>(k + 1) / 8.0);
  }
  EXPECT_EQ(bridges[0]->id, "RB1");
  EXPECT_EQ(bridges[1]->id, "OB1");
}

TEST(ShippedLine, PropertiesInsideTheStatedRanges) {
  const Line line = load_line(kShipped);
  int frames = 0, typical = 0;
  double kh_sum = 0.0;
  for (const StructureBlock& b : line.blocks) {
    SCOPED_TRACE(b.id);
    // Exact bounds: the draws are clamped or uniform in closed ranges (no tolerance needed).
    switch (b.type) {
      case BlockType::rigid_frame:
        ++frames;
        typical += b.height >= 10.5 && b.height <= 12.5 ? 1 : 0;
        kh_sum += b.kh;
        EXPECT_EQ(b.length, 24.0);
        EXPECT_GE(b.height, 5.0);
        EXPECT_LE(b.height, 12.5);
        EXPECT_GE(b.mass, 450e3);
        EXPECT_LE(b.mass, 550e3);
        break;
      case BlockType::river_bridge:
        EXPECT_EQ(b.length, 40.0);
        EXPECT_GE(b.height, 14.0);
        EXPECT_LE(b.height, 16.0);
        EXPECT_GE(b.teq, 0.9);  // the longest periods
        break;
      case BlockType::over_bridge:
        EXPECT_EQ(b.length, 30.0);
        EXPECT_GE(b.height, 7.0);
        EXPECT_LE(b.height, 9.0);
        EXPECT_LE(b.teq, 0.6);  // short periods
        break;
      case BlockType::adjustment_girder:
        EXPECT_EQ(b.length, 8.0);
        EXPECT_EQ(b.mass, 120e3);
        continue;  // kh, teq unused
      default: break;
    }
    // model.md section 5: heights 5-16 m, kh 0.5-1.0, Teq 0.5-1.0 s.
    EXPECT_GE(b.height, 5.0);
    EXPECT_LE(b.height, 16.0);
    EXPECT_GE(b.kh, 0.5);
    EXPECT_LE(b.kh, 1.0);
    EXPECT_GE(b.teq, 0.5);
    EXPECT_LE(b.teq, 1.0);
    EXPECT_EQ(b.damping, 0.05);
  }
  EXPECT_EQ(frames, 186);  // n = floor((6300 - 4 * 48 - 4 * 38) / 32 + 0.5) = 186
  // Mostly 10.5-12.5 m: the count is Binomial(186, 0.9), mean 167.4, sd 4.1; 4 sd either
  // side (a fixed seed, so this only guards the stated 90 % against a wrong branch).
  EXPECT_NEAR(typical, 167.4, 4 * 4.1);
  // kh U[0.5, 1]: the mean of 186 has sd 0.1443 / sqrt(186) = 0.0106; 4 sd.
  EXPECT_NEAR(kh_sum / frames, 0.75, 4 * 0.0106);
}

TEST(ShippedLine, RunsAreTheMeansOfTheEndFrames) {
  const Line line = generate_line(LineGeneratorOptions{});
  std::vector<const StructureBlock*> frames;
  for (const StructureBlock& b : line.blocks) {
    if (b.type == BlockType::rigid_frame) frames.push_back(&b);
  }
  ASSERT_GE(frames.size(), 20u);
  double h = 0.0, kh = 0.0, teq = 0.0, m = 0.0;
  for (std::size_t i = frames.size() - 10; i < frames.size(); ++i) {
    h += frames[i]->height;
    kh += frames[i]->kh;
    teq += frames[i]->teq;
    m += frames[i]->mass / frames[i]->length;
  }
  const StructureBlock& post = line.blocks.back();
  // Sums of 10 values in the generator's order: identical arithmetic, a few ulp at most
  // from reassociation; 1e-12 relative.
  EXPECT_NEAR(post.height, h / 10.0, 1e-12 * post.height);
  EXPECT_NEAR(post.kh, kh / 10.0, 1e-12 * post.kh);
  EXPECT_NEAR(post.teq, teq / 10.0, 1e-12 * post.teq);
  EXPECT_NEAR(post.mass, m / 10.0 * 200.0, 1e-12 * post.mass);
}

// ---- the generator ----------------------------------------------------------------------------

TEST(LineGenerator, SameSeedSameTextOtherSeedOther) {
  LineGeneratorOptions a;
  a.seed = 7;
  EXPECT_EQ(generated_line_csv(a), generated_line_csv(a));
  EXPECT_EQ(line_csv(generate_line(a)), line_csv(generate_line(a)));
  LineGeneratorOptions b = a;
  b.seed = 8;
  EXPECT_NE(line_csv(generate_line(a)), line_csv(generate_line(b)));
  // The layout does not depend on the seed, only the drawn values.
  const Line la = generate_line(a), lb = generate_line(b);
  ASSERT_EQ(la.blocks.size(), lb.blocks.size());
  for (std::size_t i = 0; i < la.blocks.size(); ++i) {
    EXPECT_EQ(la.blocks[i].id, lb.blocks[i].id);
    EXPECT_EQ(la.blocks[i].x_start, lb.blocks[i].x_start);
  }
  EXPECT_FALSE(check_line(la).has_value());
  EXPECT_FALSE(check_line(lb).has_value());
}

TEST(LineGenerator, OtherOptionsStillMakeValidLines) {
  LineGeneratorOptions o;
  o.length = 1000.0;
  o.river_bridges = 0;
  o.over_bridges = 0;
  Line line = generate_line(o);
  EXPECT_FALSE(check_line(line).has_value());
  EXPECT_EQ(count_type(line, BlockType::rigid_frame), 31);  // 1000 / 32 = 31.25 -> 31
  o.river_bridges = 3;
  o.over_bridges = 1;
  o.length = 200.0;  // (200 - 182) / 32 + 0.5 = 1.06 -> one rigid frame, bridges adjacent
  o.pre_run_length = 50.0;
  line = generate_line(o);
  EXPECT_FALSE(check_line(line).has_value());
  EXPECT_EQ(count_type(line, BlockType::river_bridge), 3);
  EXPECT_EQ(count_type(line, BlockType::over_bridge), 1);
  EXPECT_EQ(count_type(line, BlockType::rigid_frame), 1);
  EXPECT_EQ(line.blocks.front().length, 50.0);
  // The pre- and post-run both stand for the one rigid frame.
  EXPECT_EQ(line.blocks.front().kh, line.blocks.back().kh);
}

TEST(LineGenerator, InvalidOptionsAreRefused) {
  const std::vector<std::pair<std::function<void(LineGeneratorOptions&)>, std::string>> cases = {
      {[](auto& o) { o.length = 0.0; }, "length"},
      {[](auto& o) { o.length = std::numeric_limits<double>::quiet_NaN(); }, "length"},
      {[](auto& o) { o.river_bridges = -1; }, "river_bridges"},
      {[](auto& o) { o.over_bridges = 101; }, "over_bridges"},
      {[](auto& o) { o.pre_run_length = -200.0; }, "pre_run_length"},
      {[](auto& o) { o.post_run_length = 0.0; }, "post_run_length"},
      {[](auto& o) { o.length = 300.0; }, "no room"},  // the 8 bridges alone take 344 m
      {[](auto& o) { o.name = "two\nlines"; }, "name"},
  };
  for (const auto& [edit, word] : cases) {
    SCOPED_TRACE(word);
    LineGeneratorOptions o;
    edit(o);
    std::string error;
    EXPECT_FALSE(o.IsValid(&error));
    EXPECT_NE(error.find(word), std::string::npos) << error;
    EXPECT_FALSE(o.IsValid(nullptr));
    EXPECT_THROW(generate_line(o), std::invalid_argument);
  }
  EXPECT_TRUE(LineGeneratorOptions{}.IsValid(nullptr));
}

// ---- a small line by hand -------------------------------------------------------------------

StructureBlock block(const std::string& id, BlockType type, double x, double length) {
  StructureBlock b;
  b.id = id;
  b.type = type;
  b.x_start = x;
  b.length = length;
  const bool girder = type == BlockType::adjustment_girder;
  b.height = girder ? 0.0 : 11.0;
  b.mass = girder ? 120e3 : 500e3;
  b.kh = girder ? 0.0 : 0.7;
  b.teq = girder ? 0.0 : 0.8;
  return b;
}

// Rows 1..8: PRE, RF1, AG1, RF2, AG2, RB1, AG3, POST.
Line small_line() {
  Line line;
  line.name = "small";
  line.blocks = {block("PRE", BlockType::pre_run, 0.0, 200.0),
                 block("RF1", BlockType::rigid_frame, 200.0, 24.0),
                 block("AG1", BlockType::adjustment_girder, 224.0, 8.0),
                 block("RF2", BlockType::rigid_frame, 232.0, 24.0),
                 block("AG2", BlockType::adjustment_girder, 256.0, 8.0),
                 block("RB1", BlockType::river_bridge, 264.0, 40.0),
                 block("AG3", BlockType::adjustment_girder, 304.0, 8.0),
                 block("POST", BlockType::post_run, 312.0, 200.0)};
  return line;
}

TEST(Line, BlockAtJointsAndEnds) {
  const Line line = small_line();
  EXPECT_EQ(line.x_start(), 0.0);
  EXPECT_EQ(line.x_end(), 512.0);
  EXPECT_EQ(line.block_at(0.0), 0);       // the start belongs to the first block
  EXPECT_EQ(line.block_at(100.0), 0);
  EXPECT_EQ(line.block_at(200.0), 1);     // a joint belongs to the block starting there
  EXPECT_EQ(line.block_at(std::nextafter(200.0, 0.0)), 0);
  EXPECT_EQ(line.block_at(224.0), 2);
  EXPECT_EQ(line.block_at(230.0), 2);
  EXPECT_EQ(line.block_at(232.0), 3);
  EXPECT_EQ(line.block_at(311.999), 6);
  EXPECT_EQ(line.block_at(312.0), 7);
  EXPECT_EQ(line.block_at(512.0), 7);     // the end belongs to the last block
  EXPECT_EQ(line.block_at(std::nextafter(512.0, 1e9)), -1);
  EXPECT_EQ(line.block_at(-1e-9), -1);
  EXPECT_EQ(line.block_at(std::numeric_limits<double>::quiet_NaN()), -1);
  EXPECT_EQ(Line{}.block_at(0.0), -1);
  // On the generated line, each block's centre is in that block.
  const Line model = generate_line(LineGeneratorOptions{});
  for (std::size_t i = 0; i < model.blocks.size(); ++i) {
    EXPECT_EQ(model.block_at(model.blocks[i].x_centre()), static_cast<int>(i));
    EXPECT_EQ(model.block_at(model.blocks[i].x_start), static_cast<int>(i));
  }
}

TEST(CheckLine, TheSmallLineIsValidAndSoAreItsBoundaries) {
  EXPECT_FALSE(check_line(small_line()).has_value());
  Line line = small_line();
  line.blocks[1].kh = 3.0;                   // kh's closed upper bound
  line.blocks[1].teq = 5.0;                  // teq's closed upper bound
  line.blocks[1].damping = 0.0;              // damping's closed lower bound
  line.blocks[3].x_start += 0.9e-6;          // within the 1e-6 m joint tolerance
  line.blocks[2].kh = -1.0;                  // a girder's kh and teq are not used
  line.blocks[2].teq = 99.0;
  EXPECT_FALSE(check_line(line).has_value()) << check_line(line)->message;
  // A line need not start at 0, nor have runs or girders.
  Line bare;
  bare.blocks = {block("A", BlockType::rigid_frame, -50.0, 24.0)};
  EXPECT_FALSE(check_line(bare).has_value());
}

struct Violation {
  const char* what;
  std::function<void(Line&)> edit;
  int row;
  std::vector<std::string> words;  // the message names these (id, field, value, ...)
};

TEST(CheckLine, EachRuleBrokenOnceGivesItsRow) {
  const std::vector<Violation> cases = {
      {"gap", [](Line& l) { l.blocks[3].x_start += 0.5; }, 4, {"RF2", "gap", "0.5", "AG1", "232.5"}},
      {"overlap", [](Line& l) { l.blocks[3].x_start -= 2.0; }, 4, {"RF2", "overlap", "2", "230"}},
      {"gap just over the tolerance", [](Line& l) { l.blocks[5].x_start += 2e-6; }, 6, {"RB1", "gap"}},
      {"duplicate id", [](Line& l) { l.blocks[4].id = "AG1"; }, 5, {"AG1", "row 3"}},
      {"empty id", [](Line& l) { l.blocks[1].id = ""; }, 2, {"id", "empty"}},
      {"id with a blank", [](Line& l) { l.blocks[1].id = "RF 1"; }, 2, {"RF 1", "' '"}},
      {"id with a comma", [](Line& l) { l.blocks[1].id = "RF,1"; }, 2, {"','"}},
      {"zero mass", [](Line& l) { l.blocks[1].mass = 0.0; }, 2, {"RF1", "mass", "0"}},
      {"negative mass", [](Line& l) { l.blocks[2].mass = -120e3; }, 3, {"AG1", "mass", "-120000"}},
      {"zero length", [](Line& l) { l.blocks.back().length = 0.0; }, 8, {"POST", "length", "0"}},
      {"kh above 3", [](Line& l) { l.blocks[5].kh = 3.5; }, 6, {"RB1", "kh", "3.5", "(0, 3]"}},
      {"kh zero", [](Line& l) { l.blocks[0].kh = 0.0; }, 1, {"PRE", "kh", "0"}},
      {"teq above 5", [](Line& l) { l.blocks[3].teq = 5.5; }, 4, {"RF2", "teq", "5.5"}},
      {"teq negative", [](Line& l) { l.blocks[3].teq = -0.1; }, 4, {"RF2", "teq", "-0.1"}},
      {"height zero with DOFs", [](Line& l) { l.blocks[1].height = 0.0; }, 2, {"RF1", "height", "0"}},
      {"girder height negative", [](Line& l) { l.blocks[2].height = -1.0; }, 3, {"AG1", "height", "-1"}},
      {"NaN", [](Line& l) { l.blocks[3].height = std::nan(""); }, 4, {"RF2", "height", "finite"}},
      {"crack ratio", [](Line& l) { l.blocks[1].crack_ratio = 1.5; }, 2, {"RF1", "crack_ratio 1.5"}},
      {"yield secant ratio", [](Line& l) { l.blocks[1].yield_secant_ratio = 0.0; }, 2,
       {"yield_secant_ratio 0"}},
      {"damping 0.5", [](Line& l) { l.blocks[5].damping = 0.5; }, 6, {"RB1", "damping", "0.5"}},
      {"damping negative", [](Line& l) { l.blocks[5].damping = -0.01; }, 6, {"damping", "-0.01"}},
      {"girder first", [](Line& l) { l.blocks[0] = block("AG0", BlockType::adjustment_girder, 0.0, 200.0); },
       1, {"AG0", "first"}},
      {"girder last", [](Line& l) { l.blocks.pop_back(); }, 7, {"AG3", "last"}},
      {"girder next to a girder", [](Line& l) { l.blocks[3].type = BlockType::adjustment_girder; }, 3,
       {"AG1", "RF2", "row 4"}},
      {"pre_run not first", [](Line& l) { l.blocks[3].type = BlockType::pre_run; }, 4, {"RF2", "pre_run"}},
      {"post_run not last", [](Line& l) { l.blocks[5].type = BlockType::post_run; }, 6, {"RB1", "post_run"}},
      {"no blocks", [](Line& l) { l.blocks.clear(); }, 0, {"no blocks"}},
  };
  for (const Violation& v : cases) {
    SCOPED_TRACE(v.what);
    Line line = small_line();
    v.edit(line);
    const auto problem = check_line(line);
    ASSERT_TRUE(problem.has_value());
    EXPECT_EQ(problem->row, v.row) << problem->message;
    if (v.row > 0) {
      EXPECT_EQ(problem->message.rfind("row " + std::to_string(v.row) + ", block '", 0), 0u)
          << problem->message;
    }
    for (const std::string& w : v.words) {
      EXPECT_NE(problem->message.find(w), std::string::npos) << "'" << w << "' in: " << problem->message;
    }
  }
}

// ---- CSV ---------------------------------------------------------------------------------------

TEST(LineCsv, RoundTripIsExact) {
  const Line model = generate_line(LineGeneratorOptions{});
  EXPECT_EQ(parse_line(line_csv(model), "model.csv"), model);
  Line odd = small_line();
  odd.name = "odd values: 1/3, 1e-300, -0.1 # not a comment";
  for (StructureBlock& b : odd.blocks) b.x_start -= 1.0 / 3.0;  // no short decimal form
  odd.blocks[1].mass = 1.0 / 3.0;
  odd.blocks[1].kh = 1e-300;
  odd.blocks[1].teq = std::nextafter(5.0, 0.0);
  odd.blocks[1].crack_ratio = 0.1;
  odd.blocks[1].yield_secant_ratio = 0.7;
  odd.blocks[1].post_yield_ratio = 0.0;
  odd.blocks[1].damping = 0.499999999999;
  odd.blocks[2].height = 0.0;
  ASSERT_FALSE(check_line(odd).has_value()) << check_line(odd)->message;
  const std::string text = line_csv(odd);
  EXPECT_EQ(parse_line(text, "odd.csv"), odd);
  EXPECT_EQ(line_csv(parse_line(text, "odd.csv")), text);
  // No name: no name line, and an empty name back.
  odd.name.clear();
  EXPECT_EQ(line_csv(odd).rfind("id,type,", 0), 0u);
  EXPECT_EQ(parse_line(line_csv(odd), "odd.csv"), odd);
  // Comments are written after the name and skipped on reading.
  odd.name = "n";
  EXPECT_EQ(parse_line(line_csv(odd, {"a comment", "", "another"}), "c.csv"), odd);
  EXPECT_THROW(line_csv(odd, {"two\nlines"}), std::invalid_argument);
  EXPECT_THROW(line_csv(odd, {"name: x"}), std::invalid_argument);
}

TEST(LineCsv, OptionalColumnsAnyOrderBlanksCommentsAndCrlf) {
  const std::string text =
      "# a comment before the name\r\n"
      "#   name:   hand line  \r\n"
      "# name: not this one (only the first name line counts)\r\n"
      "\r\n"
      "type, id ,x_start,length,height,mass,teq,kh,damping\r\n"
      "rigid_frame,A,  0 ,24,11,5e5,0.8,+0.7,0.04\r\n"
      "   # an indented comment\r\n"
      "\t\r\n"
      "adjustment_girder,G,24,8,0,1.2E5,0,0,0.05\r\n"
      "rigid_frame,B,32,24,11,500000,0.8,0.7,0.05";  // no final line break
  const Line line = parse_line(text, "hand.csv");
  EXPECT_EQ(line.name, "hand line");
  ASSERT_EQ(line.blocks.size(), 3u);
  EXPECT_EQ(line.blocks[0].id, "A");
  EXPECT_EQ(line.blocks[0].kh, 0.7);
  EXPECT_EQ(line.blocks[0].teq, 0.8);
  EXPECT_EQ(line.blocks[0].damping, 0.04);
  EXPECT_EQ(line.blocks[1].mass, 1.2e5);
  EXPECT_EQ(line.blocks[2].x_start, 32.0);
  // The absent columns take StructureBlock's defaults.
  const StructureBlock defaults;
  for (const StructureBlock& b : line.blocks) {
    EXPECT_EQ(b.crack_ratio, defaults.crack_ratio);
    EXPECT_EQ(b.yield_secant_ratio, defaults.yield_secant_ratio);
    EXPECT_EQ(b.post_yield_ratio, defaults.post_yield_ratio);
  }
}

struct CsvError {
  const char* what;
  std::string text;
  int line, column;
  std::string rule;
  std::string word;  // in the message
};

const std::string kHeader = "id,type,x_start,length,height,mass,kh,teq\n";
const std::string kRow1 = "RF1,rigid_frame,0,24,11,5e5,0.7,0.8\n";
const std::string kRow2 = "AG1,adjustment_girder,24,8,0,1.2e5,0,0\n";
const std::string kRow3 = "RF2,rigid_frame,32,24,11,5e5,0.7,0.8\n";

TEST(LineCsv, EachErrorWithLineColumnAndRule) {
  const std::vector<CsvError> cases = {
      {"unknown column", "id,type,x_start,length,height,mass,khh,teq\n" + kRow1, 1, 36, "header", "khh"},
      {"column twice", "id,type,x_start,length,height,mass,kh,teq,  id\n", 1, 45, "header", "twice"},
      {"missing column", "# x\nid,type,x_start,length,height,mass,kh\n", 2, 1, "header", "teq"},
      {"empty column name", "id,type,,length,height,mass,kh,teq\n", 1, 9, "header", "empty"},
      {"no header", "# only comments\n\n", 2, 1, "header", "no header"},
      {"empty file", "", 1, 1, "header", "no header"},
      {"too few fields", kHeader + "RF1,rigid_frame,0,24,11,5e5,0.7\n", 2, 32, "format", "found 7"},
      {"too many fields", kHeader + "RF1,rigid_frame,0,24,11,5e5,0.7,0.8, 9\n", 2, 38, "format",
       "found 9"},
      {"not a number", kHeader + kRow1 + "AG1,adjustment_girder,24,8,0,heavy,0,0\n", 3, 30, "number",
       "'mass'"},
      {"empty number", kHeader + "RF1,rigid_frame,0,24,,5e5,0.7,0.8\n", 2, 22, "number", "'height'"},
      {"trailing text", kHeader + "RF1,rigid_frame,0,24m,11,5e5,0.7,0.8\n", 2, 19, "number", "24m"},
      {"nan", kHeader + "RF1,rigid_frame,0,24,11,5e5,nan,0.8\n", 2, 29, "number", "'kh'"},
      {"inf", kHeader + "RF1,rigid_frame,0,24,11,5e5,0.7,inf\n", 2, 33, "number", "'teq'"},
      {"overflow", kHeader + "RF1,rigid_frame,1e999,24,11,5e5,0.7,0.8\n", 2, 17, "number", "1e999"},
      {"two signs", kHeader + "RF1,rigid_frame,+-1,24,11,5e5,0.7,0.8\n", 2, 17, "number", "+-1"},
      {"unknown type", kHeader + "RF1, viaduct ,0,24,11,5e5,0.7,0.8\n", 2, 6, "enum", "viaduct"},
      {"check_line at its row", kHeader + kRow1 + "# comment\n\n" + kRow2 + "RF2,rigid_frame,32,24,11,5e5,3.5,0.8\n",
       6, 1, "line", "row 3, block 'RF2': kh"},
      {"gap at its row", kHeader + kRow1 + kRow2 + "RF2,rigid_frame,33,24,11,5e5,0.7,0.8\n", 4, 1, "line",
       "gap"},
      {"no rows", "# name: x\n" + kHeader, 2, 1, "line", "no blocks"},
  };
  for (const CsvError& c : cases) {
    SCOPED_TRACE(c.what);
    try {
      parse_line(c.text, "bad.csv");
      ADD_FAILURE() << "no error";
    } catch (const ModelError& e) {
      EXPECT_EQ(e.file, "bad.csv");
      EXPECT_EQ(e.line, c.line) << e.what();
      EXPECT_EQ(e.column, c.column) << e.what();
      EXPECT_EQ(e.rule, c.rule) << e.what();
      EXPECT_NE(e.message.find(c.word), std::string::npos) << e.what();
      const std::string prefix = "bad.csv:" + std::to_string(c.line) + ":" + std::to_string(c.column) + ":";
      EXPECT_EQ(std::string(e.what()).rfind(prefix, 0), 0u) << e.what();
    }
  }
  // The valid file these are made from.
  EXPECT_NO_THROW(parse_line(kHeader + kRow1 + kRow2 + kRow3, "good.csv"));
}

TEST(LineCsv, MissingFileIsAModelError) {
  try {
    load_line("/nonexistent/line.csv");
    ADD_FAILURE() << "no error";
  } catch (const ModelError& e) {
    EXPECT_EQ(e.rule, "file-not-readable");
    EXPECT_EQ(e.file, "/nonexistent/line.csv");
  }
}

}  // namespace
}  // namespace railquake
