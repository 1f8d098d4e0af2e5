#pragma once
// Forward kinematics of the rigid-link / PCC model (MATH.md sections 2-6).
// Positions in mm in the robot's base frame; planar robots return z = 0.
// Owner of the implementation: kinematics.cpp. Interface fixed early so render/ and dynamics can
// use it.
#include <Eigen/Core>
#include <vector>

#include "core/arc.hpp"  // drift_factor
#include "core/model.hpp"

namespace softik::core {

// Arc length l of segment k (mm) and the chord sum of its links (mm) at configuration q.
double arc_length_mm(const RobotModel& model, const Configuration& q, int segment);
double chord_length_mm(const RobotModel& model, const Configuration& q, int segment);

// Tip position of the whole robot (mm).
Eigen::Vector3d tip_position(const RobotModel& model, const Configuration& q);

// Tip orientation (rotation of the tip frame in the base frame).
Eigen::Matrix3d tip_rotation(const RobotModel& model, const Configuration& q);

// Unit tangent of the backbone at the tip (3D: tip_rotation * e_z; planar: (cos a, sin a, 0)).
Eigen::Vector3d tip_direction(const RobotModel& model, const Configuration& q);

// Planar tip angle from +X (rad): sum of theta (paper Eq. tip_angle). Meaningful for dimension 2.
double tip_angle_rad(const RobotModel& model, const Configuration& q);

// Every link node of the rigid-link chain, base first: nodes[0] is the base (origin), then
// links nodes per segment; segment k's links run from nodes[k*links] to nodes[(k+1)*links].
// Size 1 + segment_count * links.
std::vector<Eigen::Vector3d> link_nodes(const RobotModel& model, const Configuration& q);

// Points on the smooth PCC backbone (the analytic arcs), samples_per_segment + 1 per segment with
// shared end points (size 1 + segment_count * samples_per_segment).
std::vector<Eigen::Vector3d> backbone_points(const RobotModel& model, const Configuration& q,
                                             int samples_per_segment);

// Conversions to and from the dynamics state (MATH.md section 8), SI units
// (core/state_conversion.cpp): 3D: per segment [eps, kx, ky] with eps = (l - L)/L, kx = cos(phi)
// theta / L, ky = sin(phi) theta / L (L the rest length in metres: curvature per rest length, the
// authors' code's coordinates); planar: per segment [eps, k], k = theta / L. l is the arc length.
Eigen::VectorXd to_dynamics_state(const RobotModel& model, const Configuration& q);
Configuration from_dynamics_state(const RobotModel& model,
                                  const Eigen::Ref<const Eigen::VectorXd>& state);

// tip_position(model, from_dynamics_state(model, state)), to the bit, without the intermediate
// configuration (no allocation) and without the last segment's rotation (the tip needs only its
// position); the simulation logs it at every control step.
Eigen::Vector3d tip_position_of_dynamics_state(const RobotModel& model,
                                               const Eigen::Ref<const Eigen::VectorXd>& state);

}  // namespace softik::core
