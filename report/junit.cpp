#include "report/junit.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "report/svg_plot.hpp"

namespace softik::report {
namespace {

// The shared escaper (report/svg_plot.hpp) after dropping the characters XML 1.0 forbids (C0
// controls but tab, LF and CR).
std::string xml_text(const std::string& s) {
  std::string kept;
  kept.reserve(s.size());
  for (char c : s)
    if (static_cast<unsigned char>(c) >= 0x20 || c == '\t' || c == '\n' || c == '\r') kept += c;
  return xml_escape(kept);
}

std::string seconds_text(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", std::max(0.0, s));
  return buf;
}

}  // namespace

std::string junit_xml(const JunitSuite& suite) {
  using O = JunitCase::Outcome;
  auto count = [&](O o) {
    return std::count_if(suite.cases.begin(), suite.cases.end(),
                         [o](const JunitCase& c) { return c.outcome == o; });
  };
  const auto failures = count(O::Failure), errors = count(O::Error), skipped = count(O::Skipped);
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  x << "<testsuites name=\"" << xml_text(suite.name) << "\" tests=\"" << suite.cases.size()
    << "\" failures=\"" << failures << "\" errors=\"" << errors << "\" skipped=\"" << skipped
    << "\" time=\"" << seconds_text(suite.seconds) << "\">\n";
  x << "  <testsuite name=\"" << xml_text(suite.name) << "\" tests=\"" << suite.cases.size()
    << "\" failures=\"" << failures << "\" errors=\"" << errors << "\" skipped=\"" << skipped
    << "\" time=\"" << seconds_text(suite.seconds) << "\"";
  if (!suite.timestamp.empty()) x << " timestamp=\"" << xml_text(suite.timestamp) << "\"";
  x << ">\n";
  for (const JunitCase& c : suite.cases) {
    x << "    <testcase name=\"" << xml_text(c.name) << "\" classname=\"" << xml_text(c.classname)
      << "\" time=\"" << seconds_text(c.seconds) << "\">\n";
    const char* tag = c.outcome == O::Failure   ? "failure"
                      : c.outcome == O::Error   ? "error"
                      : c.outcome == O::Skipped ? "skipped"
                                                : nullptr;
    if (tag) {
      x << "      <" << tag << " message=\"" << xml_text(c.message) << "\"";
      if (c.outcome != O::Skipped) x << " type=\"" << xml_text(c.type) << "\"";
      x << ">" << xml_text(c.details) << "</" << tag << ">\n";
    }
    if (!c.system_out.empty())
      x << "      <system-out>" << xml_text(c.system_out) << "</system-out>\n";
    x << "    </testcase>\n";
  }
  x << "  </testsuite>\n</testsuites>\n";
  return x.str();
}

}  // namespace softik::report
