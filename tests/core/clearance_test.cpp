// Body clearance: the nearest links' gaps against the independent capsule distance of
// collision_reference.hpp on every link of link_nodes, their configuration gradient against
// central differences, and the mounting rule for obstacles the base touches.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "collision_reference.hpp"
#include "core/clearance.hpp"
#include "core/kinematics.hpp"

namespace softik::core {
namespace {

RobotModel robot(int segments, int dimension, int links, double radius) {
  RobotModel m;
  m.dimension = dimension;
  m.links = links;
  m.radius_mm = radius;
  for (int i = 0; i < segments; ++i) {
    SegmentSpec s;
    s.bending_min_rad = dimension == 2 ? -2.0 : 0.0;
    s.bending_max_rad = 2.0;
    m.segments.push_back(s);
  }
  return m;
}

Configuration random_posture(const RobotModel& m, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Configuration q(3 * m.segment_count());
  for (int i = 0; i < m.segment_count(); ++i)
    q.segment(3 * i, 3) << -5 + 10 * u(rng), (m.planar() ? -2 + 4 * u(rng) : 2 * u(rng)),
        m.planar() ? 0.0 : 6 * u(rng);
  return q;
}

std::vector<Obstacle> obstacles() {
  return {Obstacle::sphere({30, 10, 90}, 12.0),
          Obstacle::capsule({-40, -40, 60}, {40, -20, 70}, 5.0),
          Obstacle::box({-30, 20, 100}, {20, 30, 15}), Obstacle::plane({0, 0, -20}, {0, 0, 1})};
}

TEST(Clearance, NearestGapsEqualAnIndependentCapsuleDistanceOverEveryLink) {
  std::mt19937 rng(11);
  for (int nearest : {1, 2, 3})
    for (int dimension : {3, 2}) {
      const RobotModel m = robot(3, dimension, 5, 4.0);
      BodyClearance body(m, obstacles(), 0.0, nearest);
      ASSERT_EQ(body.rows(), 4 * nearest);
      for (int trial = 0; trial < 20; ++trial) {
        const Configuration q = random_posture(m, rng);
        body.evaluate(m, q, false);
        const std::vector<Eigen::Vector3d> nodes = link_nodes(m, q);
        double smallest = 1e300;
        for (int o = 0; o < 4; ++o) {
          std::vector<double> all;
          for (int k = 0; k < body.links(); ++k)
            all.push_back(collision_reference::reference_gap(
                obstacles()[static_cast<std::size_t>(o)], nodes[static_cast<std::size_t>(k)],
                nodes[static_cast<std::size_t>(k + 1)], 4.0));
          std::sort(all.begin(), all.end());
          smallest = std::min(smallest, all[0]);
          for (int r = 0; r < nearest; ++r) {
            EXPECT_NEAR(body.gaps()[o * nearest + r], all[static_cast<std::size_t>(r)], 1e-8)
                << "obstacle " << o << " rank " << r;
          }
        }
        EXPECT_NEAR(body.min_gap_mm(), smallest, 1e-8);
        EXPECT_NEAR(min_clearance_mm(m, obstacles(), 0.0, q), smallest, 1e-8);
      }
    }
}

TEST(Clearance, GradientMatchesCentralDifferences) {
  std::mt19937 rng(12);
  const double h = 1e-6;
  for (int dimension : {3, 2}) {
    const RobotModel m = robot(2, dimension, 4, 3.0);
    BodyClearance body(m, obstacles(), 0.0), probe(m, obstacles(), 0.0);
    for (int trial = 0; trial < 20; ++trial) {
      const Configuration q = random_posture(m, rng);
      body.evaluate(m, q, true);
      Eigen::MatrixXd fd(body.rows(), q.size());
      for (int j = 0; j < q.size(); ++j) {
        Configuration a = q, b = q;
        a[j] += h;
        b[j] -= h;
        probe.evaluate(m, a, false);
        const Eigen::VectorXd ga = probe.gaps();
        probe.evaluate(m, b, false);
        fd.col(j) = (ga - probe.gaps()) / (2 * h);
      }
      if (m.planar())
        for (int i = 0; i < 2; ++i) fd.col(3 * i + 2).setZero();
      EXPECT_LE((body.gradient() - fd).cwiseAbs().maxCoeff(), 1e-5) << "trial " << trial;
    }
  }
}

TEST(Clearance, AFloorThroughTheBaseIgnoresOnlyTheFirstLinksBaseEnd) {
  // A straight robot standing on a floor through its base: only the nodes above count
  const RobotModel m = robot(1, 3, 4, 5.0);
  const std::vector<Obstacle> floor = {Obstacle::plane({0, 0, 0}, {0, 0, 1})};
  BodyClearance body(m, floor, 2.0);
  EXPECT_TRUE(body.mounted(0));
  Configuration q = Configuration::Zero(3);
  body.evaluate(m, q, false);
  // Node 1 at 64.4 / 4 = 16.1 mm: gap 16.1 - 5
  EXPECT_NEAR(body.min_gap_mm(), 64.4 / 4 - 5.0, 1e-12);
  // An obstacle away from the base is not mounted: the full first link counts
  BodyClearance lifted(m, {Obstacle::plane({0, 0, -9}, {0, 0, 1})}, 2.0);
  EXPECT_FALSE(lifted.mounted(0));
  lifted.evaluate(m, q, false);
  EXPECT_NEAR(lifted.min_gap_mm(), 9.0 - 5.0, 1e-12);
}

}  // namespace
}  // namespace softik::core
