// Collision geometry: capsule gaps against an independent computation (the segment sampled
// densely, each sample's distance by a direct formula, the best sample refined by golden-section
// search), gradients against central differences, and the validation of obstacles.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>

#include "collision_reference.hpp"
#include "core/collision.hpp"

namespace softik::core {
namespace {

using collision_reference::reference_distance;
using collision_reference::reference_gap;

Eigen::Matrix3d rotation(double a, double b, double c) {
  return (Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(b, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(c, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

std::vector<Obstacle> zoo() {
  return {Obstacle::sphere({10, -5, 20}, 8.0), Obstacle::capsule({-10, 0, 30}, {15, 10, 25}, 4.0),
          Obstacle::box({5, 5, 15}, {12, 8, 20}, rotation(0.4, -0.3, 0.2)),
          Obstacle::box({0, 0, 10}, {6, 6, 6}), Obstacle::plane({0, 0, -3}, {0.2, 0.1, 1.0})};
}

TEST(Collision, CapsuleGapsEqualAnIndependentDenseComputation) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-30.0, 40.0);
  for (const Obstacle& o : zoo()) {
    int penetrating = 0;
    for (int trial = 0; trial < 300; ++trial) {
      const Eigen::Vector3d a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng));
      const double r = trial % 3 == 0 ? 0.0 : 2.5;
      const CapsuleGap g = capsule_gap(o, a, b, r);
      const double expected = reference_gap(o, a, b, r);
      EXPECT_NEAR(g.gap_mm, expected, 1e-9) << to_string(o.kind) << " trial " << trial;
      penetrating += g.gap_mm < 0.0;
      // The reported closest parameter attains the gap
      EXPECT_NEAR(reference_distance(o, a + g.t * (b - a)) - r, g.gap_mm, 1e-9);
    }
    if (o.kind != ObstacleKind::Plane) {
      EXPECT_GT(penetrating, 0) << to_string(o.kind);  // the cases cover overlaps too
    }
  }
}

TEST(Collision, CapsuleGapGradientMatchesCentralDifferences) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-30.0, 40.0);
  const double h = 1e-6;
  for (const Obstacle& o : zoo()) {
    int checked = 0;
    for (int trial = 0; trial < 200; ++trial) {
      const Eigen::Vector3d a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng));
      const CapsuleGap g = capsule_gap(o, a, b, 1.0);
      Eigen::Vector3d fa, fb;
      for (int k = 0; k < 3; ++k) {
        Eigen::Vector3d ap = a, am = a, bp = b, bm = b;
        ap[k] += h;
        am[k] -= h;
        bp[k] += h;
        bm[k] -= h;
        fa[k] = (capsule_gap(o, ap, b, 1.0).gap_mm - capsule_gap(o, am, b, 1.0).gap_mm) / (2 * h);
        fb[k] = (capsule_gap(o, a, bp, 1.0).gap_mm - capsule_gap(o, a, bm, 1.0).gap_mm) / (2 * h);
      }
      // Away from kinks (a closest point switching face or end) the two agree closely; a
      // plane's tie between equal ends is the only kink random segments hit with some chance
      if ((fa - g.d_a).norm() + (fb - g.d_b).norm() > 1e-5) {
        ADD_FAILURE() << to_string(o.kind) << " trial " << trial << " analytic "
                      << g.d_a.transpose() << " | " << g.d_b.transpose() << " fd " << fa.transpose()
                      << " | " << fb.transpose();
      }
      ++checked;
    }
    EXPECT_EQ(checked, 200);
  }
}

TEST(Collision, SignedDistanceIsNegativeInsideAndItsGradientIsTheOutwardNormal) {
  const Obstacle box = Obstacle::box({0, 0, 0}, {2, 4, 6});
  Eigen::Vector3d n;
  EXPECT_DOUBLE_EQ(signed_distance(box, {0.5, 0, 0}, &n), -0.5);
  EXPECT_EQ(n, Eigen::Vector3d(1, 0, 0));
  EXPECT_DOUBLE_EQ(signed_distance(box, {4, 0, 0}, &n), 3.0);
  EXPECT_NEAR(signed_distance(box, {4, 6, 0}, &n), std::hypot(3.0, 4.0), 1e-15);
  EXPECT_LE((n - Eigen::Vector3d(0.6, 0.8, 0)).norm(), 1e-15);
  const Obstacle plane = Obstacle::plane({0, 0, 1}, {0, 0, 2});
  EXPECT_DOUBLE_EQ(signed_distance(plane, {3, 4, -1}, &n), -2.0);
  EXPECT_EQ(n, Eigen::Vector3d(0, 0, 1));
  // A capsule parallel to a plane: the gap is its height minus the radius
  EXPECT_DOUBLE_EQ(capsule_gap(plane, {0, 0, 5}, {9, 0, 5}, 1.5).gap_mm, 2.5);
}

TEST(Collision, ValidationNamesTheObstacleHoldingTheBaseAndBadParameters) {
  std::vector<Obstacle> obstacles = {Obstacle::sphere({40, 0, 50}, 10),
                                     Obstacle::plane({0, 0, 0}, {0, 0, 1})};
  EXPECT_TRUE(validate_obstacles(obstacles).ok());  // a floor through the base is allowed
  obstacles.push_back(Obstacle::box({0, 0, 0}, {4, 4, 4}));
  const Status s = validate_obstacles(obstacles);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().kind, ErrorKind::InvalidInput);
  EXPECT_EQ(s.error().message, "obstacles[2] (box): the robot's base (the origin) is inside it");
  EXPECT_FALSE(validate_obstacles({Obstacle::sphere({0, 0, 50}, 0.0)}).ok());
  EXPECT_FALSE(validate_obstacles({Obstacle::plane({0, 0, -1}, {0, 0, 0})}).ok());
  EXPECT_FALSE(
      validate_obstacles({Obstacle::box({0, 0, 50}, {1, 1, 1}, 2.0 * Eigen::Matrix3d::Identity())})
          .ok());
  EXPECT_FALSE(validate_obstacles({Obstacle::capsule({-5, 0, 0}, {5, 0, 0}, 1.0)}).ok());
}

}  // namespace
}  // namespace softik::core
