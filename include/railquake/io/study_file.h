// Which kind of study a study file is: its top-level `study:` (every study file starts with
// it; the kind's own reader then checks the rest with its strict schema).
#pragma once

#include <string>
#include <vector>

namespace railquake {

// The file's `study:` value when it is one of `kinds`; ModelError (file:line:col) when the
// file cannot be read, is not one YAML map, has no `study:` (rule "required") or another
// value (rule "enum", naming the kinds).
std::string study_kind_of(const std::string& path, const std::vector<std::string>& kinds);

}  // namespace railquake
