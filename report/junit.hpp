#pragma once
// JUnit XML (the format GitLab, Jenkins and GitHub test reporters read; tests/report/junit.xsd is
// the schema the tests validate against): <testsuites><testsuite><testcase> with <failure>,
// <error>, <skipped>, <system-out>. Every text is XML-escaped and control characters dropped.
#include <string>
#include <vector>

namespace softik::report {

struct JunitCase {
  std::string name, classname;
  double seconds = 0.0;
  enum class Outcome { Pass, Failure, Error, Skipped } outcome = Outcome::Pass;
  std::string type;        // failure/error type, e.g. "checks", "visual regression", "timeout"
  std::string message;     // one line
  std::string details;     // element text (may be several lines)
  std::string system_out;  // metrics and links, shown by CI reporters beside the case
};

struct JunitSuite {
  std::string name;
  std::string timestamp;  // ISO 8601 (no time zone suffix, as the schema's xs:dateTime allows)
  double seconds = 0.0;
  std::vector<JunitCase> cases;
};

// The whole document (XML declaration, one <testsuites> with one <testsuite>).
std::string junit_xml(const JunitSuite& suite);

}  // namespace softik::report
