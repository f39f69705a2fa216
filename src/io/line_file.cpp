#include "railquake/io/line_file.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <stdexcept>
#include <string_view>

#include "text_fields.h"
#include "yaml_schema.h"  // read_file_bytes

namespace railquake {

namespace {

enum Column {
  c_id, c_type, c_x_start, c_length, c_height, c_mass, c_kh, c_teq,
  c_crack_ratio, c_yield_secant_ratio, c_post_yield_ratio, c_damping, c_count
};
constexpr int kRequiredColumns = c_teq + 1;
constexpr std::array<const char*, c_count> kColumnNames = {
    "id", "type", "x_start", "length", "height", "mass", "kh", "teq",
    "crack_ratio", "yield_secant_ratio", "post_yield_ratio", "damping"};

using io_detail::Field;
using io_detail::parse_number;
using io_detail::split_fields;
using io_detail::split_lines;
using io_detail::TextLine;
using io_detail::trim;

std::string number_text(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// "# name: <text>" -> text (trimmed); nullopt for any other comment.
std::optional<std::string> name_comment(std::string_view comment) {
  comment.remove_prefix(1);  // '#'
  comment = trim(comment);
  constexpr std::string_view key = "name:";
  if (comment.substr(0, key.size()) != key) return std::nullopt;
  return std::string(trim(comment.substr(key.size())));
}

}  // namespace

Line parse_line(const std::string& text, const std::string& file) {
  auto fail = [&](int line, int column, const std::string& message, const std::string& rule) {
    throw ModelError(file, line, column, message, rule);
  };
  Line result;
  bool named = false;
  int header_line = 0;
  std::array<int, c_count> position{};  // column index in the file of each Column, -1 absent
  position.fill(-1);
  std::vector<int> column_of_field;      // Column of each field of the header
  std::vector<int> row_line;             // file line of each row
  int last_line = 1;
  for (const TextLine& tl : split_lines(text)) {
    last_line = tl.number;
    const std::string_view content = trim(tl.text);
    if (content.empty()) continue;
    if (content.front() == '#') {
      if (header_line == 0 && !named) {
        if (auto name = name_comment(content)) {
          result.name = std::move(*name);
          named = true;
        }
      }
      continue;
    }
    const std::vector<Field> fields = split_fields(tl.text);
    if (header_line == 0) {
      header_line = tl.number;
      for (std::size_t f = 0; f < fields.size(); ++f) {
        const Field& field = fields[f];
        if (field.text.empty()) fail(tl.number, field.column, "empty column name in the header", "header");
        int found = -1;
        for (int c = 0; c < c_count; ++c) {
          if (field.text == kColumnNames[static_cast<std::size_t>(c)]) found = c;
        }
        if (found < 0) {
          std::string known;
          for (const char* name : kColumnNames) known += std::string(known.empty() ? "" : ", ") + name;
          fail(tl.number, field.column,
               "unknown column '" + std::string(field.text) + "' (the columns are " + known + ")",
               "header");
        }
        if (position[static_cast<std::size_t>(found)] >= 0) {
          fail(tl.number, field.column, "column '" + std::string(field.text) + "' named twice", "header");
        }
        position[static_cast<std::size_t>(found)] = static_cast<int>(f);
        column_of_field.push_back(found);
      }
      for (int c = 0; c < kRequiredColumns; ++c) {
        if (position[static_cast<std::size_t>(c)] < 0) {
          fail(tl.number, 1,
               std::string("the header lacks the required column '") +
                   kColumnNames[static_cast<std::size_t>(c)] +
                   "' (required: id, type, x_start, length, height, mass, kh, teq)",
               "header");
        }
      }
      continue;
    }
    if (fields.size() != column_of_field.size()) {
      const int column = fields.size() < column_of_field.size()
                             ? static_cast<int>(tl.text.size()) + 1
                             : fields[column_of_field.size()].column;
      fail(tl.number, column,
           "expected " + std::to_string(column_of_field.size()) + " fields (as the header, line " +
               std::to_string(header_line) + "), found " + std::to_string(fields.size()),
           "format");
    }
    StructureBlock b;
    for (std::size_t f = 0; f < fields.size(); ++f) {
      const Field& field = fields[f];
      const int c = column_of_field[f];
      const std::string name = kColumnNames[static_cast<std::size_t>(c)];
      if (c == c_id) {
        b.id = std::string(field.text);
        continue;
      }
      if (c == c_type) {
        const auto type = parse_block_type(std::string(field.text));
        if (!type) {
          fail(tl.number, field.column,
               "unknown block type '" + std::string(field.text) +
                   "' (rigid_frame, adjustment_girder, over_bridge, river_bridge, pre_run, post_run)",
               "enum");
        }
        b.type = *type;
        continue;
      }
      const auto value = parse_number(field.text);
      if (!value) {
        fail(tl.number, field.column,
             "'" + name + "' must be a finite number, got '" + std::string(field.text) + "'", "number");
      }
      switch (c) {
        case c_x_start: b.x_start = *value; break;
        case c_length: b.length = *value; break;
        case c_height: b.height = *value; break;
        case c_mass: b.mass = *value; break;
        case c_kh: b.kh = *value; break;
        case c_teq: b.teq = *value; break;
        case c_crack_ratio: b.crack_ratio = *value; break;
        case c_yield_secant_ratio: b.yield_secant_ratio = *value; break;
        case c_post_yield_ratio: b.post_yield_ratio = *value; break;
        default: b.damping = *value; break;
      }
    }
    result.blocks.push_back(std::move(b));
    row_line.push_back(tl.number);
  }
  if (header_line == 0) {
    fail(last_line, 1,
         "no header line (expected the column names, e.g. id,type,x_start,length,height,mass,kh,teq)",
         "header");
  }
  if (const auto problem = check_line(result)) {
    const int line = problem->row >= 1 && problem->row <= static_cast<int>(row_line.size())
                         ? row_line[static_cast<std::size_t>(problem->row - 1)]
                         : header_line;
    fail(line, 1, problem->message, "line");
  }
  return result;
}

Line load_line(const std::string& path) {
  return parse_line(io_detail::read_file_bytes(path, "line database"), path);
}

std::string line_csv(const Line& line, const std::vector<std::string>& comments) {
  std::string out;
  if (!line.name.empty()) out += "# name: " + line.name + "\n";
  for (const std::string& c : comments) {
    if (c.find_first_of("\r\n") != std::string::npos) {
      throw std::invalid_argument("line_csv: a comment contains a line break: " + c);
    }
    if (std::string_view(trim(c)).substr(0, 5) == "name:") {
      throw std::invalid_argument("line_csv: a comment starts with 'name:' (it would be read as the name): " + c);
    }
    out += c.empty() ? "#\n" : "# " + c + "\n";
  }
  for (std::size_t c = 0; c < kColumnNames.size(); ++c) {
    out += (c == 0 ? "" : ",");
    out += kColumnNames[c];
  }
  out += "\n";
  for (const StructureBlock& b : line.blocks) {
    out += b.id;
    out += ",";
    out += to_string(b.type);
    for (double v : {b.x_start, b.length, b.height, b.mass, b.kh, b.teq, b.crack_ratio,
                     b.yield_secant_ratio, b.post_yield_ratio, b.damping}) {
      out += ",";
      out += number_text(v);
    }
    out += "\n";
  }
  return out;
}

std::string line_csv(const Line& line) { return line_csv(line, {}); }

std::string generated_line_csv(const LineGeneratorOptions& options) {
  const Line line = generate_line(options);  // checks the options
  const LineGeneratorOptions defaults;
  auto g = [](double v) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return std::string(buf);
  };
  std::string command = "railquake line generate --seed " + std::to_string(options.seed);
  if (options.length != defaults.length) command += " --length " + g(options.length);
  if (options.river_bridges != defaults.river_bridges)
    command += " --river-bridges " + std::to_string(options.river_bridges);
  if (options.over_bridges != defaults.over_bridges)
    command += " --over-bridges " + std::to_string(options.over_bridges);
  if (options.pre_run_length != defaults.pre_run_length) command += " --pre-run " + g(options.pre_run_length);
  if (options.post_run_length != defaults.post_run_length)
    command += " --post-run " + g(options.post_run_length);
  if (options.name != defaults.name) command += " --name '" + options.name + "'";

  std::map<BlockType, int> count;
  for (const StructureBlock& b : line.blocks) ++count[b.type];
  const double inner = line.blocks.back().x_start - line.blocks.front().x_end();
  auto n = [&](BlockType t) { return std::to_string(count[t]); };
  // Ranges over the blocks with DOFs (pre- and post-run included).
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (const StructureBlock& b : line.blocks) {
    if (b.type == BlockType::adjustment_girder) continue;
    const double v[3] = {b.height, b.kh, b.teq};
    for (int i = 0; i < 3; ++i) {
      lo[i] = std::min(lo[i], v[i]);
      hi[i] = std::max(hi[i], v[i]);
    }
  }
  auto range = [&](int i) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.3f-%.3f", lo[i], hi[i]);
    return std::string(buf);
  };

  const std::vector<std::string> comments = {
      "railquake line database (io/line_file.h): the model line of model.md section 5 (paper",
      "Fig. 9 in kind, not in its numbers), made by generate_line (structure/line.h) from the",
      "distributions below. Regenerate with:",
      "  " + command + " --out FILE",
      "Options: seed " + std::to_string(options.seed) + ", length " + g(options.length) +
          " m between pre- and post-run, " + std::to_string(options.river_bridges) + " river bridges, " +
          std::to_string(options.over_bridges) + " over bridges, pre-run " + g(options.pre_run_length) +
          " m, post-run " + g(options.post_run_length) + " m.",
      "Blocks: " + n(BlockType::rigid_frame) + " rigid frames, " + n(BlockType::adjustment_girder) +
          " adjustment girders, " + n(BlockType::river_bridge) + " river bridges, " +
          n(BlockType::over_bridge) + " over bridges, pre-run, post-run; " + g(inner) +
          " m between pre- and post-run, " + g(line.x_end() - line.x_start()) + " m in all.",
      "Ranges (blocks with DOFs): height " + range(0) + " m, kh " + range(1) + ", Teq " + range(2) +
          " s.",
      "",
      "Layout: PRE from x = 0, then units of a rigid frame (24 m) and an adjustment girder (8 m);",
      "n = floor((length - 48 R - 38 O) / 32 + 0.5) rigid-frame units (R river, O over bridges);",
      "bridge k of N = R + O (a 40 m river or 30 m over bridge, each followed by an 8 m girder)",
      "replaces unit floor((k + 0.5) (n + N) / N); it is a river bridge when",
      "floor((k + 1) R / N + 1/2) - floor(k R / N + 1/2) = 1.",
      "Random values: std::mt19937_64(seed); u = (next() >> 11) 2^-53; U[a, b] = a + (b - a) u;",
      "z = sqrt(-2 ln(1 - u1)) cos(2 pi u2) (Box-Muller); drawn in line order, per block:",
      "  rigid frame: u0 < 0.9: height U[10.5, 12.5] m, else U[5, 10.5] m; kh U[0.5, 1.0];",
      "    Teq = 0.5 + 0.5 (height - 5) / 11 + 0.05 z clamped to [0.5, 1.0] s;",
      "    mass 500 t + 25 t z clamped to [450, 550] t.",
      "  river bridge: 40 m, height U[14, 16] m, kh U[0.5, 0.7], Teq U[0.9, 1.0] s, 900 t.",
      "  over bridge: 30 m, height U[7, 9] m, kh U[0.8, 1.0], Teq U[0.5, 0.6] s, 700 t.",
      "  adjustment girder: 8 m, 120 t, height the mean of its neighbours', kh = teq = 0 (unused).",
      "  pre-run / post-run: height, kh, Teq the means of the first / last 10 rigid frames, mass",
      "    their mean mass per metre times the run's length.",
      "  every block: crack_ratio 0.33, yield_secant_ratio 0.38, post_yield_ratio 0.02, damping 0.05.",
      "Units: m, kg, s.",
  };
  return line_csv(line, comments);
}

}  // namespace railquake
