// Obstacles in the pictures (issue 11): every view of every frame draws the obstacles translucent
// (the box mesh and translucency: geometry_test, frame_renderer_test), and the plot panel gains the
// clearance with the required gap as a line (only with obstacles).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "render/animation.hpp"
#include "render/run_plots.hpp"
#include "test_scene.hpp"

namespace softik::render {
namespace {

using testing::small_settings;
using testing::test_input;

AnimationInput with_obstacles() {
  AnimationInput in = test_input(1.0);
  in.obstacles = {core::Obstacle::sphere({25, 0, 30}, 6.0),
                  core::Obstacle::capsule({-20, -10, 10}, {-20, 10, 10}, 3.0),
                  core::Obstacle::box({0, 25, 20}, {8, 6, 10}),
                  core::Obstacle::plane({0, 0, -2}, {0, 0, 1})};
  in.clearance_mm = 1.5;
  for (std::size_t i = 0; i < in.ik_t_s.size(); ++i)
    in.ik_clearance_mm.push_back(3.0 + std::sin(in.ik_t_s[i]));
  return in;
}

TEST(ObstacleFrames, EveryViewDrawsTheObstaclesTranslucent) {
  RenderConfig s = small_settings();
  s.camera = "iso";
  s.second_camera = "top";
  const AnimationInput in = with_obstacles();
  const Animation anim(in, s);
  for (int frame : {0, anim.frame_count() - 1}) {
    const FrameDrawList f = anim.frame(frame);
    ASSERT_EQ(f.views.size(), 2u);
    for (const View& v : f.views) {
      int spheres = 0, capsule_bodies = 0;
      for (const Sphere& sp : v.scene.spheres)
        if (sp.color.a < 1.0f &&
            (sp.center.cast<double>() - in.obstacles[0].center_mm).norm() < 1e-5 &&
            std::abs(sp.radius - 6.0f) < 1e-6f)
          ++spheres;
      for (const Cylinder& c : v.scene.cylinders)
        if (c.color.a < 1.0f && (c.a.cast<double>() - in.obstacles[1].a_mm).norm() < 1e-5 &&
            (c.b.cast<double>() - in.obstacles[1].b_mm).norm() < 1e-5 &&
            std::abs(c.radius - 3.0f) < 1e-6f)
          ++capsule_bodies;
      EXPECT_EQ(spheres, 1) << "frame " << frame;
      EXPECT_EQ(capsule_bodies, 1) << "frame " << frame;
      ASSERT_EQ(v.scene.boxes.size(), 2u);  // the box and the plane's slab
      const Box& box = v.scene.boxes[0];
      EXPECT_LT((box.center.cast<double>() - Eigen::Vector3d(0, 25, 20)).norm(), 1e-5);
      EXPECT_LT((box.half_size.cast<double>() - Eigen::Vector3d(4, 3, 5)).norm(), 1e-6);
      EXPECT_LT(box.color.a, 1.0f);
      // The slab lies under the plane z = -2, its top face on it, its normal along z.
      const Box& slab = v.scene.boxes[1];
      EXPECT_NEAR(std::abs(slab.axes.col(2).z()), 1.0, 1e-6);
      EXPECT_NEAR(slab.center.z() + slab.half_size.z(), -2.0, 1e-4);
      EXPECT_GT(slab.half_size.x(), 20.0f);
      // The obstacles are inside the view's pixels (the cameras frame them).
      const Eigen::Vector3d p = v.camera.project(in.obstacles[2].center_mm);
      EXPECT_GE(p.x(), 0);
      EXPECT_LE(p.x(), v.width);
      EXPECT_GE(p.y(), 0);
      EXPECT_LE(p.y(), v.height);
    }
  }
}

TEST(ObstaclePlots, ClearanceWithTheRequiredGapOnlyWithObstacles) {
  const Theme& th = theme_or_light("light");
  auto find = [](const std::vector<PlotSpec>& plots) -> const PlotSpec* {
    for (const PlotSpec& p : plots)
      if (p.stem == "clearance") return &p;
    return nullptr;
  };
  EXPECT_EQ(find(run_plots(test_input(1.0), th)), nullptr);
  const AnimationInput in = with_obstacles();
  const std::vector<PlotSpec> plots = run_plots(in, th);
  const PlotSpec* cl = find(plots);
  ASSERT_NE(cl, nullptr);
  EXPECT_TRUE(cl->in_panel);
  EXPECT_TRUE(cl->time_axis);
  EXPECT_EQ(cl->y_unit, "mm");
  const Series* ik = nullptr;
  const Series* required = nullptr;
  for (const Series& s : cl->series) {
    if (s.label == "IK") ik = &s;
    if (s.label == "required") required = &s;
  }
  ASSERT_NE(ik, nullptr);
  ASSERT_NE(required, nullptr);
  EXPECT_EQ(ik->y, in.ik_clearance_mm);
  ASSERT_EQ(required->y.size(), 2u);
  EXPECT_EQ(required->y[0], 1.5);
  EXPECT_EQ(required->y[1], 1.5);
  EXPECT_EQ(required->x.front(), in.ik_t_s.front());
  EXPECT_EQ(required->x.back(), in.ik_t_s.back());
  EXPECT_GT(required->dash, 0.0f);
  // In the frames' panel too.
  const Animation anim(in, small_settings());
  EXPECT_FALSE(anim.frame(0).figures.empty());
}

// min_pressure's static pressures: a plot of their own (plots/ and the report), in kPa.
TEST(ObstaclePlots, StaticPressuresOnlyWhenTheIkHasThem) {
  const Theme& th = theme_or_light("light");
  auto find = [](const std::vector<PlotSpec>& plots) -> const PlotSpec* {
    for (const PlotSpec& p : plots)
      if (p.stem == "static_pressure") return &p;
    return nullptr;
  };
  AnimationInput in = test_input(1.0);
  EXPECT_EQ(find(run_plots(in, th)), nullptr);
  for (std::size_t i = 0; i < in.ik_t_s.size(); ++i) {
    Eigen::VectorXd u(6);
    for (int c = 0; c < 6; ++c) u[c] = 1000.0 * (c + 1) + 10.0 * static_cast<double>(i);
    in.ik_static_pressure_pa.push_back(u);
  }
  const std::vector<PlotSpec> plots = run_plots(in, th);
  const PlotSpec* sp = find(plots);
  ASSERT_NE(sp, nullptr);
  EXPECT_FALSE(sp->in_panel);
  ASSERT_EQ(sp->series.size(), 6u);
  for (int c = 0; c < 6; ++c) {
    ASSERT_EQ(sp->series[c].y.size(), in.ik_t_s.size());
    EXPECT_DOUBLE_EQ(sp->series[c].y[3], (1000.0 * (c + 1) + 30.0) / 1000.0);
    EXPECT_EQ(sp->series[c].x, in.ik_t_s);
  }
}

}  // namespace
}  // namespace softik::render
