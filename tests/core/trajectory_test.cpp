// Trajectory generators against their defining formulas.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/trajectory.hpp"

namespace softik::core {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(Trajectory, CirclePointsLieAtTheRadiusInTheirPlane) {
  TrajectoryConfig s;
  s.kind = TrajectoryKind::Circle;
  s.points = 101;
  s.duration_s = 4.0;
  s.centre_mm = {10, -5, 60};
  s.radius_mm = 20;
  const auto r = sample_trajectory(s);
  ASSERT_TRUE(r.ok()) << r.error().message;
  const Trajectory& t = r.value();
  ASSERT_EQ(t.size(), 101u);
  ASSERT_EQ(t.t_s.size(), 101u);
  EXPECT_DOUBLE_EQ(t.t_s.front(), 0.0);
  EXPECT_DOUBLE_EQ(t.t_s.back(), 4.0);
  for (const auto& p : t.p_mm) {
    EXPECT_NEAR((p - s.centre_mm).norm(), 20.0, 1e-12);
    EXPECT_NEAR(p.z(), 60.0, 1e-12);
  }
  // Start at +x from the centre, quarter way at +y, closed
  EXPECT_LE((t.p_mm[0] - Eigen::Vector3d(30, -5, 60)).norm(), 1e-12);
  EXPECT_LE((t.p_mm[25] - Eigen::Vector3d(10, 15, 60)).norm(), 1e-12);
  EXPECT_LE((t.p_mm[100] - t.p_mm[0]).norm(), 1e-12);
}

TEST(Trajectory, TiltedCircleStaysOrthogonalToItsNormal) {
  TrajectoryConfig s;
  s.kind = TrajectoryKind::Circle;
  s.points = 37;
  s.normal = Eigen::Vector3d(1, 1, 1);
  s.centre_mm = {0, 0, 100};
  s.radius_mm = 15;
  const auto r = sample_trajectory(s);
  ASSERT_TRUE(r.ok());
  for (const auto& p : r.value().p_mm) {
    EXPECT_NEAR((p - s.centre_mm).norm(), 15.0, 1e-12);
    EXPECT_NEAR((p - s.centre_mm).dot(s.normal.normalized()), 0.0, 1e-12);
  }
}

TEST(Trajectory, HelixRisesByPitchPerTurn) {
  TrajectoryConfig s;
  s.kind = TrajectoryKind::Helix;
  s.points = 201;
  s.turns = 2;
  s.pitch_mm = 7;
  s.radius_mm = 10;
  s.centre_mm = {0, 0, 50};
  const auto r = sample_trajectory(s);
  ASSERT_TRUE(r.ok());
  const auto& p = r.value().p_mm;
  EXPECT_NEAR(p.back().z() - p.front().z(), 14.0, 1e-12);
  EXPECT_NEAR(p[100].z(), 57.0, 1e-12);
  for (const auto& x : p) EXPECT_NEAR(std::hypot(x.x(), x.y()), 10.0, 1e-12);
}

TEST(Trajectory, LineIsUniform) {
  TrajectoryConfig s;
  s.kind = TrajectoryKind::Line;
  s.points = 11;
  s.start_mm = {0, 0, 60};
  s.end_mm = {10, 20, 40};
  const auto r = sample_trajectory(s);
  ASSERT_TRUE(r.ok());
  EXPECT_LE((r.value().p_mm[5] - Eigen::Vector3d(5, 10, 50)).norm(), 1e-12);
  EXPECT_LE((r.value().p_mm[10] - s.end_mm).norm(), 1e-12);
}

TEST(Trajectory, RoseHasFourPetalsOfTheRadius) {
  TrajectoryConfig s;  // defaults: rose, 4 petals, radius 25 at z = 60
  s.points = 1601;
  const auto r = sample_trajectory(s);
  ASSERT_TRUE(r.ok());
  const auto& p = r.value().p_mm;
  // r = a cos(2u): petal tips at u = 0, pi/2, pi, 3pi/2 (every 400 samples), centre at u = pi/4
  for (int k = 0; k < 4; ++k) {
    const double u = k * kPi / 2;
    const double r = 25 * std::cos(2 * u);
    EXPECT_LE((p[static_cast<std::size_t>(400 * k)] -
               Eigen::Vector3d(r * std::cos(u), r * std::sin(u), 60))
                  .norm(),
              1e-9);
    EXPECT_NEAR(std::abs(r), 25.0, 1e-12);
  }
  EXPECT_LE((p[200] - Eigen::Vector3d(0, 0, 60)).norm(), 1e-9);
  for (const auto& x : p) {
    EXPECT_LE(std::hypot(x.x(), x.y()), 25 + 1e-12);
    EXPECT_NEAR(x.z(), 60.0, 1e-12);
  }
}

TEST(Trajectory, AuthorsFlowerHasFourPetalsThroughTheCentre) {
  TrajectoryConfig s;
  s.flower_style = FlowerStyle::Authors;
  s.points = 1000;
  s.centre_mm = {100, 100, 100};
  s.radius_mm = 30;
  s.depth_mm = 15;
  const auto r = sample_trajectory(s);
  ASSERT_TRUE(r.ok()) << r.error().message;
  const auto& p = r.value().p_mm;
  ASSERT_EQ(p.size(), 1000u);
  const Eigen::Vector3d c(100, 100, 100);
  // Every petal starts and ends at the centre (cos(+-pi/2) = 0 terms)
  for (int k = 0; k < 4; ++k) {
    EXPECT_LE((p[static_cast<std::size_t>(250 * k)] - c).norm(), 1e-12) << k;
    EXPECT_LE((p[static_cast<std::size_t>(250 * k + 249)] - c).norm(), 1e-12) << k;
  }
  // Petal midpoints (t = 0, pi, 2 pi, 3 pi): petal 1 (130, 85, 100), petal 2 (100, 70, 115),
  // petal 3 (100, 130, 85), petal 4 (70, 115, 100); sample 124.5 sits between 124 and 125, so use
  // the exact parameter: t = -pi/2 + pi * i / 249.
  const auto t_of = [](int i) { return -kPi / 2 + kPi * i / 249.0; };
  const double t = t_of(124);
  EXPECT_LE((p[124] - Eigen::Vector3d(100 + 30 * std::cos(t), 100 - 15 * std::abs(std::cos(t)),
                                      100 + 30 * std::sin(t) * std::cos(t)))
                .norm(),
            1e-12);
  const double t2 = t + kPi;
  EXPECT_LE((p[374] - Eigen::Vector3d(100 + 30 * std::cos(t2) * std::sin(t2),
                                      100 + 30 * std::cos(t2), 100 + 15 * std::abs(std::cos(t2))))
                .norm(),
            1e-12);
  const double t3 = t + 2 * kPi;
  EXPECT_LE((p[624] - Eigen::Vector3d(100 + 30 * std::cos(t3) * std::sin(t3),
                                      100 + 30 * std::cos(t3), 100 - 15 * std::abs(std::cos(t3))))
                .norm(),
            1e-12);
  const double t4 = t + 3 * kPi;
  EXPECT_LE((p[874] - Eigen::Vector3d(100 + 30 * std::cos(t4), 100 + 15 * std::abs(std::cos(t4)),
                                      100 + 30 * std::sin(t4) * std::cos(t4)))
                .norm(),
            1e-12);
  // Extremes near the petal middles
  EXPECT_NEAR(p[124].x(), 130.0, 0.01);
  EXPECT_NEAR(p[374].y(), 70.0, 0.01);
  EXPECT_NEAR(p[624].y(), 130.0, 0.01);
  EXPECT_NEAR(p[874].x(), 70.0, 0.01);
}

TEST(Trajectory, AuthorsFlowerNeedsFourEqualPetals) {
  TrajectoryConfig s;
  s.flower_style = FlowerStyle::Authors;
  s.points = 1001;
  const auto r = sample_trajectory(s);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().kind, ErrorKind::InvalidInput);
  EXPECT_NE(r.error().message.find("trajectory.points"), std::string::npos);
}

TEST(Trajectory, ExpressionEvaluatesTheFormula) {
  TrajectoryConfig s;
  s.kind = TrajectoryKind::Expression;
  s.points = 50;
  s.t_min = 0;
  s.t_max = 2 * kPi;
  s.x_expr = "175 + 50*cos(t)";
  s.y_expr = "100 + 50*sin(t)";
  s.z_expr = "";
  const auto r = sample_trajectory(s);
  ASSERT_TRUE(r.ok()) << r.error().message;
  for (int i = 0; i < 50; ++i) {
    const double t = 2 * kPi * i / 49.0;
    EXPECT_LE((r.value().p_mm[static_cast<std::size_t>(i)] -
               Eigen::Vector3d(175 + 50 * std::cos(t), 100 + 50 * std::sin(t), 0))
                  .norm(),
              1e-12);
  }
}

TEST(Trajectory, BadExpressionIsInvalidInputNamingTheKey) {
  TrajectoryConfig s;
  s.kind = TrajectoryKind::Expression;
  s.points = 5;
  s.y_expr = "3 + foo(t)";
  auto r = sample_trajectory(s);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().kind, ErrorKind::InvalidInput);
  EXPECT_EQ(r.error().message.rfind("trajectory.y:", 0), 0u) << r.error().message;
  // Evaluating to NaN is also invalid
  s.y_expr = "0";
  s.z_expr = "sqrt(-1 - t)";
  r = sample_trajectory(s);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message.rfind("trajectory.z:", 0), 0u) << r.error().message;
  EXPECT_FALSE(check_expression("2 *").ok());
  EXPECT_TRUE(check_expression("2*pi*t").ok());
}

TEST(Trajectory, WaypointsAreKeptOrResampledByArcLength) {
  TrajectoryConfig s;
  s.kind = TrajectoryKind::Waypoints;
  s.points = 0;
  s.duration_s = 2.0;
  s.waypoints_mm = {{0, 0, 60}, {10, 0, 60}, {10, 30, 60}};
  auto r = sample_trajectory(s);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.value().size(), 3u);
  EXPECT_DOUBLE_EQ(r.value().t_s[1], 1.0);
  s.points = 5;  // total length 40: samples every 10 mm
  r = sample_trajectory(s);
  ASSERT_TRUE(r.ok());
  const auto& p = r.value().p_mm;
  ASSERT_EQ(p.size(), 5u);
  EXPECT_LE((p[1] - Eigen::Vector3d(10, 0, 60)).norm(), 1e-12);
  EXPECT_LE((p[2] - Eigen::Vector3d(10, 10, 60)).norm(), 1e-12);
  EXPECT_LE((p[4] - Eigen::Vector3d(10, 30, 60)).norm(), 1e-12);
}

TEST(Trajectory, SamplingIsDeterministic) {
  TrajectoryConfig s;
  s.points = 300;
  const auto a = sample_trajectory(s), b = sample_trajectory(s);
  ASSERT_TRUE(a.ok() && b.ok());
  for (std::size_t i = 0; i < 300; ++i) EXPECT_EQ(a.value().p_mm[i], b.value().p_mm[i]);
}

}  // namespace
}  // namespace softik::core
