// Forward kinematics: the closed-form rigid-link chain against an explicit link-by-link sum, the
// analytic PCC arc, and hand-derived values of the authors' MATLAB chaining (the drift factor:
// arc_test.cpp).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <random>

#include "core/kinematics.hpp"

namespace softik::core {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

bool sanitized() { return std::getenv("SOFTIK_SANITIZED") != nullptr; }

Eigen::Matrix3d rz(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}
Eigen::Matrix3d ry(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix();
}

RobotModel make_robot(int segments, int links, bool compensate, Convention conv = Convention::Pcc,
                      int dimension = 3) {
  RobotModel m;
  m.dimension = dimension;
  m.links = links;
  m.convention = conv;
  m.compensate_drift = compensate;
  for (int i = 0; i < segments; ++i) {
    SegmentSpec s;
    s.length_mm = 50.0 + 10.0 * i;
    s.extension_min_mm = -0.1 * s.length_mm;
    s.extension_max_mm = 0.1 * s.length_mm;
    s.bending_min_rad = dimension == 2 ? -140 * kDeg : 0.0;
    m.segments.push_back(s);
  }
  return m;
}

Configuration random_configuration(const RobotModel& m, std::mt19937& rng) {
  Configuration q(3 * m.segment_count());
  for (int i = 0; i < m.segment_count(); ++i) {
    const SegmentSpec& s = m.segments[static_cast<std::size_t>(i)];
    std::uniform_real_distribution<double> dl(s.extension_min_mm, s.extension_max_mm);
    std::uniform_real_distribution<double> th(s.bending_min_rad, s.bending_max_rad);
    std::uniform_real_distribution<double> ph(-kPi, kPi);
    q[3 * i] = dl(rng);
    q[3 * i + 1] = th(rng);
    q[3 * i + 2] = m.planar() ? 0.0 : ph(rng);
  }
  return q;
}

// Paper Eq. 1 literally: n links of chord length d, direction u_j at angle (2j-1) theta/(2n),
// chained by the convention's rotation. The chord comes from the arc geometry: an arc of length
// l and angle theta has radius l/theta, and a chord over theta/n is 2 (l/theta) sin(theta/(2n)).
std::vector<Eigen::Vector3d> explicit_chain(const RobotModel& m, const Configuration& q) {
  std::vector<Eigen::Vector3d> nodes{Eigen::Vector3d::Zero()};
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rot = Eigen::Matrix3d::Identity();
  const int n = m.links;
  for (int i = 0; i < m.segment_count(); ++i) {
    const double L = m.segments[static_cast<std::size_t>(i)].length_mm;
    const double dL = q[3 * i], th = q[3 * i + 1], ph = q[3 * i + 2];
    double d;
    if (m.compensate_drift) {
      const double l = L + dL;
      d = std::abs(th) < 1e-12 ? l / n : 2.0 * (l / th) * std::sin(th / (2.0 * n));
    } else {
      d = (L + dL) / n;
    }
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for (int j = 1; j <= n; ++j) {
      const double a = (2.0 * j - 1.0) * th / (2.0 * n);
      p += d * Eigen::Vector3d(std::cos(ph) * std::sin(a), std::sin(ph) * std::sin(a), std::cos(a));
      nodes.push_back(pos + rot * p);
    }
    pos += rot * p;
    rot = m.convention == Convention::Pcc ? Eigen::Matrix3d(rot * rz(ph) * ry(th) * rz(-ph))
                                          : Eigen::Matrix3d(rot * rz(ph) * ry(th));
  }
  return nodes;
}

// The analytic PCC arc chain (MATH.md section 4), tip only.
Eigen::Vector3d analytic_arc_tip(const RobotModel& m, const Configuration& q) {
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rot = Eigen::Matrix3d::Identity();
  for (int i = 0; i < m.segment_count(); ++i) {
    const double l = m.segments[static_cast<std::size_t>(i)].length_mm + q[3 * i];
    const double th = q[3 * i + 1], ph = q[3 * i + 2];
    const Eigen::Vector3d p = std::abs(th) < 1e-12
                                  ? Eigen::Vector3d(0, 0, l)
                                  : Eigen::Vector3d((l / th) * std::cos(ph) * (1 - std::cos(th)),
                                                    (l / th) * std::sin(ph) * (1 - std::cos(th)),
                                                    (l / th) * std::sin(th));
    pos += rot * p;
    rot = rot * rz(ph) * ry(th) * rz(-ph);
  }
  return pos;
}

TEST(Kinematics, CompensatedRigidLinkChainEqualsAnalyticArc) {
  std::mt19937 rng(20260613);
  const int max_links = sanitized() ? 12 : 50;
  for (int links = 1; links <= max_links; ++links) {
    for (int segments = 1; segments <= 4; ++segments) {
      const RobotModel m = make_robot(segments, links, true);
      for (int trial = 0; trial < 5; ++trial) {
        const Configuration q = random_configuration(m, rng);
        const auto chain = explicit_chain(m, q);
        const Eigen::Vector3d arc = analytic_arc_tip(m, q);
        // The rigid links of the compensated model are chords of the PCC arc
        EXPECT_LE((chain.back() - arc).norm(), 1e-9) << "n=" << links << " N=" << segments;
        EXPECT_LE((tip_position(m, q) - arc).norm(), 1e-9) << "n=" << links << " N=" << segments;
        const auto nodes = link_nodes(m, q);
        ASSERT_EQ(nodes.size(), chain.size());
        for (std::size_t k = 0; k < nodes.size(); ++k)
          EXPECT_LE((nodes[k] - chain[k]).norm(), 1e-9);
      }
    }
  }
}

TEST(Kinematics, UncompensatedClosedFormEqualsLinkByLinkSum) {
  std::mt19937 rng(7);
  for (int links : {1, 2, 3, 6, 10, 37}) {
    for (Convention conv : {Convention::Pcc, Convention::Paper}) {
      const RobotModel m = make_robot(3, links, false, conv);
      for (int trial = 0; trial < 10; ++trial) {
        const Configuration q = random_configuration(m, rng);
        const auto chain = explicit_chain(m, q);
        EXPECT_LE((tip_position(m, q) - chain.back()).norm(), 1e-9);
        const auto nodes = link_nodes(m, q);
        ASSERT_EQ(nodes.size(), chain.size());
        for (std::size_t k = 0; k < nodes.size(); ++k)
          EXPECT_LE((nodes[k] - chain[k]).norm(), 1e-9);
        // Without compensation the chord sum is L + dL and the arc is longer by c(theta, n)
        for (int s = 0; s < 3; ++s) {
          const double L = m.segments[static_cast<std::size_t>(s)].length_mm;
          EXPECT_NEAR(chord_length_mm(m, q, s), L + q[3 * s], 1e-12);
          EXPECT_GE(arc_length_mm(m, q, s), chord_length_mm(m, q, s));
        }
      }
    }
  }
}

TEST(Kinematics, ChordSumIsShorterThanArcWithCompensation) {
  const RobotModel m = make_robot(1, 6, true);
  Configuration q(3);
  q << 2.0, 1.2, 0.3;
  const double l = 52.0;
  EXPECT_NEAR(arc_length_mm(m, q, 0), l, 1e-12);
  // chord of the arc over theta/n, times n
  const double chord = 6 * 2.0 * (l / 1.2) * std::sin(1.2 / 12.0);
  EXPECT_NEAR(chord_length_mm(m, q, 0), chord, 1e-12);
}

TEST(Kinematics, StraightSegmentPointsAlongBaseAxis) {
  const RobotModel m = make_robot(2, 6, true);
  Configuration q = Configuration::Zero(6);
  q[0] = 1.5;
  q[2] = 0.7;  // phi is irrelevant at theta = 0
  EXPECT_LE((tip_position(m, q) - Eigen::Vector3d(0, 0, 50 + 1.5 + 60)).norm(), 1e-12);
  EXPECT_LE((tip_rotation(m, q) - Eigen::Matrix3d::Identity()).norm(), 1e-12);
}

TEST(Kinematics, BackbonePointsLieOnTheArcs) {
  std::mt19937 rng(11);
  const RobotModel m = make_robot(3, 4, true);
  const Configuration q = random_configuration(m, rng);
  const auto pts = backbone_points(m, q, 20);
  ASSERT_EQ(pts.size(), 1u + 3u * 20u);
  EXPECT_LE((pts.back() - analytic_arc_tip(m, q)).norm(), 1e-9);
  // Midpoint of segment 1: the arc tip of half its length and half its angle
  Configuration half = q.head(3);
  half[0] = 0.5 * (50.0 + q[0]) - 50.0;
  half[1] = 0.5 * q[1];
  EXPECT_LE((pts[10] - analytic_arc_tip(make_robot(1, 4, true), half)).norm(), 1e-9);
  // Segment ends coincide with the link nodes' segment ends
  const auto nodes = link_nodes(m, q);
  for (int s = 1; s <= 3; ++s)
    EXPECT_LE(
        (pts[static_cast<std::size_t>(20 * s)] - nodes[static_cast<std::size_t>(4 * s)]).norm(),
        1e-9);
}

TEST(Kinematics, PlanarRobotBendsPositiveThetaTowardPlusY) {
  const RobotModel m = make_robot(1, 6, true, Convention::Pcc, 2);
  Configuration q(3);
  const double th = 0.8, l = 50.0 + 2.0;
  q << 2.0, th, 0.0;
  const Eigen::Vector3d expected(l * std::sin(th) / th, l * (1 - std::cos(th)) / th, 0.0);
  EXPECT_LE((tip_position(m, q) - expected).norm(), 1e-12);
  q[1] = -th;
  EXPECT_LE((tip_position(m, q) - Eigen::Vector3d(expected.x(), -expected.y(), 0)).norm(), 1e-12);
  // Tip frame: Rz(theta), its x axis the tangent
  EXPECT_LE((tip_rotation(m, q) - rz(-th)).norm(), 1e-12);
  for (const auto& p : link_nodes(m, q)) EXPECT_EQ(p.z(), 0.0);
}

TEST(Kinematics, PlanarTwoSegmentsMatchHandComputation) {
  // Two straight-then-quarter segments: segment 1 straight along +X (60 mm), segment 2 a quarter
  // circle of length 40*pi/2 bending toward +Y: tip at (60 + 40, 40).
  RobotModel m = make_robot(2, 6, true, Convention::Pcc, 2);
  m.segments[0].length_mm = 60.0;
  m.segments[1].length_mm = 20.0 * kPi;
  Configuration q = Configuration::Zero(6);
  q[4] = kPi / 2;
  EXPECT_LE((tip_position(m, q) - Eigen::Vector3d(100.0, 40.0, 0.0)).norm(), 1e-12);
}

// forward_kinematics.m of MahboubehKeyvanara/Inverse-Kinematics-of-Soft-Robots, transcribed:
// S per segment = [dL per link (mm), half link angle (deg), phi (deg)]; L = link length (mm);
// alpha = prod_{k<j} rotz(phi_k) roty(2 n a_k); tip = sum_j (L + dL_j) alpha_j [cosd(phi) sum
// sind((2i-1)a), ...].
Eigen::Vector3d matlab_forward_kinematics(const std::vector<double>& S, int num_link, int numseg,
                                          double L) {
  Eigen::Vector3d tip = Eigen::Vector3d::Zero();
  for (int j = 1; j <= numseg; ++j) {
    Eigen::Matrix3d alpha = Eigen::Matrix3d::Identity();
    for (int k = 1; k <= j - 1; ++k)
      alpha = alpha * rz(S[static_cast<std::size_t>(3 * k - 1)] * kDeg) *
              ry(2 * num_link * S[static_cast<std::size_t>(3 * k - 2)] * kDeg);
    double ss = 0, sc = 0;
    const double a = S[static_cast<std::size_t>(3 * j - 2)],
                 ph = S[static_cast<std::size_t>(3 * j - 1)];
    for (int i = 1; i <= num_link; ++i) {
      ss += std::sin((2 * i - 1) * a * kDeg);
      sc += std::cos((2 * i - 1) * a * kDeg);
    }
    tip += (L + S[static_cast<std::size_t>(3 * j - 3)]) * alpha *
           Eigen::Vector3d(std::cos(ph * kDeg) * ss, std::sin(ph * kDeg) * ss, sc);
  }
  return tip;
}

RobotModel authors_robot(Convention conv) {
  RobotModel m = make_robot(3, 6, false, conv);
  for (auto& s : m.segments) s.length_mm = 65.0;
  return m;
}

TEST(Kinematics, PaperConventionReproducesHandDerivedAuthorsFk) {
  // Segment 1 bends 90 deg in the plane phi = 90 deg, n = 6, L = 65: its tip is k (0, 1, 1) with
  // k = (65/6) sin^2(45 deg)/sin(7.5 deg) = (65/6) sin(90 deg)/(2 sin(7.5 deg)).
  const double k = (65.0 / 6.0) * 0.5 / std::sin(7.5 * kDeg);
  Configuration q = Configuration::Zero(9);
  q[1] = 90 * kDeg;
  q[2] = 90 * kDeg;
  // Segments 2, 3 straight: they continue along the tip tangent +y, 130 mm
  for (Convention conv : {Convention::Paper, Convention::Pcc})
    EXPECT_LE((tip_position(authors_robot(conv), q) - Eigen::Vector3d(0, k + 130, k)).norm(), 1e-9);
  // Segment 2 also bends 90 deg with phi = 0, local tip k (1, 0, 1). Authors: the frame
  // Rz(90)Ry(90) maps it to k (0, 1, -1); segment 3 runs straight along Rz(90)Ry(180) e_z = -z.
  q[4] = 90 * kDeg;
  q[5] = 0.0;
  EXPECT_LE(
      (tip_position(authors_robot(Convention::Paper), q) - Eigen::Vector3d(0, 2 * k, -65)).norm(),
      1e-9);
  // PCC: segment 2's tip k (1, 1, 0) after k (0, 1, 1); its tangent is then +x: segment 3 adds 65 x
  EXPECT_LE(
      (tip_position(authors_robot(Convention::Pcc), q) - Eigen::Vector3d(k + 65, 2 * k, k)).norm(),
      1e-9);
}

TEST(Kinematics, PaperConventionEqualsTranscribedAuthorsCode) {
  std::mt19937 rng(3);
  const RobotModel m = authors_robot(Convention::Paper);
  std::uniform_real_distribution<double> dl(-65.0 / 60, 65.0 / 60), a(-140.0 / 12, 140.0 / 12),
      ph(-180, 180);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<double> S(9);
    Configuration q(9);
    for (int j = 0; j < 3; ++j) {
      S[3 * j] = dl(rng);
      S[3 * j + 1] = a(rng);
      S[3 * j + 2] = ph(rng);
      // Our variables: segment extension n dL, total bend 2 n a, phi in rad
      q[3 * j] = 6 * S[3 * j];
      q[3 * j + 1] = 12 * S[3 * j + 1] * kDeg;
      q[3 * j + 2] = S[3 * j + 2] * kDeg;
    }
    EXPECT_LE((tip_position(m, q) - matlab_forward_kinematics(S, 6, 3, 65.0 / 6)).norm(), 1e-9);
  }
}

TEST(Kinematics, CostOfTipIsFlatInLinkCountAndResultIndependentOfNWithCompensation) {
  std::mt19937 rng(5);
  const RobotModel m1 = make_robot(2, 1, true);
  const RobotModel m1000 = make_robot(2, 1000, true);
  const Configuration q = random_configuration(m1, rng);
  EXPECT_LE((tip_position(m1, q) - tip_position(m1000, q)).norm(), 1e-9);
}

TEST(Kinematics, WrongConfigurationSizeIsAProgrammerError) {
  const RobotModel m = make_robot(2, 6, true);
  EXPECT_THROW(tip_position(m, Configuration::Zero(3)), std::logic_error);
}

}  // namespace
}  // namespace softik::core
