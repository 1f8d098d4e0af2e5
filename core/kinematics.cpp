// Forward kinematics of the rigid-link chain in closed form (MATH.md sections 2-6).
//
// Every segment's links are chords of one circular arc (paper Eq. 1), so the partial sums of the
// link vectors have closed forms: node k of a segment is the point at arc fraction k/n of the arc
// with length l. With compensation l = L + dL (the links are chords of that arc); without it,
// L + dL is the chord sum and l = (L + dL) c(theta, n). The cost is flat in the link count n.
#include "core/kinematics.hpp"

#include <cmath>

#include "core/arc.hpp"
#include "core/status.hpp"

namespace softik::core {
namespace {

// Point at arc fraction f in [0, 1] of a segment, in its base frame (mm).
Eigen::Vector3d arc_point_local(double l, double theta, double phi, double f) {
  const ArcShape a = arc_shape(f * theta);
  const double lf = f * l;
  return {lf * std::cos(phi) * a.g, lf * std::sin(phi) * a.g, lf * a.h};
}

double phi_of(const RobotModel& model, const Configuration& q, int i) {
  return model.planar() ? 0.0 : q[3 * i + 2];
}

void check_configuration(const RobotModel& model, const Configuration& q) {
  SOFTIK_CHECK_SIZE(q.size(), kVarsPerSegment * model.segment_count());
}

// Walks the chain; visit(i, base_position, base_rotation, local) for every segment, base first.
template <class Visit>
void walk_chain(const RobotModel& model, const Configuration& q, Visit&& visit) {
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rot = Eigen::Matrix3d::Identity();
  SegmentLocal s;
  for (int i = 0; i < model.segment_count(); ++i) {
    segment_local(model, i, q[3 * i], q[3 * i + 1], phi_of(model, q, i), false, &s);
    visit(i, pos, rot, s);
    pos += rot * s.p;
    rot = rot * s.R;
  }
  visit(model.segment_count(), pos, rot, s);
}

Eigen::Vector3d to_output_frame(const RobotModel& model, const Eigen::Vector3d& v) {
  return model.planar() ? Eigen::Vector3d(v.z(), v.x(), v.y()) : v;
}

}  // namespace

double arc_length_mm(const RobotModel& model, const Configuration& q, int segment) {
  check_configuration(model, q);
  const double base = model.segments[static_cast<std::size_t>(segment)].length_mm + q[3 * segment];
  return model.compensate_drift ? base : base * drift_factor(q[3 * segment + 1], model.links);
}

double chord_length_mm(const RobotModel& model, const Configuration& q, int segment) {
  check_configuration(model, q);
  const double base = model.segments[static_cast<std::size_t>(segment)].length_mm + q[3 * segment];
  return model.compensate_drift ? base / drift_factor(q[3 * segment + 1], model.links) : base;
}

Eigen::Vector3d tip_position(const RobotModel& model, const Configuration& q) {
  check_configuration(model, q);
  Eigen::Vector3d tip = Eigen::Vector3d::Zero();
  walk_chain(model, q,
             [&](int, const Eigen::Vector3d& pos, const Eigen::Matrix3d&, const SegmentLocal&) {
               tip = pos;
             });
  return to_output_frame(model, tip);
}

Eigen::Matrix3d tip_rotation(const RobotModel& model, const Configuration& q) {
  check_configuration(model, q);
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  walk_chain(model, q,
             [&](int, const Eigen::Vector3d&, const Eigen::Matrix3d& rot, const SegmentLocal&) {
               r = rot;
             });
  if (!model.planar()) return r;
  // Planar: M R M^T = Rz(sum theta); its x column is the tip tangent
  const Eigen::Matrix3d m = planar_frame();
  return m * r * m.transpose();
}

std::vector<Eigen::Vector3d> link_nodes(const RobotModel& model, const Configuration& q) {
  check_configuration(model, q);
  const int n = model.links;
  std::vector<Eigen::Vector3d> nodes;
  nodes.reserve(static_cast<std::size_t>(1 + model.segment_count() * n));
  nodes.push_back(Eigen::Vector3d::Zero());
  walk_chain(
      model, q,
      [&](int i, const Eigen::Vector3d& pos, const Eigen::Matrix3d& rot, const SegmentLocal& s) {
        if (i == model.segment_count()) return;
        const double theta = q[3 * i + 1], phi = phi_of(model, q, i);
        for (int k = 1; k <= n; ++k) {
          const double f = static_cast<double>(k) / n;
          nodes.push_back(
              to_output_frame(model, pos + rot * arc_point_local(s.arc_length_mm, theta, phi, f)));
        }
      });
  return nodes;
}

std::vector<Eigen::Vector3d> backbone_points(const RobotModel& model, const Configuration& q,
                                             int samples_per_segment) {
  check_configuration(model, q);
  SOFTIK_CHECK(samples_per_segment >= 1,
               "expected >= 1 sample per segment, got " << samples_per_segment);
  std::vector<Eigen::Vector3d> pts;
  pts.reserve(static_cast<std::size_t>(1 + model.segment_count() * samples_per_segment));
  pts.push_back(Eigen::Vector3d::Zero());
  walk_chain(
      model, q,
      [&](int i, const Eigen::Vector3d& pos, const Eigen::Matrix3d& rot, const SegmentLocal& s) {
        if (i == model.segment_count()) return;
        const double theta = q[3 * i + 1], phi = phi_of(model, q, i);
        for (int k = 1; k <= samples_per_segment; ++k) {
          const double f = static_cast<double>(k) / samples_per_segment;
          pts.push_back(
              to_output_frame(model, pos + rot * arc_point_local(s.arc_length_mm, theta, phi, f)));
        }
      });
  return pts;
}

Eigen::Vector3d tip_direction(const RobotModel& model, const Configuration& q) {
  const Eigen::Matrix3d r = tip_rotation(model, q);
  return model.planar() ? Eigen::Vector3d(r.col(0)) : Eigen::Vector3d(r.col(2));
}

double tip_angle_rad(const RobotModel& model, const Configuration& q) {
  double a = 0.0;
  for (int i = 0; i < model.segment_count(); ++i) a += q[3 * i + 1];
  return a;
}

}  // namespace softik::core
