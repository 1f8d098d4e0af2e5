#pragma once
// The figures of a solved IK track, computed once and formatted by ik.json, summary.json and the
// report page (Ceres' Solver::Summary). Errors in mm, times in ms (per point) and s (total).
#include <limits>
#include <vector>

#include "core/ik_solver.hpp"

namespace softik::core {

struct IkSummary {
  IkSolverKind solver = IkSolverKind::Sqp;
  int points = 0;
  int converged = 0;
  double converged_pct = 0.0;  // 100 * converged / points (0 points: 0)
  double mean_error_mm = 0.0;  // mean over points of |p_d - FK(q)|
  double max_error_mm = 0.0;
  double rms_error_mm = 0.0;
  double mean_solve_ms = 0.0;    // solve time per point (wall clock, IkPoint::solve_us)
  double median_solve_ms = 0.0;  // middle value (mean of the two middle values for even counts)
  double max_solve_ms = 0.0;
  double total_solve_s = 0.0;  // sum of the per-point solve times
  double mean_iterations = 0.0;
  bool has_secondary = false;      // the options asked for a secondary task
  int secondary_met = 0;           // points meeting it (every point when there is none)
  double secondary_met_pct = 0.0;  // 100 * secondary_met / points
  double max_secondary_error_deg = 0.0;
  // The global fallback and the obstacles (issue 11).
  GlobalSearch global = GlobalSearch::Auto;  // options.global
  int fallback_points = 0;                   // points the fallback searched (IkPoint::restarts > 0)
  long long restarts_total = 0;              // sum of IkPoint::restarts
  int outside_workspace = 0;                 // unconverged points by IkPoint::reason
  int blocked = 0;
  int iteration_limit = 0;
  std::vector<int> unconverged;  // indices of the points that did not converge, in path order
  bool has_obstacles = false;    // options.obstacles is not empty
  double clearance_mm = 0.0;     // options.clearance_mm, the required gap
  // Smallest IkPoint::clearance_mm over the path (mm); NaN without obstacles or points.
  double min_clearance_mm = std::numeric_limits<double>::quiet_NaN();
};

// Summarises `track`, solved with `options`. An empty track gives zeros.
IkSummary summarize(const IkTrack& track, const IkConfig& options);

}  // namespace softik::core
