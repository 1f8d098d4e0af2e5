#pragma once
// Distance from a point to a polyline (mm in, mm out; any consistent unit works): the nearest
// point of any of its segments. Chunks of 32 segments are skipped by their bounding boxes.
#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace softik::core {

class PolylineDistance {
 public:
  // `points`: the polyline's vertices in order; a single point is a degenerate segment.
  explicit PolylineDistance(std::vector<Eigen::Vector3d> points);
  // `hint`: a segment index likely to be near (its distance starts the search), e.g. the sample of
  // the same instant; any value is correct.
  double operator()(const Eigen::Vector3d& p, std::size_t hint = 0) const;

 private:
  static constexpr std::size_t kChunk = 32;
  std::vector<Eigen::Vector3d> pts_;
  std::vector<Eigen::Vector3d> lo_, hi_;  // bounding box of chunk c's points
  double segment(const Eigen::Vector3d& p, std::size_t i) const;
};

}  // namespace softik::core
