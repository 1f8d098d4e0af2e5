#pragma once
// Distance from a point to a polyline (mm in, mm out; any consistent unit works), through a
// bounding-volume hierarchy over the polyline's segments, so that m queries against n points cost
// O(n log n) to build and about O(m log n) to answer instead of O(m n).
//
// Runs of collinear points are merged first (a point is dropped when it lies within
// kMergeTolerance times the path's bounding-box diagonal of the line the run follows, further
// along it): a simulation's targets, interpolated linearly between the trajectory's samples at
// every control step, collapse to the trajectory's own segments, so 10^6 steps over 1150 points
// index ~1150 segments. The distance then differs from the exact one by at most twice that
// tolerance (1e-9 of the path's size).
//
// The tree: leaves of up to kLeafSize segments; an inner node splits its segments at the median
// of their midpoints along the longest axis of their bounding box (std::nth_element), so the
// tree is balanced whatever the path's shape (a path that revisits a place, a long hold at one
// point). A query walks the tree depth first, nearer child first, and skips every node whose box
// is at least as far as the best distance found so far. Memory: the points (24 bytes each) plus
// about 2 n / kLeafSize nodes of 64 bytes and n segment indices (4 bytes): ~70 bytes per kept
// point.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace softik::core {

class PolylineDistance {
 public:
  // `points`: the polyline's vertices in order. One point is a degenerate segment (the distance
  // to it); no points: every distance is +infinity. Non-finite points are kept but never nearest.
  explicit PolylineDistance(std::vector<Eigen::Vector3d> points);

  // Distance from p to the nearest point of any segment. `hint`: a segment index likely to be
  // near (e.g. the sample of the same instant), whose distance starts the search; any value gives
  // the same result. A non-finite p gives +infinity.
  double operator()(const Eigen::Vector3d& p, std::size_t hint = 0) const;

  // Segments after merging collinear runs (what the tree indexes).
  std::size_t segment_count() const { return segments_; }
  // The input's segments (what `hint` counts).
  std::size_t input_segment_count() const { return input_segments_; }

  static constexpr double kMergeTolerance = 1e-9;

 private:
  static constexpr int kLeafSize = 4;
  struct Node {
    Eigen::Vector3d lo, hi;             // bounding box of the node's segments
    std::uint32_t begin = 0, end = 0;   // range in order_ (leaves)
    std::uint32_t left = 0, right = 0;  // children (inner nodes); left == 0: a leaf
  };
  std::uint32_t build(std::uint32_t begin, std::uint32_t end);
  double segment_squared(const Eigen::Vector3d& p, std::size_t i) const;

  std::vector<Eigen::Vector3d> pts_;  // kept vertices (after merging)
  std::vector<std::size_t> first_;    // input index of each kept vertex (ascending)
  std::size_t segments_ = 0, input_segments_ = 0;
  std::vector<std::uint32_t> order_;  // segment indices, grouped by leaf
  std::vector<Node> nodes_;           // nodes_[0] is the root
};

// The same distance by looking at every segment: the reference the tree is tested against.
double polyline_distance_brute_force(const std::vector<Eigen::Vector3d>& points,
                                     const Eigen::Vector3d& p);

}  // namespace softik::core
