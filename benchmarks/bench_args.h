// The command line of the benchmark programs that are not Google Benchmark ones
// (bench_integrators, bench_step_cost): options read in turn, a value that must be there, a
// number that must be the whole text and in range (std::stod alone takes "3x" for 3 and
// throws on "x", which ended the program). Bad input: one message naming the program, the
// option, its text and the rule, and exit status 2.
#pragma once

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>

namespace railquake::bench {

class Args {
 public:
  Args(const char* program, int argc, char** argv) : program_(program), argc_(argc), argv_(argv) {}

  // Moves to the next option; false when none is left.
  bool next() {
    if (++i_ >= argc_) return false;
    option_ = argv_[i_];
    return true;
  }
  const std::string& option() const { return option_; }

  // The option's value (the next word).
  std::string value() {
    if (i_ + 1 >= argc_) fail("needs a value");
    return argv_[++i_];
  }
  // A finite number >= lo, the whole of the value's text.
  double number(double lo) {
    const std::string text = value();
    const double v = parse(text);
    if (!(v >= lo) || !std::isfinite(v)) fail(text + ": expected a number >= " + format(lo));
    return v;
  }
  // A whole number in lo..hi.
  long whole(long lo, long hi) {
    const std::string text = value();
    const double v = parse(text);
    if (!(v >= static_cast<double>(lo) && v <= static_cast<double>(hi)) || v != std::floor(v))
      fail(text + ": expected a whole number in " + std::to_string(lo) + ".." + std::to_string(hi));
    return static_cast<long>(v);
  }

  [[noreturn]] void fail(const std::string& what) const {
    std::cerr << program_ << ": " << option_ << " " << what << "\n";
    std::exit(2);
  }

 private:
  // NaN when the text is not wholly a number.
  static double parse(const std::string& text) {
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(text, &used);
    } catch (const std::exception&) {
      return std::nan("");
    }
    return used == text.size() ? v : std::nan("");
  }
  static std::string format(double x) {
    std::string s = std::to_string(x);
    s.erase(s.find_last_not_of('0') + 1);
    if (!s.empty() && s.back() == '.') s.pop_back();
    return s;
  }

  const char* program_;
  int argc_;
  char** argv_;
  int i_ = 0;
  std::string option_;
};

}  // namespace railquake::bench
