#pragma once
// CLI11 validators with readable messages: CLI::PositiveNumber and CLI::NonNegativeNumber print
// their range as "0.000000 to 179769313486231570814527...000" (DBL_MAX, 309 digits) when a value
// is refused; these say what is expected in words.
#include <CLI/CLI.hpp>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string>

namespace softik::app {

// A finite number > 0 (e.g. --timeout seconds).
inline CLI::Validator positive_number(const std::string& what) {
  return CLI::Validator(
      [what](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (end == text.c_str() || *end != '\0' || !std::isfinite(v) || !(v > 0.0))
          return "expected " + what + " > 0, got \"" + text + "\"";
        return {};
      },
      "NUMBER > 0");
}

// A whole number >= 0 (e.g. --max-diff-pixels).
inline CLI::Validator non_negative_count(const std::string& what) {
  return CLI::Validator(
      [what](std::string& text) -> std::string {
        char* end = nullptr;
        errno = 0;
        const long long v = std::strtoll(text.c_str(), &end, 10);
        if (end == text.c_str() || *end != '\0' || errno == ERANGE || v < 0)
          return "expected " + what + " (a whole number >= 0), got \"" + text + "\"";
        return {};
      },
      "INTEGER >= 0");
}

}  // namespace softik::app
