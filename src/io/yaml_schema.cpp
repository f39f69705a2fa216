#include "yaml_schema.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include <yaml-cpp/anchor.h>
#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/emitterstyle.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace railquake::io_detail {
namespace {

// yaml-cpp marks a plain scalar "?", a quoted one "!" (0.7).
bool is_quoted(const YAML::Node& n) { return n.Tag() == "!"; }

bool is_yaml_special_float(const std::string& s) {
  static const char* const specials[] = {
      ".inf", ".Inf", ".INF", "+.inf", "+.Inf", "+.INF", "-.inf", "-.Inf", "-.INF",
      ".nan", ".NaN", ".NAN"};
  return std::find(std::begin(specials), std::end(specials), s) != std::end(specials);
}

// Strict full-string conversions (std::from_chars: locale-independent, no leading blanks).
bool parse_double(std::string s, double& out, bool& out_of_range) {
  out_of_range = false;
  if (!s.empty() && s.front() == '+') s.erase(0, 1);
  if (s.empty() || s.front() == '+') return false;
  const char* first = s.data();
  const char* last = s.data() + s.size();
  auto [ptr, ec] = std::from_chars(first, last, out, std::chars_format::general);
  if (ec == std::errc::result_out_of_range && ptr == last) {
    out_of_range = true;
    return true;
  }
  return ec == std::errc() && ptr == last;
}

bool parse_integer(std::string s, long long& out) {
  if (!s.empty() && s.front() == '+') s.erase(0, 1);
  if (s.empty()) return false;
  const char* last = s.data() + s.size();
  auto [ptr, ec] = std::from_chars(s.data(), last, out);
  return ec == std::errc() && ptr == last;
}

// Optimal string alignment distance: Levenshtein plus adjacent transpositions ("rial" is
// one edit from "rail"), the commonest typos.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[n][m];
}

}  // namespace

SourceLocation location_of(const YAML::Node& node) {
  if (!node.IsDefined()) return {};
  const YAML::Mark m = node.Mark();
  if (m.line < 0 || m.column < 0) return {};
  return {m.line + 1, m.column + 1};
}

std::string describe_node(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing (an empty value)";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a map";
  if (is_quoted(node)) return "the quoted string \"" + node.Scalar() + "\"";
  return "'" + node.Scalar() + "'";
}

std::string closest_match(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_distance = std::max<std::size_t>(1, std::min<std::size_t>(2, word.size() / 3));
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d <= best_distance && (best.empty() || d < best_distance)) {
      best = c;
      best_distance = d;
    }
  }
  return best;
}

std::string join(const std::vector<std::string>& words) {
  std::string out;
  for (const auto& w : words) {
    if (!out.empty()) out += ", ";
    out += w;
  }
  return out;
}

void SchemaContext::fail(SourceLocation at, const std::string& message,
                         const std::string& rule) const {
  throw ModelError(file_, at.line, at.column, message, rule);
}

double read_number(const SchemaContext& ctx, const YAML::Node& node, const std::string& field,
                   Bound bound, SourceLocation at) {
  if (!node.IsScalar() || is_quoted(node)) {
    ctx.fail(at, field + " must be a number, got " + describe_node(node), "type");
  }
  const std::string& text = node.Scalar();
  double value = 0.0;
  bool out_of_range = false;
  if (is_yaml_special_float(text)) {
    ctx.fail(at, field + " must be a finite number, got " + text, "finite");
  }
  if (!parse_double(text, value, out_of_range)) {
    ctx.fail(at, field + " must be a number, got " + describe_node(node), "type");
  }
  if (out_of_range || !std::isfinite(value)) {
    ctx.fail(at, field + " must be a finite number, got " + text, "finite");
  }
  if (bound == Bound::positive && !(value > 0.0)) {
    ctx.fail(at, field + " must be > 0, got " + text, "positive");
  }
  if (bound == Bound::non_negative && !(value >= 0.0)) {
    ctx.fail(at, field + " must be >= 0, got " + text, "non-negative");
  }
  return value;
}

long long read_integer(const SchemaContext& ctx, const YAML::Node& node,
                       const std::string& field, long long min, long long max,
                       SourceLocation at) {
  if (!node.IsScalar() || is_quoted(node)) {
    ctx.fail(at, field + " must be a whole number, got " + describe_node(node), "type");
  }
  long long value = 0;
  if (!parse_integer(node.Scalar(), value)) {
    ctx.fail(at, field + " must be a whole number, got " + describe_node(node), "type");
  }
  if (value < min) {
    ctx.fail(at, field + " must be >= " + std::to_string(min) + ", got " + node.Scalar(),
             "range");
  }
  if (value > max) {
    ctx.fail(at, field + " must be <= " + std::to_string(max) + ", got " + node.Scalar(),
             "range");
  }
  return value;
}

bool read_bool(const SchemaContext& ctx, const YAML::Node& node, const std::string& field,
               SourceLocation at) {
  // YAML 1.2 core schema only: "yes", "on", "y" are not booleans here.
  if (node.IsScalar() && !is_quoted(node)) {
    const std::string& s = node.Scalar();
    if (s == "true" || s == "True" || s == "TRUE") return true;
    if (s == "false" || s == "False" || s == "FALSE") return false;
  }
  ctx.fail(at, field + " must be true or false, got " + describe_node(node), "type");
}

std::string read_string(const SchemaContext& ctx, const YAML::Node& node,
                        const std::string& field, SourceLocation at) {
  if (!node.IsScalar()) {
    ctx.fail(at, field + " must be a string, got " + describe_node(node), "type");
  }
  if (node.Scalar().empty()) ctx.fail(at, field + " must not be empty", "empty");
  return node.Scalar();
}

MapReader::MapReader(const SchemaContext& ctx, const YAML::Node& node, std::string what,
                     std::vector<std::string> allowed, SourceLocation at)
    : ctx_(ctx), node_(node), what_(std::move(what)), allowed_(std::move(allowed)) {
  if (!node_.IsMap()) {
    if (at.line == 0 && !node_.IsNull()) at = location_of(node_);
    ctx_.fail(at, what_ + " must be a map (key: value lines), got " + describe_node(node_),
              "type");
  }
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const YAML::Node key = it->first;
    if (!key.IsScalar()) {
      ctx_.fail(key, "keys in " + what_ + " must be plain words, got " + describe_node(key),
                "type");
    }
    const std::string& name = key.Scalar();
    if (std::find(allowed_.begin(), allowed_.end(), name) == allowed_.end()) {
      ctx_.fail(key, "unknown key '" + name + "' in " + what_ + "; allowed: " + join(allowed_),
                "unknown-key");
    }
    if (const Entry* first = find(name)) {
      ctx_.fail(key,
                "duplicate key '" + name + "' in " + what_ + " (first at line " +
                    std::to_string(location_of(first->key_node).line) + ")",
                "duplicate-key");
    }
    entries_.push_back({name, key, it->second});
  }
}

MapReader MapReader::open(const std::string& key, std::string what,
                          std::vector<std::string> allowed) const {
  return MapReader(ctx_, value(key), std::move(what), std::move(allowed), value_location(key));
}

const MapReader::Entry* MapReader::find(const std::string& key) const {
  for (const auto& e : entries_) {
    if (e.key == key) return &e;
  }
  return nullptr;
}

void MapReader::check_declared(const std::string& key) const {
  if (std::find(allowed_.begin(), allowed_.end(), key) == allowed_.end()) {
    throw std::logic_error("railquake io: key '" + key + "' read but not declared for " + what_);
  }
}

const MapReader::Entry& MapReader::require(const std::string& key) const {
  check_declared(key);
  const Entry* e = find(key);
  if (e == nullptr) {
    ctx_.fail(node_, "missing required key '" + key + "' in " + what_, "required");
  }
  return *e;
}

const YAML::Node& MapReader::value(const std::string& key) const { return require(key).value; }

SourceLocation MapReader::key_location(const std::string& key) const {
  const Entry* e = find(key);
  return e ? location_of(e->key_node) : location();
}

SourceLocation MapReader::value_location(const std::string& key) const {
  const Entry* e = find(key);
  if (e == nullptr) return location();
  // yaml-cpp puts an empty value's mark on the next line: point at its key instead.
  if (e->value.IsNull()) return location_of(e->key_node);
  const SourceLocation at = location_of(e->value);
  return at.line > 0 ? at : location_of(e->key_node);
}

std::string MapReader::field(const std::string& key) const {
  return "'" + key + "' in " + what_;
}

double MapReader::number(const std::string& key, Bound bound) const {
  return read_number(ctx_, value(key), field(key), bound, value_location(key));
}

double MapReader::number_or(const std::string& key, double fallback, Bound bound) const {
  check_declared(key);
  return has(key) ? number(key, bound) : fallback;
}

void MapReader::number_into(const std::string& key, double& out, Bound bound) const {
  check_declared(key);
  if (has(key)) out = number(key, bound);
}

void MapReader::optional_number_into(const std::string& key, std::optional<double>& out,
                                     Bound bound) const {
  check_declared(key);
  if (has(key)) out = number(key, bound);
}

long long MapReader::integer(const std::string& key, long long min, long long max) const {
  return read_integer(ctx_, value(key), field(key), min, max, value_location(key));
}

long long MapReader::integer_or(const std::string& key, long long fallback, long long min,
                                long long max) const {
  check_declared(key);
  return has(key) ? integer(key, min, max) : fallback;
}

bool MapReader::boolean_or(const std::string& key, bool fallback) const {
  check_declared(key);
  if (!has(key)) return fallback;
  return read_bool(ctx_, value(key), field(key), value_location(key));
}

std::string MapReader::string(const std::string& key) const {
  return read_string(ctx_, value(key), field(key), value_location(key));
}

std::string MapReader::string_or(const std::string& key, const std::string& fallback) const {
  check_declared(key);
  return has(key) ? string(key) : fallback;
}

std::string MapReader::choice(const std::string& key,
                              const std::vector<std::string>& choices) const {
  const YAML::Node& v = value(key);
  if (!v.IsScalar() || v.Scalar().empty()) {
    fail(key, field(key) + " must be one of " + join(choices) + ", got " + describe_node(v),
         "type");
  }
  if (std::find(choices.begin(), choices.end(), v.Scalar()) == choices.end()) {
    fail(key, field(key) + " must be one of " + join(choices) + ", got '" + v.Scalar() + "'",
         "enum");
  }
  return v.Scalar();
}

std::string MapReader::choice_or(const std::string& key, const std::string& fallback,
                                 const std::vector<std::string>& choices) const {
  check_declared(key);
  return has(key) ? choice(key, choices) : fallback;
}

std::vector<YAML::Node> MapReader::sequence(const std::string& key) const {
  check_declared(key);
  std::vector<YAML::Node> out;
  if (!has(key)) return out;
  const YAML::Node& v = value(key);
  if (!v.IsSequence()) {
    fail(key, field(key) + " must be a list, got " + describe_node(v), "type");
  }
  for (auto it = v.begin(); it != v.end(); ++it) out.push_back(*it);
  return out;
}

SourceLocation MapReader::item_location(const std::string& key, const YAML::Node& item) const {
  const SourceLocation at = location_of(item);
  return (at.line > 0 && !item.IsNull()) ? at : value_location(key);
}

std::vector<double> MapReader::number_list(const std::string& key, Bound bound) const {
  std::vector<double> out;
  const auto items = sequence(key);
  for (std::size_t i = 0; i < items.size(); ++i) {
    out.push_back(read_number(ctx_, items[i], "'" + key + "[" + std::to_string(i) + "]' in " + what_,
                              bound, item_location(key, items[i])));
  }
  return out;
}

std::vector<long long> MapReader::integer_list(const std::string& key, long long min,
                                               long long max) const {
  std::vector<long long> out;
  const auto items = sequence(key);
  for (std::size_t i = 0; i < items.size(); ++i) {
    out.push_back(read_integer(ctx_, items[i],
                               "'" + key + "[" + std::to_string(i) + "]' in " + what_, min, max,
                               item_location(key, items[i])));
  }
  return out;
}

std::vector<std::string> MapReader::string_list(const std::string& key) const {
  std::vector<std::string> out;
  const auto items = sequence(key);
  for (std::size_t i = 0; i < items.size(); ++i) {
    out.push_back(read_string(ctx_, items[i],
                              "'" + key + "[" + std::to_string(i) + "]' in " + what_,
                              item_location(key, items[i])));
  }
  return out;
}

namespace {

bool is_identifier_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
}

// Position in `message` where `word` first appears as a whole word; npos if nowhere.
std::size_t find_word(const std::string& message, const std::string& word) {
  for (std::size_t p = message.find(word); p != std::string::npos;
       p = message.find(word, p + 1)) {
    const bool left_ok = p == 0 || !is_identifier_char(message[p - 1]);
    const std::size_t end = p + word.size();
    const bool right_ok = end >= message.size() || !is_identifier_char(message[end]);
    if (left_ok && right_ok) return p;
  }
  return std::string::npos;
}

}  // namespace

SourceLocation locate_option(const std::string& message, const KeyLocations& keys,
                             SourceLocation section) {
  std::size_t best = std::string::npos;
  SourceLocation at = section;
  for (const auto& [key, location] : keys) {
    const std::size_t p = find_word(message, key);
    if (p != std::string::npos && (best == std::string::npos || p < best)) {
      best = p;
      at = location;
    }
  }
  return at;
}

void add_written_keys(const MapReader& m, const std::vector<std::string>& keys,
                      KeyLocations& out) {
  for (const auto& k : keys) {
    if (m.has(k)) out.emplace_back(k, m.value_location(k));
  }
}

namespace {

// Walks the YAML stream's documents without building them, to count them and to see which
// hold something. yaml-cpp 0.7's LoadAll loops without end (and without bound on memory) on
// some malformed streams, e.g. a line that starts with ',' (yaml-cpp issue 1040, fixed
// upstream after 0.8 in pull request 1319): the parser then reports an empty document
// again and again without consuming its token. Here a cap on the documents ends that.
class DocumentCounter final : public YAML::EventHandler {
 public:
  struct Document {
    YAML::Mark start;
    bool empty = true;
  };
  std::vector<Document> documents;

  void OnDocumentStart(const YAML::Mark& mark) override {
    documents.push_back({mark, true});
    depth_ = 0;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark& m, YAML::anchor_t) override { node(m); }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t, const std::string&) override { node(m); }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    node(m);
    ++depth_;
  }
  void OnSequenceEnd() override { --depth_; }
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    node(m);
    ++depth_;
  }
  void OnMapEnd() override { --depth_; }

 private:
  // The document's root node: it is not empty, and messages point at the node itself.
  void node(const YAML::Mark& m) {
    if (depth_ == 0 && !documents.empty() && documents.back().empty) {
      documents.back().empty = false;
      documents.back().start = m;
    }
  }
  int depth_ = 0;
};

// More documents than any file of ours holds: past it the parser is looping.
constexpr std::size_t kMaxDocuments = 64;

}  // namespace

YAML::Node load_single_document(const SchemaContext& ctx, const std::string& text,
                                const std::string& what) {
  DocumentCounter counter;
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    while (counter.documents.size() <= kMaxDocuments && parser.HandleNextDocument(counter)) {
    }
  } catch (const YAML::DeepRecursion& e) {
    // yaml-cpp's depth guard says only "bad file": say what it is.
    ctx.fail(SourceLocation{e.mark.line + 1, e.mark.column + 1},
             "YAML syntax: nested " + std::to_string(e.depth()) +
                 " levels deep, past the parser's limit (no railquake file needs more than a few)",
             "yaml-syntax");
  } catch (const YAML::Exception& e) {
    ctx.fail(SourceLocation{e.mark.line + 1, e.mark.column + 1}, "YAML syntax: " + e.msg, "yaml-syntax");
  }
  if (counter.documents.size() > kMaxDocuments) {
    const YAML::Mark& m = counter.documents.back().start;
    ctx.fail(SourceLocation{m.line + 1, m.column + 1},
             "YAML syntax: the parser makes no progress here (a stray ',' or another token out of place?)",
             "yaml-syntax");
  }
  // A trailing "---" leaves an empty document: only non-empty ones count.
  std::vector<const DocumentCounter::Document*> non_empty;
  for (const auto& d : counter.documents)
    if (!d.empty) non_empty.push_back(&d);
  if (non_empty.empty()) {
    ctx.fail(SourceLocation{1, 1}, "the " + what + " is empty (no YAML document)", "empty-file");
  }
  if (non_empty.size() > 1) {
    ctx.fail(SourceLocation{non_empty[1]->start.line + 1, non_empty[1]->start.column + 1},
             "the " + what + " holds " + std::to_string(non_empty.size()) + " YAML documents; one is expected",
             "multiple-documents");
  }
  if (non_empty.front() != &counter.documents.front()) {
    const YAML::Mark& m = non_empty.front()->start;
    ctx.fail(SourceLocation{m.line + 1, m.column + 1},
             "the " + what + " starts with an empty YAML document ('---' before '---'); remove it", "multiple-documents");
  }
  // One document, the first: YAML::Load builds it (one call of the parser, no loop).
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    ctx.fail(SourceLocation{e.mark.line + 1, e.mark.column + 1}, "YAML syntax: " + e.msg, "yaml-syntax");
  }
}

std::string read_file_bytes(const std::string& path, const std::string& what,
                            const SchemaContext* ctx, SourceLocation at) {
  auto fail_at = [&](int line, int column, const std::string& reason, const std::string& rule) {
    const std::string message = "cannot read the " + what + ": " + reason;
    if (ctx != nullptr) ctx->fail(at, message, rule);
    throw ModelError(path, line, column, message, rule);
  };
  auto fail = [&](const std::string& reason) { fail_at(0, 0, reason, "file-not-readable"); };
  // stat() and its errno, so that a symlink loop, a parent folder without permission and
  // a missing file each say what they are.
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    const int e = errno;
    fail(e == ENOENT ? std::string("no such file") : std::string(std::strerror(e)));
  }
  if (S_ISDIR(st.st_mode)) fail("it is a directory");
  // A named pipe or a device would block or never end (/dev/zero): regular files only.
  if (!S_ISREG(st.st_mode)) fail("it is not a regular file (a named pipe, a socket or a device)");
  if (static_cast<std::uint64_t>(st.st_size) > kMaxInputFileBytes) {
    fail_at(0, 0,
            "it holds " + std::to_string(st.st_size) + " bytes, more than the limit of " +
                std::to_string(kMaxInputFileBytes) + " for an input file",
            "file-too-large");
  }
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) fail(std::strerror(errno));
  std::string bytes;
  bytes.reserve(static_cast<std::size_t>(st.st_size));
  char buffer[1 << 16];
  int read_errno = 0;
  for (;;) {
    const ssize_t got = ::read(fd, buffer, sizeof buffer);
    if (got < 0) {
      if (errno == EINTR) continue;
      read_errno = errno;
      break;
    }
    if (got == 0) break;
    bytes.append(buffer, static_cast<std::size_t>(got));
    if (bytes.size() > kMaxInputFileBytes) break;  // it grew while being read
  }
  ::close(fd);
  if (read_errno != 0) fail(std::string("read error: ") + std::strerror(read_errno));
  if (bytes.size() > kMaxInputFileBytes) {
    fail_at(0, 0, "it grew past the limit of " + std::to_string(kMaxInputFileBytes) + " bytes while being read",
            "file-too-large");
  }
  // A UTF-8 byte order mark is not part of the text (editors on Windows write one): every
  // reader, CSV and YAML alike, sees the text after it.
  if (bytes.size() >= 3 && static_cast<unsigned char>(bytes[0]) == 0xEF &&
      static_cast<unsigned char>(bytes[1]) == 0xBB && static_cast<unsigned char>(bytes[2]) == 0xBF) {
    bytes.erase(0, 3);
  }
  // A NUL byte means a binary file (and would cut messages short): refuse it, located.
  const std::size_t nul = bytes.find('\0');
  if (nul != std::string::npos) {
    int line = 1;
    int column = 1;
    for (std::size_t i = 0; i < nul; ++i) {
      if (bytes[i] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
    fail_at(line, column, "it holds a NUL byte at line " + std::to_string(line) + ", column " + std::to_string(column) +
                              " (a binary file, not text)",
            "binary-file");
  }
  return bytes;
}

std::optional<std::pair<YAML::Node, YAML::Node>> peek_key(const YAML::Node& map,
                                                           const std::string& key) {
  if (!map.IsMap()) return std::nullopt;
  for (auto it = map.begin(); it != map.end(); ++it) {
    if (it->first.IsScalar() && it->first.Scalar() == key) {
      return std::make_pair(YAML::Node(it->first), YAML::Node(it->second));
    }
  }
  return std::nullopt;
}

}  // namespace railquake::io_detail
