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

// Flower styles: a rose curve r = a cos(k u) on a plane (petals = 2k or k), or the authors'
// three-segment flower (MATH.md section 10: four petals about a centre, a = radius, b = depth).
enum class FlowerStyle { Rose, Authors };

// What a scene's [trajectory] table says (fields per kind; see scenes/README.md).
// The loader (app/scene_trajectory.cpp) fills it; waypoint files are read by the loader, so core
// never does I/O.
struct TrajectoryConfig {
  TrajectoryKind kind = TrajectoryKind::Flower;
  int points = 1150;
  double duration_s = 10.0;
  // Point i (0-based) has t_s = duration_s * i / (points - 1) (points = 1: t_s = 0), and the
  // path parameter advances uniformly with i unless stated otherwise.

  // flower: style rose: r = radius_mm cos(k u), u in [0, 2 pi] (petals even: k = petals / 2;
  // odd: k = petals, u in [0, pi]), in the plane through centre_mm spanned by two unit vectors
  // orthogonal to normal (normal = z: the x-y plane, u measured from +x), rotated by start_deg.
  // style authors: 4 petals of points/4 samples each (MATH.md section 10), c = centre_mm,
  // a = radius_mm, b = depth_mm; defaults of the authors' code: c = (100, 100, 100), a = 30, b
  // = 15.
  FlowerStyle flower_style = FlowerStyle::Rose;
  int petals = 4;
  double depth_mm = 15.0;

  // Shared by flower / circle / helix: centre (mm), radius (mm), plane normal (unit, default z),
  // start angle (deg) of the parameter, number of turns (circle / helix).
  Eigen::Vector3d centre_mm = Eigen::Vector3d(0.0, 0.0, 60.0);
  double radius_mm = 25.0;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double start_deg = 0.0;
  double turns = 1.0;

  // helix: centre_mm is the centre of the first turn's circle; the point rises along normal by
  // pitch_mm per turn: p(u) = centre + radius (cos u e1 + sin u e2) + pitch u / (2 pi) normal.
  double pitch_mm = 5.0;

  // line: uniform samples from start_mm to end_mm.
  Eigen::Vector3d start_mm = Eigen::Vector3d(0.0, 0.0, 60.0);
  Eigen::Vector3d end_mm = Eigen::Vector3d(20.0, 0.0, 60.0);

  // expression: muparser expressions in the parameter t (and the constant pi), t uniform in
  // t_range; an empty expression is 0. Units: mm.
  std::string x_expr = "0", y_expr = "0", z_expr = "0";
  double t_min = 0.0, t_max = 6.283185307179586;

  // waypoints: the path itself (mm), filled by the loader from waypoints_file; points <= 0 (or
  // equal to the number of waypoints) keeps them as they are, otherwise the polyline is resampled
  // uniformly by arc length to `points` samples (first and last kept).
  std::vector<Eigen::Vector3d> waypoints_mm;
  std::string waypoints_file;  // as written in the scene (for the resolved scene), not read by core
};

// Samples the path. Errors (e.g. an expression that does not parse, or that evaluates to NaN or
// infinity) are InvalidInput naming the key (e.g. "trajectory.x: ...").
Result<Trajectory> sample_trajectory(const TrajectoryConfig& spec);

// Checks that a muparser expression in t parses and evaluates (at t = 0) to a finite number.
// The message names no key (the loader prefixes its place).
Status check_expression(const std::string& expression);

// Checks that the expression is finite at every sample sample_trajectory() takes, t = t_min +
// (t_max - t_min) i / (points - 1), i = 0..points-1 (e.g. "sqrt(3-t)" is NaN past t = 3), so
// that the loader can name the key's place; the message gives the first bad t.
Status check_expression_samples(const std::string& expression, double t_min, double t_max,
                                int points);

}  // namespace softik::core
