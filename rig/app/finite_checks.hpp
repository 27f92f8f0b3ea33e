#pragma once
// Number options that must be finite: CLI11's PositiveNumber and NonNegativeNumber let "inf"
// through (a --time-limit-s of inf is no limit) and its Range lets "nan" through (no comparison
// with nan is true), so every such option uses these instead.
#include <cmath>
#include <string>

#include <CLI/CLI.hpp>

namespace ldvrig::app {

// A finite number that is above 0 (or, with zero_allowed, at least 0).
inline CLI::Validator finite_number(bool zero_allowed) {
  const std::string what = zero_allowed ? "a finite number of at least 0" : "a finite number above 0";
  return CLI::Validator(
      [zero_allowed, what](std::string& input) {
        double v = 0.0;
        if (CLI::detail::lexical_cast(input, v) && std::isfinite(v) && (v > 0.0 || (zero_allowed && v == 0.0))) return std::string();
        return "Value " + input + " is not " + what;
      },
      zero_allowed ? "FINITE >= 0" : "FINITE > 0");
}

inline const CLI::Validator kFinitePositive = finite_number(false);
inline const CLI::Validator kFiniteNonNegative = finite_number(true);

// A finite number from lo to hi.
inline CLI::Validator finite_in(double lo, double hi) {
  const std::string what = "a finite number from " + CLI::detail::to_string(lo) + " to " + CLI::detail::to_string(hi);
  return CLI::Validator(
      [lo, hi, what](std::string& input) {
        double v = 0.0;
        if (CLI::detail::lexical_cast(input, v) && std::isfinite(v) && v >= lo && v <= hi) return std::string();
        return "Value " + input + " is not " + what;
      },
      "FINITE in [" + CLI::detail::to_string(lo) + ", " + CLI::detail::to_string(hi) + "]");
}

}  // namespace ldvrig::app
