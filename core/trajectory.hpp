#pragma once
// Desired tip paths (mm, s). Trajectory generators for every scene `trajectory.kind`.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/status.hpp"

namespace softik::core {

// A sampled desired path: t_s[i] (s) and p_mm[i] (mm, planar robots z = 0), same size.
struct Trajectory {
  std::vector<double> t_s;
  std::vector<Eigen::Vector3d> p_mm;
  std::size_t size() const { return p_mm.size(); }
};

enum class TrajectoryKind { Flower, Circle, Helix, Line, Expression, Waypoints };

// What a scene's [trajectory] table says (fields per kind; see scenes/README.md).
// The loader (app/scene_trajectory.cpp) fills it; waypoint files are read by the loader, so core
// never does I/O.
struct TrajectorySpec {
  TrajectoryKind kind = TrajectoryKind::Flower;
  int points = 1150;
  double duration_s = 10.0;
  // Kind-specific parameters are added here by the trajectory owner.
};

// Samples the path. Errors (e.g. an expression that does not parse) are InvalidInput.
Result<Trajectory> sample_trajectory(const TrajectorySpec& spec);

}  // namespace softik::core
