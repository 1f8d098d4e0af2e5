// Checks and the run summary against hand-computed values.
#include <gtest/gtest.h>

#include <cmath>

#include "core/ik_summary.hpp"
#include "core/three_point_track.hpp"
#include "report/metrics.hpp"

namespace softik::report {
namespace {

using testing::three_point_track;

TEST(Checks, ThresholdsPassAndFailOnTheRightSide) {
  RunMetrics m;
  m.ik = core::summarize(three_point_track(), core::IkConfig{});
  ChecksConfig c;
  c.max_ik_error_mm = 3.0;     // max 3: passes (<=)
  c.min_converged_pct = 70.0;  // 66.7 %: fails
  CheckReport r = evaluate_checks(c, m);
  ASSERT_EQ(r.outcomes.size(), 2u);
  EXPECT_TRUE(r.outcomes[0].passed);
  EXPECT_FALSE(r.outcomes[1].passed);
  EXPECT_FALSE(r.passed);
  c.min_converged_pct = 60.0;
  EXPECT_TRUE(evaluate_checks(c, m).passed);
}

TEST(Checks, TrackingThresholdWithoutSimulationFailsAsNotMeasured) {
  RunMetrics m;
  m.ik = core::summarize(three_point_track(), core::IkConfig{});
  ChecksConfig c;
  c.max_tracking_error_pct = 2.5;
  const CheckReport r = evaluate_checks(c, m);
  ASSERT_EQ(r.outcomes.size(), 1u);
  EXPECT_FALSE(r.outcomes[0].value.has_value());
  EXPECT_FALSE(r.passed);
}

TEST(Checks, FailedSimulationFailsEvenWithoutThresholds) {
  RunMetrics m;
  m.ik = core::summarize(three_point_track(), core::IkConfig{});
  m.sim.emplace();
  m.sim->failed = true;
  m.sim->failure = "NaN at t = 1 s";
  const CheckReport r = evaluate_checks(ChecksConfig{}, m);
  EXPECT_FALSE(r.passed);
  ASSERT_EQ(r.notes.size(), 1u);
  EXPECT_NE(r.notes[0].find("NaN"), std::string::npos);
}

TEST(Summary, JsonRoundTripKeepsMetricsAndVerdict) {
  RunSummary s;
  s.scene = "fig4";
  s.title = "t \"quoted\" <b>";
  core::IkConfig secondary;
  secondary.secondary = core::SecondaryTask::TipDirection;
  s.metrics.ik = core::summarize(three_point_track(), secondary);
  s.metrics.stage_seconds = {{"ik", 0.25}, {"render", 1.5}};
  s.metrics.total_seconds = 1.75;
  s.metrics.sim.emplace();
  s.metrics.sim->steady_max_error_pct = 0.75;
  s.metrics.sim->pressure.present = true;
  s.metrics.sim->pressure.bellows = 3;
  ChecksConfig c;
  c.max_ik_error_mm = 1.0;
  s.checks = evaluate_checks(c, s.metrics);
  s.passed = s.checks.passed;
  s.published.mean_ik_error_mm = 8.41e-6;
  auto back = parse_run_summary(run_summary_json(s));
  ASSERT_TRUE(back.ok()) << back.error().message;
  const RunSummary& b = back.value();
  EXPECT_EQ(b.title, s.title);
  EXPECT_FALSE(b.passed);
  EXPECT_DOUBLE_EQ(b.metrics.ik.mean_error_mm, 2.0);
  EXPECT_DOUBLE_EQ(b.metrics.ik.converged_pct, s.metrics.ik.converged_pct);
  ASSERT_EQ(b.metrics.stage_seconds.size(), 2u);
  EXPECT_EQ(b.metrics.stage_seconds[1].first, "render");
  ASSERT_EQ(b.checks.outcomes.size(), 1u);
  EXPECT_DOUBLE_EQ(*b.checks.outcomes[0].value, 3.0);
  EXPECT_DOUBLE_EQ(*b.published.mean_ik_error_mm, 8.41e-6);
  EXPECT_FALSE(b.published.ms_per_point.has_value());
  ASSERT_TRUE(b.metrics.sim.has_value());
  EXPECT_DOUBLE_EQ(b.metrics.sim->steady_max_error_pct, 0.75);
  EXPECT_EQ(b.metrics.sim->pressure.bellows, 3);
  s.metrics.sim.reset();
  EXPECT_FALSE(parse_run_summary(run_summary_json(s)).value().metrics.sim.has_value());
}

// The path against the workspace (issue 17): min_condition compares the smallest inverse
// condition, fails "not measured" without dexterity, and summary.json keeps the counts.
TEST(Summary, MinConditionAndWorkspaceCountsRoundTrip) {
  RunSummary s;
  s.scene = "ws";
  s.metrics.ik = core::summarize(three_point_track(), core::IkConfig{});
  ChecksConfig c;
  c.min_condition = 0.1;
  EXPECT_FALSE(evaluate_checks(c, s.metrics).passed);  // not measured
  EXPECT_FALSE(evaluate_checks(c, s.metrics).outcomes.at(0).value.has_value());
  WorkspaceMetrics& w = s.metrics.workspace;
  w.present = w.dexterity = true;
  w.samples = 200000;
  w.cell_mm = 1.0;
  w.targets = 42;
  w.outside = 17;
  w.sampled_outside = 19;
  w.max_outside_mm = 9.8;
  w.min_inverse_condition = 0.125;
  w.near_singular = 3;
  w.warning = "sparse";
  s.checks = evaluate_checks(c, s.metrics);
  EXPECT_TRUE(s.checks.passed);
  EXPECT_DOUBLE_EQ(*s.checks.outcomes.at(0).value, 0.125);
  c.min_condition = 0.13;
  EXPECT_FALSE(evaluate_checks(c, s.metrics).passed);
  auto back = parse_run_summary(run_summary_json(s));
  ASSERT_TRUE(back.ok()) << back.error().message;
  const WorkspaceMetrics& b = back.value().metrics.workspace;
  EXPECT_TRUE(b.present && b.dexterity);
  EXPECT_EQ(b.samples, 200000);
  EXPECT_EQ(b.targets, 42);
  EXPECT_EQ(b.outside, 17);
  EXPECT_EQ(b.sampled_outside, 19);
  EXPECT_DOUBLE_EQ(b.max_outside_mm, 9.8);
  EXPECT_DOUBLE_EQ(b.min_inverse_condition, 0.125);
  EXPECT_EQ(b.near_singular, 3);
  EXPECT_EQ(b.warning, "sparse");
}

TEST(Summary, MalformedJsonIsInvalidInput) {
  auto r = parse_run_summary("{\"scene\": ");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().kind, ErrorKind::InvalidInput);
}

TEST(Format, NumbersUseThreeSignificantDigitsOrScientific) {
  EXPECT_EQ(format_number(8.41e-6), "8.41e-06");
  EXPECT_EQ(format_number(2.5), "2.5");
  EXPECT_EQ(format_number(123.456), "123.5");
  EXPECT_EQ(format_number(0.0), "0");
  EXPECT_EQ(format_number(NAN), "n/a");
}

}  // namespace
}  // namespace softik::report
