// Internal: strict, located reading of yaml-cpp nodes, so that each schema in the readers
// is a few declarative lines. Every failure throws one ModelError at the offending node.
//
// Why not node.as<T>(): it accepts a quoted "2000" or "yes" as a number or bool, inserts keys
// on operator[] of a non-const node, keeps duplicate keys silently, and its exceptions carry
// no rule. Here: numbers must be plain (unquoted) scalars, finite, and in their bound;
// unknown and duplicate keys are refused when a map is opened.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "railquake/base/error.h"
#include "railquake/io/motion_spec.h"
#include "railquake/vehicle/car.h"

namespace railquake {
struct ViaductOptions;
}

namespace railquake::io_detail {

// 1-based position of a node; {0, 0} when yaml-cpp has none (e.g. an empty document).
SourceLocation location_of(const YAML::Node& node);

// A few words for a node's kind, for "must be X, got Y" messages.
std::string describe_node(const YAML::Node& node);

// Closest candidate within a small edit distance, for "did you mean" hints; empty if none.
std::string closest_match(const std::string& word, const std::vector<std::string>& candidates);

class SchemaContext {
 public:
  explicit SchemaContext(std::string file) : file_(std::move(file)) {}
  const std::string& file() const { return file_; }
  [[noreturn]] void fail(SourceLocation at, const std::string& message,
                         const std::string& rule) const;
  [[noreturn]] void fail(const YAML::Node& at, const std::string& message,
                         const std::string& rule) const {
    fail(location_of(at), message, rule);
  }

 private:
  std::string file_;
};

enum class Bound {
  any,           // finite
  positive,      // finite and > 0
  non_negative,  // finite and >= 0
};

// Scalar conversions of one node; `field` names it in messages (e.g. "'mass' in point_mass
// 'm1'"), `at` is where to point (the value, or its key when the value is empty).
double read_number(const SchemaContext& ctx, const YAML::Node& node, const std::string& field,
                   Bound bound, SourceLocation at);
long long read_integer(const SchemaContext& ctx, const YAML::Node& node,
                       const std::string& field, long long min, long long max,
                       SourceLocation at);
bool read_bool(const SchemaContext& ctx, const YAML::Node& node, const std::string& field,
               SourceLocation at);
std::string read_string(const SchemaContext& ctx, const YAML::Node& node,
                        const std::string& field, SourceLocation at);

// A YAML map opened against a fixed key list: on construction it must be a map, and every
// key must be allowed and appear once. Accessors then read typed, bounded values.
class MapReader {
 public:
  // `what` names the map in messages, e.g. "spring_damper 'k1'" or "the integrator section".
  // `at`: where to point if the node is not a map (default: the node itself).
  MapReader(const SchemaContext& ctx, const YAML::Node& node, std::string what,
            std::vector<std::string> allowed, SourceLocation at = {});
  // The value of `key` (required) opened as a map.
  MapReader open(const std::string& key, std::string what,
                 std::vector<std::string> allowed) const;

  const SchemaContext& context() const { return ctx_; }
  const std::string& what() const { return what_; }
  const YAML::Node& node() const { return node_; }
  SourceLocation location() const { return location_of(node_); }

  bool has(const std::string& key) const { return find(key) != nullptr; }
  // The value node; a missing required key fails with rule "required" at the map.
  const YAML::Node& value(const std::string& key) const;
  // Where to point for the key's value (its key when the value is empty/null).
  SourceLocation value_location(const std::string& key) const;
  SourceLocation key_location(const std::string& key) const;
  // "'key' in <what>"
  std::string field(const std::string& key) const;

  double number(const std::string& key, Bound bound = Bound::any) const;
  double number_or(const std::string& key, double fallback, Bound bound = Bound::any) const;
  // Writes into `out` only when the key is present (keeps the options struct's default).
  void number_into(const std::string& key, double& out, Bound bound = Bound::any) const;
  void optional_number_into(const std::string& key, std::optional<double>& out,
                            Bound bound = Bound::any) const;

  long long integer(const std::string& key, long long min, long long max) const;
  long long integer_or(const std::string& key, long long fallback, long long min,
                       long long max) const;
  template <class Int>
  void integer_into(const std::string& key, Int& out, long long min, long long max) const {
    if (has(key)) out = static_cast<Int>(integer(key, min, max));
  }

  bool boolean_or(const std::string& key, bool fallback) const;
  void boolean_into(const std::string& key, bool& out) const {
    out = boolean_or(key, out);
  }

  std::string string(const std::string& key) const;
  std::string string_or(const std::string& key, const std::string& fallback) const;
  // One of `choices` (rule "enum" otherwise).
  std::string choice(const std::string& key, const std::vector<std::string>& choices) const;
  std::string choice_or(const std::string& key, const std::string& fallback,
                        const std::vector<std::string>& choices) const;

  // A sequence of scalars (rule "type" when not a sequence). Empty when absent.
  std::vector<double> number_list(const std::string& key, Bound bound = Bound::any) const;
  std::vector<long long> integer_list(const std::string& key, long long min,
                                      long long max) const;
  std::vector<std::string> string_list(const std::string& key) const;
  // The elements of a sequence value, each with its own location. Empty when absent.
  std::vector<YAML::Node> sequence(const std::string& key) const;
  // An item of sequence(key): its own position, or the list's when it has none.
  SourceLocation item_location(const std::string& key, const YAML::Node& item) const;

  [[noreturn]] void fail(const std::string& key, const std::string& message,
                         const std::string& rule) const {
    ctx_.fail(value_location(key), message, rule);
  }

 private:
  struct Entry {
    std::string key;
    YAML::Node key_node;
    YAML::Node value;
  };
  const Entry* find(const std::string& key) const;
  const Entry& require(const std::string& key) const;
  void check_declared(const std::string& key) const;

  const SchemaContext& ctx_;
  YAML::Node node_;
  std::string what_;
  std::vector<std::string> allowed_;
  std::vector<Entry> entries_;
};

// Value of a key in a map node without opening it against a schema (to pick the schema,
// e.g. a component's `type`); nullopt when absent or when the node is not a map.
std::optional<std::pair<YAML::Node, YAML::Node>> peek_key(const YAML::Node& map,
                                                           const std::string& key);

// "a, b, c"
std::string join(const std::vector<std::string>& words);

// The one YAML document of `text` (`what` names the file kind in messages, e.g. "model
// file"): rules yaml-syntax, empty-file, multiple-documents.
YAML::Node load_single_document(const SchemaContext& ctx, const std::string& text,
                                const std::string& what);
// The largest input file any reader takes (records, lines, models, studies, counts): far
// above any real strong-motion record or line database, far below what exhausts memory.
inline constexpr std::uint64_t kMaxInputFileBytes = 256ull << 20;
// The bytes of the file at `path` (regular files only, at most kMaxInputFileBytes, a
// leading UTF-8 byte order mark dropped, no NUL byte: rules file-not-readable,
// file-too-large, binary-file); ModelError (rule file-not-readable) located at `at` in
// `ctx`'s file, or in `path` itself with no position when ctx is null.
std::string read_file_bytes(const std::string& path, const std::string& what,
                            const SchemaContext* ctx = nullptr, SourceLocation at = {});

// The option keys a validator's message may name, with where the file wrote them.
using KeyLocations = std::vector<std::pair<std::string, SourceLocation>>;
// Points at the option the validator's message names first (if the file wrote it), else
// at `section`: the validators know the rule, the reader knows where the value is.
SourceLocation locate_option(const std::string& message, const KeyLocations& keys,
                             SourceLocation section);
// Appends (key, value location) for each of `keys` that `m` has.
void add_written_keys(const MapReader& m, const std::vector<std::string>& keys,
                      KeyLocations& out);

// The vehicle schema (vehicle_file.h) read from a map node: used by the vehicle file and
// by a model's inline `train.vehicle`. `at`: where to point if the node is not a map.
// VehicleParameters::IsValid is run: its failures point at the key its message names.
VehicleParameters read_vehicle(const SchemaContext& ctx, const YAML::Node& node,
                               SourceLocation at);

// The `motion` map of parent's `key` (motion_spec.h), paths resolved against ctx's file;
// record and target files are checked readable here (located at their key).
// also_allowed: keys of the motion's map read by the caller (a named motion's 'name').
MotionSpec read_motion_spec(const MapReader& parent, const std::string& key,
                            const std::vector<std::string>& also_allowed = {});

// A study's list of named motions under `key`: each item a map with a `name` (unique) and
// the motion keys of read_motion_spec. Not empty.
std::vector<std::pair<std::string, MotionSpec>> read_named_motions(const MapReader& top, const std::string& key);

// A study's optional `structure` and `wave` sections into viaduct options.
void read_structure_sections(const MapReader& top, ViaductOptions& o);

}  // namespace railquake::io_detail
