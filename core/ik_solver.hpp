#pragma once
// Inverse kinematics along a trajectory (MATH.md section 7): the paper's warm-started local
// solve, a deterministic global fallback (core/ik_global.hpp), obstacles as hard constraints
// (core/clearance.hpp) and a pressure-optimal redundancy (core/static_pressure.hpp).
#include <Eigen/Core>
#include <cstddef>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "core/collision.hpp"
#include "core/model.hpp"
#include "core/static_pressure.hpp"
#include "core/status.hpp"
#include "core/trajectory.hpp"

namespace softik::core {

enum class IkSolverKind { Sqp, Dls, Analytic };
// MinPressure: among the postures reaching the target, the one with the smallest static
// pressures |u|, u = H^+ (K + G) (needs IkConfig::static_pressure with bellows).
enum class SecondaryTask { None, TipAngle, TipDirection, MinPressure };

// When the global fallback runs: Auto, when the local solve does not reach the target (or
// collides), or started on a straight segment and left it straight; Always, at every point;
// Off, never (the paper's local method alone).
enum class GlobalSearch { Auto, Always, Off };

// Why a point ended as it did. OutsideWorkspace: the returned posture is a stationary point of
// the distance within the bounds (with the search: the closest found over all its starts; with
// global = off a local minimum, which the local method cannot tell from the workspace's edge).
// Blocked: the clearance constraint is active at the closest collision-free posture.
// IterationLimit: the solver stopped elsewhere (iteration limit, stall).
enum class IkReason { Converged, OutsideWorkspace, Blocked, IterationLimit };

struct IkConfig {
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

  // Global fallback (core/ik_global.hpp): when it runs, the budget of extra starts per point,
  // and the number of starts reaching the target (or, for an unreachable target, after a quarter
  // of the budget, agreeing on the closest distance) after which it stops early. Among the postures
  // that reach the target it returns the one closest to the previous point's posture.
  GlobalSearch global = GlobalSearch::Auto;
  int restarts = 32;
  int restart_solutions = 3;

  // Obstacles (the scene's [[obstacles]], not an [ik] key) and the minimum gap (mm) between them
  // and the body (every link a capsule of RobotModel::radius_mm). Hard constraints: a returned
  // posture never has a gap below clearance_mm. Need the sqp solver.
  std::vector<Obstacle> obstacles;
  double clearance_mm = 0.0;

  // The static model for IkPoint::static_pressure_pa and the min_pressure task (the scene's
  // [dynamics] and [actuator] tables); empty: no static pressures.
  std::optional<StaticPressureSpec> static_pressure;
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
  Configuration q;               // (dL, theta, phi) per segment
  bool secondary_met = true;     // false when the redundancy could not satisfy the secondary task
  double secondary_error = 0.0;  // rad (tip angle / direction error); min_pressure: 0
  IkReason reason = IkReason::IterationLimit;  // Converged iff converged
  int restarts = 0;  // extra starts the global fallback took (0: the local solve alone)
  // Smallest signed gap (mm) over all links and obstacles; NaN without obstacles.
  double clearance_mm = std::numeric_limits<double>::quiet_NaN();
  // Static pressures u = H^+ (K + G) at q (Pa, bellows x segments); empty without a static model.
  Eigen::VectorXd static_pressure_pa;
};

struct IkTrack {
  IkSolverKind solver = IkSolverKind::Sqp;
  std::vector<IkPoint> points;
};

// Solves every trajectory point, warm-started from the previous solution (the first from
// `initial`, or the straight rest posture when it is empty). Never throws for unreachable
// targets: they come back as the closest reachable posture with converged = false.
IkTrack solve_track(const RobotModel& model, const IkConfig& options, const Trajectory& path,
                    const Configuration& initial = Configuration());

const char* to_string(IkSolverKind kind);
const char* to_string(GlobalSearch mode);  // "auto" | "always" | "off"
const char* to_string(
    IkReason reason);  // "converged" | "outside_workspace" | "blocked" | "iteration_limit"

// Checks that the options fit the robot: analytic needs exactly one segment; tip_angle needs a
// planar robot, tip_direction a spatial one, min_pressure a static model with bellows;
// tolerances > 0; restarts >= 0, restart_solutions >= 1; obstacles need sqp, clearance_mm and
// the body radius >= 0, valid obstacles outside the base (validate_obstacles). InvalidInput
// naming the key (ik.*, robot.radius_mm, obstacles[i]).
Status validate_ik(const RobotModel& model, const IkConfig& options);

// Closed-form IK of one segment (MATH.md section 4) for a tip target in mm (planar: X-Y). phi is
// chosen within pi of phi_near (unwrapped, continuous along a path); on the base axis phi =
// phi_near. Returns false (q still filled, possibly out of bounds) when dL or theta violate the
// segment's bounds or the target is not on any arc (e.g. behind the base).
bool closed_form_ik(const RobotModel& model, const Eigen::Vector3d& target_mm, double phi_near,
                    Configuration* q);

}  // namespace softik::core
