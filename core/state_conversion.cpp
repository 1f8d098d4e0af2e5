// Conversions between the kinematic configuration (dL [mm], theta, phi) and the dynamics state
// (MATH.md section 8, the authors' code's coordinates), SI units. The arc length l is
// arc_length_mm (L + dL with drift compensation, (L + dL) c(theta, n) without); eps = (l - L)/L,
// kappa = theta / L: curvature per REST length (theta = L |kappa| whatever the stretch).
#include <cmath>

#include "core/jacobian.hpp"
#include "core/kinematics.hpp"
#include "core/status.hpp"

namespace softik::core {
namespace {

struct SegmentConfiguration {
  double dL_mm, theta, phi;
};

// Segment i's (dL, theta, phi) from the dynamics state (vps = 2 planar, 3 spatial).
SegmentConfiguration segment_configuration(const RobotModel& model,
                                           const Eigen::Ref<const Eigen::VectorXd>& state, int i,
                                           int vps) {
  const double L = model.segments[i].length_mm;
  const double l_mm = L * (1.0 + state[vps * i]);
  const double L_m = L * 1e-3;
  double theta, phi;
  if (model.planar()) {
    theta = state[vps * i + 1] * L_m;
    phi = 0.0;
  } else {
    const double kx = state[vps * i + 1], ky = state[vps * i + 2];
    theta = std::hypot(kx, ky) * L_m;
    phi = (kx == 0.0 && ky == 0.0) ? 0.0 : std::atan2(ky, kx);
  }
  // Arc length -> dL: compensated models store the arc's extension, raw ones the chord sum.
  const double chord_sum = model.compensate_drift ? l_mm : l_mm / drift_factor(theta, model.links);
  return {chord_sum - L, theta, phi};
}

}  // namespace

Eigen::VectorXd to_dynamics_state(const RobotModel& model, const Configuration& q) {
  const int segs = model.segment_count();
  SOFTIK_CHECK_SIZE(q.size(), kVarsPerSegment * segs);
  const int vps = model.planar() ? 2 : 3;
  Eigen::VectorXd s(vps * segs);
  for (int i = 0; i < segs; ++i) {
    const double L = model.segments[i].length_mm;
    const double l_mm = arc_length_mm(model, q, i);
    const double L_m = L * 1e-3;
    const double theta = q[3 * i + 1];
    const double phi = q[3 * i + 2];
    s[vps * i] = (l_mm - L) / L;
    if (model.planar()) {
      s[vps * i + 1] = theta / L_m;
    } else {
      s[vps * i + 1] = std::cos(phi) * theta / L_m;
      s[vps * i + 2] = std::sin(phi) * theta / L_m;
    }
  }
  return s;
}

Configuration from_dynamics_state(const RobotModel& model,
                                  const Eigen::Ref<const Eigen::VectorXd>& state) {
  const int segs = model.segment_count();
  const int vps = model.planar() ? 2 : 3;
  SOFTIK_CHECK_SIZE(state.size(), vps * segs);
  Configuration q(kVarsPerSegment * segs);
  for (int i = 0; i < segs; ++i) {
    const SegmentConfiguration c = segment_configuration(model, state, i, vps);
    q[3 * i] = c.dL_mm;
    q[3 * i + 1] = c.theta;
    q[3 * i + 2] = c.phi;
  }
  return q;
}

// The same chain as tip_position (kinematics.cpp, walk_chain and segment_local): pos += rot p_i,
// rot = rot R_i; the last segment contributes only p (segment_local's formula for it, with fewer
// trig calls), so its rotation is skipped.
Eigen::Vector3d tip_position_of_dynamics_state(const RobotModel& model,
                                               const Eigen::Ref<const Eigen::VectorXd>& state) {
  const int segs = model.segment_count();
  const int vps = model.planar() ? 2 : 3;
  SOFTIK_CHECK_SIZE(state.size(), vps * segs);
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rot = Eigen::Matrix3d::Identity();
  SegmentLocal s;
  for (int i = 0; i + 1 < segs; ++i) {
    const SegmentConfiguration c = segment_configuration(model, state, i, vps);
    segment_local(model, i, c.dL_mm, c.theta, c.phi, false, &s);
    pos += rot * s.p;
    rot = rot * s.R;
  }
  // The last segment contributes only its tip, l (g cos phi, g sin phi, h) with g = (1 - cos t)/t,
  // h = sin t / t (segment_local's p): l is the arc length (with or without drift compensation
  // the chain's chord sum times the drift factor is the arc), cos and sin of phi come straight
  // from the curvature (kx, ky) / |kappa| and g, h from one sin and cos of t/2, without atan2,
  // hypot and arc_shape's derivatives: the same values to rounding.
  const int i = segs - 1;
  const double L = model.segments[static_cast<std::size_t>(i)].length_mm;
  const double l = L * (1.0 + state[vps * i]);
  double cp = 1.0, sp = 0.0, t;
  if (model.planar()) {
    t = state[vps * i + 1] * L * 1e-3;
  } else {
    const double kx = state[vps * i + 1], ky = state[vps * i + 2];
    const double r = std::sqrt(kx * kx + ky * ky);
    if (r > 0.0) {
      const double inv = 1.0 / r;
      cp = kx * inv;
      sp = ky * inv;
    }
    t = r * L * 1e-3;
  }
  double g, hh;
  if (std::abs(t) < 1e-2) {
    const ArcShape a = arc_shape(t);  // its Taylor series
    g = a.g;
    hh = a.h;
  } else {
    const double sh = std::sin(0.5 * t), ch = std::cos(0.5 * t);
    const double inv_t = 1.0 / t;
    g = 2.0 * sh * sh * inv_t;
    hh = 2.0 * sh * ch * inv_t;
  }
  s.p << l * cp * g, l * sp * g, l * hh;
  pos += rot * s.p;
  return model.planar() ? Eigen::Vector3d(pos.z(), pos.x(), pos.y()) : pos;
}

}  // namespace softik::core
