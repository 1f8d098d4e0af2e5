// The analytic tip Jacobian (position and tangent direction) and the link nodes' Jacobians
// against central finite differences.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "core/jacobian.hpp"
#include "core/kinematics.hpp"

namespace softik::core {
namespace {

constexpr double kPi = std::numbers::pi;

RobotModel robot(int segments, int links, bool compensate, Convention conv, int dimension) {
  RobotModel m;
  m.dimension = dimension;
  m.links = links;
  m.convention = conv;
  m.compensate_drift = compensate;
  for (int i = 0; i < segments; ++i) {
    SegmentSpec s;
    s.length_mm = 60.0 + 5.0 * i;
    s.bending_min_rad = dimension == 2 ? -2.4 : 0.0;
    m.segments.push_back(s);
  }
  return m;
}

// Central differences of tip position and tip direction, step h per variable.
void finite_difference(const RobotModel& m, const Configuration& q, Eigen::Matrix3Xd* jp,
                       Eigen::Matrix3Xd* jd) {
  const double h = 1e-6;
  jp->resize(3, q.size());
  jd->resize(3, q.size());
  for (int k = 0; k < q.size(); ++k) {
    Configuration a = q, b = q;
    a[k] += h;
    b[k] -= h;
    jp->col(k) = (tip_position(m, a) - tip_position(m, b)) / (2 * h);
    jd->col(k) = (tip_direction(m, a) - tip_direction(m, b)) / (2 * h);
  }
  if (m.planar())
    for (int i = 0; i < m.segment_count(); ++i) {
      jp->col(3 * i + 2).setZero();
      jd->col(3 * i + 2).setZero();
    }
}

struct Case {
  int segments, links, dimension;
  bool compensate;
  Convention conv;
};

TEST(Jacobian, MatchesCentralFiniteDifferenceAtRandomConfigurations) {
  std::mt19937 rng(424242);
  std::uniform_real_distribution<double> dl(-5, 5), th(0.0, 2.4), ths(-2.4, 2.4),
      ph(-2 * kPi, 2 * kPi);
  const Case cases[] = {{1, 6, 3, true, Convention::Pcc},    {1, 1, 3, false, Convention::Pcc},
                        {2, 6, 3, true, Convention::Pcc},    {3, 6, 3, false, Convention::Paper},
                        {3, 10, 3, true, Convention::Paper}, {4, 6, 2, true, Convention::Pcc},
                        {4, 3, 2, false, Convention::Pcc},   {5, 100, 3, false, Convention::Pcc}};
  TipJacobian jac;
  for (const Case& c : cases) {
    const RobotModel m = robot(c.segments, c.links, c.compensate, c.conv, c.dimension);
    for (int trial = 0; trial < 20; ++trial) {
      Configuration q(3 * c.segments);
      for (int i = 0; i < c.segments; ++i) {
        q[3 * i] = dl(rng);
        q[3 * i + 1] = c.dimension == 2 ? ths(rng) : th(rng);
        q[3 * i + 2] = c.dimension == 2 ? 0.0 : ph(rng);
      }
      jac.evaluate(m, q);
      Eigen::Matrix3Xd jp, jd;
      finite_difference(m, q, &jp, &jd);
      EXPECT_LE((jac.tip() - tip_position(m, q)).norm(), 1e-12);
      EXPECT_LE((jac.direction() - tip_direction(m, q)).norm(), 1e-12);
      EXPECT_LE((jac.position() - jp).cwiseAbs().maxCoeff(), 1e-6) << "segments " << c.segments;
      EXPECT_LE((jac.direction_jacobian() - jd).cwiseAbs().maxCoeff(), 1e-7)
          << "segments " << c.segments;
    }
  }
}

TEST(Jacobian, IsFiniteAndCorrectAtStraightAndNearlyStraightSegments) {
  for (bool compensate : {true, false}) {
    for (Convention conv : {Convention::Pcc, Convention::Paper}) {
      const RobotModel m = robot(2, 6, compensate, conv, 3);
      for (double theta : {0.0, 1e-9, 1e-5, 5e-3, 1.5e-2}) {
        Configuration q(6);
        q << 1.0, theta, 0.4, -2.0, theta, -1.1;
        TipJacobian jac;
        jac.evaluate(m, q);
        ASSERT_TRUE(jac.position().allFinite());
        Eigen::Matrix3Xd jp, jd;
        finite_difference(m, q, &jp, &jd);
        EXPECT_LE((jac.position() - jp).cwiseAbs().maxCoeff(), 1e-6) << theta;
        EXPECT_LE((jac.direction_jacobian() - jd).cwiseAbs().maxCoeff(), 1e-7) << theta;
      }
    }
  }
}

TEST(Jacobian, StraightSingleSegmentBendsTipAlongItsPlaneAtHalfTheLength) {
  // d tip / d theta at theta = 0 is (l/2)(cos phi, sin phi, 0): the arc's tip moves sideways
  const RobotModel m = robot(1, 6, true, Convention::Pcc, 3);
  Configuration q(3);
  q << 0.0, 0.0, 0.3;
  TipJacobian jac;
  jac.evaluate(m, q);
  EXPECT_LE(
      (jac.position().col(1) - 30.0 * Eigen::Vector3d(std::cos(0.3), std::sin(0.3), 0)).norm(),
      1e-12);
  EXPECT_LE(jac.position().col(2).norm(), 1e-12);  // phi is a coordinate singularity here
  EXPECT_LE((jac.position().col(0) - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
}

TEST(Jacobian, NodeJacobiansMatchLinkNodesAndCentralFiniteDifferences) {
  const Case cases[] = {{3, 4, 3, true, Convention::Pcc},
                        {2, 6, 3, false, Convention::Paper},
                        {3, 3, 2, true, Convention::Pcc},
                        {1, 1, 3, true, Convention::Pcc}};
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const Case& c : cases) {
    const RobotModel m = robot(c.segments, c.links, c.compensate, c.conv, c.dimension);
    NodeJacobian nj;
    for (int trial = 0; trial < 5; ++trial) {
      Configuration q(3 * c.segments);
      for (int i = 0; i < c.segments; ++i)
        q.segment(3 * i, 3) << 5 * u(rng), (c.dimension == 2 ? 2.0 : 1.0) * (1.0 + u(rng)),
            kPi * u(rng);
      if (c.dimension == 2)
        for (int i = 0; i < c.segments; ++i) q[3 * i + 2] = 0.0;
      nj.evaluate(m, q);
      const std::vector<Eigen::Vector3d> nodes = link_nodes(m, q);
      ASSERT_EQ(nj.size(), static_cast<int>(nodes.size()));
      const double h = 1e-6;
      for (int k = 0; k < nj.size(); ++k) {
        EXPECT_LE(
            (nj.nodes()[static_cast<std::size_t>(k)] - nodes[static_cast<std::size_t>(k)]).norm(),
            1e-12);
        Eigen::Matrix3Xd fd(3, q.size());
        for (int j = 0; j < q.size(); ++j) {
          Configuration a = q, b = q;
          a[j] += h;
          b[j] -= h;
          fd.col(j) = (link_nodes(m, a)[static_cast<std::size_t>(k)] -
                       link_nodes(m, b)[static_cast<std::size_t>(k)]) /
                      (2 * h);
        }
        if (m.planar())
          for (int i = 0; i < m.segment_count(); ++i) fd.col(3 * i + 2).setZero();
        EXPECT_LE((nj.jacobian(k) - fd).cwiseAbs().maxCoeff(), 1e-6)
            << "node " << k << " segments " << c.segments;
      }
      EXPECT_EQ(nj.jacobian(0).norm(), 0.0);
    }
  }
}

}  // namespace
}  // namespace softik::core
