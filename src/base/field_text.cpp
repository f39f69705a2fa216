#include "railquake/base/field_text.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <stdexcept>

namespace railquake {

std::string exact_text(double x) {
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

void put_field(std::string& o, const std::string& s) { o += std::to_string(s.size()) + ":" + s + " "; }
void put_field(std::string& o, double x) { o += exact_text(x) + " "; }
void put_field(std::string& o, long long x) { o += std::to_string(x) + " "; }

std::string FieldReader::word() {
  const std::size_t e = t_.find(' ', p_);
  if (e == std::string::npos) bad();
  std::string w = t_.substr(p_, e - p_);
  p_ = e + 1;
  return w;
}

std::string FieldReader::str() {
  const std::size_t c = t_.find(':', p_);
  if (c == std::string::npos || c == p_ || c - p_ > 12) bad();
  for (std::size_t k = p_; k < c; ++k)
    if (t_[k] < '0' || t_[k] > '9') bad();
  const std::size_t n = std::stoul(t_.substr(p_, c - p_));
  if (n > t_.size() || c + 1 + n + 1 > t_.size() || t_[c + 1 + n] != ' ') bad();
  std::string s = t_.substr(c + 1, n);
  p_ = c + 1 + n + 1;
  return s;
}

double FieldReader::real() {
  const std::string w = word();
  if (w == "inf") return std::numeric_limits<double>::infinity();
  if (w == "-inf") return -std::numeric_limits<double>::infinity();
  char* end = nullptr;
  const double x = std::strtod(w.c_str(), &end);
  if (w.empty() || end != w.c_str() + w.size()) bad();
  return x;
}

long long FieldReader::integer() {
  const std::string w = word();
  std::size_t used = 0;
  long long x = 0;
  try {
    x = std::stoll(w, &used);
  } catch (const std::exception&) {
    bad();
  }
  if (used != w.size()) bad();
  return x;
}

long long FieldReader::integer_in(long long lo, long long hi) {
  const long long x = integer();
  if (x < lo || x > hi) bad();
  return x;
}

void FieldReader::bad() const {
  throw std::invalid_argument("malformed " + what_ + " at byte " + std::to_string(p_));
}

}  // namespace railquake
