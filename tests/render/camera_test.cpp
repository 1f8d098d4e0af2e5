// Cameras: projection conventions and automatic framing.
#include "render/camera.hpp"

#include <gtest/gtest.h>

namespace softik::render {
namespace {

TEST(Camera, TargetProjectsToViewportCentre) {
  Bounds b;
  b.extend({-50, -20, 0});
  b.extend({50, 20, 120});
  for (const auto& name : camera_preset_names()) {
    auto cam = make_camera(name, b, 640, 360);
    ASSERT_TRUE(cam.ok()) << name;
    const Eigen::Vector3d p = cam.value().project(cam.value().target);
    EXPECT_NEAR(p.x(), 320.0, 1e-6) << name;
    EXPECT_NEAR(p.y(), 180.0, 1e-6) << name;
  }
}

TEST(Camera, PresetsFrameEveryCornerOfTheBox) {
  Bounds b;
  b.extend({-80, -30, -10});
  b.extend({60, 90, 150});
  for (const auto& name : camera_preset_names()) {
    const Camera cam = make_camera(name, b, 400, 300).value();
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector3d corner((c & 1) ? b.hi.x() : b.lo.x(), (c & 2) ? b.hi.y() : b.lo.y(),
                                   (c & 4) ? b.hi.z() : b.lo.z());
      const Eigen::Vector3d p = cam.project(corner);
      EXPECT_GE(p.x(), 0) << name;
      EXPECT_LE(p.x(), 400) << name;
      EXPECT_GE(p.y(), 0) << name;
      EXPECT_LE(p.y(), 300) << name;
      EXPECT_GT(p.z(), -1) << name;
      EXPECT_LT(p.z(), 1) << name;
    }
  }
}

TEST(Camera, TopViewHasXRightAndYUp) {
  Bounds b;
  b.extend({-10, -10, 0});
  b.extend({10, 10, 10});
  const Camera cam = make_camera("top", b, 200, 200).value();
  const Eigen::Vector3d o = cam.project({0, 0, 0}), x = cam.project({5, 0, 0}),
                        y = cam.project({0, 5, 0});
  EXPECT_GT(x.x(), o.x() + 1);
  EXPECT_NEAR(x.y(), o.y(), 1e-9);
  EXPECT_LT(y.y(), o.y() - 1);  // pixel rows grow downwards
}

TEST(Camera, FrontViewLooksAlongPlusYWithZUp) {
  Bounds b;
  b.extend({-10, -10, 0});
  b.extend({10, 10, 10});
  const Camera cam = make_camera("front", b, 200, 200).value();
  const Eigen::Vector3d o = cam.project({0, 0, 0}), z = cam.project({0, 0, 5}),
                        x = cam.project({5, 0, 0});
  EXPECT_LT(z.y(), o.y() - 1);
  EXPECT_GT(x.x(), o.x() + 1);
}

TEST(Camera, PresetsAreAzimuthAndElevationOfTheEye) {
  // iso looks from (1, -1.25, 0.85), front from -y, side from +x, top from +z.
  const Eigen::Vector3d iso = preset_view("iso").value().eye_direction();
  EXPECT_NEAR((iso - Eigen::Vector3d(1, -1.25, 0.85).normalized()).norm(), 0, 1e-12);
  EXPECT_NEAR((preset_view("front").value().eye_direction() - Eigen::Vector3d(0, -1, 0)).norm(), 0,
              1e-12);
  EXPECT_NEAR((preset_view("side").value().eye_direction() - Eigen::Vector3d(1, 0, 0)).norm(), 0,
              1e-12);
  EXPECT_NEAR((preset_view("top").value().eye_direction() - Eigen::Vector3d(0, 0, 1)).norm(), 0,
              1e-12);
  EXPECT_FALSE(preset_view("iso").value().orthographic);
  EXPECT_TRUE(preset_view("front").value().orthographic);
}

TEST(Camera, FramingFillsTheViewInsideTheMarginsAndCentresTheBox) {
  Bounds b;
  b.extend({-40, -25, 0});
  b.extend({35, 30, 90});
  const Margins m{40, 20, 10, 30};
  for (const char* name : {"iso", "front", "side", "top"}) {
    const Camera cam = frame_box(preset_view(name).value(), b, 640, 480, m);
    double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector3d p =
          cam.project({(c & 1) ? b.hi.x() : b.lo.x(), (c & 2) ? b.hi.y() : b.lo.y(),
                       (c & 4) ? b.hi.z() : b.lo.z()});
      x0 = std::min(x0, p.x());
      x1 = std::max(x1, p.x());
      y0 = std::min(y0, p.y());
      y1 = std::max(y1, p.y());
    }
    // Inside the margins, touching them on one axis (as large as it can be), centred in them.
    EXPECT_GE(x0, m.left - 0.5) << name;
    EXPECT_LE(x1, 640 - m.right + 0.5) << name;
    EXPECT_GE(y0, m.top - 0.5) << name;
    EXPECT_LE(y1, 480 - m.bottom + 0.5) << name;
    const double fill =
        std::max((x1 - x0) / (640 - m.left - m.right), (y1 - y0) / (480 - m.top - m.bottom));
    EXPECT_GT(fill, 0.98) << name;
    EXPECT_NEAR(0.5 * (x0 + x1), m.left + 0.5 * (640 - m.left - m.right), 1.5) << name;
    EXPECT_NEAR(0.5 * (y0 + y1), m.top + 0.5 * (480 - m.top - m.bottom), 1.5) << name;
  }
}

TEST(Camera, ZoomDistanceAndTargetChangeTheFraming) {
  Bounds b;
  b.extend({-10, -10, 0});
  b.extend({10, 10, 60});
  ViewSpec v = preset_view("iso").value();
  const Camera base = frame_box(v, b, 400, 300);
  v.zoom = 2;
  const Camera zoomed = frame_box(v, b, 400, 300);
  EXPECT_NEAR((zoomed.eye - zoomed.target).norm(), 0.5 * (base.eye - base.target).norm(), 1e-9);
  v.zoom = 1;
  v.distance_mm = 500;
  v.target_mm = Eigen::Vector3d(1, 2, 3);
  const Camera fixed = frame_box(v, b, 400, 300);
  EXPECT_NEAR((fixed.eye - fixed.target).norm(), 500, 1e-9);
  EXPECT_NEAR((fixed.target - Eigen::Vector3d(1, 2, 3)).norm(), 0, 1e-12);
  // The target projects to the centre.
  const Eigen::Vector3d c = fixed.project(fixed.target);
  EXPECT_NEAR(c.x(), 200, 1e-6);
  EXPECT_NEAR(c.y(), 150, 1e-6);
}

TEST(Camera, UnknownPresetIsInvalidInputListingThePresets) {
  auto cam = make_camera("fisheye", Bounds{}, 100, 100);
  ASSERT_FALSE(cam.ok());
  EXPECT_EQ(cam.error().kind, ErrorKind::InvalidInput);
  EXPECT_NE(cam.error().message.find("iso|top|front|side"), std::string::npos);
}

}  // namespace
}  // namespace softik::render
