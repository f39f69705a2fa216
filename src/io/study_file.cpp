#include "railquake/io/study_file.h"

#include <algorithm>

#include "railquake/base/error.h"
#include "yaml_schema.h"

namespace railquake {

std::string study_kind_of(const std::string& path, const std::vector<std::string>& kinds) {
  const io_detail::SchemaContext ctx(path);
  const YAML::Node doc = io_detail::load_single_document(ctx, io_detail::read_file_bytes(path, "study file"), "study file");
  if (!doc.IsMap()) ctx.fail(doc, "the study file must be a map, got " + io_detail::describe_node(doc), "type");
  const YAML::Node kind = doc["study"];
  if (!kind) ctx.fail(doc, "'study' is required (one of " + io_detail::join(kinds) + ")", "required");
  if (!kind.IsScalar()) ctx.fail(kind, "'study' must be one of " + io_detail::join(kinds) + ", got " + io_detail::describe_node(kind), "enum");
  const std::string value = kind.Scalar();
  if (std::find(kinds.begin(), kinds.end(), value) == kinds.end()) {
    const std::string hint = io_detail::closest_match(value, kinds);
    ctx.fail(kind, "'study' must be one of " + io_detail::join(kinds) + ", got '" + value + "'" +
                       (hint.empty() ? std::string() : " (did you mean '" + hint + "'?)"),
             "enum");
  }
  return value;
}

}  // namespace railquake
