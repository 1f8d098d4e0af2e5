#pragma once
// Numbers as CSV text: the shortest decimal that parses back to exactly the same double
// (std::to_chars), so every CSV value round-trips.
#include <charconv>
#include <string>

namespace softik::report {

inline void append_number(std::string& out, double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

inline void append_int(std::string& out, long long v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

}  // namespace softik::report
