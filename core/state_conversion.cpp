// Conversions between the kinematic configuration (dL [mm], theta, phi) and the dynamics state
// (MATH.md section 8), SI units. The arc length l is arc_length_mm (L + dL with drift
// compensation, (L + dL) c(theta, n) without); eps = (l - L)/L, kappa = theta / l.
#include <cmath>

#include "core/kinematics.hpp"
#include "core/status.hpp"

namespace softik::core {

Eigen::VectorXd to_dynamics_state(const RobotModel& model, const Configuration& q) {
  const int segs = model.segment_count();
  SOFTIK_CHECK_SIZE(q.size(), kVarsPerSegment * segs);
  const int vps = model.planar() ? 2 : 3;
  Eigen::VectorXd s(vps * segs);
  for (int i = 0; i < segs; ++i) {
    const double L = model.segments[i].length_mm;
    const double l_mm = arc_length_mm(model, q, i);
    const double l = l_mm * 1e-3;
    const double theta = q[3 * i + 1];
    const double phi = q[3 * i + 2];
    s[vps * i] = (l_mm - L) / L;
    if (model.planar()) {
      s[vps * i + 1] = theta / l;
    } else {
      s[vps * i + 1] = std::cos(phi) * theta / l;
      s[vps * i + 2] = std::sin(phi) * theta / l;
    }
  }
  return s;
}

Configuration from_dynamics_state(const RobotModel& model, const Eigen::VectorXd& state) {
  const int segs = model.segment_count();
  const int vps = model.planar() ? 2 : 3;
  SOFTIK_CHECK_SIZE(state.size(), vps * segs);
  Configuration q(kVarsPerSegment * segs);
  for (int i = 0; i < segs; ++i) {
    const double L = model.segments[i].length_mm;
    const double l_mm = L * (1.0 + state[vps * i]);
    const double l = l_mm * 1e-3;
    double theta, phi;
    if (model.planar()) {
      theta = state[vps * i + 1] * l;
      phi = 0.0;
    } else {
      const double kx = state[vps * i + 1], ky = state[vps * i + 2];
      theta = std::hypot(kx, ky) * l;
      phi = (kx == 0.0 && ky == 0.0) ? 0.0 : std::atan2(ky, kx);
    }
    // Arc length -> dL: compensated models store the arc's extension, raw ones the chord sum.
    const double chord_sum = model.compensate_drift ? l_mm : l_mm / drift_factor(theta, model.links);
    q[3 * i] = chord_sum - L;
    q[3 * i + 1] = theta;
    q[3 * i + 2] = phi;
  }
  return q;
}

}  // namespace softik::core
