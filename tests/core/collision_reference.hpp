#pragma once
// An independent capsule-distance computation for the tests (no code shared with
// core/collision.cpp): each point's signed distance by a direct formula, the segment sampled
// on a grid (the distance is convex along it) and the best sample refined by golden-section search.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "core/collision.hpp"

namespace softik::core::collision_reference {

// Independent signed distances of a point (no shared code with collision.cpp).
inline double reference_distance(const Obstacle& o, const Eigen::Vector3d& p) {
  switch (o.kind) {
    case ObstacleKind::Sphere:
      return (p - o.center_mm).norm() - o.radius_mm;
    case ObstacleKind::Capsule: {
      // Projection on the axis, clamped to its ends
      const Eigen::Vector3d axis = o.b_mm - o.a_mm;
      const double t = std::clamp((p - o.a_mm).dot(axis) / axis.squaredNorm(), 0.0, 1.0);
      return (p - (o.a_mm + t * axis)).norm() - o.radius_mm;
    }
    case ObstacleKind::Box: {
      const Eigen::Vector3d local = o.rotation.transpose() * (p - o.center_mm);
      const Eigen::Vector3d half = 0.5 * o.size_mm;
      Eigen::Vector3d clamped;
      bool inside = true;
      for (int k = 0; k < 3; ++k) {
        clamped[k] = std::clamp(local[k], -half[k], half[k]);
        inside = inside && std::abs(local[k]) <= half[k];
      }
      if (!inside) return (local - clamped).norm();
      double depth = 1e300;
      for (int k = 0; k < 3; ++k) depth = std::min(depth, half[k] - std::abs(local[k]));
      return -depth;
    }
    case ObstacleKind::Plane:
      return o.normal.normalized().dot(p - o.point_mm);
  }
  return 0.0;
}

inline double reference_gap(const Obstacle& o, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                            double r) {
  const auto f = [&](double t) { return reference_distance(o, a + t * (b - a)); };
  // Convex in t: the best of a grid brackets the minimiser within one grid step either side
  const int samples = 400;
  int best = 0;
  double f_best = f(0.0);
  for (int i = 1; i <= samples; ++i) {
    const double v = f(static_cast<double>(i) / samples);
    if (v < f_best) {
      f_best = v;
      best = i;
    }
  }
  double lo = std::max(0.0, (best - 1.0) / samples), hi = std::min(1.0, (best + 1.0) / samples);
  const double g = (std::sqrt(5.0) - 1) / 2;
  for (int i = 0; i < 100; ++i) {
    const double m1 = hi - g * (hi - lo), m2 = lo + g * (hi - lo);
    if (f(m1) < f(m2)) {
      hi = m2;
    } else {
      lo = m1;
    }
  }
  return std::min({f(0.5 * (lo + hi)), f(0.0), f(1.0)}) - r;
}

}  // namespace softik::core::collision_reference
