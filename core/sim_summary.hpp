#pragma once
// The figures of a closed-loop log, computed once and formatted by sim.csv (the per-step error),
// sim.json, summary.json and the report page. Lengths in mm, times in s; percentages refer to
// the robot's maximum length (every segment at its upper extension bound, SimLog::max_length_mm).
#include <string>
#include <vector>

#include "core/simulation.hpp"

namespace softik::core {

// Bellow pressures over the whole log (an under-actuated robot; absent for direct actuation).
struct PressureSummary {
  bool present = false;  // the log holds pressures
  int bellows = 0;       // pressures per step
  double min_kpa = 0.0, max_kpa = 0.0;
  double limit_kpa = 100.0;    // |u| limit the saturation share refers to, kPa
  double saturated_pct = 0.0;  // % of pressure samples with |u| >= 99.9 % of the limit
};

struct SimSummary {
  // |tip - target| at every logged step (mm): the one per-step error everything else reads.
  std::vector<double> error_mm;
  int steps = 0;
  double simulated_s = 0.0;   // last - first logged time
  double reference_mm = 0.0;  // what % refer to (the maximum length)
  double rms_error_mm = 0.0, max_error_mm = 0.0, final_error_mm = 0.0;  // non-finite max: inf
  double rms_error_pct = 0.0, max_error_pct = 0.0;
  // Over the second half of the run by time (after the start transient: runs start from rest),
  // at the same instant and as the distance to the desired path (the polyline of the targets,
  // wherever along it: a lag along the path does not count, as in a top view of both paths).
  double steady_max_error_mm = 0.0, steady_max_error_pct = 0.0, steady_rms_error_mm = 0.0;
  double steady_max_path_error_mm = 0.0, steady_rms_path_error_mm = 0.0;
  // First t after which the error stays <= settle_percent of the reference; -1 never.
  double settling_time_s = -1.0;
  double energy_drift = 0.0;      // max |energy balance| / max(E range, 1e-12 J)
  double real_time_factor = 0.0;  // simulated_s / SimLog::wall_s
  double newton_iterations_per_step = 0.0;
  PressureSummary pressure;
  int warnings = 0;     // SimLog::warnings
  bool failed = false;  // the simulation ended early (NaN, divergence)
  std::string failure;
};

// Summarises `log`, simulated with `cfg` (its settle_percent).
SimSummary summarize(const SimLog& log, const SimulationConfig& cfg);

}  // namespace softik::core
