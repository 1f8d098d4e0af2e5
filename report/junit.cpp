#include "report/junit.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>

namespace softik::report {
namespace {

// XML text and attribute escaping; characters XML 1.0 forbids (C0 controls but tab, LF, CR) go.
std::string xml_text(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default:
        if (u < 0x20 && c != '\t' && c != '\n' && c != '\r') break;
        out += c;
    }
  }
  return out;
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
    return std::count_if(suite.cases.begin(), suite.cases.end(), [o](const JunitCase& c) { return c.outcome == o; });
  };
  const auto failures = count(O::Failure), errors = count(O::Error), skipped = count(O::Skipped);
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  x << "<testsuites name=\"" << xml_text(suite.name) << "\" tests=\"" << suite.cases.size() << "\" failures=\""
    << failures << "\" errors=\"" << errors << "\" skipped=\"" << skipped << "\" time=\"" << seconds_text(suite.seconds)
    << "\">\n";
  x << "  <testsuite name=\"" << xml_text(suite.name) << "\" tests=\"" << suite.cases.size() << "\" failures=\""
    << failures << "\" errors=\"" << errors << "\" skipped=\"" << skipped << "\" time=\"" << seconds_text(suite.seconds)
    << "\"";
  if (!suite.timestamp.empty()) x << " timestamp=\"" << xml_text(suite.timestamp) << "\"";
  x << ">\n";
  for (const JunitCase& c : suite.cases) {
    x << "    <testcase name=\"" << xml_text(c.name) << "\" classname=\"" << xml_text(c.classname) << "\" time=\""
      << seconds_text(c.seconds) << "\">\n";
    const char* tag = c.outcome == O::Failure ? "failure" : c.outcome == O::Error ? "error" : c.outcome == O::Skipped ? "skipped" : nullptr;
    if (tag) {
      x << "      <" << tag << " message=\"" << xml_text(c.message) << "\"";
      if (c.outcome != O::Skipped) x << " type=\"" << xml_text(c.type) << "\"";
      x << ">" << xml_text(c.details) << "</" << tag << ">\n";
    }
    if (!c.system_out.empty()) x << "      <system-out>" << xml_text(c.system_out) << "</system-out>\n";
    x << "    </testcase>\n";
  }
  x << "  </testsuite>\n</testsuites>\n";
  return x.str();
}

}  // namespace softik::report
