// Body-obstacle gaps of the nearest links and their configuration gradients (chain rule through
// the node Jacobians), pruned by a lower bound at each link's midpoint.
#include "core/clearance.hpp"

#include <algorithm>
#include <limits>

namespace softik::core {

BodyClearance::BodyClearance(const RobotModel& model, std::vector<Obstacle> obstacles,
                             double mount_margin_mm, int nearest)
    : obstacles_(std::move(obstacles)),
      links_(model.segment_count() * model.links),
      radius_(model.radius_mm) {
  nearest_ = std::clamp(nearest, 1, std::max(1, links_));
  for (const Obstacle& o : obstacles_)
    mounted_.push_back(signed_distance(o, Eigen::Vector3d::Zero()) <= radius_ + mount_margin_mm);
  gaps_.resize(rows());
  link_.assign(static_cast<std::size_t>(rows()), 0);
  rank_.resize(static_cast<std::size_t>(nearest_));
  order_.resize(static_cast<std::size_t>(links_));
  grad_.resize(rows(), kVarsPerSegment * model.segment_count());
}

void BodyClearance::evaluate(const RobotModel& model, const Configuration& q, bool with_gradient) {
  nodes_.evaluate(model, q, with_gradient);
  const std::vector<Eigen::Vector3d>& p = nodes_.nodes();
  min_gap_ = std::numeric_limits<double>::infinity();
  for (int o = 0; o < obstacle_count(); ++o) {
    const auto so = static_cast<std::size_t>(o);
    const Obstacle& ob = obstacles_[so];
    // A mounted obstacle sees the first link as the ball at node 1
    const auto start = [&](int k) { return (k == 0 && mounted_[so]) ? 1 : k; };
    // Lower bounds of every link's gap, ascending: the signed distance is 1-Lipschitz, so no
    // point of a link is nearer than the distance at its midpoint minus half its length
    for (int k = 0; k < links_; ++k) {
      const Eigen::Vector3d& a = p[static_cast<std::size_t>(start(k))];
      const Eigen::Vector3d& b = p[static_cast<std::size_t>(k + 1)];
      const double bound = signed_distance(ob, 0.5 * (a + b)) - 0.5 * (b - a).norm() - radius_;
      order_[static_cast<std::size_t>(k)] = {bound, k};
    }
    std::sort(order_.begin(), order_.end());
    // Exact gaps in that order until no further link can be among the nearest
    int filled = 0;
    for (const auto& [bound, k] : order_) {
      if (filled == nearest_ && bound >= rank_[static_cast<std::size_t>(nearest_ - 1)].gap_mm)
        break;
      CapsuleGap g = capsule_gap(ob, p[static_cast<std::size_t>(start(k))],
                                 p[static_cast<std::size_t>(k + 1)], radius_);
      if (filled == nearest_ && g.gap_mm >= rank_[static_cast<std::size_t>(nearest_ - 1)].gap_mm)
        continue;
      // Insert into the ranks, smallest first (the last rank drops out when they are full)
      int r = filled < nearest_ ? filled++ : nearest_ - 1;
      while (r > 0 && rank_[static_cast<std::size_t>(r - 1)].gap_mm > g.gap_mm) {
        rank_[static_cast<std::size_t>(r)] = rank_[static_cast<std::size_t>(r - 1)];
        link_[static_cast<std::size_t>(o * nearest_ + r)] =
            link_[static_cast<std::size_t>(o * nearest_ + r - 1)];
        --r;
      }
      rank_[static_cast<std::size_t>(r)] = g;
      link_[static_cast<std::size_t>(o * nearest_ + r)] = k;
    }
    for (int r = 0; r < nearest_; ++r) {
      const int row = o * nearest_ + r;
      const CapsuleGap& g = rank_[static_cast<std::size_t>(r)];
      gaps_[row] = g.gap_mm;
      min_gap_ = std::min(min_gap_, g.gap_mm);
      if (!with_gradient) continue;
      const int k = link_[static_cast<std::size_t>(row)];
      const Eigen::Matrix3Xd& Ja = nodes_.jacobian(start(k));
      const Eigen::Matrix3Xd& Jb = nodes_.jacobian(k + 1);
      for (int c = 0; c < grad_.cols(); ++c)
        grad_(row, c) = g.d_a.dot(Ja.col(c)) + g.d_b.dot(Jb.col(c));
    }
  }
}

double min_clearance_mm(const RobotModel& model, const std::vector<Obstacle>& obstacles,
                        double mount_margin_mm, const Configuration& q) {
  if (obstacles.empty()) return std::numeric_limits<double>::infinity();
  BodyClearance c(model, obstacles, mount_margin_mm, 1);
  c.evaluate(model, q, false);
  return c.min_gap_mm();
}

}  // namespace softik::core
