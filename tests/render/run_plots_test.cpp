// The run's plots: phi unwrapped (a helix's bending plane turns 900 deg, not a sawtooth), gaps
// where theta ~ 0 (a flower's segment passes through straight and its plane flips), the plot set
// for each kind of run, the secondary error when a task is set.
#include "render/run_plots.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/sim_summary.hpp"
#include "render/run_data.hpp"
#include "test_scene.hpp"

namespace softik::render {
namespace {

constexpr double kPi = std::numbers::pi;

double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }

TEST(UnwrappedPhi, AHelixTurnsContinuouslyThroughTwoAndAHalfTurns) {
  std::vector<double> phi, theta, truth;
  for (int i = 0; i <= 1000; ++i) {
    const double a = 2.5 * 2 * kPi * i / 1000;  // 900 deg
    truth.push_back(a * 180 / kPi);
    phi.push_back(wrap(a));
    theta.push_back(0.6);
  }
  const std::vector<double> out = unwrapped_phi_deg(phi, theta);
  ASSERT_EQ(out.size(), truth.size());
  for (std::size_t i = 0; i < out.size(); ++i) EXPECT_NEAR(out[i], truth[i], 1e-9) << i;
}

TEST(UnwrappedPhi, GapsWhereThetaPassesThroughZeroAndNoLineAcrossTheFlip) {
  // A planar sweep through the base axis: the tip at (r cos s, 0) for s in [-1, 1]: theta ~ |s|,
  // phi 180 deg for s < 0 and 0 for s > 0 (the plane flips as the segment straightens).
  std::vector<double> phi, theta;
  const int n = 201;
  for (int i = 0; i < n; ++i) {
    const double s = -1 + 2.0 * i / (n - 1) + 1e-4;
    theta.push_back(0.8 * std::abs(s));
    phi.push_back(s < 0 ? kPi : 0.0);
  }
  const std::vector<double> out = unwrapped_phi_deg(phi, theta);
  int gaps = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (std::isnan(out[i])) {
      ++gaps;
      EXPECT_LT(theta[i], 6.0 * kPi / 180) << i;  // only near straight
    }
    // No drawn segment joins values more than 60 deg apart.
    if (i && std::isfinite(out[i]) && std::isfinite(out[i - 1])) {
      EXPECT_LT(std::abs(out[i] - out[i - 1]), 60.0) << i;
    }
  }
  EXPECT_GE(gaps, 1);
  EXPECT_LE(gaps, 3);
  // Away from the crossing the values are phi itself (mod 360).
  EXPECT_NEAR(std::fmod(out.front() + 720, 360), 180, 1e-9);
  EXPECT_NEAR(std::fmod(out.back() + 720, 360), 0, 1e-9);
}

TEST(AlignTurns, TheTrackedPhiJoinsTheIkBranchByWholeTurns) {
  // IK phi unwrapped from 350 deg upward; the tracked one (same motion, wrapped differently) starts
  // at -8 deg, a turn below: shifted by +360 it lies on the IK curve within the tracking lag.
  std::vector<double> ref_t, ref_y, t, y;
  for (int i = 0; i < 50; ++i) {
    ref_t.push_back(0.1 * i);
    ref_y.push_back(350.0 + 2.0 * i);
    t.push_back(0.05 + 0.1 * i);
    y.push_back(-8.0 + 2.0 * i);
  }
  ref_y[0] = NAN;  // the first reference sample undefined (theta ~ 0): the next one is used
  y[0] = NAN;
  align_turns_deg(y, t, ref_y, ref_t);
  EXPECT_TRUE(std::isnan(y[0]));
  EXPECT_NEAR(y[1], 354.0, 1e-12);
  EXPECT_NEAR(y[49], 450.0, 1e-12);
  // Already on the branch: unchanged; no finite reference: unchanged.
  std::vector<double> same = {352.0, 354.0};
  align_turns_deg(same, {0.1, 0.2}, ref_y, ref_t);
  EXPECT_EQ(same[0], 352.0);
  std::vector<double> none(3, NAN);
  align_turns_deg(same, {0.1, 0.2}, none, {0.0, 0.1, 0.2});
  EXPECT_EQ(same[1], 354.0);
}

TEST(RunPlots, TheTrackingErrorIsTheSummarysPerStepError) {
  // A three-step log: tip and target 3-4-5 apart, then on top of each other, then 1 mm in z.
  core::SimLog log;
  log.t_s = {0.0, 0.5, 1.0};
  log.tip_mm = {{3, 4, 60}, {0, 0, 64}, {0, 0, 61}};
  log.target_mm = {{0, 0, 60}, {0, 0, 64}, {0, 0, 60}};
  log.max_length_mm = 70;
  const core::SimSummary summary = core::summarize(log, core::SimulationConfig{});
  ASSERT_EQ(summary.error_mm.size(), 3u);
  const AnimationInput in = animation_input("s", "t", testing::test_input().robot, core::IkConfig{},
                                            core::Trajectory{}, core::IkTrack{}, &log, &summary);
  const auto plots = run_plots(in, theme_or_light("light"));
  const auto it = std::find_if(plots.begin(), plots.end(),
                               [](const PlotSpec& p) { return p.stem == "tip_error"; });
  ASSERT_NE(it, plots.end());
  ASSERT_EQ(it->series.size(), 2u);
  EXPECT_EQ(it->series[1].label, "tracking");
  EXPECT_EQ(it->series[1].y, (std::vector<double>{5.0, 0.0, 1.0}));
  // Without a summary the error is unknown (NaN), not recomputed.
  const AnimationInput bare =
      animation_input("s", "t", testing::test_input().robot, core::IkConfig{}, core::Trajectory{},
                      core::IkTrack{}, &log, nullptr);
  EXPECT_TRUE(std::isnan(bare.sim_error_mm[0]));
}

std::vector<std::string> stems(const std::vector<PlotSpec>& ps) {
  std::vector<std::string> out;
  for (const auto& p : ps) out.push_back(p.stem);
  return out;
}

TEST(RunPlots, ThePlotSetOfEachKindOfRun) {
  const Theme& th = theme_or_light("light");
  EXPECT_EQ(
      stems(run_plots(testing::test_input(), th)),
      (std::vector<std::string>{"theta", "phi", "tip_error", "length", "path_xy", "path_xz"}));
  EXPECT_EQ(stems(run_plots(testing::test_input_with_sim(), th)),
            (std::vector<std::string>{"theta", "phi", "tip_error", "length", "pressure", "path_xy",
                                      "path_xz"}));
  // A path in a horizontal plane without a simulation: no x-z plot (a line), the height in the x-y
  // title.
  AnimationInput flat = testing::test_input();
  for (auto* pts : {&flat.path_mm, &flat.ik_tip_mm}) {
    for (std::size_t i = 0; i < pts->size(); ++i) (*pts)[i].z() = 60.0 + (i % 2 ? 1e-12 : 0.0);
  }
  const auto fs = run_plots(flat, th);
  EXPECT_EQ(stems(fs),
            (std::vector<std::string>{"theta", "phi", "tip_error", "length", "path_xy"}));
  EXPECT_NE(fs.back().title.find("z = 60 mm throughout"), std::string::npos) << fs.back().title;
  AnimationInput planar = testing::planar_input();
  planar.secondary = core::SecondaryTask::TipAngle;
  planar.secondary_angle_rad = 0.5;
  planar.ik_secondary_error_rad.assign(planar.ik_t_s.size(), 1e-10);
  const auto ps = run_plots(planar, th);
  EXPECT_EQ(stems(ps), (std::vector<std::string>{"theta", "tip_error", "secondary_error", "length",
                                                 "tip_angle", "path_xy"}));
  // Errors on log axes; the secondary error has the IK's and the tracked one.
  EXPECT_EQ(ps[1].y_scale, YScale::Log);
  ASSERT_EQ(ps[2].series.size(), 2u);
  EXPECT_EQ(ps[2].y_unit, "deg");
  EXPECT_NEAR(ps[2].series[0].y[3], 1e-10 * 180 / kPi, 1e-20);
  // The tracked tip angle error from the simulated postures: |alpha_d - sum theta| (deg).
  const auto& q = planar.sim_q[7];
  double sum = 0;
  for (int k = 0; k < 4; ++k) sum += q[3 * k + 1];
  EXPECT_NEAR(ps[2].series[1].y[7], std::abs(0.5 - sum) * 180 / kPi, 1e-9);
  // The desired tip angle is drawn in the tip angle plot.
  EXPECT_EQ(ps[4].series.back().label, "desired");
  EXPECT_NEAR(ps[4].series.back().y.front(), 0.5 * 180 / kPi, 1e-12);
}

TEST(RunPlots, TheSameColoursAsTheFramesForSegmentsAndRoles) {
  const Theme& th = theme_or_light("paper");
  const auto ps = run_plots(testing::test_input_with_sim(), th);
  EXPECT_EQ(ps[0].series[0].color, segment_color(0));
  EXPECT_EQ(ps[0].series[2].color, segment_color(1));
  EXPECT_EQ(ps[2].series[0].color, th.role(Role::Ik));
  EXPECT_EQ(ps[2].series[1].color, th.role(Role::Tracked));
  const PlotSpec& path = ps[5];
  EXPECT_EQ(path.series[0].color, th.role(Role::Desired));
  EXPECT_EQ(path.series[1].color, th.role(Role::Ik));
  EXPECT_EQ(path.series[2].color, th.role(Role::Tracked));
}

}  // namespace
}  // namespace softik::render
