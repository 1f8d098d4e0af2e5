// The path against the workspace in a run (issue 17, part 2): targets planted outside one
// segment's reach are reported outside at their closed-form distance and targets inside are not;
// the dexterity along the IK track equals an independent central-difference Jacobian's; the
// outline drawn behind the robot lies on the closed-form boundary; [checks] min_condition; the
// outline in every camera.
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>

#include <nlohmann/json.hpp>

#include "app/cli_support.hpp"
#include "app/pipeline.hpp"
#include "app/scene_loader.hpp"
#include "core/kinematics.hpp"
#include "render/animation.hpp"

namespace softik::app {
namespace {
namespace fs = std::filesystem;

Scene default_scene() {
  Result<Scene> s = load_default_scene();
  EXPECT_TRUE(s.ok());
  return s.value();
}

// The default scene's robot (one 3D segment, 64.4 mm, +-6.44 mm, 0..140 deg) on a straight line
// up its axis from z0 to z1 (mm), n points, no simulation.
Scene axis_line_scene(double z0, double z1, int n) {
  Scene s = default_scene();
  s.trajectory = core::TrajectoryConfig{};
  s.trajectory.kind = core::TrajectoryKind::Line;
  s.trajectory.points = n;
  s.trajectory.start_mm = {0, 0, z0};
  s.trajectory.end_mm = {0, 0, z1};
  s.checks = report::ChecksConfig{};
  return s;
}

Result<RunResult> report_only(const Scene& scene, const std::string& name) {
  PipelineOptions o;
  o.output = test::scratch_dir("run_workspace", name) / "out";
  o.render = false;
  o.simulate = false;
  return run_pipeline(scene, o);
}

// Independent dexterity: J by central differences of core::tip_position (h = 1e-6 mm or rad), the
// singular values by Eigen's JacobiSVD; manipulability = their product (raw J), inverse condition
// = smallest / largest of J with each dL column times the rest length.
struct FdDexterity {
  double manipulability, inverse_condition;
};
FdDexterity fd_dexterity(const core::RobotModel& m, const core::Configuration& q) {
  Eigen::Matrix3Xd j(3, q.size());
  const double h = 1e-6;
  for (int c = 0; c < q.size(); ++c) {
    core::Configuration a = q, b = q;
    a[c] += h;
    b[c] -= h;
    j.col(c) = (core::tip_position(m, a) - core::tip_position(m, b)) / (2 * h);
  }
  const Eigen::VectorXd s = Eigen::JacobiSVD<Eigen::MatrixXd>(j).singularValues();
  Eigen::Matrix3Xd js = j;
  for (int k = 0; k < m.segment_count(); ++k) js.col(3 * k) *= m.segments[k].length_mm;
  const Eigen::VectorXd ss = Eigen::JacobiSVD<Eigen::MatrixXd>(js).singularValues();
  const int rank = m.planar() ? 2 : 3;
  double w = 1;
  for (int i = 0; i < rank; ++i) w *= s[i];
  return {w, ss[rank - 1] / ss[0]};
}

TEST(RunWorkspace, TargetsPastTheReachAreOutsideAtTheirDistanceAndTheOthersInside) {
  const double lmax = 64.4 + 6.44;
  // 0.5 mm steps from 60 mm up to 10 mm past the longest straight segment
  const Scene scene = axis_line_scene(60.0, lmax + 10.0, 42);
  Result<RunResult> run = report_only(scene, "axis");
  ASSERT_TRUE(run.ok()) << run.error().message;
  const RunResult& r = run.value();
  ASSERT_TRUE(r.workspace.has_value());
  const double h = r.workspace_metrics.cell_mm;
  EXPECT_GE(h, 1.0);  // the scene's voxel_mm (1), coarsened to reach / 100 = 0.71 at most
  const std::vector<bool>& outside = r.workspace_overlay.target_outside;
  ASSERT_EQ(outside.size(), r.trajectory.size());
  int expected_outside = 0, checked_distance = 0;
  for (std::size_t i = 0; i < outside.size(); ++i) {
    const double past = r.trajectory.p_mm[i].z() - lmax;  // closed form: the reach ends at l_max
    if (past <= -h) EXPECT_FALSE(outside[i]) << "z = " << r.trajectory.p_mm[i].z();
    if (past > 2 * h) {
      EXPECT_TRUE(outside[i]) << "z = " << r.trajectory.p_mm[i].z();
      ++expected_outside;
    }
    if (outside[i]) {
      const double d = core::reach_of(*r.workspace, r.trajectory.p_mm[i]).distance_mm;
      EXPECT_NEAR(d, past, h) << "z = " << r.trajectory.p_mm[i].z();
      ++checked_distance;
    }
  }
  EXPECT_GE(expected_outside, 15);
  EXPECT_GE(r.workspace_metrics.outside, expected_outside);
  EXPECT_LE(r.workspace_metrics.outside, expected_outside + 3);  // the band (-h, 2h] either way
  EXPECT_EQ(checked_distance, r.workspace_metrics.outside);
  EXPECT_NEAR(r.workspace_metrics.max_outside_mm, 10.0, h);
  // The report says it, and summary.json keeps it
  const std::string html = test::read_file(r.folder / "index.html");
  EXPECT_NE(html.find("targets outside the sampled workspace"), std::string::npos);
  EXPECT_NE(html.find(std::to_string(r.workspace_metrics.outside) + " of 42"), std::string::npos);
  const auto summary = nlohmann::json::parse(test::read_file(r.folder / "summary.json"));
  EXPECT_EQ(summary["workspace"]["outside"].get<int>(), r.workspace_metrics.outside);
  EXPECT_EQ(summary["workspace"]["targets"].get<int>(), 42);
}

TEST(RunWorkspace, TheDefaultFlowerIsInsideAndItsDexterityIsTheFiniteDifferenceJacobians) {
  Scene scene = default_scene();
  scene.checks = report::ChecksConfig{};
  Result<RunResult> run = report_only(scene, "flower");
  ASSERT_TRUE(run.ok()) << run.error().message;
  const RunResult& r = run.value();
  EXPECT_EQ(r.workspace_metrics.outside, 0);
  EXPECT_EQ(r.workspace_metrics.targets, 300);
  const render::WorkspaceOverlay& w = r.workspace_overlay;
  ASSERT_EQ(w.manipulability.size(), r.ik.points.size());
  ASSERT_EQ(w.inverse_condition.size(), r.ik.points.size());
  double min_c = 1e300;
  for (std::size_t i = 0; i < r.ik.points.size(); i += 7) {
    const FdDexterity fd = fd_dexterity(scene.robot, r.ik.points[i].q);
    EXPECT_NEAR(w.manipulability[i], fd.manipulability, 1e-6 * fd.manipulability) << i;
    EXPECT_NEAR(w.inverse_condition[i], fd.inverse_condition, 1e-6) << i;
  }
  for (double c : w.inverse_condition) min_c = std::min(min_c, c);
  EXPECT_EQ(r.workspace_metrics.min_inverse_condition, min_c);
  // Strain scaling makes the number meaningful: the flower bends 0.25..0.70 rad, so the smallest
  // inverse condition is near theta / 2 = 0.12 (the raw J's never exceeds 0.035 for this segment)
  EXPECT_GT(min_c, 0.08);
  EXPECT_LT(min_c, 0.2);
  // Not drawn without [render] workspace
  EXPECT_TRUE(w.outline.empty());
  EXPECT_FALSE(w.in_panel);
}

TEST(RunWorkspace, MinConditionPassesAtTheMinimumAndFailsAboveIt) {
  Scene scene = default_scene();
  scene.checks = report::ChecksConfig{};
  scene.checks.min_condition = 0.0;
  Result<RunResult> first = report_only(scene, "cond-pass");
  ASSERT_TRUE(first.ok()) << first.error().message;
  const double min_c = first.value().workspace_metrics.min_inverse_condition;
  ASSERT_TRUE(first.value().verdict.has_value());
  EXPECT_TRUE(first.value().verdict->passed);
  EXPECT_EQ(first.value().workspace_metrics.near_singular, 0);
  // A threshold between the smallest and the largest value: fails, and marks exactly the points
  // below
  const auto& c = first.value().workspace_overlay.inverse_condition;
  const double max_c = *std::max_element(c.begin(), c.end());
  scene.checks.min_condition = 0.5 * (min_c + max_c);
  Result<RunResult> second = report_only(scene, "cond-fail");
  ASSERT_TRUE(second.ok()) << second.error().message;
  const RunResult& r = second.value();
  ASSERT_TRUE(r.verdict.has_value());
  EXPECT_FALSE(r.verdict->passed);
  const auto it =
      std::find_if(r.verdict->outcomes.begin(), r.verdict->outcomes.end(),
                   [](const report::CheckOutcome& o) { return o.key == "min_condition"; });
  ASSERT_NE(it, r.verdict->outcomes.end());
  ASSERT_TRUE(it->value.has_value());
  EXPECT_DOUBLE_EQ(*it->value, min_c);
  EXPECT_FALSE(it->passed);
  const int below = static_cast<int>(
      std::count_if(c.begin(), c.end(), [&](double v) { return v < *scene.checks.min_condition; }));
  EXPECT_GT(below, 0);
  EXPECT_EQ(r.workspace_metrics.near_singular, below);
  EXPECT_TRUE(r.workspace_overlay.in_panel);  // the check puts the manipulability in the panel
  // The plots mark those points: a series of exactly `below` finite values on the condition plot
  render::AnimationInput in;
  in.robot = scene.robot;
  for (const core::IkPoint& p : r.ik.points) {
    in.ik_t_s.push_back(p.t_s);
    in.ik_q.push_back(p.q);
  }
  in.workspace = r.workspace_overlay;
  int marked = -1;
  for (const render::PlotSpec& p : render::run_plots(in, render::theme_or_light("light")))
    if (p.stem == "condition")
      for (const render::Series& s : p.series)
        if (s.label.rfind("condition <", 0) == 0)
          marked = static_cast<int>(
              std::count_if(s.y.begin(), s.y.end(), [](double v) { return std::isfinite(v); }));
  EXPECT_EQ(marked, below);
}

// One segment's (r, z) boundary: the arcs of the shortest and longest segment and the ray of the
// largest bend (tip of an arc of length l bent by theta: l sin(a)/a at angle a = theta/2 from the
// axis; tests/core/workspace_test.cpp derives it).
double distance_to_one_segment_boundary(const Eigen::Vector2d& p) {
  const double lmin = 64.4 - 6.44, lmax = 64.4 + 6.44, tmax = 140.0 * std::numbers::pi / 180;
  auto point = [](double l, double theta) {
    const double a = theta / 2, d = a == 0 ? l : l * std::sin(a) / a;
    return Eigen::Vector2d(d * std::sin(a), d * std::cos(a));
  };
  double best = 1e300;
  const int n = 4000;
  for (int k = 0; k <= n; ++k) {
    const double t = tmax * k / n, l = lmin + (lmax - lmin) * k / n;
    for (const Eigen::Vector2d& q : {point(lmin, t), point(lmax, t), point(l, tmax)})
      best = std::min(best, (q - p).norm());
  }
  return best;
}

TEST(RunWorkspace, TheOutlineLiesOnTheClosedFormBoundaryAndIsDrawnInEveryCamera) {
  Scene scene = default_scene();
  scene.workspace.slices_mm = 20.0;
  const core::WorkspaceOptions options = run_workspace_options(scene);
  EXPECT_EQ(options.samples, kRunWorkspaceSamples);
  const core::Workspace ws = core::compute_workspace(scene.robot, options);
  const auto outline = render::workspace_outline(ws);
  const double h = ws.options.voxel_mm;
  int checked = 0, meridian = 0, circles = 0;
  double worst = 0, worst_meridian = 0;
  for (const auto& line : outline) {
    EXPECT_EQ(line.front(), line.back());  // closed
    const bool is_meridian = std::all_of(line.begin(), line.end(), [](const Eigen::Vector3d& p) {
      return p.y() == 0 || p.x() == 0;
    });
    (is_meridian ? meridian : circles)++;
    for (const Eigen::Vector3d& p : line) {
      const Eigen::Vector2d rz(std::hypot(p.x(), p.y()), p.z());
      if (rz.x() < 2 * h) continue;  // the axis (a mirror line, not a boundary)
      const double d = distance_to_one_segment_boundary(rz);
      worst = std::max(worst, d);
      if (is_meridian) worst_meridian = std::max(worst_meridian, d);
      ++checked;
    }
  }
  std::cout << "outline vs closed form: meridians " << worst_meridian << " mm, all " << worst
            << " mm (cell " << h << " mm, " << checked << " points)\n";
  // The meridians are the profile's own contour; the circles come from the profile resampled
  // bilinearly onto an x-y grid of the same cell and contoured again (two discretisations of h).
  EXPECT_LE(worst_meridian, h);
  EXPECT_LE(worst, 1.5 * h);
  EXPECT_GT(checked, 400);
  EXPECT_GE(meridian, 2);
  EXPECT_GE(circles, 2);  // slices at z = 20, 40, 60 mm cross the region

  // Drawn, translucent, in every view of a frame, and the same in each
  render::AnimationInput in;
  in.robot = scene.robot;
  for (int i = 0; i < 5; ++i) {
    core::Configuration q = core::Configuration::Zero(3);
    q[1] = 0.1 * i;
    in.ik_t_s.push_back(0.25 * i);
    in.ik_q.push_back(q);
    in.ik_tip_mm.push_back(core::tip_position(scene.robot, q));
    in.ik_error_mm.push_back(0);
  }
  in.path_t_s = in.ik_t_s;
  in.path_mm = in.ik_tip_mm;
  in.path_mm[3].z() += 20;  // planted outside: marked over the desired path
  in.path_mm[4].z() += 20;
  in.workspace.target_outside = {false, false, false, true, true};
  in.workspace.outline = outline;
  render::RenderConfig s;
  s.width = 640;
  s.height = 360;
  s.fps = 4;
  s.camera = "iso";
  s.second_camera = "top";
  s.workspace = true;
  const render::Animation anim(in, s);
  const render::FrameDrawList f = anim.frame(1);
  ASSERT_EQ(f.views.size(), 2u);
  for (const render::View& v : f.views) {
    int found = 0;
    for (const render::Polyline& l : v.scene.lines)
      if (l.points.size() == outline[0].size() && l.color.a < 1.0f &&
          l.points.front().isApprox(outline[0].front().cast<float>()))
        ++found;
    EXPECT_EQ(found, 1);
    int marked = 0;
    for (const render::Polyline& l : v.scene.lines)
      if (l.points.size() == 2 && l.points[0].isApprox(in.path_mm[3].cast<float>()) &&
          l.points[1].isApprox(in.path_mm[4].cast<float>()))
        ++marked;
    EXPECT_EQ(marked, 1);
    // The camera frames the whole outline: every point projects inside the view
    for (const auto& line : outline)
      for (const Eigen::Vector3d& p : line) {
        const Eigen::Vector3d px = v.camera.project(p);
        EXPECT_GE(px.x(), 0);
        EXPECT_LE(px.x(), v.width);
        EXPECT_GE(px.y(), 0);
        EXPECT_LE(px.y(), v.height);
      }
  }
}

}  // namespace
}  // namespace softik::app
