// What every JSON writer of the project (run summaries, study results, shake-table and risk
// reports) shares.
#pragma once

#include <string>

namespace railquake {

// A string as a JSON string's contents (quotes, backslashes and control characters escaped).
std::string json_escape(const std::string& s);

}  // namespace railquake
