// Frames as draw lists: the camera keys (follow keeps the tip in frame, orbit turns the azimuth),
// the target ring, the tracked path's colour, shadows on the floor, the secondary task's arrow,
// notes when the frame is too small for the panel.
#include "render/animation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "test_scene.hpp"

namespace softik::render {
namespace {

using testing::small_settings;

bool inside(const View& v, const Eigen::Vector3d& p) {
  const Eigen::Vector3d s = v.camera.project(p);
  return s.x() >= 0 && s.x() <= v.width && s.y() >= 0 && s.y() <= v.height;
}

TEST(Animation, FollowKeepsTheTipInFrameWhereAStillCameraLosesIt) {
  RenderConfig s = small_settings();
  s.view.zoom = 4;
  const AnimationInput in = testing::test_input(2.0);
  const Animation still(in, s);
  s.view.follow = true;
  const Animation follow(in, s);
  int lost = 0;
  for (int f = 0; f < follow.frame_count(); ++f) {
    const Eigen::Vector3d tip = follow.nodes(f).back();
    EXPECT_TRUE(inside(follow.frame(f).views[0], tip)) << f;
    lost += !inside(still.frame(f).views[0], tip);
  }
  EXPECT_GT(lost, 0);  // the still camera at 4x zoom does lose it
}

TEST(Animation, OrbitTurnsTheAzimuthAtItsRate) {
  RenderConfig s = small_settings();
  s.view.orbit_deg_per_s = 90;
  const Animation a(testing::test_input(1.0), s);
  auto azimuth = [&](int f) {
    const FrameDrawList frame = a.frame(f);  // by value: a reference into a.frame(f) would dangle
    const Camera& c = frame.views[0].camera;
    const Eigen::Vector3d d = c.eye - c.target;
    return std::atan2(d.y(), d.x()) * 180 / std::numbers::pi;
  };
  const double a0 = azimuth(0), a5 = azimuth(5);  // 0.5 s apart
  EXPECT_NEAR(std::remainder(a5 - a0, 360.0), 45.0, 1e-6);
}

TEST(Animation, TargetRingTrackedColourShadowsAndTheSecondaryArrow) {
  RenderConfig s = small_settings();
  AnimationInput in = testing::test_input_with_sim(1.0);
  in.secondary = core::SecondaryTask::TipDirection;
  in.secondary_direction = Eigen::Vector3d(1, 0, 0);
  const Animation a(in, s);
  const Theme& th = a.theme();
  const FrameDrawList f = a.frame(4);
  const View& v = f.views[0];
  // The target: one ring at the desired point of that time.
  ASSERT_EQ(v.scene.markers.size(), 1u);
  const Eigen::Vector3d want = in.path_mm[nearest_index(in.path_t_s, a.frame_time(4))];
  EXPECT_NEAR((v.scene.markers[0].center.cast<double>() - want).norm(), 0, 1e-4);
  EXPECT_EQ(v.scene.markers[0].ring, th.role(Role::Target));
  // The tracked path: its role's colour, solid.
  bool tracked = false, arrow = false;
  int shadows = 0;
  const Eigen::Vector3d tip = a.nodes(4).back();
  for (const Polyline& l : v.scene.lines) {
    if (l.color == th.role(Role::Tracked)) {
      tracked = true;
      EXPECT_EQ(l.dash_px, 0);
    }
    if (l.color == th.shadow) {
      ++shadows;
      for (const auto& p : l.points) EXPECT_NEAR(p.z(), 0.0, 1e-6);  // on the floor
    }
    // The arrow's shaft: from just past the tip along +x.
    if (l.color == th.role(Role::Secondary) && l.points.size() == 2) {
      const Eigen::Vector3d d = (l.points[1] - l.points[0]).cast<double>().normalized();
      if ((d - Eigen::Vector3d(1, 0, 0)).norm() < 1e-5 &&
          (l.points[0].cast<double>() - tip).norm() < 10)
        arrow = true;
    }
  }
  EXPECT_TRUE(tracked);
  EXPECT_TRUE(arrow);
  EXPECT_GE(shadows, 3);  // two segments, the trails (and the desired path's)
  s.shadow = false;
  const FrameDrawList no_shadow = Animation(in, s).frame(4);  // kept: the loop reads into it
  for (const Polyline& l : no_shadow.views[0].scene.lines) EXPECT_FALSE(l.color == th.shadow);
}

TEST(Animation, ATooSmallFrameHasNoPanelAndSaysSo) {
  RenderConfig s = small_settings();
  s.width = 160;
  s.height = 90;
  const Animation a(testing::test_input_with_sim(1.0), s);
  EXPECT_TRUE(a.frame(0).figures.empty());
  ASSERT_FALSE(a.notes().empty());
  EXPECT_NE(a.notes().back().find("no plot panel"), std::string::npos) << a.notes().back();
  EXPECT_EQ(a.frame(0).views[0].width, 160);  // the view takes the width
  s.width = 640;
  s.height = 360;
  const Animation b(testing::test_input_with_sim(1.0), s);
  EXPECT_EQ(b.frame(0).figures.size(), 1u);
  EXPECT_TRUE(b.notes().empty());
}

}  // namespace
}  // namespace softik::render
