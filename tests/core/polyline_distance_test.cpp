// Point-to-polyline distance through the segment tree, against closed forms and against a
// brute-force scan over every segment (polyline_distance_brute_force, written independently of the
// tree: one loop, no pruning) on paths that stress the tree: a random walk, a helix revisiting
// the same circle, a rose through its centre, a long hold at one point, a zigzag.
#include "core/polyline_distance.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

namespace softik::core {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(PolylineDistance, MatchesClosedForms) {
  const PolylineDistance square({{0, 0, 0}, {10, 0, 0}, {10, 10, 0}, {0, 10, 0}});
  EXPECT_DOUBLE_EQ(square({5, -3, 4}), 5.0);     // above the first edge's interior: (3, 4)
  EXPECT_DOUBLE_EQ(square({13, 14, 0}), 5.0);    // past the corner (10, 10): (3, 4)
  EXPECT_DOUBLE_EQ(square({5, 5, 0}, 2), 5.0);   // the centre, hint on the far edge
  EXPECT_DOUBLE_EQ(square({5, 5, 0}, 99), 5.0);  // a hint past the end is ignored
  EXPECT_DOUBLE_EQ(PolylineDistance({{1, 2, 3}})({4, 6, 3}), 5.0);  // one point
  EXPECT_EQ(PolylineDistance({})({0, 0, 0}), std::numeric_limits<double>::infinity());
  // A point on the path is at distance 0.
  EXPECT_DOUBLE_EQ(square({10, 4, 0}), 0.0);
}

TEST(PolylineDistance, NonFiniteQueriesAndPointsNeverWin) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const PolylineDistance d({{0, 0, 0}, {10, 0, 0}, {nan, 0, 0}, {10, 10, 0}, {20, 10, 0}});
  EXPECT_EQ(d({nan, 0, 0}), std::numeric_limits<double>::infinity());
  // The two segments touching the NaN point are left out; the others count.
  EXPECT_DOUBLE_EQ(d({5, 3, 0}), 3.0);
  EXPECT_DOUBLE_EQ(d({15, 12, 0}), 2.0);
  EXPECT_DOUBLE_EQ(d({10, 5, 0}, 2), 5.0);  // hint on a left-out segment
}

void expect_matches_brute_force(const std::vector<Eigen::Vector3d>& path, std::mt19937& rng,
                                double spread, int queries) {
  const PolylineDistance tree(path);
  Eigen::Vector3d lo = path[0], hi = path[0];
  for (const auto& p : path) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> near(0.0, spread);
  for (int k = 0; k < queries; ++k) {
    Eigen::Vector3d q;
    if (k % 2 == 0) {  // near the path (what a tracking tip is)
      q = path[static_cast<std::size_t>(u(rng) * (path.size() - 1))] +
          Eigen::Vector3d(near(rng), near(rng), near(rng));
    } else {  // anywhere in (and around) the box
      for (int i = 0; i < 3; ++i) q[i] = lo[i] + (hi[i] - lo[i]) * (1.5 * u(rng) - 0.25);
    }
    const std::size_t hint = static_cast<std::size_t>(u(rng) * path.size());
    const double brute = polyline_distance_brute_force(path, q);
    // Merged collinear runs move the path by at most 2 kMergeTolerance of its size.
    const double tolerance =
        2 * PolylineDistance::kMergeTolerance * (hi - lo).norm() + 1e-12 * (1.0 + brute);
    EXPECT_NEAR(tree(q, hint), brute, tolerance) << "query " << k;
  }
}

TEST(PolylineDistance, MatchesBruteForceOnAwkwardPaths) {
  std::mt19937 rng(12345);
  std::normal_distribution<double> step(0.0, 1.0);
  {  // random walk
    std::vector<Eigen::Vector3d> walk{{0, 0, 0}};
    for (int i = 0; i < 3000; ++i)
      walk.push_back(walk.back() + Eigen::Vector3d(step(rng), step(rng), step(rng)));
    expect_matches_brute_force(walk, rng, 2.0, 400);
  }
  {  // helix of 40 turns with a tiny pitch: every turn passes the same place
    std::vector<Eigen::Vector3d> helix;
    for (int i = 0; i <= 8000; ++i) {
      const double u = 40 * 2 * kPi * i / 8000.0;
      helix.push_back({20 * std::cos(u), 20 * std::sin(u), 0.01 * u});
    }
    expect_matches_brute_force(helix, rng, 1.0, 400);
  }
  {  // four-petal rose: every petal passes through the centre
    std::vector<Eigen::Vector3d> rose;
    for (int i = 0; i <= 4000; ++i) {
      const double u = 2 * kPi * i / 4000.0, r = 25 * std::cos(2 * u);
      rose.push_back({r * std::cos(u), r * std::sin(u), 60});
    }
    expect_matches_brute_force(rose, rng, 3.0, 400);
  }
  {  // a line, then 5000 samples held at its end (a simulation's hold_s)
    std::vector<Eigen::Vector3d> hold;
    for (int i = 0; i <= 1000; ++i) hold.push_back({0.02 * i, 0, 50});
    for (int i = 0; i < 5000; ++i) hold.push_back(hold.back());
    expect_matches_brute_force(hold, rng, 1.0, 400);
  }
  {  // zigzag with growing amplitude (the old chunked scan's test)
    std::vector<Eigen::Vector3d> zig;
    for (int i = 0; i < 2000; ++i) zig.push_back({double(i), (i % 2) ? 1.0 : 0.0, 0.01 * i * i});
    expect_matches_brute_force(zig, rng, 5.0, 400);
  }
}

// A simulation's targets: the trajectory's samples interpolated linearly at every control step
// (and held at the end). The collinear runs collapse to the trajectory's own segments, and the
// distances are those of the trajectory's polyline.
TEST(PolylineDistance, SimulationTargetsCollapseToTheTrajectorysSegments) {
  std::vector<Eigen::Vector3d> samples;
  for (int i = 0; i < 200; ++i) {
    const double u = 2 * kPi * i / 199.0;
    samples.push_back({5 * std::cos(u), 5 * std::sin(u), 30});
  }
  std::vector<Eigen::Vector3d> targets;
  const int per = 2000;  // control steps per trajectory segment
  for (std::size_t i = 0; i + 1 < samples.size(); ++i)
    for (int k = 0; k < per; ++k) {
      const double w = double(k) / per;
      targets.push_back((1 - w) * samples[i] + w * samples[i + 1]);
    }
  for (int k = 0; k < 5000; ++k) targets.push_back(samples.back());  // hold_s
  const PolylineDistance d(targets);
  EXPECT_EQ(d.input_segment_count(), targets.size() - 1);
  EXPECT_LE(d.segment_count(), samples.size() - 1);
  EXPECT_GE(d.segment_count(), samples.size() - 2);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-8, 8);
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d q(u(rng), u(rng), 30 + u(rng));
    EXPECT_NEAR(d(q, static_cast<std::size_t>(k) * 1000), polyline_distance_brute_force(samples, q),
                1e-7)
        << k;
  }
}

// A large case end to end (the speed itself is tests/bench/polyline_bench.cpp's): 3e5 queries
// near a 3e5-point path, each a known 0.37 mm off it, and one checked against brute force.
TEST(PolylineDistance, ThreeHundredThousandQueriesAgainstAsManyPoints) {
  std::vector<Eigen::Vector3d> path;
  const int n = 300000;
  path.reserve(n);
  for (int i = 0; i < n; ++i) {
    const double u = 2 * kPi * 10 * i / n;  // 10 turns of a flower-like curve
    const double r = 25 * std::cos(2 * u);
    path.push_back({r * std::cos(u), r * std::sin(u), 60 + 0.001 * i / n});
  }
  const PolylineDistance tree(path);
  double worst = 0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d q = path[static_cast<std::size_t>(i)] + Eigen::Vector3d(0.3, -0.2, 0.1);
    worst = std::max(worst, tree(q, static_cast<std::size_t>(i)));
  }
  EXPECT_LE(worst, std::sqrt(0.14) + 1e-12);
  const Eigen::Vector3d q(3, 4, 61);
  EXPECT_NEAR(tree(q), polyline_distance_brute_force(path, q), 1e-12);
}

}  // namespace
}  // namespace softik::core
