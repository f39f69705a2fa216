#include "railquake/base/error.h"

#include <utility>

namespace railquake {

namespace {

std::string format_error(const std::string& file, int line, int column, const std::string& message,
                         const std::string& rule) {
  std::string where = file;
  if (line > 0) where += ":" + std::to_string(line) + ":" + std::to_string(column);
  return where + ": error: " + message + " [" + rule + "]";
}

}  // namespace

ModelError::ModelError(std::string file_in, int line_in, int column_in, std::string message_in,
                       std::string rule_in)
    : std::runtime_error(format_error(file_in, line_in, column_in, message_in, rule_in)),
      file(std::move(file_in)),
      line(line_in),
      column(column_in),
      message(std::move(message_in)),
      rule(std::move(rule_in)) {}

}  // namespace railquake
