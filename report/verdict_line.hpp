#pragma once
// The console line of a run whose checks failed, naming every failing check with its value and
// rule, e.g. `softik: run fig6: checks failed: secondary task met (min_secondary_met_pct) 15 %,
// expected >= 100 %`. What app/cmd_run.cpp prints and the nightly row can show.
#include <string>
#include <string_view>

#include "report/metrics.hpp"

namespace softik::report {

// "" when the report passed. `scene` is the scene's name.
std::string failed_checks_line(std::string_view scene, const CheckReport& report);

// The failing checks alone, "secondary task met (min_secondary_met_pct) 15 %, expected >= 100 %;
// ..."
std::string failed_checks(const CheckReport& report);

}  // namespace softik::report
