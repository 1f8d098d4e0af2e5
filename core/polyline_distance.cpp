#include "core/polyline_distance.hpp"

#include <algorithm>
#include <cmath>

namespace softik::core {

PolylineDistance::PolylineDistance(std::vector<Eigen::Vector3d> points) : pts_(std::move(points)) {
  if (pts_.size() == 1) pts_.push_back(pts_.front());
  const std::size_t segments = pts_.size() > 1 ? pts_.size() - 1 : 0;
  for (std::size_t c = 0; c * kChunk < segments; ++c) {
    Eigen::Vector3d lo = pts_[c * kChunk], hi = lo;
    const std::size_t end = std::min(pts_.size() - 1, (c + 1) * kChunk);
    for (std::size_t i = c * kChunk; i <= end; ++i) {
      lo = lo.cwiseMin(pts_[i]);
      hi = hi.cwiseMax(pts_[i]);
    }
    lo_.push_back(lo);
    hi_.push_back(hi);
  }
}

double PolylineDistance::segment(const Eigen::Vector3d& p, std::size_t i) const {
  const Eigen::Vector3d a = pts_[i], ab = pts_[i + 1] - a;
  const double l2 = ab.squaredNorm();
  const double s = l2 > 0.0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (a + s * ab - p).norm();
}

double PolylineDistance::operator()(const Eigen::Vector3d& p, std::size_t hint) const {
  if (pts_.size() < 2) return HUGE_VAL;
  const std::size_t segments = pts_.size() - 1;
  double best = segment(p, std::min(hint, segments - 1));
  for (std::size_t c = 0; c < lo_.size(); ++c) {
    // Distance to the chunk's box: a lower bound for all of its segments.
    const Eigen::Vector3d gap = (lo_[c] - p).cwiseMax(p - hi_[c]).cwiseMax(0.0);
    if (gap.norm() >= best) continue;
    const std::size_t end = std::min(segments, (c + 1) * kChunk);
    for (std::size_t i = c * kChunk; i < end; ++i) best = std::min(best, segment(p, i));
  }
  return best;
}

}  // namespace softik::core
