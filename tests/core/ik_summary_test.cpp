// The IK summary against hand-computed values.
#include <gtest/gtest.h>

#include <cmath>

#include "core/ik_summary.hpp"
#include "core/three_point_track.hpp"

namespace softik::core {
namespace {

using testing::three_point_track;

TEST(IkSummary, MatchesHandComputedMeansMediansAndMaxima) {
  IkConfig options;
  options.secondary = SecondaryTask::TipDirection;
  const IkSummary m = summarize(three_point_track(), options);
  EXPECT_EQ(m.points, 3);
  EXPECT_EQ(m.converged, 2);
  EXPECT_NEAR(m.converged_pct, 200.0 / 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(m.mean_error_mm, 2.0);
  EXPECT_DOUBLE_EQ(m.max_error_mm, 3.0);
  EXPECT_NEAR(m.rms_error_mm, std::sqrt(14.0 / 3.0), 1e-12);
  EXPECT_NEAR(m.mean_solve_ms, 2.0, 1e-12);
  EXPECT_NEAR(m.max_solve_ms, 3.0, 1e-12);
  EXPECT_NEAR(m.median_solve_ms, 2.0, 1e-12);
  EXPECT_NEAR(m.total_solve_s, 0.006, 1e-12);
  EXPECT_NEAR(m.mean_iterations, 20.0, 1e-12);
  EXPECT_TRUE(m.has_secondary);
  EXPECT_EQ(m.secondary_met, 1);
  EXPECT_NEAR(m.secondary_met_pct, 100.0 / 3.0, 1e-12);
  EXPECT_NEAR(m.max_secondary_error_deg, 0.2 * 180.0 / M_PI, 1e-9);
  EXPECT_EQ(m.solver, IkSolverKind::Sqp);
}

// Even counts take the mean of the two middle times; an empty track is all zeros.
TEST(IkSummary, MedianOfAnEvenCountAndTheEmptyTrack) {
  IkTrack t = three_point_track();
  t.points.pop_back();  // 1000 and 2000 us
  EXPECT_NEAR(summarize(t, IkConfig{}).median_solve_ms, 1.5, 1e-12);
  EXPECT_FALSE(summarize(t, IkConfig{}).has_secondary);
  const IkSummary empty = summarize(IkTrack{}, IkConfig{});
  EXPECT_EQ(empty.points, 0);
  EXPECT_EQ(empty.mean_error_mm, 0.0);
}

// The fallback and obstacle figures: counts by reason, restarts, the smallest clearance (NaN
// without obstacles, whatever the points say).
TEST(IkSummary, FallbackReasonsAndClearance) {
  IkTrack t = three_point_track();  // point 2 does not converge
  t.points[0].restarts = 0;
  t.points[1].restarts = 12;
  t.points[2].restarts = 3;
  t.points[2].reason = IkReason::Blocked;
  t.points[1].reason = IkReason::OutsideWorkspace;  // converged: counted only where not converged
  t.points[0].clearance_mm = 4.0;
  t.points[1].clearance_mm = 1.25;
  t.points[2].clearance_mm = 2.0;
  IkConfig options;
  options.global = GlobalSearch::Always;
  const IkSummary free = summarize(t, options);
  EXPECT_EQ(free.global, GlobalSearch::Always);
  EXPECT_EQ(free.fallback_points, 2);
  EXPECT_EQ(free.restarts_total, 15);
  EXPECT_EQ(free.unconverged, std::vector<int>{2});
  EXPECT_EQ(free.blocked, 1);
  EXPECT_EQ(free.outside_workspace + free.iteration_limit, 0);
  EXPECT_FALSE(free.has_obstacles);
  EXPECT_TRUE(std::isnan(free.min_clearance_mm));
  options.obstacles = {Obstacle::sphere({40, 0, 50}, 10.0)};
  options.clearance_mm = 1.0;
  const IkSummary blocked = summarize(t, options);
  EXPECT_TRUE(blocked.has_obstacles);
  EXPECT_EQ(blocked.clearance_mm, 1.0);
  EXPECT_EQ(blocked.min_clearance_mm, 1.25);
}

}  // namespace
}  // namespace softik::core
