// The counts file of a fragility fit (analysis/fragility.h fits them).
#pragma once

#include <string>

#include "railquake/analysis/fragility.h"

namespace railquake {

// Reads "im,n,failures" CSV (that header exactly, in that order; '#' comments and blank
// lines skipped); ModelError on bad input (io conventions: file:line:col [rule]), rules
// header, format (field count, no rows), number, range (n < 1, failures outside [0, n],
// im <= 0 or not strictly increasing); file-not-readable from load.
FragilityCounts parse_fragility_counts(const std::string& text, const std::string& file);
FragilityCounts load_fragility_counts(const std::string& path);

}  // namespace railquake
