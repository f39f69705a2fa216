// Internal to the CLI: option validators that say plainly what they want. CLI11's own
// PositiveNumber and Range let NaN through (every comparison with NaN is false), print
// their range as a 300-digit number, and an unsigned option takes "-1" or a 20-digit
// number as 2^64 - 1 without a word. These refuse all three.
#pragma once

#include <charconv>
#include <cmath>
#include <cstdint>
#include <exception>
#include <string>
#include <system_error>

#include <CLI/CLI.hpp>

namespace railquake::cli {

namespace detail {
// The whole of `s` as a finite double, or false.
inline bool parse_finite(const std::string& s, double& x) {
  try {
    std::size_t used = 0;
    x = std::stod(s, &used);
    return used == s.size() && std::isfinite(x);
  } catch (const std::exception&) {
    return false;
  }
}
inline std::string shortest(double x) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}
}  // namespace detail

// A finite number > 0; `unit` (e.g. "seconds", "gal") goes into the message.
inline CLI::Validator finite_positive(const std::string& unit = "") {
  return CLI::Validator(
      [unit](std::string& s) -> std::string {
        double x = 0.0;
        if (detail::parse_finite(s, x) && x > 0.0) return "";
        return "must be a finite number > 0" + (unit.empty() ? std::string() : " (" + unit + ")") + ", got '" + s + "'";
      },
      "X>0");
}

// A finite number in [lo, hi].
inline CLI::Validator finite_in(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& s) -> std::string {
        double x = 0.0;
        if (detail::parse_finite(s, x) && x >= lo && x <= hi) return "";
        return "must be a finite number in [" + detail::shortest(lo) + ", " + detail::shortest(hi) + "], got '" + s + "'";
      },
      "[" + detail::shortest(lo) + ", " + detail::shortest(hi) + "]");
}

// A seed: decimal digits only, 0 .. 2^64 - 1 (no sign, no wrap-around, no saturation).
inline CLI::Validator seed_value() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        std::uint64_t v = 0;
        const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
        const bool digits = !s.empty() && s.find_first_not_of("0123456789") == std::string::npos;
        if (digits && r.ec == std::errc() && r.ptr == s.data() + s.size()) return "";
        return "must be a whole number in 0..18446744073709551615, got '" + s + "'";
      },
      "SEED");
}

}  // namespace railquake::cli
