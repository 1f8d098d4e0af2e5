#pragma once
// Collision geometry: obstacles (sphere, capsule, box, half-space) and the signed gap between an
// obstacle and a capsule (a line segment swept by a ball), with its gradient w.r.t. the segment's
// end points. Units: mm, in the robot's base frame (planar robots live in z = 0; obstacles are
// solids of the 3D world, so a sphere cut by z = 0 acts as a circle).
//
// Signed distance of a point p to an obstacle: > 0 outside, < 0 inside (minus the depth). The gap
// of the capsule {a + t (b - a), t in [0, 1]} of radius r is min_t sd(a + t (b - a)) - r: every
// obstacle is convex, so the minimum over t is unique in value, and by the envelope theorem the
// gradient is the obstacle's outward unit normal n at the closest point, split over the end
// points: d gap / d a = (1 - t*) n, d gap / d b = t* n (a subgradient where the closest point is
// not unique, e.g. a segment parallel to a box face or a plane).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/status.hpp"

namespace softik::core {

enum class ObstacleKind { Sphere, Capsule, Box, Plane };

struct Obstacle {
  ObstacleKind kind = ObstacleKind::Sphere;
  Eigen::Vector3d center_mm = Eigen::Vector3d::Zero();  // sphere, box
  double radius_mm = 0.0;                               // sphere, capsule
  Eigen::Vector3d a_mm = Eigen::Vector3d::Zero();       // capsule axis end points
  Eigen::Vector3d b_mm = Eigen::Vector3d::Zero();
  Eigen::Vector3d size_mm = Eigen::Vector3d::Zero();  // box: full edge lengths along its axes
  Eigen::Matrix3d rotation =
      Eigen::Matrix3d::Identity();                     // box: its axes (columns) in the base frame
  Eigen::Vector3d point_mm = Eigen::Vector3d::Zero();  // plane: a point on it
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();   // plane: unit, toward the free side

  static Obstacle sphere(const Eigen::Vector3d& center_mm, double radius_mm);
  static Obstacle capsule(const Eigen::Vector3d& a_mm, const Eigen::Vector3d& b_mm,
                          double radius_mm);
  static Obstacle box(const Eigen::Vector3d& center_mm, const Eigen::Vector3d& size_mm,
                      const Eigen::Matrix3d& rotation = Eigen::Matrix3d::Identity());
  // normal need not be unit (it is normalised).
  static Obstacle plane(const Eigen::Vector3d& point_mm, const Eigen::Vector3d& normal);
};

const char* to_string(ObstacleKind kind);

// Signed distance (mm) from p to the obstacle's surface, and its gradient (the outward unit
// normal; any unit vector where it is not unique, e.g. at a sphere's centre).
double signed_distance(const Obstacle& o, const Eigen::Vector3d& p,
                       Eigen::Vector3d* gradient = nullptr);

// Signed gap between the capsule [a, b] of radius r (mm) and the obstacle (< 0: they overlap),
// the closest segment parameter t in [0, 1], and the gradient w.r.t. a and b.
struct CapsuleGap {
  double gap_mm = 0.0;
  double t = 0.0;
  Eigen::Vector3d d_a = Eigen::Vector3d::Zero(), d_b = Eigen::Vector3d::Zero();
};
CapsuleGap capsule_gap(const Obstacle& o, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                       double radius_mm);

// Checks the obstacles' parameters (finite, radii and sizes > 0, a non-zero plane normal, a
// rotation matrix) and that none holds the robot's base (the origin) inside it: InvalidInput
// "obstacles[i] (kind): ..." naming the index (0-based, in list order).
Status validate_obstacles(const std::vector<Obstacle>& obstacles);

}  // namespace softik::core
