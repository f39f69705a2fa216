// A record as one self-delimiting text that reads back exactly: strings length-prefixed
// ("<n>:<bytes>"), numbers as exact decimal text (doubles to 17 significant digits, "inf"
// and "-inf"), each followed by one space. What an MPI worker sends to the writer, and what
// a study kind keeps of a case's result.
#pragma once

#include <cstddef>
#include <string>

namespace railquake {

// A double as text that reads back to the same double ("inf", "-inf" for infinities).
std::string exact_text(double x);

void put_field(std::string& out, const std::string& s);
void put_field(std::string& out, double x);
void put_field(std::string& out, long long x);

// Reads the fields back in order; std::invalid_argument ("malformed ... at byte N") on text
// that is not what was written.
class FieldReader {
 public:
  explicit FieldReader(const std::string& text, std::string what = "case text") : t_(text), what_(std::move(what)) {}
  std::string word();
  std::string str();
  double real();
  long long integer();
  // An integer in [lo, hi], else malformed.
  long long integer_in(long long lo, long long hi);
  bool end() const { return p_ == t_.size(); }
  [[noreturn]] void bad() const;

 private:
  const std::string& t_;
  std::string what_;
  std::size_t p_ = 0;
};

}  // namespace railquake
