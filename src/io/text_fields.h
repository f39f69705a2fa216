// Internal: the pieces of the project's small CSV readers (line database, fragility counts):
// lines with their numbers, comma-separated fields with their columns, and strict numbers
// (the whole field; finite; one optional leading '+').
#pragma once

#include <charconv>
#include <cmath>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace railquake::io_detail {

struct TextLine {
  int number = 0;  // 1-based
  std::string_view text;
};

// The lines of `text` (a final '\r' dropped), numbered from 1; views into `text`.
inline std::vector<TextLine> split_lines(const std::string& text) {
  std::vector<TextLine> lines;
  std::size_t start = 0;
  int number = 1;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string_view line(text.data() + start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back({number++, line});
    start = end + 1;
  }
  return lines;
}

inline bool is_blank(char c) { return c == ' ' || c == '\t'; }

inline std::string_view trim(std::string_view s) {
  while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
  return s;
}

struct Field {
  std::string_view text;  // trimmed
  int column = 0;         // 1-based, of its first non-blank character (or where it starts)
};

inline std::vector<Field> split_fields(std::string_view line) {
  std::vector<Field> fields;
  std::size_t start = 0;
  while (true) {
    std::size_t end = line.find(',', start);
    if (end == std::string_view::npos) end = line.size();
    std::size_t first = start;
    while (first < end && is_blank(line[first])) ++first;
    if (first == end) first = start;
    fields.push_back({trim(line.substr(start, end - start)), static_cast<int>(first) + 1});
    if (end == line.size()) break;
    start = end + 1;
  }
  return fields;
}

// from_chars takes no '+': one is allowed here, "+-1" and "++1" stay bad.
inline std::string_view without_plus(std::string_view s, bool* bad) {
  *bad = false;
  if (!s.empty() && s.front() == '+') {
    s.remove_prefix(1);
    *bad = !s.empty() && (s.front() == '-' || s.front() == '+');
  }
  return s;
}

inline std::optional<double> parse_number(std::string_view s) {
  bool bad = false;
  s = without_plus(s, &bad);
  if (bad) return std::nullopt;
  double x = 0.0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
  if (ec != std::errc() || ptr != s.data() + s.size() || !std::isfinite(x)) return std::nullopt;
  return x;
}

inline std::optional<int> parse_int(std::string_view s) {
  bool bad = false;
  s = without_plus(s, &bad);
  if (bad) return std::nullopt;
  int x = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
  if (ec != std::errc() || ptr != s.data() + s.size()) return std::nullopt;
  return x;
}

}  // namespace railquake::io_detail
