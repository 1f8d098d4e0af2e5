// The IK summary against hand-computed values.
#include <gtest/gtest.h>

#include <cmath>

#include "core/ik_summary.hpp"
#include "core/three_point_track.hpp"

namespace softik::core {
namespace {

using testing::three_point_track;

TEST(IkSummary, MatchesHandComputedMeansMediansAndMaxima) {
  IkOptions options;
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
  EXPECT_NEAR(summarize(t, IkOptions{}).median_solve_ms, 1.5, 1e-12);
  EXPECT_FALSE(summarize(t, IkOptions{}).has_secondary);
  const IkSummary empty = summarize(IkTrack{}, IkOptions{});
  EXPECT_EQ(empty.points, 0);
  EXPECT_EQ(empty.mean_error_mm, 0.0);
}

}  // namespace
}  // namespace softik::core
