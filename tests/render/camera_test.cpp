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
  const Eigen::Vector3d o = cam.project({0, 0, 0}), x = cam.project({5, 0, 0}), y = cam.project({0, 5, 0});
  EXPECT_GT(x.x(), o.x() + 1);
  EXPECT_NEAR(x.y(), o.y(), 1e-9);
  EXPECT_LT(y.y(), o.y() - 1);  // pixel rows grow downwards
}

TEST(Camera, FrontViewLooksAlongPlusYWithZUp) {
  Bounds b;
  b.extend({-10, -10, 0});
  b.extend({10, 10, 10});
  const Camera cam = make_camera("front", b, 200, 200).value();
  const Eigen::Vector3d o = cam.project({0, 0, 0}), z = cam.project({0, 0, 5}), x = cam.project({5, 0, 0});
  EXPECT_LT(z.y(), o.y() - 1);
  EXPECT_GT(x.x(), o.x() + 1);
}

TEST(Camera, UnknownPresetIsInvalidInputListingThePresets) {
  auto cam = make_camera("fisheye", Bounds{}, 100, 100);
  ASSERT_FALSE(cam.ok());
  EXPECT_EQ(cam.error().kind, ErrorKind::InvalidInput);
  EXPECT_NE(cam.error().message.find("iso|top|front|side"), std::string::npos);
}

}  // namespace
}  // namespace softik::render
