#pragma once
// Segment-level kinematics with derivatives, and the analytic Jacobian of the tip
// (MATH.md sections 2-6). Positions in mm, angles in rad, base frame of the robot.
//
// Configuration layout (core/model.hpp): q = [dL_1, theta_1, phi_1, dL_2, ...], size 3N.
// Jacobian columns follow the same layout; planar robots have zero phi columns.
#include <Eigen/Core>
#include <vector>

#include "core/model.hpp"

namespace softik::core {

// Shape functions of a PCC arc with bending angle theta (rad): the arc tip in its base frame is
// l * [cos(phi) g(theta), sin(phi) g(theta), h(theta)] with g = (1 - cos theta)/theta (odd) and
// h = sin(theta)/theta (even); series near theta = 0. Derivatives g', h' in 1/rad.
struct ArcShape {
  double g = 0.0, h = 1.0, dg = 0.5, dh = 0.0;
};
ArcShape arc_shape(double theta_rad);

// Derivative of the drift factor c(theta, n) = (theta/n) / (2 sin(theta/(2n))) w.r.t. theta (1/rad).
double drift_factor_derivative(double theta_rad, int links);

// One segment in its base frame: local rotation R (tip frame of the segment), local tip p (mm),
// and their derivatives w.r.t. the segment's (dL, theta, phi). The rotation depends on the
// convention (Pcc: Rz(phi) Ry(theta) Rz(-phi); Paper: Rz(phi) Ry(theta)); p does not.
struct SegmentLocal {
  Eigen::Matrix3d R;
  Eigen::Vector3d p;
  Eigen::Matrix3d dR_dtheta, dR_dphi;
  Eigen::Vector3d dp_ddL, dp_dtheta, dp_dphi;
  double arc_length_mm = 0.0;  // l
};
void segment_local(const RobotModel& model, int segment, double dL_mm, double theta_rad,
                   double phi_rad, bool with_derivatives, SegmentLocal* out);

// Maps the internal spatial frame (base tangent +z, bending toward +x at phi = 0) to the planar
// frame of MATH.md section 6 (base tangent +X, positive theta bends toward +Y): (x, y, z) -> (z, x, y).
Eigen::Matrix3d planar_frame();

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
  std::vector<Eigen::Vector3d> rest_;      // r_i: segment i's base -> tip, in segment i's base frame
  std::vector<Eigen::Vector3d> axis_;      // z_i: tip tangent in segment i's tip frame
  Eigen::Vector3d tip_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d dir_ = Eigen::Vector3d::UnitZ();
  Eigen::Matrix3Xd jp_, jd_;
};

// Unit tangent of the backbone at the tip (3D: tip_rotation * e_z; planar: (cos a, sin a, 0)).
Eigen::Vector3d tip_direction(const RobotModel& model, const Configuration& q);

// Planar tip angle from +X (rad): sum of theta (paper Eq. tip_angle). Meaningful for dimension 2.
double tip_angle_rad(const RobotModel& model, const Configuration& q);

}  // namespace softik::core
