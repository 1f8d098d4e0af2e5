// Segment kinematics with derivatives, and the tip Jacobian by one forward and one backward pass.
#include "core/jacobian.hpp"

#include <cmath>

#include "core/arc.hpp"
#include "core/status.hpp"

namespace softik::core {

void TipJacobian::evaluate(const RobotModel& model, const Configuration& q, bool want_direction) {
  const int n = model.segment_count();
  SOFTIK_CHECK_SIZE(q.size(), kVarsPerSegment * n);
  const bool planar = model.planar();
  if (static_cast<int>(seg_.size()) != n) {
    seg_.resize(static_cast<std::size_t>(n));
    base_rot_.resize(static_cast<std::size_t>(n));
    rest_.resize(static_cast<std::size_t>(n));
    axis_.resize(static_cast<std::size_t>(n));
    jp_.resize(3, kVarsPerSegment * n);
    jd_.resize(3, kVarsPerSegment * n);
  }
  // Forward pass: local kinematics and base rotations R_{i-1}
  Eigen::Matrix3d rot = Eigen::Matrix3d::Identity();
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double phi = planar ? 0.0 : q[3 * i + 2];
    segment_local(model, i, q[3 * i], q[3 * i + 1], phi, true, &seg_[k]);
    base_rot_[k] = rot;
    rot = rot * seg_[k].R;
  }
  // Backward pass: r_{i} = p_i + R_i r_{i+1} (segment i's base to the tip, in its base frame),
  // z_i = tip tangent in segment i's base frame
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
  Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  for (int i = n - 1; i >= 0; --i) {
    const auto k = static_cast<std::size_t>(i);
    const SegmentLocal& s = seg_[k];
    // Columns: d tip = R_{i-1} (dp + dR r_{i+1}); d dir = R_{i-1} dR z_{i+1}
    const Eigen::Matrix3d& base = base_rot_[k];
    jp_.col(3 * i) = base * s.dp_ddL;
    jp_.col(3 * i + 1) = base * (s.dp_dtheta + s.dR_dtheta * r);
    jp_.col(3 * i + 2) = base * (s.dp_dphi + s.dR_dphi * r);
    if (want_direction) {
      jd_.col(3 * i).setZero();
      jd_.col(3 * i + 1) = base * (s.dR_dtheta * z);
      jd_.col(3 * i + 2) = base * (s.dR_dphi * z);
    }
    r = s.p + s.R * r;
    z = s.R * z;
  }
  tip_ = r;
  dir_ = z;
  if (planar) {
    // (x, y, z) -> (z, x, y), see planar_frame(); phi is not a variable of planar robots
    const auto to_planar = [](auto&& v) {
      const Eigen::Vector3d c = v;
      v << c.z(), c.x(), c.y();
    };
    to_planar(tip_);
    to_planar(dir_);
    for (int j = 0; j < 3 * n; ++j) {
      to_planar(jp_.col(j));
      if (want_direction) to_planar(jd_.col(j));
    }
    for (int i = 0; i < n; ++i) {
      jp_.col(3 * i + 2).setZero();
      jd_.col(3 * i + 2).setZero();
    }
  }
}

void NodeJacobian::evaluate(const RobotModel& model, const Configuration& q, bool with_jacobian) {
  const int segs = model.segment_count(), n = model.links;
  SOFTIK_CHECK_SIZE(q.size(), kVarsPerSegment * segs);
  const bool planar = model.planar();
  const auto count = static_cast<std::size_t>(1 + segs * n);
  if (nodes_.size() != count || seg_.size() != static_cast<std::size_t>(segs)) {
    seg_.resize(static_cast<std::size_t>(segs));
    base_rot_.resize(static_cast<std::size_t>(segs + 1));
    base_pos_.resize(static_cast<std::size_t>(segs + 1));
    nodes_.resize(count);
    nodes_internal_.resize(count);
    jac_.assign(count, Eigen::Matrix3Xd::Zero(3, kVarsPerSegment * segs));
  }
  // Forward pass: segment frames (the chain of kinematics.cpp's walk_chain)
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rot = Eigen::Matrix3d::Identity();
  nodes_internal_[0].setZero();
  for (int i = 0; i < segs; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double phi = planar ? 0.0 : q[3 * i + 2];
    segment_local(model, i, q[3 * i], q[3 * i + 1], phi, with_jacobian, &seg_[k]);
    base_rot_[k] = rot;
    base_pos_[k] = pos;
    pos += rot * seg_[k].p;
    rot = rot * seg_[k].R;
  }
  base_rot_[static_cast<std::size_t>(segs)] = rot;
  base_pos_[static_cast<std::size_t>(segs)] = pos;
  // Nodes: own-segment columns from the arc at fraction f, earlier segments through their frames
  for (int i = 0; i < segs; ++i) {
    const auto si = static_cast<std::size_t>(i);
    const SegmentLocal& s = seg_[si];
    const double theta = q[3 * i + 1], phi = planar ? 0.0 : q[3 * i + 2];
    const double cp = std::cos(phi), sp = std::sin(phi), l = s.arc_length_mm;
    const Eigen::Matrix3d& base = base_rot_[si];
    for (int k = 1; k <= n; ++k) {
      const auto node = static_cast<std::size_t>(i * n + k);
      const double f = static_cast<double>(k) / n;
      const ArcShape a = arc_shape(f * theta);
      const double lf = f * l;
      const Eigen::Vector3d shape(cp * a.g, sp * a.g, a.h);
      const Eigen::Vector3d local(lf * cp * a.g, lf * sp * a.g, lf * a.h);
      const Eigen::Vector3d p = base_pos_[si] + base * local;
      nodes_internal_[node] = p;
      if (!with_jacobian) continue;
      Eigen::Matrix3Xd& J = jac_[node];
      J.setZero();
      J.col(3 * i) = base * (f * s.dl_ddL * shape);
      J.col(3 * i + 1) =
          base * (f * s.dl_dtheta * shape + lf * f * Eigen::Vector3d(cp * a.dg, sp * a.dg, a.dh));
      J.col(3 * i + 2) = base * Eigen::Vector3d(-lf * sp * a.g, lf * cp * a.g, 0.0);
      for (int j = 0; j < i; ++j) {
        const auto sj = static_cast<std::size_t>(j);
        // The node seen from segment j's tip frame
        const Eigen::Vector3d w = base_rot_[sj + 1].transpose() * (p - base_pos_[sj + 1]);
        J.col(3 * j) = base_rot_[sj] * seg_[sj].dp_ddL;
        J.col(3 * j + 1) = base_rot_[sj] * (seg_[sj].dp_dtheta + seg_[sj].dR_dtheta * w);
        J.col(3 * j + 2) = base_rot_[sj] * (seg_[sj].dp_dphi + seg_[sj].dR_dphi * w);
      }
    }
  }
  // Output frame
  for (std::size_t k = 0; k < count; ++k) {
    const Eigen::Vector3d& v = nodes_internal_[k];
    nodes_[k] = planar ? Eigen::Vector3d(v.z(), v.x(), v.y()) : v;
    if (!planar || !with_jacobian) continue;
    Eigen::Matrix3Xd& J = jac_[k];
    for (int c = 0; c < J.cols(); ++c) {
      const Eigen::Vector3d col = J.col(c);
      J.col(c) << col.z(), col.x(), col.y();
    }
    for (int i = 0; i < segs; ++i) J.col(3 * i + 2).setZero();
  }
}

}  // namespace softik::core
