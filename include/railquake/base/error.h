// One bad input, located: the error every reader of a file (model, vehicle, study, record,
// table) throws, and the position it points at. The lowest layer: every folder may use it.
#pragma once

#include <stdexcept>
#include <string>

namespace railquake {

// 1-based line and column in a file; 0 where there is none (e.g. an unreadable file).
struct SourceLocation {
  int line = 0;
  int column = 0;
};

// what() = "file:line:col: error: <message> [rule]" (1-based line and column; "file: error:
// ..." when there is no position, e.g. an unreadable file).
class ModelError : public std::runtime_error {
 public:
  ModelError(std::string file, int line, int column, std::string message, std::string rule);

  std::string file;
  int line = 0;
  int column = 0;
  std::string message;  // without the location prefix and rule suffix
  std::string rule;     // e.g. "unknown-key", "required", "type", "positive"
};

}  // namespace railquake
