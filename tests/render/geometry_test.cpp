// The renderer's CPU geometry without GL: levels of detail meet their tolerance (closed form),
// meshes are closed and outward, ribbons have the area of width times centre-line length (mitred
// joins neither gap nor overlap), thinning keeps corners.
#include "render/geometry.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

namespace softik::render {
namespace {

TEST(Geometry, LevelOfDetailIsTheCoarsestWithinTolerance) {
  for (float r : {1.0f, 3.0f, 10.0f, 40.0f, 200.0f}) {
    const int level = mesh_level(r, 0.15f);
    auto deviation = [&](int sides) {
      const double c = std::cos(std::numbers::pi / sides);
      return r * (1 - c) / (1 + c);
    };
    if (level < kMeshLevelCount - 1) {
      EXPECT_LE(deviation(kMeshLevels[level]), 0.15 + 1e-9) << r;
    }
    if (level > 0) {
      EXPECT_GT(deviation(kMeshLevels[level - 1]), 0.15) << r;
    }
  }
}

// Signed volume of a closed triangle mesh (divergence theorem): positive when wound outward.
double volume(const std::vector<MeshVertex>& v) {
  double sum = 0;
  for (std::size_t i = 0; i + 2 < v.size(); i += 3) {
    const Eigen::Vector3d a(v[i].p[0], v[i].p[1], v[i].p[2]),
        b(v[i + 1].p[0], v[i + 1].p[1], v[i + 1].p[2]),
        c(v[i + 2].p[0], v[i + 2].p[1], v[i + 2].p[2]);
    sum += a.dot(b.cross(c)) / 6.0;
  }
  return sum;
}

TEST(Geometry, MeshesAreClosedOutwardAndStraddleTheCircle) {
  for (int sides : {8, 16, 64}) {
    const double k = straddle_scale(sides);
    // The straddled prism: a regular polygon of circumradius k, height 1.
    const double polygon = 0.5 * sides * k * k * std::sin(2 * std::numbers::pi / sides);
    EXPECT_NEAR(volume(cylinder_mesh(sides)), polygon, 1e-5) << sides;
    // Its area is between the inscribed and the circumscribed polygons' (it straddles the circle).
    EXPECT_GT(polygon, 0.5 * sides * std::sin(2 * std::numbers::pi / sides));
    EXPECT_LT(polygon, sides * std::tan(std::numbers::pi / sides));
    EXPECT_GT(volume(sphere_mesh(sides)), 0.0);
  }
}

// The obstacles' box (issue 11): the cube [-1, 1]^3, every face outward.
TEST(Geometry, TheBoxMeshIsTheClosedOutwardCube) {
  const std::vector<MeshVertex> v = box_mesh();
  ASSERT_EQ(v.size(), 36u);
  EXPECT_NEAR(volume(v), 8.0, 1e-12);  // [-1, 1]^3
  for (std::size_t i = 0; i < v.size(); i += 3) {
    const Eigen::Vector3d a(v[i].p[0], v[i].p[1], v[i].p[2]),
        b(v[i + 1].p[0], v[i + 1].p[1], v[i + 1].p[2]),
        c(v[i + 2].p[0], v[i + 2].p[1], v[i + 2].p[2]);
    const Eigen::Vector3d face = (b - a).cross(c - a).normalized();
    const Eigen::Vector3d n(v[i].n[0], v[i].n[1], v[i].n[2]);
    EXPECT_NEAR(face.dot(n), 1.0, 1e-12)
        << "triangle " << i / 3;  // wound counter-clockwise outside
    EXPECT_NEAR(a.dot(n), 1.0, 1e-12) << "on its face";
  }
}

// Area of the triangles (px^2, from NDC of a W x H view), overlaps counted twice.
double area(const std::vector<LineVertex>& v, float W, float H) {
  double sum = 0;
  for (std::size_t i = 0; i + 2 < v.size(); i += 3) {
    const double ax = v[i].p[0] * W / 2, ay = v[i].p[1] * H / 2, bx = v[i + 1].p[0] * W / 2,
                 by = v[i + 1].p[1] * H / 2, cx = v[i + 2].p[0] * W / 2, cy = v[i + 2].p[1] * H / 2;
    sum += 0.5 * std::abs((bx - ax) * (cy - ay) - (cx - ax) * (by - ay));
  }
  return sum;
}

TEST(Geometry, RibbonsHaveWidthTimesLengthWithMitredJoins) {
  const float W = 400, H = 300, rgba[4] = {1, 0, 0, 1};
  // Straight: 100 px long, 6 px wide.
  std::vector<LineVertex> v;
  emit_polyline({{{0, 0}, 0}, {{100, 0}, 0}}, 3, W, H, rgba, 0, v);
  EXPECT_NEAR(area(v, W, H), 600, 1e-2);
  // A right-angle turn, 100 + 80 px: a mitre neither gaps nor overlaps, so the area is exact.
  v.clear();
  emit_polyline({{{0, 0}, 0}, {{100, 0}, 0}, {{100, 80}, 0}}, 3, W, H, rgba, 0, v);
  EXPECT_NEAR(area(v, W, H), 6 * 180, 1e-2);
  // A zigzag of 90 degree turns.
  v.clear();
  std::vector<ScreenPoint> zig;
  double len = 0;
  for (int i = 0; i <= 6; ++i) {
    zig.push_back({{static_cast<float>(20 * i), static_cast<float>(i % 2 ? 20 : 0)}, 0});
    if (i) len += (zig[i].s - zig[i - 1].s).norm();
  }
  emit_polyline(zig, 2, W, H, rgba, 0, v);
  EXPECT_NEAR(area(v, W, H), 4 * len, 1e-2);
}

TEST(Geometry, ThinningDropsCollinearPointsAndKeepsCorners) {
  std::vector<ScreenPoint> pts;
  for (int i = 0; i <= 50; ++i) pts.push_back({{static_cast<float>(i), 0}, 0});
  for (int i = 1; i <= 50; ++i) pts.push_back({{50, static_cast<float>(i)}, 0});
  thin_polyline(pts, 0.1f, 1e-6f);
  ASSERT_EQ(pts.size(), 3u);
  EXPECT_EQ(pts[1].s, Eigen::Vector2f(50, 0));
  EXPECT_EQ(pts[2].s, Eigen::Vector2f(50, 50));
}

TEST(Geometry, ViewLinesBecomeTrianglesAndDashesLeaveGaps) {
  View v;
  v.width = 200;
  v.height = 100;
  Bounds b;
  b.extend({-50, -50, -50});
  b.extend({50, 50, 50});
  v.camera = make_camera("top", b, 200, 100).value();
  const double ppm = v.camera.pixels_per_mm();
  v.scene.lines.push_back({{Eigen::Vector3f(-20, 0, 0), Eigen::Vector3f(20, 0, 0)}, Color{}, 4, 0});
  std::vector<LineVertex> solid;
  stroke_view_lines(v, solid);
  EXPECT_NEAR(area(solid, 200, 100), 40 * ppm * 4, 0.5);
  v.scene.lines.front().dash_px = 5;
  std::vector<LineVertex> dashed;
  stroke_view_lines(v, dashed);
  EXPECT_NEAR(area(dashed, 200, 100), 0.5 * area(solid, 200, 100), 4 * 5 + 1);
}

}  // namespace
}  // namespace softik::render
