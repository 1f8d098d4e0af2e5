// Obstacles as hard constraints of the IK: no returned posture violates the clearance (checked
// with the independent capsule distance of collision_reference.hpp on link_nodes), targets the
// clearance forbids come back "blocked" at the closest collision-free posture, and obstacles that
// hold the base are invalid input.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdlib>
#include <numbers>

#include "collision_reference.hpp"
#include "core/clearance.hpp"
#include "core/ik_solver.hpp"
#include "core/kinematics.hpp"

namespace softik::core {
namespace {

constexpr double kPi = std::numbers::pi;

bool sanitized() { return std::getenv("SOFTIK_SANITIZED") != nullptr; }
int scaled(int n) { return sanitized() ? std::max(10, n / 8) : n; }

RobotModel two_segments(double radius_mm) {
  RobotModel m;
  m.radius_mm = radius_mm;
  m.segments.assign(2, SegmentSpec{});  // 64.4 mm, dL +-6.44 mm, theta [0, 140 deg]
  return m;
}

// Smallest gap of the body at q, from link_nodes and the independent distance (obstacles that
// do not touch the base; the mounting rule is tested in clearance_test.cpp).
double independent_clearance(const RobotModel& m, const std::vector<Obstacle>& obstacles,
                             const Configuration& q) {
  const std::vector<Eigen::Vector3d> nodes = link_nodes(m, q);
  double gap = 1e300;
  for (const Obstacle& o : obstacles)
    for (std::size_t k = 0; k + 1 < nodes.size(); ++k)
      gap =
          std::min(gap, collision_reference::reference_gap(o, nodes[k], nodes[k + 1], m.radius_mm));
  return gap;
}

// Targets on a loop behind a sphere (as seen from the base): the body must bend around it.
Trajectory loop_behind(int points) {
  Trajectory path;
  for (int k = 0; k < points; ++k) {
    const double s = 2 * kPi * k / points;
    path.t_s.push_back(0.05 * k);
    path.p_mm.push_back(Eigen::Vector3d(62.0 + 6.0 * std::cos(s), 25.0 * std::sin(s),
                                        52.0 + 12.0 * std::cos(2 * s)));
  }
  return path;
}

TEST(IkObstacles, ReturnedPosturesNeverViolateTheClearanceAndReachableTargetsAreReached) {
  const RobotModel m = two_segments(6.5);
  IkConfig o;
  o.obstacles = {Obstacle::sphere({40, 0, 50}, 10.0)};
  o.clearance_mm = 2.0;
  const Trajectory path = loop_behind(scaled(120));
  // Without the obstacle the solver walks through it: the test has teeth
  {
    IkConfig free = o;
    free.obstacles.clear();
    int violating = 0;
    for (const IkPoint& p : solve_track(m, free, path).points)
      violating += independent_clearance(m, o.obstacles, p.q) < o.clearance_mm;
    EXPECT_GT(violating, 0);
  }
  const IkTrack track = solve_track(m, o, path);
  int converged = 0;
  for (const IkPoint& p : track.points) {
    const double gap = independent_clearance(m, o.obstacles, p.q);
    EXPECT_GE(gap, o.clearance_mm - 1e-9) << "t " << p.t_s;
    EXPECT_NEAR(p.clearance_mm, gap, 1e-8);
    EXPECT_GE(p.clearance_mm, o.clearance_mm);  // never below, not even by rounding
    if (p.converged) {
      ++converged;
      EXPECT_LE(p.error_mm, o.tolerance_mm);
    } else {
      EXPECT_EQ(p.reason, IkReason::Blocked) << to_string(p.reason) << " t " << p.t_s;
    }
  }
  EXPECT_EQ(converged, static_cast<int>(track.points.size()))
      << "every point of the loop is reachable around the sphere";
}

TEST(IkObstacles, TargetInsideAnObstacleIsBlockedAtTheClosestCollisionFreePosture) {
  // The tip ball must stay R + r + clearance from the centre: the closest reachable tip lies on
  // that sphere, so the error is R + r + c - |target - centre|
  const RobotModel m = two_segments(4.0);
  const Eigen::Vector3d centre(30, 20, 90);
  const double R = 12.0, c = 1.5;
  IkConfig o;
  o.obstacles = {Obstacle::sphere(centre, R)};
  o.clearance_mm = c;
  Trajectory path;
  path.t_s = {0.0, 1.0};
  path.p_mm = {centre, centre + Eigen::Vector3d(3, -2, 4)};
  for (GlobalSearch g : {GlobalSearch::Auto, GlobalSearch::Off}) {
    o.global = g;
    const IkTrack track = solve_track(m, o, path);
    for (const IkPoint& p : track.points) {
      EXPECT_FALSE(p.converged);
      EXPECT_EQ(p.reason, IkReason::Blocked) << to_string(p.reason);
      EXPECT_GE(independent_clearance(m, o.obstacles, p.q), c - 1e-9);
      if (g == GlobalSearch::Auto) {
        EXPECT_NEAR(p.error_mm, R + m.radius_mm + c - (p.target_mm - centre).norm(), 1e-6) << p.t_s;
      }
    }
  }
}

TEST(IkObstacles, EveryKindConstrainsAPlanarAndASpatialRobot) {
  struct Case {
    RobotModel robot;
    std::vector<Obstacle> obstacles;
    Trajectory path;
  };
  std::vector<Case> cases;
  {
    // Spatial: a capsule bar and a tilted box beside the path, a floor through the base
    RobotModel m = two_segments(3.0);
    Trajectory path;
    for (int k = 0; k < scaled(80); ++k) {
      const double s = 2 * kPi * k / scaled(80);
      path.t_s.push_back(0.1 * k);
      path.p_mm.push_back(
          Eigen::Vector3d(45 + 20 * std::cos(s), 20 * std::sin(s), 95 + 5 * std::sin(2 * s)));
    }
    const Eigen::Matrix3d tilt =
        Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
    cases.push_back(
        {m,
         {Obstacle::capsule({20, -40, 60}, {20, 40, 60}, 3.0),
          Obstacle::box({-25, 0, 70}, {10, 60, 40}, tilt), Obstacle::plane({0, 0, 0}, {0, 0, 1})},
         path});
  }
  {
    // Planar: a disc (a sphere cut by z = 0) and a wall (a half-space) in the x-y plane
    RobotModel m;
    m.dimension = 2;
    m.radius_mm = 2.0;
    m.segments.assign(3, SegmentSpec{});
    for (auto& s : m.segments) s.bending_min_rad = -s.bending_max_rad;
    Trajectory path;
    for (int k = 0; k < scaled(80); ++k) {
      const double s = 2 * kPi * k / scaled(80);
      path.t_s.push_back(0.1 * k);
      path.p_mm.push_back(Eigen::Vector3d(120 + 25 * std::cos(s), 60 + 25 * std::sin(s), 0));
    }
    cases.push_back(
        {m, {Obstacle::sphere({90, 20, 0}, 8.0), Obstacle::plane({0, -25, 0}, {0, 1, 0})}, path});
  }
  for (const Case& c : cases) {
    IkConfig o;
    o.obstacles = c.obstacles;
    o.clearance_mm = 1.0;
    // Without them the obstacles would be hit
    int violating = 0;
    for (const IkPoint& p : solve_track(c.robot, IkConfig{}, c.path).points)
      violating += min_clearance_mm(c.robot, c.obstacles, o.clearance_mm, p.q) < o.clearance_mm;
    EXPECT_GT(violating, 0);
    const IkTrack track = solve_track(c.robot, o, c.path);
    int converged = 0;
    for (const IkPoint& p : track.points) {
      EXPECT_GE(p.clearance_mm, o.clearance_mm);
      converged += p.converged;
      if (!p.converged) {
        EXPECT_EQ(p.reason, IkReason::Blocked) << to_string(p.reason);
      }
    }
    EXPECT_GT(converged, static_cast<int>(track.points.size()) * 9 / 10);
  }
}

TEST(IkObstacles, AnObstacleHoldingTheBaseOrANonSqpSolverIsInvalidInput) {
  const RobotModel m = two_segments(2.0);
  IkConfig o;
  o.obstacles = {Obstacle::sphere({40, 0, 50}, 10.0), Obstacle::sphere({0, 0, 3}, 5.0)};
  const Status s = validate_ik(m, o);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().kind, ErrorKind::InvalidInput);
  EXPECT_EQ(s.error().message, "obstacles[1] (sphere): the robot's base (the origin) is inside it");
  o.obstacles.pop_back();
  EXPECT_TRUE(validate_ik(m, o).ok());
  o.solver = IkSolverKind::Dls;
  EXPECT_FALSE(validate_ik(m, o).ok());
  o.solver = IkSolverKind::Sqp;
  o.clearance_mm = -1.0;
  EXPECT_FALSE(validate_ik(m, o).ok());
  RobotModel negative = m;
  negative.radius_mm = -1.0;
  o.clearance_mm = 0.0;
  EXPECT_FALSE(validate_ik(negative, o).ok());
}

TEST(IkObstacles, WithoutObstaclesTheClearanceIsNotANumber) {
  Trajectory one;
  one.t_s = {0.0};
  one.p_mm = {{20, 0, 100}};
  const IkPoint p = solve_track(two_segments(0.0), IkConfig{}, one).points[0];
  EXPECT_TRUE(std::isnan(p.clearance_mm));
  EXPECT_TRUE(p.converged);
  EXPECT_EQ(p.reason, IkReason::Converged);
}

}  // namespace
}  // namespace softik::core
