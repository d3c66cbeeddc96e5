// Command-line checks CLI11 2.1 lacks. Its Range, NonNegativeNumber and
// PositiveNumber let "nan" through (every comparison with NaN is false), so
// every floating-point option of our executables also gets finiteNumber().
// nonEmpty() is for string options whose default "" means "not given".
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

/// Refuses "": for options whose absence means "take the config file's",
/// so an explicitly empty value must not silently mean the same.
inline CLI::Validator nonEmpty() {
  return CLI::Validator(
      [](std::string& s) { return s.empty() ? std::string("must not be empty") : std::string{}; },
      "NONEMPTY");
}

}  // namespace tt::cli
