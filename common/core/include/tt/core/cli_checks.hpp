// Command-line checks CLI11 2.1 lacks. Its Range, NonNegativeNumber and
// PositiveNumber let "nan" through (every comparison with NaN is false), so
// every floating-point option of our executables also gets finiteNumber().
#pragma once

#include <CLI/CLI.hpp>
#include <cmath>
#include <string>

namespace tt::cli {

/// Refuses what does not parse as a finite double ("nan", "inf", "abc").
inline CLI::Validator finiteNumber() {
  return CLI::Validator(
      [](std::string& s) {
        double v = 0.0;
        return CLI::detail::lexical_cast(s, v) && std::isfinite(v) ? std::string{}
                                                                   : "not a finite number: " + s;
      },
      "FINITE");
}

}  // namespace tt::cli
