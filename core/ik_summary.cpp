#include "core/ik_summary.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace softik::core {

IkSummary summarize(const IkTrack& track, const IkConfig& options) {
  IkSummary s;
  s.solver = track.solver;
  s.has_secondary = options.secondary != SecondaryTask::None;
  s.global = options.global;
  s.has_obstacles = !options.obstacles.empty();
  s.clearance_mm = options.clearance_mm;
  s.points = static_cast<int>(track.points.size());
  if (s.points == 0) return s;
  // Sums over points
  double sum_err = 0.0, sum_sq = 0.0, sum_us = 0.0, sum_it = 0.0, max_us = 0.0;
  std::vector<double> times_us;
  times_us.reserve(track.points.size());
  for (const IkPoint& p : track.points) {
    s.converged += p.converged ? 1 : 0;
    sum_err += p.error_mm;
    sum_sq += p.error_mm * p.error_mm;
    s.max_error_mm = std::max(s.max_error_mm, p.error_mm);
    sum_us += p.solve_us;
    max_us = std::max(max_us, p.solve_us);
    times_us.push_back(p.solve_us);
    sum_it += p.iterations;
    s.secondary_met += p.secondary_met ? 1 : 0;
    s.max_secondary_error_deg =
        std::max(s.max_secondary_error_deg, std::abs(p.secondary_error) * 180.0 / std::numbers::pi);
    s.fallback_points += p.restarts > 0 ? 1 : 0;
    s.restarts_total += p.restarts;
    if (!p.converged) {
      s.unconverged.push_back(static_cast<int>(&p - track.points.data()));
      s.outside_workspace += p.reason == IkReason::OutsideWorkspace ? 1 : 0;
      s.blocked += p.reason == IkReason::Blocked ? 1 : 0;
      s.iteration_limit += p.reason == IkReason::IterationLimit ? 1 : 0;
    }
    // NaN (no obstacles) never wins: !(x >= min) holds for the first finite x only
    if (s.has_obstacles && std::isfinite(p.clearance_mm) && !(p.clearance_mm >= s.min_clearance_mm))
      s.min_clearance_mm = p.clearance_mm;
  }
  const double n = s.points;
  s.converged_pct = 100.0 * s.converged / n;
  s.mean_error_mm = sum_err / n;
  s.rms_error_mm = std::sqrt(sum_sq / n);
  s.mean_solve_ms = sum_us * 1e-3 / n;
  s.max_solve_ms = max_us * 1e-3;
  s.total_solve_s = sum_us * 1e-6;
  std::sort(times_us.begin(), times_us.end());
  const std::size_t m = times_us.size();
  s.median_solve_ms =
      1e-3 * (m % 2 ? times_us[m / 2] : 0.5 * (times_us[m / 2 - 1] + times_us[m / 2]));
  s.mean_iterations = sum_it / n;
  s.secondary_met_pct = 100.0 * s.secondary_met / n;
  return s;
}

}  // namespace softik::core
