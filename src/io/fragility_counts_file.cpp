// The "im,n,failures" counts CSV (io/fragility_counts_file.h).
#include "railquake/io/fragility_counts_file.h"

#include <algorithm>
#include <array>
#include <optional>
#include <string_view>

#include "railquake/base/error.h"
#include "text_fields.h"
#include "yaml_schema.h"  // read_file_bytes

namespace railquake {

namespace {

// ---- CSV --------------------------------------------------------------------------------

using io_detail::Field;
using io_detail::split_fields;
using io_detail::trim;
using io_detail::parse_int;
using io_detail::parse_number;

std::string quoted(std::string_view s) { return "'" + std::string(s) + "'"; }

}  // namespace

FragilityCounts parse_fragility_counts(const std::string& text, const std::string& file) {
  auto fail = [&](int line, int column, const std::string& message, const std::string& rule) {
    throw ModelError(file, line, column, message, rule);
  };
  static constexpr std::array<std::string_view, 3> kNames = {"im", "n", "failures"};
  FragilityCounts c;
  bool header = false;
  int number = 0;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string_view line(text.data() + start, end - start);
    start = end + 1;
    ++number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const std::string_view content = trim(line);
    if (content.empty() || content.front() == '#') continue;
    const std::vector<Field> fields = split_fields(line);
    if (!header) {
      for (std::size_t k = 0; k < std::max(fields.size(), kNames.size()); ++k) {
        if (k >= fields.size()) {
          fail(number, static_cast<int>(line.size()) + 1,
               "the header must be 'im,n,failures': missing column " + quoted(kNames[k]), "header");
        }
        if (k >= kNames.size()) {
          fail(number, fields[k].column, "the header must be 'im,n,failures': extra column " +
               quoted(fields[k].text), "header");
        }
        if (fields[k].text != kNames[k]) {
          fail(number, fields[k].column, "the header must be 'im,n,failures': column " +
               std::to_string(k + 1) + " is " + quoted(fields[k].text) + ", expected " + quoted(kNames[k]),
               "header");
        }
      }
      header = true;
      continue;
    }
    if (fields.size() != 3) {
      const int col = fields.size() > 3 ? fields[3].column : static_cast<int>(line.size()) + 1;
      fail(number, col, "a row must have 3 fields (im,n,failures), got " + std::to_string(fields.size()),
           "format");
    }
    const std::optional<double> im = parse_number(fields[0].text);
    if (!im) fail(number, fields[0].column, "im must be a finite number, got " + quoted(fields[0].text), "number");
    const std::optional<int> n = parse_int(fields[1].text);
    if (!n) fail(number, fields[1].column, "n must be an integer, got " + quoted(fields[1].text), "number");
    const std::optional<int> z = parse_int(fields[2].text);
    if (!z) fail(number, fields[2].column, "failures must be an integer, got " + quoted(fields[2].text), "number");
    if (*im <= 0.0) fail(number, fields[0].column, "im must be > 0, got " + std::string(fields[0].text), "range");
    if (!c.im.empty() && !(*im > c.im.back())) {
      fail(number, fields[0].column, "im must be strictly increasing, got " + std::string(fields[0].text) +
           " after the previous row's value", "range");
    }
    if (*n < 1) fail(number, fields[1].column, "n must be >= 1, got " + std::to_string(*n), "range");
    if (*z < 0 || *z > *n) {
      fail(number, fields[2].column, "failures must be in [0, n] = [0, " + std::to_string(*n) + "], got " +
           std::to_string(*z), "range");
    }
    c.im.push_back(*im);
    c.cases.push_back(*n);
    c.failures.push_back(*z);
  }
  if (!header) fail(std::max(number, 1), 1, "no header line 'im,n,failures'", "header");
  if (c.im.empty()) fail(std::max(number, 1), 1, "no data rows after the header", "format");
  return c;
}

FragilityCounts load_fragility_counts(const std::string& path) {
  return parse_fragility_counts(io_detail::read_file_bytes(path, "fragility counts file"), path);
}

}  // namespace railquake
