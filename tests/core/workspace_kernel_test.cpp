// The workspace kernel against the IK's kinematics (core::tip_position, core::TipJacobian), finite
// differences and singular values computed by Eigen's SVD; the low-discrepancy sequence.
#include "core/workspace_kernel.hpp"

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cmath>
#include <numbers>
#include <random>

#include "core/jacobian.hpp"
#include "core/kinematics.hpp"

namespace softik::core {
namespace {

constexpr double kPi = std::numbers::pi;

RobotModel robot(int dimension, int segments, bool compensate, Convention convention,
                 int links = 6) {
  RobotModel m;
  m.dimension = dimension;
  m.links = links;
  m.compensate_drift = compensate;
  m.convention = convention;
  for (int i = 0; i < segments; ++i) {
    SegmentSpec s;
    s.length_mm = 64.4 - 7.0 * i;
    s.extension_min_mm = -0.1 * s.length_mm;
    s.extension_max_mm = 0.1 * s.length_mm;
    s.bending_min_rad = dimension == 2 ? -kPi / 2 : 0.0;
    s.bending_max_rad = dimension == 2 ? kPi / 2 : 140.0 * kPi / 180.0;
    m.segments.push_back(s);
  }
  return m;
}

std::vector<RobotModel> robots() {
  std::vector<RobotModel> out;
  for (bool comp : {true, false}) {
    for (Convention c : {Convention::Pcc, Convention::Paper}) {
      out.push_back(robot(3, 1, comp, c));
      out.push_back(robot(3, 2, comp, c));
      out.push_back(robot(3, 3, comp, c, 4));
    }
    out.push_back(robot(2, 1, comp, Convention::Pcc));
    out.push_back(robot(2, 4, comp, Convention::Pcc));
    out.push_back(robot(2, 9, comp, Convention::Pcc, 3));  // past the Lagrange-identity branch
  }
  return out;
}

// Random configurations inside the bounds, with a few near theta = 0 (the series branch).
std::vector<Configuration> configurations(const RobotModel& m, int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Configuration> out;
  for (int c = 0; c < count; ++c) {
    Configuration q = Configuration::Zero(3 * m.segment_count());
    for (int i = 0; i < m.segment_count(); ++i) {
      const SegmentSpec& s = m.segments[static_cast<std::size_t>(i)];
      q[3 * i] = s.extension_min_mm + unit(rng) * (s.extension_max_mm - s.extension_min_mm);
      q[3 * i + 1] = s.bending_min_rad + unit(rng) * (s.bending_max_rad - s.bending_min_rad);
      if (c % 5 == 0) q[3 * i + 1] *= 1e-3;  // |theta| < 1e-2: the series
      q[3 * i + 2] = m.planar() ? 0.0 : -kPi + 2 * kPi * unit(rng);
    }
    out.push_back(q);
  }
  return out;
}

// Central finite differences of core::tip_position (step 1e-6 mm / rad).
Eigen::Matrix3Xd fd_jacobian(const RobotModel& m, const Configuration& q) {
  Eigen::Matrix3Xd j(3, q.size());
  const double step = 1e-6;
  for (int k = 0; k < q.size(); ++k) {
    Configuration a = q, b = q;
    a[k] += step;
    b[k] -= step;
    j.col(k) = (tip_position(m, a) - tip_position(m, b)) / (2 * step);
  }
  if (m.planar())
    for (int i = 0; i < m.segment_count(); ++i) j.col(3 * i + 2).setZero();
  return j;
}

// Singular values of the position Jacobian (planar: its x-y rows), by Eigen's SVD.
Eigen::VectorXd singular_values(const RobotModel& m, const Eigen::Matrix3Xd& j) {
  const Eigen::MatrixXd rows = m.planar() ? Eigen::MatrixXd(j.topRows(2)) : Eigen::MatrixXd(j);
  return Eigen::JacobiSVD<Eigen::MatrixXd>(rows).singularValues();
}

TEST(WorkspaceKernel, TipAndJacobianEqualTheIkKinematics) {
  for (const RobotModel& m : robots()) {
    const WorkspaceKernel kernel(m);
    WorkspaceKernel::Scratch s = kernel.make_scratch();
    TipJacobian reference;
    for (const Configuration& q : configurations(m, 200, 7)) {
      const TipSample t = kernel.evaluate(q.data(), s, true);
      const Eigen::Vector3d tip = tip_position(m, q);
      EXPECT_LT((t.tip_mm - tip).norm(), 1e-12 * (1.0 + tip.norm()))
          << m.segment_count() << " segments, dim " << m.dimension << ", q = " << q.transpose();
      reference.evaluate(m, q, false);
      EXPECT_LT((s.jacobian - reference.position()).norm(),
                1e-11 * (1.0 + reference.position().norm()))
          << m.segment_count() << " segments, dim " << m.dimension;
    }
  }
}

TEST(WorkspaceKernel, DexterityEqualsTheSvdOfFiniteDifferences) {
  for (const RobotModel& m : robots()) {
    const WorkspaceKernel kernel(m);
    WorkspaceKernel::Scratch s = kernel.make_scratch();
    for (const Configuration& q : configurations(m, 40, 11)) {
      const Dexterity d = kernel.evaluate(q.data(), s).dexterity;
      const Eigen::VectorXd sv = singular_values(m, fd_jacobian(m, q));
      const double w = sv.prod();
      const double inv_cond = sv.minCoeff() / sv.maxCoeff();
      EXPECT_NEAR(d.manipulability, w, 1e-6 * (1.0 + w))
          << m.segment_count() << " segments, q = " << q.transpose();
      EXPECT_NEAR(d.inverse_condition, inv_cond, 1e-6)
          << m.segment_count() << " segments, q = " << q.transpose();
    }
  }
}

TEST(WorkspaceKernel, OneSegmentIsSingularWhenStraight) {
  for (bool comp : {true, false})
    for (int dim : {3, 2}) {
      const RobotModel m = robot(dim, 1, comp, Convention::Pcc);
      const WorkspaceKernel kernel(m);
      WorkspaceKernel::Scratch s = kernel.make_scratch();
      for (double dL : {-6.0, 0.0, 6.0})
        for (double phi : {0.0, 1.0, -2.5}) {
          const Configuration q = Eigen::Vector3d(dL, 0.0, dim == 3 ? phi : 0.0);
          const Dexterity d = kernel.evaluate(q.data(), s).dexterity;
          if (dim == 3) {
            // The phi column vanishes at theta = 0: rank 2, w = 0
            EXPECT_EQ(d.manipulability, 0.0);
            EXPECT_EQ(d.inverse_condition, 0.0);
          } else {
            // In the plane, extension (along X) and bending (along Y) stay independent
            EXPECT_GT(d.manipulability, 10.0);
          }
        }
    }
}

TEST(WorkspaceKernel, OneSegmentManipulabilityMatchesTheClosedForm) {
  // With compensation the tip is l (cos phi g, sin phi g, h) (MATH.md section 4), so
  // |det J| = l^2 g |g' h - g h'| with g = (1 - cos t)/t, h = sin t / t.
  const RobotModel m = robot(3, 1, true, Convention::Pcc);
  const WorkspaceKernel kernel(m);
  WorkspaceKernel::Scratch s = kernel.make_scratch();
  for (double t : {0.05, 0.4, 1.0, 2.0, 2.4})
    for (double dL : {-5.0, 3.0}) {
      const double l = 64.4 + dL;
      const double g = (1 - std::cos(t)) / t, h = std::sin(t) / t;
      const double dg = (t * std::sin(t) - (1 - std::cos(t))) / (t * t);
      const double dh = (t * std::cos(t) - std::sin(t)) / (t * t);
      const double expected = l * l * g * std::abs(dg * h - g * dh);
      const Configuration q = Eigen::Vector3d(dL, t, 0.7);
      EXPECT_NEAR(kernel.evaluate(q.data(), s).dexterity.manipulability, expected, 1e-10 * expected)
          << "theta " << t;
    }
}

TEST(WorkspaceKernel, ConfigurationsFillTheBoundsAndPhiTurnsFully) {
  const RobotModel m = robot(3, 2, true, Convention::Pcc);
  const WorkspaceKernel kernel(m);
  ASSERT_EQ(kernel.space().dimension(), 6);
  const LowDiscrepancySequence seq(6);
  std::vector<double> u(6);
  Configuration q(6);
  Eigen::VectorXd lo = Eigen::VectorXd::Constant(6, 1e9), hi = Eigen::VectorXd::Constant(6, -1e9);
  for (std::uint64_t n = 0; n < 20000; ++n) {
    seq.point(n, u.data());
    kernel.configuration(u.data(), q.data());
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  for (int i = 0; i < 2; ++i) {
    const SegmentSpec& s = m.segments[static_cast<std::size_t>(i)];
    EXPECT_NEAR(lo[3 * i], s.extension_min_mm, 0.01);
    EXPECT_NEAR(hi[3 * i], s.extension_max_mm, 0.01);
    EXPECT_GE(lo[3 * i], s.extension_min_mm);
    EXPECT_LE(hi[3 * i], s.extension_max_mm);
    EXPECT_NEAR(lo[3 * i + 1], s.bending_min_rad, 0.01);
    EXPECT_NEAR(hi[3 * i + 1], s.bending_max_rad, 0.01);
    EXPECT_NEAR(lo[3 * i + 2], -kPi, 0.01);
    EXPECT_NEAR(hi[3 * i + 2], kPi, 0.01);
  }
}

TEST(LowDiscrepancySequence, IsEquidistributedInEveryPairOfCoordinates) {
  // Every 2D projection of the first 40000 points hits each of the 20 x 20 boxes 100 +- 15 times
  // (independent uniform points: +- 10 is one standard deviation; a low-discrepancy sequence
  // does far better).
  for (int d : {1, 3, 6, 12}) {
    const LowDiscrepancySequence seq(d);
    std::vector<double> u(static_cast<std::size_t>(d));
    const int pairs = d == 1 ? 1 : d - 1;
    std::vector<std::vector<int>> boxes(static_cast<std::size_t>(pairs), std::vector<int>(400, 0));
    for (std::uint64_t n = 0; n < 40000; ++n) {
      seq.point(n, u.data());
      for (int j = 0; j < d; ++j) {
        ASSERT_GE(u[j], 0.0);
        ASSERT_LT(u[j], 1.0);
      }
      for (int p = 0; p < pairs; ++p) {
        const int a = static_cast<int>(u[p] * 20), b = static_cast<int>(u[d == 1 ? 0 : p + 1] * 20);
        ++boxes[static_cast<std::size_t>(p)][static_cast<std::size_t>(d == 1 ? a : 20 * a + b)];
      }
    }
    for (int p = 0; p < pairs; ++p)
      for (int k = 0; k < (d == 1 ? 20 : 400); ++k) {
        const int expected = d == 1 ? 2000 : 100;
        EXPECT_NEAR(boxes[static_cast<std::size_t>(p)][static_cast<std::size_t>(k)], expected,
                    0.15 * expected)
            << "dimension " << d << ", pair " << p << ", box " << k;
      }
  }
}

TEST(LowDiscrepancySequence, PointsDependOnlyOnTheirIndexAndCursorsAgree) {
  const LowDiscrepancySequence a(5);
  std::vector<double> u(5), v(5);
  LowDiscrepancySequence::Cursor cursor(a, 123456);
  for (std::uint64_t n = 123456; n < 123456 + 5000; ++n) {
    a.point(n, u.data());
    cursor.next(v.data());
    ASSERT_EQ(u, v) << n;
  }
  // Base 2 (the first coordinate) has only the identity permutation: van der Corput's sequence
  const LowDiscrepancySequence one(1);
  double x;
  one.point(6, &x);  // 110 in binary -> 0.011
  EXPECT_EQ(x, 0.375);
  one.point(1u << 20, &x);
  EXPECT_EQ(x, 0x1p-21);
  // Base 3: the first 9 points take every ninth once (a permutation of the digits)
  const LowDiscrepancySequence two(2);
  std::vector<int> ninths(9, 0);
  for (std::uint64_t n = 0; n < 9; ++n) {
    two.point(n, u.data());
    ++ninths[static_cast<std::size_t>(std::lround(u[1] * 9))];
  }
  EXPECT_EQ(ninths, std::vector<int>(9, 1));
}

}  // namespace
}  // namespace softik::core
