// Run metrics and checks against hand-computed values.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "report/metrics.hpp"

namespace softik::report {
namespace {

core::IkTrack three_point_track() {
  core::IkTrack t;
  t.solver = core::IkSolverKind::Sqp;
  const double errors[] = {1.0, 2.0, 3.0};
  const double us[] = {1000.0, 2000.0, 3000.0};
  for (int i = 0; i < 3; ++i) {
    core::IkPoint p;
    p.t_s = i;
    p.error_mm = errors[i];
    p.solve_us = us[i];
    p.iterations = 10 * (i + 1);
    p.converged = i != 2;
    p.secondary_met = i == 0;
    p.secondary_error = i * 0.1;
    p.q = Eigen::VectorXd::Zero(3);
    t.points.push_back(p);
  }
  return t;
}

TEST(Metrics, IkMetricsMatchHandComputedMeansAndMaxima) {
  const IkMetrics m = ik_metrics(three_point_track(), true);
  EXPECT_EQ(m.points, 3);
  EXPECT_EQ(m.converged, 2);
  EXPECT_NEAR(m.converged_pct, 200.0 / 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(m.mean_error_mm, 2.0);
  EXPECT_DOUBLE_EQ(m.max_error_mm, 3.0);
  EXPECT_NEAR(m.rms_error_mm, std::sqrt(14.0 / 3.0), 1e-12);
  EXPECT_NEAR(m.mean_solve_ms, 2.0, 1e-12);
  EXPECT_NEAR(m.max_solve_ms, 3.0, 1e-12);
  EXPECT_NEAR(m.total_solve_s, 0.006, 1e-12);
  EXPECT_NEAR(m.mean_iterations, 20.0, 1e-12);
  EXPECT_EQ(m.secondary_met, 1);
  EXPECT_NEAR(m.max_secondary_error_deg, 0.2 * 180.0 / M_PI, 1e-9);
  EXPECT_EQ(m.solver, "sqp");
}

TEST(Metrics, TrackingErrorIsTipTargetDistanceInMmAndPercentOfLength) {
  core::SimLog log;
  // Offsets 3-4-5 and 0: errors 5 mm and 0 mm
  for (int i = 0; i < 2; ++i) {
    log.t_s.push_back(0.5 * i);
    log.target_mm.push_back(Eigen::Vector3d(10, 20, 30));
    log.tip_mm.push_back(i == 0 ? Eigen::Vector3d(13, 24, 30) : Eigen::Vector3d(10, 20, 30));
  }
  log.warnings = {"w"};
  const TrackingMetrics m = tracking_metrics(log, 200.0);
  EXPECT_EQ(m.steps, 2);
  EXPECT_DOUBLE_EQ(m.max_error_mm, 5.0);
  EXPECT_NEAR(m.rms_error_mm, std::sqrt(12.5), 1e-12);
  EXPECT_DOUBLE_EQ(m.final_error_mm, 0.0);
  EXPECT_NEAR(m.max_error_pct, 2.5, 1e-12);
  EXPECT_DOUBLE_EQ(m.duration_s, 0.5);
  EXPECT_EQ(m.warnings, 1);
}

// The steady-state figures cover the second half of the run by time: a start transient of
// 40 mm over t < 5 s does not count, the 2 mm and 1 mm errors after it do.
TEST(Metrics, SteadyTrackingErrorIgnoresTheFirstHalfOfTheRun) {
  core::SimLog log;
  for (int i = 0; i <= 10; ++i) {
    log.t_s.push_back(i);
    log.target_mm.push_back(Eigen::Vector3d::Zero());
    const double e = i < 5 ? 40.0 : (i % 2 ? 2.0 : 1.0);
    log.tip_mm.push_back(Eigen::Vector3d(0, e, 0));
  }
  const TrackingMetrics m = tracking_metrics(log, 80.0);
  EXPECT_DOUBLE_EQ(m.max_error_mm, 40.0);
  EXPECT_DOUBLE_EQ(m.steady_max_error_mm, 2.0);
  EXPECT_NEAR(m.steady_max_error_pct, 2.5, 1e-12);
  // t = 5..10: errors 2,1,2,1,2,1 (i = 5 odd -> 2)
  EXPECT_NEAR(m.steady_rms_error_mm, std::sqrt((3 * 4.0 + 3 * 1.0) / 6.0), 1e-12);
}

// A tip running 0.2 rad behind its target on the same 20 mm circle: the error at the same instant
// is the chord 2 r sin(0.1), the path error only the sagitta of the target polyline's chords.
TEST(Metrics, PathErrorDoesNotCountALagAlongThePath) {
  core::SimLog log;
  const double r = 20.0, lag = 0.2;
  const int n = 2001;
  for (int i = 0; i < n; ++i) {
    const double a = 4.0 * M_PI * i / (n - 1);
    log.t_s.push_back(0.001 * i);
    log.target_mm.push_back({r * std::cos(a), r * std::sin(a), 60.0});
    log.tip_mm.push_back({r * std::cos(a - lag), r * std::sin(a - lag), 60.0});
  }
  const TrackingMetrics m = tracking_metrics(log, 70.0);
  EXPECT_NEAR(m.steady_max_error_mm, 2.0 * r * std::sin(lag / 2.0), 1e-9);
  const double step = 4.0 * M_PI / (n - 1);
  const double sagitta = r * (1.0 - std::cos(step / 2.0));
  EXPECT_LE(m.steady_max_path_error_mm, sagitta + 1e-12);
  EXPECT_LE(m.steady_rms_path_error_mm, m.steady_max_path_error_mm);
}

TEST(Metrics, PressureSaturationCountsSamplesAtTheLimit) {
  core::SimLog log;
  Eigen::VectorXd u(3);
  u << 100e3, -50e3, 0.0;  // one of three at +100 kPa
  log.u_pa = {u, Eigen::VectorXd::Zero(3)};
  const PressureMetrics m = pressure_metrics(log, 100.0);
  ASSERT_TRUE(m.present);
  EXPECT_EQ(m.bellows, 3);
  EXPECT_DOUBLE_EQ(m.min_kpa, -50.0);
  EXPECT_DOUBLE_EQ(m.max_kpa, 100.0);
  EXPECT_NEAR(m.saturated_pct, 100.0 / 6.0, 1e-12);
}

TEST(Metrics, FullyActuatedLogHasNoPressures) {
  core::SimLog log;
  log.u_pa = {Eigen::VectorXd(), Eigen::VectorXd()};
  EXPECT_FALSE(pressure_metrics(log).present);
}

TEST(Checks, ThresholdsPassAndFailOnTheRightSide) {
  RunMetrics m;
  m.ik = ik_metrics(three_point_track(), false);
  Checks c;
  c.max_ik_error_mm = 3.0;      // max 3: passes (<=)
  c.min_converged_pct = 70.0;   // 66.7 %: fails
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
  m.ik = ik_metrics(three_point_track(), false);
  Checks c;
  c.max_tracking_error_pct = 2.5;
  const CheckReport r = evaluate_checks(c, m);
  ASSERT_EQ(r.outcomes.size(), 1u);
  EXPECT_FALSE(r.outcomes[0].value.has_value());
  EXPECT_FALSE(r.passed);
}

TEST(Checks, FailedSimulationFailsEvenWithoutThresholds) {
  RunMetrics m;
  m.ik = ik_metrics(three_point_track(), false);
  m.tracking.present = true;
  m.tracking.failed = true;
  m.tracking.failure = "NaN at t = 1 s";
  const CheckReport r = evaluate_checks(Checks{}, m);
  EXPECT_FALSE(r.passed);
  ASSERT_EQ(r.notes.size(), 1u);
  EXPECT_NE(r.notes[0].find("NaN"), std::string::npos);
}

TEST(Summary, JsonRoundTripKeepsMetricsAndVerdict) {
  RunSummary s;
  s.scene = "fig4";
  s.title = "t \"quoted\" <b>";
  s.metrics.ik = ik_metrics(three_point_track(), true);
  s.metrics.stage_seconds = {{"ik", 0.25}, {"render", 1.5}};
  s.metrics.total_seconds = 1.75;
  Checks c;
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
