// The message of an options struct's IsValid(std::string*) ("" when valid), for tests that
// pin which option a message names.
#pragma once

#include <string>

namespace railquake {

template <class Options>
std::string problem(const Options& options) {
  std::string error;
  if (options.IsValid(&error)) return "";
  return error;
}

}  // namespace railquake
