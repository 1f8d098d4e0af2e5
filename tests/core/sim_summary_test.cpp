// The simulation summary against hand-computed values and closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/sim_summary.hpp"

namespace softik::core {
namespace {

TEST(SimSummary, TrackingErrorIsTipTargetDistanceInMmAndPercentOfLength) {
  SimLog log;
  // Offsets 3-4-5 and 0: errors 5 mm and 0 mm
  for (int i = 0; i < 2; ++i) {
    log.t_s.push_back(0.5 * i);
    log.target_mm.push_back(Eigen::Vector3d(10, 20, 30));
    log.tip_mm.push_back(i == 0 ? Eigen::Vector3d(13, 24, 30) : Eigen::Vector3d(10, 20, 30));
  }
  log.warnings = {"w"};
  log.max_length_mm = 200.0;
  const SimSummary m = summarize(log, SimulationConfig{});
  EXPECT_EQ(m.steps, 2);
  EXPECT_DOUBLE_EQ(m.max_error_mm, 5.0);
  EXPECT_NEAR(m.rms_error_mm, std::sqrt(12.5), 1e-12);
  EXPECT_DOUBLE_EQ(m.final_error_mm, 0.0);
  EXPECT_NEAR(m.max_error_pct, 2.5, 1e-12);
  EXPECT_DOUBLE_EQ(m.simulated_s, 0.5);
  EXPECT_EQ(m.error_mm, (std::vector<double>{5.0, 0.0}));
  EXPECT_EQ(m.warnings, 1);
}

// The steady-state figures cover the second half of the run by time: a start transient of
// 40 mm over t < 5 s does not count, the 2 mm and 1 mm errors after it do.
TEST(SimSummary, SteadyTrackingErrorIgnoresTheFirstHalfOfTheRun) {
  SimLog log;
  for (int i = 0; i <= 10; ++i) {
    log.t_s.push_back(i);
    log.target_mm.push_back(Eigen::Vector3d::Zero());
    const double e = i < 5 ? 40.0 : (i % 2 ? 2.0 : 1.0);
    log.tip_mm.push_back(Eigen::Vector3d(0, e, 0));
  }
  log.max_length_mm = 80.0;
  const SimSummary m = summarize(log, SimulationConfig{});
  EXPECT_DOUBLE_EQ(m.max_error_mm, 40.0);
  EXPECT_DOUBLE_EQ(m.steady_max_error_mm, 2.0);
  EXPECT_NEAR(m.steady_max_error_pct, 2.5, 1e-12);
  // t = 5..10: errors 2,1,2,1,2,1 (i = 5 odd -> 2)
  EXPECT_NEAR(m.steady_rms_error_mm, std::sqrt((3 * 4.0 + 3 * 1.0) / 6.0), 1e-12);
}

// A tip running 0.2 rad behind its target on the same 20 mm circle: the error at the same instant
// is the chord 2 r sin(0.1), the path error only the sagitta of the target polyline's chords.
TEST(SimSummary, PathErrorDoesNotCountALagAlongThePath) {
  SimLog log;
  const double r = 20.0, lag = 0.2;
  const int n = 2001;
  for (int i = 0; i < n; ++i) {
    const double a = 4.0 * M_PI * i / (n - 1);
    log.t_s.push_back(0.001 * i);
    log.target_mm.push_back({r * std::cos(a), r * std::sin(a), 60.0});
    log.tip_mm.push_back({r * std::cos(a - lag), r * std::sin(a - lag), 60.0});
  }
  log.max_length_mm = 70.0;
  const SimSummary m = summarize(log, SimulationConfig{});
  EXPECT_NEAR(m.steady_max_error_mm, 2.0 * r * std::sin(lag / 2.0), 1e-9);
  const double step = 4.0 * M_PI / (n - 1);
  const double sagitta = r * (1.0 - std::cos(step / 2.0));
  EXPECT_LE(m.steady_max_path_error_mm, sagitta + 1e-12);
  EXPECT_LE(m.steady_rms_path_error_mm, m.steady_max_path_error_mm);
}

TEST(SimSummary, PressureSaturationCountsSamplesAtTheLimit) {
  SimLog log;
  Eigen::VectorXd u(3);
  u << 100e3, -50e3, 0.0;  // one of three at +100 kPa
  log.u_pa = {u, Eigen::VectorXd::Zero(3)};
  const PressureSummary m = summarize(log, SimulationConfig{}).pressure;
  ASSERT_TRUE(m.present);
  EXPECT_EQ(m.bellows, 3);
  EXPECT_DOUBLE_EQ(m.min_kpa, -50.0);
  EXPECT_DOUBLE_EQ(m.max_kpa, 100.0);
  EXPECT_NEAR(m.saturated_pct, 100.0 / 6.0, 1e-12);
}

TEST(SimSummary, FullyActuatedLogHasNoPressures) {
  SimLog log;
  log.u_pa = {Eigen::VectorXd(), Eigen::VectorXd()};
  EXPECT_FALSE(summarize(log, SimulationConfig{}).pressure.present);
}

// Settling: the first logged time after which the error stays within settle_percent of the
// reference length (2.5 % of 40 mm = 1 mm); never settled gives -1.
TEST(SimSummary, SettlingTimeIsTheFirstTimeTheErrorStaysWithinTolerance) {
  SimLog log;
  const double errors[] = {3.0, 0.5, 2.0, 0.9, 0.2};
  for (int i = 0; i < 5; ++i) {
    log.t_s.push_back(0.1 * i);
    log.target_mm.push_back(Eigen::Vector3d::Zero());
    log.tip_mm.push_back(Eigen::Vector3d(errors[i], 0, 0));
  }
  log.max_length_mm = 40.0;
  SimulationConfig cfg;
  cfg.controller.settle_percent = 2.5;
  EXPECT_DOUBLE_EQ(summarize(log, cfg).settling_time_s, 0.1 * 3);
  cfg.controller.settle_percent = 0.1;  // 0.04 mm: never
  EXPECT_DOUBLE_EQ(summarize(log, cfg).settling_time_s, -1.0);
}
}  // namespace
}  // namespace softik::core
