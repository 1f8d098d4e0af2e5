#pragma once
// Building blocks of one constant-curvature segment (MATH.md sections 2-5): the arc's shape
// functions, the drift-compensation factor, and the segment's local transform with its
// derivatives. Shared by forward kinematics (core/kinematics.cpp), the tip Jacobian
// (core/jacobian.cpp) and the body geometry (core/body_geometry.cpp). Units: mm and rad.
#include <Eigen/Core>

#include "core/model.hpp"

namespace softik::core {

// Drift-compensation factor c(theta, n) = (theta/n) / (2 sin(theta/(2n))) (sine form, c(0) = 1).
double drift_factor(double theta_rad, int links);

// Derivative of the drift factor c(theta, n) w.r.t. theta (1/rad).
double drift_factor_derivative(double theta_rad, int links);

// Shape functions of a PCC arc with bending angle theta (rad): the arc tip in its base frame is
// l * [cos(phi) g(theta), sin(phi) g(theta), h(theta)] with g = (1 - cos theta)/theta (odd) and
// h = sin(theta)/theta (even); series near theta = 0. Derivatives g', h' in 1/rad.
struct ArcShape {
  double g = 0.0, h = 1.0, dg = 0.5, dh = 0.0;
};
ArcShape arc_shape(double theta_rad);

// One segment in its base frame: local rotation R (tip frame of the segment), local tip p (mm),
// and their derivatives w.r.t. the segment's (dL, theta, phi). The rotation depends on the
// convention (Pcc: Rz(phi) Ry(theta) Rz(-phi); Paper: Rz(phi) Ry(theta)); p does not.
struct SegmentLocal {
  Eigen::Matrix3d R;
  Eigen::Vector3d p;
  Eigen::Matrix3d dR_dtheta, dR_dphi;
  Eigen::Vector3d dp_ddL, dp_dtheta, dp_dphi;
  double arc_length_mm = 0.0;            // l
  double dl_ddL = 1.0, dl_dtheta = 0.0;  // derivatives of l (filled with the derivatives)
};
void segment_local(const RobotModel& model, int segment, double dL_mm, double theta_rad,
                   double phi_rad, bool with_derivatives, SegmentLocal* out);

// Maps the internal spatial frame (base tangent +z, bending toward +x at phi = 0) to the planar
// frame of MATH.md section 6 (base tangent +X, positive theta bends toward +Y): (x, y, z) -> (z, x,
// y).
Eigen::Matrix3d planar_frame();

}  // namespace softik::core
