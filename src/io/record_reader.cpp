#include "railquake/io/record_reader.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <regex>
#include <sstream>
#include <string_view>

#include "yaml_schema.h"  // read_file_bytes

namespace railquake {

const char* to_string(RecordFormat f) {
  switch (f) {
    case RecordFormat::automatic: return "auto";
    case RecordFormat::at2: return "at2";
    case RecordFormat::knet: return "knet";
    case RecordFormat::two_column: return "two-column";
  }
  return "?";
}

std::optional<RecordFormat> parse_record_format(const std::string& text) {
  if (text == "auto") return RecordFormat::automatic;
  if (text == "at2") return RecordFormat::at2;
  if (text == "knet" || text == "kiknet") return RecordFormat::knet;
  if (text == "two-column" || text == "csv") return RecordFormat::two_column;
  return std::nullopt;
}

namespace {

struct Line {
  int number = 0;  // 1-based
  std::string_view text;
};

std::vector<Line> split_lines(const std::string& text) {
  std::vector<Line> lines;
  std::size_t start = 0;
  int number = 1;
  while (start <= text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string_view line(text.data() + start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back({number++, line});
    if (end == text.size()) break;
    start = end + 1;
  }
  while (!lines.empty() && lines.back().text.find_first_not_of(" \t") == std::string_view::npos)
    lines.pop_back();
  return lines;
}

bool is_separator(char c, bool allow_punctuation) {
  return c == ' ' || c == '\t' || (allow_punctuation && (c == ',' || c == ';'));
}

struct Token {
  std::string_view text;
  int column = 0;  // 1-based
};

std::vector<Token> tokens_of(std::string_view line, bool allow_punctuation) {
  std::vector<Token> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_separator(line[i], allow_punctuation)) ++i;
    if (i >= line.size()) break;
    const std::size_t start = i;
    while (i < line.size() && !is_separator(line[i], allow_punctuation)) ++i;
    out.push_back({line.substr(start, i - start), static_cast<int>(start) + 1});
  }
  return out;
}

std::optional<double> to_number(std::string_view s) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  double x = 0.0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
  if (ec != std::errc() || ptr != s.data() + s.size() || !std::isfinite(x)) return std::nullopt;
  return x;
}

std::optional<long long> to_integer(std::string_view s) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  long long x = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
  if (ec != std::errc() || ptr != s.data() + s.size()) return std::nullopt;
  return x;
}

std::string upper(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

std::string trimmed(std::string_view s) {
  const std::size_t a = s.find_first_not_of(" \t");
  if (a == std::string_view::npos) return "";
  const std::size_t b = s.find_last_not_of(" \t");
  return std::string(s.substr(a, b - a + 1));
}

class Reader {
 public:
  Reader(const std::string& text, std::string file) : file_(std::move(file)), lines_(split_lines(text)) {}

  [[noreturn]] void fail(int line, int column, const std::string& message, const std::string& rule) const {
    throw ModelError(file_, line, column, message, rule);
  }
  const std::vector<Line>& lines() const { return lines_; }
  const std::string& file() const { return file_; }

  GroundMotion base(const std::string& format, AccelerationUnit unit) const {
    GroundMotion m;
    m.name = std::filesystem::path(file_).stem().string();
    m.source = file_;
    m.format = format;
    m.source_unit = unit;
    return m;
  }

 private:
  std::string file_;
  std::vector<Line> lines_;
};

// ---- PEER AT2 --------------------------------------------------------------------------

// "NPTS=  5372, DT= .0100 SEC,", "NPTS =  7500 , DT = .020 SEC ,", "NPTS= 16396, DT= 0.005 SEC"
const std::regex& npts_dt_named() {
  static const std::regex r(R"(NPTS\s*=\s*([-+0-9.Ee]+)\s*,?\s*DT\s*=\s*([-+0-9.Ee]+))",
                            std::regex::icase);
  return r;
}
// Very old files: "4000 0.0100 NPTS, DT"
const std::regex& npts_dt_trailing() {
  static const std::regex r(R"(^\s*([-+0-9.Ee]+)\s+([-+0-9.Ee]+)\s+NPTS\s*,\s*DT)",
                            std::regex::icase);
  return r;
}

constexpr int kAt2HeaderSearch = 10;  // the NPTS/DT line comes within the first lines
// libstdc++'s std::regex recurses once per character: a header line of tens of thousands
// of characters overflowed the stack (found by fuzzing). No real header line is longer
// than this, so longer lines are never handed to a regex.
constexpr std::size_t kMaxHeaderLine = 512;

std::optional<std::size_t> find_npts_line(const std::vector<Line>& lines) {
  for (std::size_t i = 0; i < lines.size() && i < kAt2HeaderSearch; ++i) {
    const std::string s(lines[i].text);
    if (s.size() > kMaxHeaderLine) continue;
    if (std::regex_search(s, npts_dt_named()) || std::regex_search(s, npts_dt_trailing())) return i;
  }
  return std::nullopt;
}

GroundMotion read_at2(const Reader& r) {
  const auto& lines = r.lines();
  const std::optional<std::size_t> at = find_npts_line(lines);
  if (!at) {
    r.fail(1, 1,
           "PEER AT2: no 'NPTS=..., DT=...' line in the first " + std::to_string(kAt2HeaderSearch) +
               " lines",
           "npts-dt");
  }
  const Line& nl = lines[*at];
  const std::string s(nl.text);
  std::smatch m;
  if (!std::regex_search(s, m, npts_dt_named())) std::regex_search(s, m, npts_dt_trailing());
  const auto npts = to_integer(m.str(1));
  const auto dt = to_number(m.str(2));
  const int npts_col = static_cast<int>(m.position(1)) + 1, dt_col = static_cast<int>(m.position(2)) + 1;
  if (!npts || *npts < 2) {
    r.fail(nl.number, npts_col, "PEER AT2: NPTS must be an integer >= 2, got '" + m.str(1) + "'", "npts-dt");
  }
  if (!dt || !(*dt > 0.0)) {
    r.fail(nl.number, dt_col, "PEER AT2: DT must be a number > 0 (seconds), got '" + m.str(2) + "'", "dt");
  }
  // A sampling step outside 1 us .. 10 s is no strong-motion record: DT = 1e-300 was blamed
  // on "sample 0 is not finite" after the velocity overflowed.
  if (!(*dt >= 1e-6 && *dt <= 10.0)) {
    r.fail(nl.number, dt_col, "PEER AT2: DT must be between 1e-6 and 10 seconds, got '" + m.str(2) + "'", "dt");
  }
  if (static_cast<std::uint64_t>(*npts) > kMaxMotionSamples) {
    r.fail(nl.number, npts_col,
           "PEER AT2: NPTS = " + m.str(1) + " is more than the " + std::to_string(kMaxMotionSamples) +
               " samples a record may hold",
           "npts-dt");
  }

  // Units: g by the format's definition; a header that says cm/s^2 is honoured.
  AccelerationUnit unit = AccelerationUnit::g;
  std::vector<std::string> header;
  for (std::size_t i = 0; i <= *at; ++i) {
    header.emplace_back(lines[i].text);
    const std::string u = upper(lines[i].text);
    if (i < *at && (u.find("CM/S") != std::string::npos || u.find("GAL") != std::string::npos))
      unit = AccelerationUnit::gal;
  }
  GroundMotion g = r.base("PEER AT2", unit);
  g.header = std::move(header);
  g.dt = *dt;
  const double factor = metres_per_second2(unit);
  const auto wanted = static_cast<std::size_t>(*npts);
  g.acceleration.reserve(wanted);
  int last_line = nl.number, last_column = 1;
  for (std::size_t i = *at + 1; i < lines.size(); ++i) {
    for (const Token& t : tokens_of(lines[i].text, false)) {
      const auto x = to_number(t.text);
      if (!x) {
        r.fail(lines[i].number, t.column,
               "PEER AT2: '" + std::string(t.text) + "' is not a number (value " +
                   std::to_string(g.acceleration.size() + 1) + " of " + std::to_string(wanted) + ")",
               "number");
      }
      if (g.acceleration.size() == wanted) {
        r.fail(lines[i].number, t.column,
               "PEER AT2: more values than NPTS = " + std::to_string(wanted) +
                   " (the NPTS/DT line is on line " + std::to_string(nl.number) + ")",
               "extra-values");
      }
      g.acceleration.push_back(*x * factor);
      last_line = lines[i].number;
      last_column = t.column + static_cast<int>(t.text.size());
    }
  }
  if (g.acceleration.size() < wanted) {
    r.fail(last_line, last_column,
           "PEER AT2: truncated: " + std::to_string(g.acceleration.size()) +
               " values, but NPTS = " + std::to_string(wanted) + " (line " +
               std::to_string(nl.number) + ")",
           "truncated");
  }
  return g;
}

// ---- K-NET / KiK-net ---------------------------------------------------------------------

constexpr int kKnetHeaderLines = 17;

struct KnetField {
  const Line* line = nullptr;
  std::string value;  // after the key, trimmed
  int column = 1;
};

std::optional<KnetField> knet_field(const std::vector<Line>& lines, const std::string& key) {
  for (std::size_t i = 0; i < lines.size() && i < kKnetHeaderLines; ++i) {
    const std::string_view t = lines[i].text;
    if (t.substr(0, key.size()) == key) {
      const std::string_view rest = t.substr(key.size());
      const std::size_t a = rest.find_first_not_of(" \t");
      KnetField f;
      f.line = &lines[i];
      f.value = trimmed(rest);
      f.column = static_cast<int>(key.size() + (a == std::string_view::npos ? 0 : a)) + 1;
      return f;
    }
  }
  return std::nullopt;
}

GroundMotion read_knet(const Reader& r) {
  const auto& lines = r.lines();
  auto require = [&](const std::string& key) {
    auto f = knet_field(lines, key);
    if (!f) {
      r.fail(1, 1, "K-NET/KiK-net: no '" + key + "' line in the " +
                       std::to_string(kKnetHeaderLines) + "-line header", "header");
    }
    return *f;
  };
  const KnetField freq = require("Sampling Freq(Hz)");
  const KnetField scale = require("Scale Factor");
  const KnetField duration = require("Duration Time(s)");
  const KnetField memo = require("Memo.");

  // "100Hz"
  std::string f_text = freq.value;
  if (f_text.size() > 2 && upper(f_text.substr(f_text.size() - 2)) == "HZ") f_text.resize(f_text.size() - 2);
  const auto hz = to_number(f_text);
  if (!hz || !(*hz > 0.0)) {
    r.fail(freq.line->number, freq.column,
           "K-NET/KiK-net: sampling frequency must be a number > 0 (e.g. '100Hz'), got '" + freq.value + "'",
           "dt");
  }
  // "7845(gal)/8223790"
  static const std::regex scale_re(R"(^([-+0-9.Ee]+)\s*\(([^)]*)\)\s*/\s*([-+0-9.Ee]+)$)");
  std::smatch sm;
  const std::string sv = scale.value;
  if (sv.size() > kMaxHeaderLine || !std::regex_match(sv, sm, scale_re)) {
    r.fail(scale.line->number, scale.column,
           "K-NET/KiK-net: Scale Factor must read 'N(gal)/D', got '" + sv.substr(0, 80) + (sv.size() > 80 ? "...'" : "'"), "header");
  }
  const auto num = to_number(sm.str(1)), den = to_number(sm.str(3));
  const auto unit = parse_acceleration_unit(sm.str(2));
  if (!num || !den || *den == 0.0 || !unit) {
    r.fail(scale.line->number, scale.column,
           "K-NET/KiK-net: Scale Factor must read 'N(gal)/D' with numbers and D != 0, got '" + sv + "'",
           "header");
  }
  const auto seconds = to_number(duration.value);
  if (!seconds || !(*seconds > 0.0)) {
    r.fail(duration.line->number, duration.column,
           "K-NET/KiK-net: Duration Time must be a number > 0, got '" + duration.value + "'", "header");
  }

  const bool kiknet = [&] {
    const std::string ext = std::filesystem::path(r.file()).extension().string();
    return !ext.empty() && std::isdigit(static_cast<unsigned char>(ext.back()));
  }();
  GroundMotion g = r.base(kiknet ? "KiK-net ASCII" : "K-NET ASCII", *unit);
  g.dt = 1.0 / *hz;
  const std::size_t data_start = static_cast<std::size_t>(memo.line - lines.data()) + 1;
  for (std::size_t i = 0; i < data_start; ++i) g.header.emplace_back(lines[i].text);
  if (auto peak = knet_field(lines, "Max. Acc. (gal)")) {
    if (auto p = to_number(peak->value)) g.header_pga = *p * 0.01;
  }

  const double factor = *num / *den * metres_per_second2(*unit);
  std::vector<long long> counts;
  for (std::size_t i = data_start; i < lines.size(); ++i) {
    const auto tokens = tokens_of(lines[i].text, false);
    if (tokens.size() != 8 && i + 1 < lines.size()) {
      r.fail(lines[i].number, 1,
             "K-NET/KiK-net: data line has " + std::to_string(tokens.size()) +
                 " values; every data line but the last has 8",
             "truncated");
    }
    for (const Token& t : tokens) {
      const auto c = to_integer(t.text);
      if (!c) {
        r.fail(lines[i].number, t.column,
               "K-NET/KiK-net: '" + std::string(t.text) + "' is not an integer count", "number");
      }
      counts.push_back(*c);
    }
  }
  // The file gives no count; it has Duration Time x frequency samples.
  const auto expected = static_cast<std::size_t>(std::llround(*seconds * *hz));
  const int last = lines.empty() ? 1 : lines.back().number;
  if (counts.size() < expected) {
    r.fail(last, 1,
           "K-NET/KiK-net: truncated: " + std::to_string(counts.size()) + " values, but Duration Time " +
               duration.value + " s at " + freq.value + " needs " + std::to_string(expected),
           "truncated");
  }
  if (counts.size() > expected) {
    r.fail(last, 1,
           "K-NET/KiK-net: " + std::to_string(counts.size()) + " values, more than Duration Time " +
               duration.value + " s at " + freq.value + " (" + std::to_string(expected) + ")",
           "extra-values");
  }
  if (counts.size() < 2) r.fail(last, 1, "K-NET/KiK-net: fewer than 2 values", "too-short");
  double mean = 0.0;
  g.acceleration.resize(counts.size());
  for (std::size_t i = 0; i < counts.size(); ++i) {
    g.acceleration[i] = static_cast<double>(counts[i]) * factor;
    mean += g.acceleration[i];
  }
  mean /= static_cast<double>(counts.size());
  for (double& a : g.acceleration) a -= mean;
  std::ostringstream note;
  note << "counts x " << sv << ", mean of the record (" << mean * 100.0 << " gal) removed (NIED practice)";
  g.processing.push_back(note.str());
  return g;
}

// ---- two columns -------------------------------------------------------------------------

// A unit in parentheses or brackets of a header line, e.g. "time,acc (g)" or "a [m/s2]":
// the last one that names an acceleration unit.
std::optional<AccelerationUnit> header_unit(std::string_view header) {
  std::optional<AccelerationUnit> found;
  for (std::size_t i = 0; i < header.size(); ++i) {
    const char open = header[i];
    if (open != '(' && open != '[') continue;
    const char close = open == '(' ? ')' : ']';
    const std::size_t j = header.find(close, i + 1);
    if (j == std::string_view::npos) break;
    if (auto u = parse_acceleration_unit(header.substr(i + 1, j - i - 1))) found = u;
    i = j;
  }
  return found;
}

GroundMotion read_two_column(const Reader& r, const RecordReadOptions& options) {
  const auto& lines = r.lines();
  std::vector<double> times, values;
  std::vector<int> line_of;
  std::optional<AccelerationUnit> stated;
  int header_line = 0;
  std::vector<std::string> header;
  for (const Line& line : lines) {
    const auto tokens = tokens_of(line.text, true);
    if (tokens.empty()) continue;  // blank lines are allowed anywhere
    const auto t = to_number(tokens[0].text);
    if (!t && times.empty() && header_line == 0) {  // one header line before the data
      header_line = line.number;
      header.emplace_back(line.text);
      stated = header_unit(line.text);
      continue;
    }
    if (tokens.size() != 2) {
      r.fail(line.number, tokens.size() < 2 ? static_cast<int>(line.text.size()) + 1 : tokens[2].column,
             "two-column file: expected 2 values (time, acceleration), found " + std::to_string(tokens.size()),
             "format");
    }
    const auto a = to_number(tokens[1].text);
    if (!t) r.fail(line.number, tokens[0].column, "two-column file: time '" + std::string(tokens[0].text) + "' is not a number", "number");
    if (!a) r.fail(line.number, tokens[1].column, "two-column file: acceleration '" + std::string(tokens[1].text) + "' is not a number", "number");
    if (times.empty() && *t < 0.0) r.fail(line.number, tokens[0].column, "two-column file: the first time must be >= 0", "dt");
    if (!times.empty() && !(*t > times.back())) {
      r.fail(line.number, tokens[0].column,
             "two-column file: times must increase (dt > 0): " + std::string(tokens[0].text) +
                 " after " + std::to_string(times.back()),
             "dt");
    }
    times.push_back(*t);
    values.push_back(*a);
    line_of.push_back(line.number);
  }
  if (times.size() < 2) {
    r.fail(lines.empty() ? 1 : lines.back().number, 1,
           "two-column file: needs at least 2 samples, has " + std::to_string(times.size()), "too-short");
  }
  const double dt = (times.back() - times.front()) / static_cast<double>(times.size() - 1);
  // Printed times are rounded: a sample within 0.1 % of a step of its place is uniform.
  for (std::size_t i = 0; i < times.size(); ++i) {
    const double place = times.front() + dt * static_cast<double>(i);
    if (std::abs(times[i] - place) > 1e-3 * dt) {
      r.fail(line_of[i], 1,
             "two-column file: times are not uniformly spaced: " + std::to_string(times[i]) +
                 " should be " + std::to_string(place) + " (dt " + std::to_string(dt) + ")",
             "uniform-time");
    }
  }
  AccelerationUnit unit;
  if (options.unit && stated && *options.unit != *stated) {
    r.fail(header_line, 1,
           std::string("two-column file: the header states the unit '") + to_string(*stated) +
               "' but '" + to_string(*options.unit) + "' was given",
           "units");
  } else if (options.unit) {
    unit = *options.unit;
  } else if (stated) {
    unit = *stated;
  } else {
    r.fail(header_line > 0 ? header_line : line_of.front(), 1,
           "two-column file: the acceleration unit is not stated; give it (g, gal or m/s2), "
           "e.g. --units g, or in the header as 'acc (g)'",
           "units");
  }
  GroundMotion g = r.base("two-column", unit);
  g.header = std::move(header);
  g.dt = dt;
  const double factor = metres_per_second2(unit);
  g.acceleration.resize(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) g.acceleration[i] = values[i] * factor;
  if (times.front() != 0.0) {
    g.processing.push_back("time axis shifted by -" + std::to_string(times.front()) +
                           " s (the first sample is at t = 0)");
  }
  return g;
}

}  // namespace

std::optional<RecordFormat> detect_record_format(const std::string& text) {
  const auto lines = split_lines(text);
  bool scale = false, freq = false;
  for (std::size_t i = 0; i < lines.size() && i < kKnetHeaderLines; ++i) {
    scale = scale || lines[i].text.substr(0, 12) == "Scale Factor";
    freq = freq || lines[i].text.substr(0, 13) == "Sampling Freq";
  }
  if (scale && freq) return RecordFormat::knet;
  if (find_npts_line(lines)) return RecordFormat::at2;
  int seen = 0;
  for (const Line& line : lines) {
    const auto tokens = tokens_of(line.text, true);
    if (tokens.empty()) continue;
    if (tokens.size() == 2 && to_number(tokens[0].text) && to_number(tokens[1].text))
      return RecordFormat::two_column;
    if (++seen >= 2) break;  // at most one header line
  }
  return std::nullopt;
}

GroundMotion parse_record(const std::string& text, const std::string& file,
                          const RecordReadOptions& options) {
  Reader reader(text, file);
  RecordFormat format = options.format;
  if (format == RecordFormat::automatic) {
    const auto detected = detect_record_format(text);
    if (!detected) {
      throw ModelError(file, 1, 1,
                       "not a recognised record: no NPTS/DT line (PEER AT2), no Scale Factor "
                       "header (K-NET/KiK-net), no two numbers on the first data line "
                       "(two-column); name the format to see what is wrong",
                       "format");
    }
    format = *detected;
  }
  if (options.unit && format != RecordFormat::two_column) {
    throw ModelError(file, 0, 0,
                     std::string("a unit is given only for two-column files; this is ") +
                         (format == RecordFormat::at2 ? "PEER AT2 (g)" : "K-NET/KiK-net (its Scale Factor)"),
                     "units");
  }
  GroundMotion g;
  switch (format) {
    case RecordFormat::at2: g = read_at2(reader); break;
    case RecordFormat::knet: g = read_knet(reader); break;
    default: g = read_two_column(reader, options); break;
  }
  return g;
}

GroundMotion read_record(const std::string& path, const RecordReadOptions& options) {
  const std::string text = io_detail::read_file_bytes(path, "record");
  return parse_record(text, path, options);
}

}  // namespace railquake
