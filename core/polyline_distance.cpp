// Point-to-polyline distance through a bounding-volume hierarchy over the segments.
#include "core/polyline_distance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/status.hpp"

namespace softik::core {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Squared distance from p to segment [a, b] (a point when a == b).
double segment_distance_squared(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double l2 = ab.squaredNorm();
  const double s = l2 > 0.0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (a + s * ab - p).squaredNorm();
}

// Squared distance from p to the box [lo, hi] (0 inside): a lower bound for everything in it.
double box_distance_squared(const Eigen::Vector3d& p, const Eigen::Vector3d& lo,
                            const Eigen::Vector3d& hi) {
  return (lo - p).cwiseMax(p - hi).cwiseMax(0.0).squaredNorm();
}

// Merges runs of collinear points of `in` (see the header); returns the kept points and fills
// `first` with their input indices (ascending). A run grows while each next point lies within
// `tol` of the line from the run's anchor along its first direction, further along it; a point
// that coincides with the run's end is skipped. Non-finite points are kept and end runs.
std::vector<Eigen::Vector3d> merge_collinear(const std::vector<Eigen::Vector3d>& in,
                                             std::vector<std::size_t>& first) {
  std::vector<Eigen::Vector3d> out;
  first.clear();
  if (in.empty()) return out;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(kInf), hi = -lo;
  for (const auto& p : in)
    if (p.allFinite()) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const double tol = PolylineDistance::kMergeTolerance * (lo.allFinite() ? (hi - lo).norm() : 0.0);
  out.push_back(in[0]);
  first.push_back(0);
  bool open = false;  // out.back() ends a run from out[size - 2] along u
  Eigen::Vector3d u = Eigen::Vector3d::Zero();
  double reach = 0.0;  // how far along u the run's end is
  for (std::size_t i = 1; i < in.size(); ++i) {
    const Eigen::Vector3d& q = in[i];
    const Eigen::Vector3d& end = out.back();
    const bool finite = q.allFinite() && end.allFinite();
    if (finite && (q - end).norm() <= tol) continue;  // a repeated point (a hold)
    if (open && finite) {
      const Eigen::Vector3d d = q - out[out.size() - 2];
      const double along = d.dot(u);
      if (along >= reach && (d - along * u).norm() <= tol) {  // further along the same line
        out.back() = q;
        first.back() = i;
        reach = along;
        continue;
      }
    }
    open = finite;
    if (open) {
      reach = (q - end).norm();
      u = (q - end) / reach;
    }
    out.push_back(q);
    first.push_back(i);
  }
  return out;
}

}  // namespace

PolylineDistance::PolylineDistance(std::vector<Eigen::Vector3d> points) {
  if (points.size() == 1) points.push_back(points.front());
  input_segments_ = points.size() > 1 ? points.size() - 1 : 0;
  pts_ = merge_collinear(points, first_);
  if (pts_.size() == 1 && !points.empty())
    pts_.push_back(pts_.front()), first_.push_back(points.size() - 1);
  segments_ = pts_.size() > 1 ? pts_.size() - 1 : 0;
  SOFTIK_CHECK(segments_ < std::numeric_limits<std::uint32_t>::max() / 2,
               "expected fewer than 2^31 segments, got " << segments_);
  order_.reserve(segments_);
  for (std::size_t i = 0; i < segments_; ++i)
    if (pts_[i].allFinite() && pts_[i + 1].allFinite())
      order_.push_back(static_cast<std::uint32_t>(i));
  if (order_.empty()) return;
  nodes_.reserve(2 * (order_.size() / kLeafSize + 1));
  build(0, static_cast<std::uint32_t>(order_.size()));  // the root is nodes_[0]
}

std::uint32_t PolylineDistance::build(std::uint32_t begin, std::uint32_t end) {
  const auto self = static_cast<std::uint32_t>(nodes_.size());
  nodes_.emplace_back();
  // Box of the segments, and of their midpoints (the split axis).
  Eigen::Vector3d lo = pts_[order_[begin]], hi = lo;
  Eigen::Vector3d mid_lo = Eigen::Vector3d::Constant(kInf), mid_hi = -mid_lo;
  for (std::uint32_t k = begin; k < end; ++k) {
    const Eigen::Vector3d& a = pts_[order_[k]];
    const Eigen::Vector3d& b = pts_[order_[k] + 1];
    lo = lo.cwiseMin(a).cwiseMin(b);
    hi = hi.cwiseMax(a).cwiseMax(b);
    const Eigen::Vector3d m = 0.5 * (a + b);
    mid_lo = mid_lo.cwiseMin(m);
    mid_hi = mid_hi.cwiseMax(m);
  }
  nodes_[self].lo = lo;
  nodes_[self].hi = hi;
  nodes_[self].begin = begin;
  nodes_[self].end = end;
  if (end - begin <= static_cast<std::uint32_t>(kLeafSize)) return self;
  // Median split along the longest axis of the midpoints.
  Eigen::Index axis = 0;
  (mid_hi - mid_lo).maxCoeff(&axis);
  const std::uint32_t half = begin + (end - begin) / 2;
  std::nth_element(order_.begin() + begin, order_.begin() + half, order_.begin() + end,
                   [&](std::uint32_t i, std::uint32_t j) {
                     return pts_[i][axis] + pts_[i + 1][axis] < pts_[j][axis] + pts_[j + 1][axis];
                   });
  const std::uint32_t left = build(begin, half);
  const std::uint32_t right = build(half, end);
  nodes_[self].left = left;
  nodes_[self].right = right;
  return self;
}

double PolylineDistance::segment_squared(const Eigen::Vector3d& p, std::size_t i) const {
  return segment_distance_squared(p, pts_[i], pts_[i + 1]);
}

double PolylineDistance::operator()(const Eigen::Vector3d& p, std::size_t hint) const {
  if (nodes_.empty() || !p.allFinite()) return kInf;
  double best = kInf;
  if (hint < input_segments_) {
    // The kept segment covering input segment `hint`: the last kept vertex at or before it.
    const auto it = std::upper_bound(first_.begin(), first_.end(), hint);
    const std::size_t k =
        std::min<std::size_t>(static_cast<std::size_t>(it - first_.begin()) - 1, segments_ - 1);
    if (pts_[k].allFinite() && pts_[k + 1].allFinite()) best = segment_squared(p, k);
  }
  // Depth first, nearer child first; the depth of a median-split tree is about log2(n / leaf),
  // so 128 entries hold the pending far children of any tree of < 2^31 segments.
  std::uint32_t stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (box_distance_squared(p, node.lo, node.hi) >= best) continue;
    if (node.left == 0) {
      for (std::uint32_t k = node.begin; k < node.end; ++k)
        best = std::min(best, segment_squared(p, order_[k]));
      continue;
    }
    const double dl = box_distance_squared(p, nodes_[node.left].lo, nodes_[node.left].hi);
    const double dr = box_distance_squared(p, nodes_[node.right].lo, nodes_[node.right].hi);
    // Push the farther child first so the nearer one is searched first.
    if (dl <= dr) {
      stack[top++] = node.right;
      stack[top++] = node.left;
    } else {
      stack[top++] = node.left;
      stack[top++] = node.right;
    }
  }
  return std::sqrt(best);
}

double polyline_distance_brute_force(const std::vector<Eigen::Vector3d>& points,
                                     const Eigen::Vector3d& p) {
  if (points.empty() || !p.allFinite()) return kInf;
  if (points.size() == 1) return points[0].allFinite() ? (points[0] - p).norm() : kInf;
  double best = kInf;
  for (std::size_t i = 0; i + 1 < points.size(); ++i)
    if (points[i].allFinite() && points[i + 1].allFinite())
      best = std::min(best, segment_distance_squared(p, points[i], points[i + 1]));
  return std::sqrt(best);
}

}  // namespace softik::core
