// Internal: numbers in messages and processing lines of the seismic code.
#pragma once

#include <sstream>
#include <string>

namespace railquake::seismic_detail {

// 10 significant digits ("0.04", "1e-05"): enough to tell the user which value it was.
inline std::string number_text(double x) {
  std::ostringstream s;
  s.precision(10);
  s << x;
  return s.str();
}

}  // namespace railquake::seismic_detail
