#include "railquake/structure/line.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string_view>

#include "railquake/structure/trilinear.h"

namespace railquake {

const char* to_string(BlockType t) {
  switch (t) {
    case BlockType::rigid_frame: return "rigid_frame";
    case BlockType::adjustment_girder: return "adjustment_girder";
    case BlockType::over_bridge: return "over_bridge";
    case BlockType::river_bridge: return "river_bridge";
    case BlockType::pre_run: return "pre_run";
    case BlockType::post_run: return "post_run";
  }
  return "?";
}

std::optional<BlockType> parse_block_type(const std::string& s) {
  for (BlockType t : {BlockType::rigid_frame, BlockType::adjustment_girder, BlockType::over_bridge,
                      BlockType::river_bridge, BlockType::pre_run, BlockType::post_run}) {
    if (s == to_string(t)) return t;
  }
  return std::nullopt;
}

int Line::block_at(double x) const {
  if (blocks.empty() || !(x >= x_start() && x <= x_end())) return -1;
  // The last block starting at or before x: a joint belongs to the block that starts there.
  const auto it = std::upper_bound(blocks.begin(), blocks.end(), x,
                                   [](double v, const StructureBlock& b) { return v < b.x_start; });
  return static_cast<int>(it - blocks.begin()) - 1;
}

namespace {

constexpr double kJointTolerance = 1e-6;  // m, contiguity of consecutive blocks

bool has_dofs(BlockType t) { return t != BlockType::adjustment_girder; }

// The shortest text that reads back as v (for messages).
std::string number(double v) {
  char buf[40];
  const auto result = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, result.ptr);
}

bool valid_id_char(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '-' || c == '.';
}

}  // namespace

std::optional<LineProblem> check_line(const Line& line) {
  if (line.blocks.empty()) return LineProblem{0, "the line has no blocks"};
  const int n = static_cast<int>(line.blocks.size());
  for (int i = 0; i < n; ++i) {
    const StructureBlock& b = line.blocks[static_cast<std::size_t>(i)];
    const int row = i + 1;
    const std::string where = "row " + std::to_string(row) + ", block '" + b.id + "': ";
    auto problem = [&](const std::string& what) { return LineProblem{row, where + what}; };

    if (b.id.empty()) return problem("the id is empty");
    for (char c : b.id) {
      if (!valid_id_char(c)) {
        return problem("the id may contain letters, digits, '_', '-' and '.' only, not '" +
                       std::string(1, c) + "'");
      }
    }
    for (int j = 0; j < i; ++j) {
      if (line.blocks[static_cast<std::size_t>(j)].id == b.id) {
        return problem("id already used by row " + std::to_string(j + 1));
      }
    }
    const std::pair<const char*, double> fields[] = {
        {"x_start", b.x_start},         {"length", b.length},
        {"height", b.height},           {"mass", b.mass},
        {"kh", b.kh},                   {"teq", b.teq},
        {"crack_ratio", b.crack_ratio}, {"yield_secant_ratio", b.yield_secant_ratio},
        {"post_yield_ratio", b.post_yield_ratio}, {"damping", b.damping}};
    for (const auto& [name, value] : fields) {
      if (!std::isfinite(value)) return problem(std::string(name) + " must be finite, got " + number(value));
    }
    if (!(b.length > 0.0)) return problem("length must be > 0 m, got " + number(b.length));
    if (i > 0) {
      const StructureBlock& p = line.blocks[static_cast<std::size_t>(i - 1)];
      const double d = b.x_start - p.x_end();
      if (d > kJointTolerance) {
        return problem("gap of " + number(d) + " m after block '" + p.id + "': x_start " +
                       number(b.x_start) + " but the previous block ends at " + number(p.x_end()));
      }
      if (d < -kJointTolerance) {
        return problem("overlap of " + number(-d) + " m with block '" + p.id + "': x_start " +
                       number(b.x_start) + " but the previous block ends at " + number(p.x_end()));
      }
    }
    if (!(b.mass > 0.0)) return problem("mass must be > 0 kg, got " + number(b.mass));
    if (has_dofs(b.type)) {
      if (!(b.height > 0.0)) {
        return problem(std::string("height must be > 0 m for a ") + to_string(b.type) + ", got " +
                       number(b.height));
      }
      if (!(b.kh > 0.0 && b.kh <= 3.0)) return problem("kh must be in (0, 3], got " + number(b.kh));
      if (!(b.teq > 0.0 && b.teq <= 5.0)) {
        return problem("teq must be in (0, 5] s, got " + number(b.teq));
      }
    } else if (!(b.height >= 0.0)) {
      return problem("height must be >= 0 m, got " + number(b.height));
    }
    SkeletonRatios ratios;
    ratios.crack_ratio = b.crack_ratio;
    ratios.yield_secant_ratio = b.yield_secant_ratio;
    ratios.post_yield_ratio = b.post_yield_ratio;
    std::string error;
    if (!ratios.IsValid(&error)) {
      return problem("skeleton ratios (crack_ratio " + number(b.crack_ratio) + ", yield_secant_ratio " +
                     number(b.yield_secant_ratio) + ", post_yield_ratio " +
                     number(b.post_yield_ratio) + "): " + error);
    }
    if (!(b.damping >= 0.0 && b.damping < 0.5)) {
      return problem("damping must be in [0, 0.5), got " + number(b.damping));
    }
    if (b.type == BlockType::adjustment_girder) {
      if (i == 0) return problem("an adjustment girder cannot be the first block (it rests on its neighbours)");
      if (i == n - 1) return problem("an adjustment girder cannot be the last block (it rests on its neighbours)");
      for (int j : {i - 1, i + 1}) {
        const StructureBlock& o = line.blocks[static_cast<std::size_t>(j)];
        if (!has_dofs(o.type)) {
          return problem("an adjustment girder must rest on blocks with DOFs, but its neighbour '" +
                         o.id + "' (row " + std::to_string(j + 1) + ") is an adjustment girder too");
        }
      }
    }
    if (b.type == BlockType::pre_run && i != 0) {
      return problem("type pre_run is allowed only as the first block");
    }
    if (b.type == BlockType::post_run && i != n - 1) {
      return problem("type post_run is allowed only as the last block");
    }
  }
  return std::nullopt;
}

// ---- generator ----------------------------------------------------------------------------

namespace {

constexpr double kRigidFrameLength = 24.0, kGirderLength = 8.0;
constexpr double kUnitLength = kRigidFrameLength + kGirderLength;  // 32 m
constexpr double kRiverBridgeLength = 40.0, kOverBridgeLength = 30.0;
constexpr double kRiverUnitLength = kRiverBridgeLength + kGirderLength;  // 48 m
constexpr double kOverUnitLength = kOverBridgeLength + kGirderLength;    // 38 m
constexpr double kTonne = 1000.0;
constexpr int kRunAverageCount = 10;  // rigid frames averaged for the pre- / post-run

// The number n of rigid-frame units (line.h: nearest integer, halves up).
long long rigid_frame_units(const LineGeneratorOptions& o) {
  const double rest = o.length - kRiverUnitLength * o.river_bridges - kOverUnitLength * o.over_bridges;
  return static_cast<long long>(std::floor(rest / kUnitLength + 0.5));
}

// The random source of line.h: bit-identical wherever mt19937_64 and libm's log/cos are.
class Draws {
 public:
  explicit Draws(std::uint64_t seed) : engine_(seed) {}
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }  // [0, 1)
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  double normal() {
    const double u1 = uniform();
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(1.0 - u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }

 private:
  std::mt19937_64 engine_;
};

std::string numbered(const char* prefix, int k, int width) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%s%0*d", prefix, width, k);
  return buf;
}

// A pre- or post-run of `length` standing for the rigid frames `frames` (means).
StructureBlock run_block(const std::vector<const StructureBlock*>& frames, BlockType type,
                         const char* id, double length) {
  StructureBlock r;
  r.id = id;
  r.type = type;
  r.length = length;
  double height = 0.0, mass_per_metre = 0.0, kh = 0.0, teq = 0.0;
  for (const StructureBlock* f : frames) {
    height += f->height;
    mass_per_metre += f->mass / f->length;
    kh += f->kh;
    teq += f->teq;
  }
  const double count = static_cast<double>(frames.size());
  r.height = height / count;
  r.mass = mass_per_metre / count * length;
  r.kh = kh / count;
  r.teq = teq / count;
  return r;
}

}  // namespace

bool LineGeneratorOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (name.find_first_of("\r\n") != std::string::npos) return fail("name must not contain a line break");
  if (!(std::isfinite(length) && length > 0.0 && length <= 1e6)) {
    return fail("length must be in (0, 1e6] m, got " + number(length));
  }
  if (river_bridges < 0 || river_bridges > 100) {
    return fail("river_bridges must be in 0..100, got " + std::to_string(river_bridges));
  }
  if (over_bridges < 0 || over_bridges > 100) {
    return fail("over_bridges must be in 0..100, got " + std::to_string(over_bridges));
  }
  if (!(std::isfinite(pre_run_length) && pre_run_length > 0.0 && pre_run_length <= 1e5)) {
    return fail("pre_run_length must be in (0, 1e5] m, got " + number(pre_run_length));
  }
  if (!(std::isfinite(post_run_length) && post_run_length > 0.0 && post_run_length <= 1e5)) {
    return fail("post_run_length must be in (0, 1e5] m, got " + number(post_run_length));
  }
  if (rigid_frame_units(*this) < 1) {
    return fail("length " + number(length) + " m leaves no room for a rigid-frame unit (32 m) after " +
                std::to_string(river_bridges) + " river bridges (48 m each) and " +
                std::to_string(over_bridges) + " over bridges (38 m each)");
  }
  return true;
}

Line generate_line(const LineGeneratorOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("generate_line: " + error);
  const int n = static_cast<int>(rigid_frame_units(options));
  const int bridges = options.river_bridges + options.over_bridges;
  const int units = n + bridges;

  // The unit each bridge replaces, and its type (line.h).
  std::vector<int> bridge_slot(static_cast<std::size_t>(bridges));
  std::vector<bool> bridge_is_river(static_cast<std::size_t>(bridges));
  for (int k = 0; k < bridges; ++k) {
    bridge_slot[static_cast<std::size_t>(k)] =
        static_cast<int>((2LL * k + 1) * units / (2LL * bridges));
    // floor((k + 1) R / N + 1/2) - floor(k R / N + 1/2), in integers.
    const long long r = options.river_bridges;
    bridge_is_river[static_cast<std::size_t>(k)] =
        (2 * (k + 1LL) * r + bridges) / (2LL * bridges) - (2LL * k * r + bridges) / (2LL * bridges) == 1;
  }

  Line line;
  line.name = options.name;
  line.blocks.reserve(static_cast<std::size_t>(2 * units + 2));
  line.blocks.emplace_back().type = BlockType::pre_run;  // PRE, filled in at the end (no draws)
  double x = options.pre_run_length;
  Draws draws(options.seed);
  const int id_width = std::max(3, static_cast<int>(std::to_string(units).size()));
  int rf = 0, ag = 0, rb = 0, ob = 0;
  std::size_t next_bridge = 0;
  for (int slot = 0; slot < units; ++slot) {
    StructureBlock b;
    b.x_start = x;
    if (next_bridge < bridge_slot.size() && bridge_slot[next_bridge] == slot) {
      if (bridge_is_river[next_bridge]) {
        b.id = "RB" + std::to_string(++rb);
        b.type = BlockType::river_bridge;
        b.length = kRiverBridgeLength;
        b.height = draws.uniform(14.0, 16.0);
        b.kh = draws.uniform(0.5, 0.7);
        b.teq = draws.uniform(0.9, 1.0);
        b.mass = 900.0 * kTonne;
      } else {
        b.id = "OB" + std::to_string(++ob);
        b.type = BlockType::over_bridge;
        b.length = kOverBridgeLength;
        b.height = draws.uniform(7.0, 9.0);
        b.kh = draws.uniform(0.8, 1.0);
        b.teq = draws.uniform(0.5, 0.6);
        b.mass = 700.0 * kTonne;
      }
      ++next_bridge;
    } else {
      b.id = numbered("RF", ++rf, id_width);
      b.type = BlockType::rigid_frame;
      b.length = kRigidFrameLength;
      const double u0 = draws.uniform();
      b.height = u0 < 0.9 ? draws.uniform(10.5, 12.5) : draws.uniform(5.0, 10.5);
      b.kh = draws.uniform(0.5, 1.0);
      b.teq = std::clamp(0.5 + 0.5 * (b.height - 5.0) / 11.0 + 0.05 * draws.normal(), 0.5, 1.0);
      b.mass = std::clamp(500.0 * kTonne + 25.0 * kTonne * draws.normal(), 450.0 * kTonne,
                          550.0 * kTonne);
    }
    x = b.x_end();
    line.blocks.push_back(std::move(b));
    StructureBlock g;
    g.id = numbered("AG", ++ag, id_width);
    g.type = BlockType::adjustment_girder;
    g.x_start = x;
    g.length = kGirderLength;
    g.mass = 120.0 * kTonne;
    x = g.x_end();
    line.blocks.push_back(std::move(g));
  }

  std::vector<const StructureBlock*> frames;
  for (const StructureBlock& b : line.blocks) {
    if (b.type == BlockType::rigid_frame) frames.push_back(&b);
  }
  const std::size_t m = std::min<std::size_t>(kRunAverageCount, frames.size());
  StructureBlock pre = run_block({frames.begin(), frames.begin() + static_cast<std::ptrdiff_t>(m)},
                                 BlockType::pre_run, "PRE", options.pre_run_length);
  StructureBlock post = run_block({frames.end() - static_cast<std::ptrdiff_t>(m), frames.end()},
                                  BlockType::post_run, "POST", options.post_run_length);
  pre.x_start = 0.0;
  post.x_start = x;
  line.blocks.front() = std::move(pre);
  line.blocks.push_back(std::move(post));

  // A girder's deck at the mean of its neighbours' (no DOFs: the height is descriptive).
  for (std::size_t i = 1; i + 1 < line.blocks.size(); ++i) {
    StructureBlock& g = line.blocks[i];
    if (g.type == BlockType::adjustment_girder) {
      g.height = 0.5 * (line.blocks[i - 1].height + line.blocks[i + 1].height);
    }
  }
  return line;
}

}  // namespace railquake
