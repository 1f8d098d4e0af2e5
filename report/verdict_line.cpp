// Failed checks as one console line.
#include "report/verdict_line.hpp"

namespace softik::report {

std::string failed_checks(const CheckReport& report) {
  std::string out;
  auto add = [&](const std::string& part) { out += (out.empty() ? "" : "; ") + part; };
  for (const CheckOutcome& o : report.outcomes) {
    if (o.passed) continue;
    const std::string value = o.value ? format_number(*o.value) + " " + o.unit : "not measured";
    add(o.label + " (" + o.key + ") " + value + ", expected " + o.comparison + " " +
        format_number(o.threshold) + " " + o.unit);
  }
  for (const std::string& n : report.notes) add(n);
  return out;
}

std::string failed_checks_line(std::string_view scene, const CheckReport& report) {
  if (report.passed) return "";
  const std::string what = failed_checks(report);
  return "softik: run " + std::string(scene) +
         ": checks failed: " + (what.empty() ? "see the report" : what);
}

}  // namespace softik::report
