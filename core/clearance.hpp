#pragma once
// Clearance between the robot's body and the obstacles (core/collision.hpp), with the gradient
// w.r.t. the configuration: the inequality constraints of the obstacle-aware IK.
//
// The body is the rigid-link chain (core/kinematics.hpp link_nodes): every link is a capsule of
// radius model.radius_mm around the chord between two consecutive nodes.
// Per obstacle, the gaps of its `nearest` closest links, smallest first (order statistics of the
// link gaps: each a continuous function of q, and together with the smallest they describe the
// feasible set {every gap >= c} exactly, while near a tie the second row gives SLSQP the other
// link's gradient). Row index = obstacle * nearest + rank. Links are pruned by a lower bound
// (the signed distance at the link's midpoint minus half its length, the distance being
// 1-Lipschitz): only those that can be among the nearest get the exact capsule distance.
// Mounting: the base is fixed, so an obstacle the base already touches (its signed distance to
// the origin is at most radius_mm + mount_margin_mm, e.g. a floor plane through the base) cannot
// be cleared by any posture near the base; for such an obstacle the first link's capsule is
// replaced by the ball at its far node (node 1). Every other pair is measured over the whole link.
#include <Eigen/Core>
#include <vector>

#include "core/collision.hpp"
#include "core/jacobian.hpp"
#include "core/model.hpp"

namespace softik::core {

class BodyClearance {
 public:
  // mount_margin_mm: the IK's clearance (see the mounting rule above); nearest >= 1 (clamped to
  // the link count).
  BodyClearance(const RobotModel& model, std::vector<Obstacle> obstacles, double mount_margin_mm,
                int nearest = 2);

  int links() const { return links_; }
  int nearest() const { return nearest_; }
  int obstacle_count() const { return static_cast<int>(obstacles_.size()); }
  int rows() const { return nearest_ * obstacle_count(); }
  bool mounted(int obstacle) const { return mounted_[static_cast<std::size_t>(obstacle)]; }

  // The rows at q; with_gradient: also their gradient (rows x 3N, mm per mm / per rad).
  void evaluate(const RobotModel& model, const Configuration& q, bool with_gradient);

  const Eigen::VectorXd& gaps() const { return gaps_; }          // mm, per row
  const std::vector<int>& link_of_row() const { return link_; }  // the link each row measures
  const Eigen::MatrixXd& gradient() const { return grad_; }
  double min_gap_mm() const { return min_gap_; }

 private:
  std::vector<Obstacle> obstacles_;
  std::vector<bool> mounted_;
  int links_ = 0, nearest_ = 1;
  double radius_ = 0.0, min_gap_ = 0.0;
  NodeJacobian nodes_;
  Eigen::VectorXd gaps_;
  std::vector<int> link_;
  std::vector<CapsuleGap> rank_;
  std::vector<std::pair<double, int>> order_;  // (lower bound, link)
  Eigen::MatrixXd grad_;
};

// The smallest signed gap (mm) between the body at q and the obstacles (+inf without obstacles),
// with the same mounting rule.
double min_clearance_mm(const RobotModel& model, const std::vector<Obstacle>& obstacles,
                        double mount_margin_mm, const Configuration& q);

}  // namespace softik::core
