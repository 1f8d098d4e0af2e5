// The failed-checks console line names each failing check, its value and its rule.
#include "report/verdict_line.hpp"

#include <gtest/gtest.h>

namespace softik::report {
namespace {

TEST(VerdictLine, NamesEveryFailingCheckWithValueAndRuleAndNothingWhenPassed) {
  RunMetrics m;
  m.ik.points = 100;
  m.ik.has_secondary = true;
  m.ik.secondary_met = 15;
  m.ik.secondary_met_pct = 15;
  m.ik.max_error_mm = 1e-12;
  ChecksConfig c;
  c.min_secondary_met_pct = 100;
  c.max_ik_error_mm = 1e-9;      // passes: not named
  c.max_tracking_error_pct = 2;  // no simulation: not measured
  const CheckReport r = evaluate_checks(c, m);
  ASSERT_FALSE(r.passed);
  const std::string line = failed_checks_line("fig6-circle-4seg-tip30", r);
  EXPECT_EQ(line.rfind("softik: run fig6-circle-4seg-tip30: checks failed: ", 0), 0u) << line;
  EXPECT_NE(line.find("min_secondary_met_pct"), std::string::npos) << line;
  EXPECT_NE(line.find("15 %, expected >= " + format_number(100) + " %"), std::string::npos) << line;
  EXPECT_NE(line.find("max_tracking_error_pct"), std::string::npos) << line;
  EXPECT_NE(line.find("not measured"), std::string::npos) << line;
  EXPECT_EQ(line.find("max_ik_error_mm"), std::string::npos) << line;

  ChecksConfig ok;
  ok.max_ik_error_mm = 1e-9;
  EXPECT_EQ(failed_checks_line("x", evaluate_checks(ok, m)), "");
}

}  // namespace
}  // namespace softik::report
