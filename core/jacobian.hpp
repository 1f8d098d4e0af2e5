#pragma once
// The analytic Jacobian of the tip (MATH.md sections 2-6); the segment-level building blocks
// are in core/arc.hpp. Positions in mm, angles in rad, base frame of the robot.
//
// Configuration layout (core/model.hpp): q = [dL_1, theta_1, phi_1, dL_2, ...], size 3N.
// Jacobian columns follow the same layout; planar robots have zero phi columns.
#include <Eigen/Core>
#include <vector>

#include "core/arc.hpp"
#include "core/model.hpp"

namespace softik::core {

// Tip position, its Jacobian, and the tip tangent direction with its Jacobian, in one pass.
// position(): 3 x 3N (mm per mm / mm per rad); direction(): unit tip tangent (3D: third column
// of tip_rotation; planar: (cos a, sin a, 0) with a = sum theta); direction_jacobian(): 3 x 3N.
// Buffers are reused: evaluate() allocates only when the segment count changes.
class TipJacobian {
 public:
  void evaluate(const RobotModel& model, const Configuration& q, bool want_direction = true);

  const Eigen::Vector3d& tip() const { return tip_; }
  const Eigen::Matrix3Xd& position() const { return jp_; }
  const Eigen::Vector3d& direction() const { return dir_; }
  const Eigen::Matrix3Xd& direction_jacobian() const { return jd_; }

 private:
  std::vector<SegmentLocal> seg_;
  std::vector<Eigen::Matrix3d> base_rot_;  // R_{i-1}: rotation of segment i's base frame
  std::vector<Eigen::Vector3d> rest_;  // r_i: segment i's base -> tip, in segment i's base frame
  std::vector<Eigen::Vector3d> axis_;  // z_i: tip tangent in segment i's tip frame
  Eigen::Vector3d tip_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d dir_ = Eigen::Vector3d::UnitZ();
  Eigen::Matrix3Xd jp_, jd_;
};

// Every link node of the rigid-link chain (link_nodes' order and values: base first, then `links`
// nodes per segment) and the Jacobian of each node w.r.t. q (3 x 3N, mm per mm / mm per rad;
// planar robots: X-Y frame, zero phi columns). The base node's Jacobian is zero. Buffers are
// reused: evaluate() allocates only when the robot's size changes.
class NodeJacobian {
 public:
  // with_jacobian = false: the nodes only (jacobian() then keeps stale values).
  void evaluate(const RobotModel& model, const Configuration& q, bool with_jacobian = true);

  int size() const { return static_cast<int>(nodes_.size()); }
  const std::vector<Eigen::Vector3d>& nodes() const { return nodes_; }
  const Eigen::Matrix3Xd& jacobian(int node) const { return jac_[static_cast<std::size_t>(node)]; }

 private:
  std::vector<SegmentLocal> seg_;
  std::vector<Eigen::Matrix3d> base_rot_;  // segment i's base rotation (internal frame)
  std::vector<Eigen::Vector3d> base_pos_;  // segment i's base position; [N] = the tip
  std::vector<Eigen::Vector3d> nodes_;     // output frame
  std::vector<Eigen::Vector3d> nodes_internal_;
  std::vector<Eigen::Matrix3Xd> jac_;
};

}  // namespace softik::core
