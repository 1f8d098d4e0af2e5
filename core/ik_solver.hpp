#pragma once
// Inverse kinematics along a trajectory (MATH.md section 7).
#include <Eigen/Core>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "core/model.hpp"
#include "core/status.hpp"
#include "core/trajectory.hpp"

namespace softik::core {

enum class IkSolverKind { Sqp, Dls, Analytic };
enum class SecondaryTask { None, TipAngle, TipDirection };

struct IkOptions {
  IkSolverKind solver = IkSolverKind::Sqp;
  double tolerance_mm = 1e-9;  // a point converges when |p_d - FK(q)| <= tolerance_mm
  int max_iterations = 200;
  SecondaryTask secondary = SecondaryTask::None;
  double secondary_angle_rad = 30.0 * 3.14159265358979323846 / 180.0;  // tip_angle (2D)
  Eigen::Vector3d secondary_direction = Eigen::Vector3d::UnitZ();      // tip_direction (3D), unit
  // Warm start from the previous solution extrapolated to first order (2 x_{k-1} - x_{k-2}) when
  // the two previous points converged; false: the previous solution itself (the paper's choice).
  bool extrapolate_warm_start = true;
  // The secondary task counts as met when its error is at most this (rad).
  double secondary_tolerance_rad = 1e-9;
  // Called with (points done, total) at most ~100 times per track, last with done == total.
  std::function<void(std::size_t done, std::size_t total)> on_progress;
};

// One solved trajectory point.
struct IkPoint {
  double t_s = 0.0;
  Eigen::Vector3d target_mm = Eigen::Vector3d::Zero();
  Eigen::Vector3d tip_mm = Eigen::Vector3d::Zero();
  double error_mm = 0.0;
  bool converged = false;
  int iterations = 0;
  double solve_us = 0.0;
  Configuration q;                // (dL, theta, phi) per segment
  bool secondary_met = true;      // false when the redundancy could not satisfy the secondary task
  double secondary_error = 0.0;   // rad (tip angle / direction error)
};

struct IkTrack {
  IkSolverKind solver = IkSolverKind::Sqp;
  std::vector<IkPoint> points;
};

// Solves every trajectory point, warm-started from the previous solution (the first from
// `initial`, or the straight rest posture when it is empty). Never throws for unreachable
// targets: they come back as the closest reachable posture with converged = false.
IkTrack solve_track(const RobotModel& model, const IkOptions& options, const Trajectory& path,
                    const Configuration& initial = Configuration());

const char* to_string(IkSolverKind kind);

// Checks that the options fit the robot: analytic needs exactly one segment; tip_angle needs a
// planar robot, tip_direction a spatial one; tolerances > 0. InvalidInput naming the ik key.
Status validate_ik(const RobotModel& model, const IkOptions& options);

// Closed-form IK of one segment (MATH.md section 4) for a tip target in mm (planar: X-Y). phi is
// chosen within pi of phi_near (unwrapped, continuous along a path); on the base axis phi =
// phi_near. Returns false (q still filled, possibly out of bounds) when dL or theta violate the
// segment's bounds or the target is not on any arc (e.g. behind the base).
bool closed_form_ik(const RobotModel& model, const Eigen::Vector3d& target_mm, double phi_near,
                    Configuration* q);

}  // namespace softik::core
