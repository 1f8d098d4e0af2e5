// Distance to a polyline against closed forms and brute force.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/polyline_distance.hpp"

namespace softik::core {
namespace {

// Distance to a polyline against closed forms: the nearest point of a segment's interior, of a
// vertex, of a degenerate one-point path; the bounding-box pruning of 32-segment chunks must not
// skip the nearest segment (a long zigzag, checked against brute force).
TEST(PolylineDistance, MatchesClosedForms) {
  const PolylineDistance square({{0, 0, 0}, {10, 0, 0}, {10, 10, 0}, {0, 10, 0}});
  EXPECT_DOUBLE_EQ(square({5, -3, 4}), 5.0);       // above the first edge's interior: (3, 4)
  EXPECT_DOUBLE_EQ(square({13, 14, 0}), 5.0);      // past the corner (10, 10): (3, 4)
  EXPECT_DOUBLE_EQ(square({5, 5, 0}, 2), 5.0);     // the centre, hint on the far edge
  EXPECT_DOUBLE_EQ(PolylineDistance({{1, 2, 3}})({4, 6, 3}), 5.0);
  std::vector<Eigen::Vector3d> zig;
  for (int i = 0; i < 200; ++i) zig.push_back({double(i), (i % 2) ? 1.0 : 0.0, 0.01 * i * i});
  const PolylineDistance d(zig);
  for (int k = 0; k < 50; ++k) {
    const Eigen::Vector3d p(4.1 * k - 3, 2.0 * std::sin(k), 0.3 * k * k - 40);
    double brute = HUGE_VAL;
    for (std::size_t i = 0; i + 1 < zig.size(); ++i) {
      const Eigen::Vector3d ab = zig[i + 1] - zig[i];
      const double s = std::clamp((p - zig[i]).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
      brute = std::min(brute, (zig[i] + s * ab - p).norm());
    }
    EXPECT_NEAR(d(p, static_cast<std::size_t>(k)), brute, 1e-12) << k;
  }
}

}  // namespace
}  // namespace softik::core
