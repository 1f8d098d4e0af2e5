#pragma once
// What a scene's [checks] table says: pass/fail thresholds of a run. Fields are added by the
// report owner.
#include <optional>

namespace softik::report {

struct Checks {
  std::optional<double> max_ik_error_mm;
  std::optional<double> min_converged_pct;
  std::optional<double> max_tracking_error_pct;
};

}  // namespace softik::report
