#pragma once
// The robot model: segments, links, conventions. Units: mm and rad (kinematics).
// Conventions: ../shared/design/MATH.md (mirrored in docs/MATH.md).
#include <Eigen/Core>
#include <numbers>
#include <vector>

namespace softik::core {

// How segment frames are chained (MATH.md section 5).
enum class Convention {
  Pcc,    // torsion-free PCC: T_i = T_{i-1} * [Rz(phi) Ry(theta) Rz(-phi) | p]  (default)
  Paper,  // authors' MATLAB code: prod_{k<j} Rz(phi_k) Ry(theta_k), no trailing Rz(-phi_k)
};

// One extensible segment. Bounds are on the configuration variables (MATH.md section 1).
struct SegmentSpec {
  double length_mm = 64.4;          // rest length L
  double extension_min_mm = -6.44;  // dL lower bound
  double extension_max_mm = 6.44;   // dL upper bound
  double bending_min_rad = 0.0;     // theta lower bound (2D: may be negative)
  double bending_max_rad = 140.0 * std::numbers::pi / 180.0;  // theta upper bound
};

struct RobotModel {
  int dimension = 3;  // 3 (spatial) or 2 (planar, X-Y plane, base tangent +X, MATH.md section 6)
  int links = 6;      // rigid links per segment, 1..1000
  Convention convention = Convention::Pcc;
  // With compensation (default) dL is the extension of the real arc: arc length l = L + dL, and the
  // links are chords of that arc (chord sum l / c(theta, n)). Without it, L + dL is the chord sum
  // (the paper's raw rigid-link model) and the arc length is (L + dL) * c(theta, n).
  bool compensate_drift = true;
  // Body radius (mm): for collisions every rigid link is a capsule of this radius (0: a line).
  double radius_mm = 0.0;
  std::vector<SegmentSpec> segments;

  int segment_count() const { return static_cast<int>(segments.size()); }
  bool planar() const { return dimension == 2; }
};

// A configuration: per segment (dL [mm], theta [rad], phi [rad]) stacked as
// q = [dL_1, theta_1, phi_1, dL_2, theta_2, phi_2, ...], size 3 * segment_count.
// Planar robots keep the layout with phi = 0.
using Configuration = Eigen::VectorXd;

inline constexpr int kVarsPerSegment = 3;

}  // namespace softik::core
