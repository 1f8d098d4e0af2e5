// IK along trajectories: closed-form oracle, reachable targets from random in-bounds postures,
// bounds, secondary task priority, unreachable targets, the phi wrap and the theta = 0 singularity.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <numbers>
#include <random>

#include "core/ik_solver.hpp"
#include "core/jacobian.hpp"
#include "core/kinematics.hpp"

namespace softik::core {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

bool sanitized() { return std::getenv("SOFTIK_SANITIZED") != nullptr; }
int scaled(int n) { return sanitized() ? std::max(10, n / 8) : n; }

RobotModel single_segment(int links = 6) {
  RobotModel m;
  m.links = links;
  m.segments.push_back(SegmentSpec{});  // 64.4 mm, dL [-6.44, 6.44], theta [0, 140 deg]
  return m;
}

RobotModel multi_segment(int segments, int dimension, Convention conv, double bend_deg) {
  RobotModel m;
  m.dimension = dimension;
  m.convention = conv;
  for (int i = 0; i < segments; ++i) {
    SegmentSpec s;
    s.length_mm = 65.0 - 5.0 * i;
    s.extension_min_mm = -0.1 * s.length_mm;
    s.extension_max_mm = 0.1 * s.length_mm;
    s.bending_min_rad = dimension == 2 ? -bend_deg * kDeg : 0.0;
    s.bending_max_rad = bend_deg * kDeg;
    m.segments.push_back(s);
  }
  return m;
}

void expect_in_bounds(const RobotModel& m, const IkTrack& track) {
  for (const IkPoint& p : track.points) {
    ASSERT_EQ(p.q.size(), 3 * m.segment_count());
    ASSERT_TRUE(p.q.allFinite());
    for (int i = 0; i < m.segment_count(); ++i) {
      const SegmentSpec& s = m.segments[static_cast<std::size_t>(i)];
      EXPECT_GE(p.q[3 * i], s.extension_min_mm - 1e-12);
      EXPECT_LE(p.q[3 * i], s.extension_max_mm + 1e-12);
      EXPECT_GE(p.q[3 * i + 1], s.bending_min_rad - 1e-12);
      EXPECT_LE(p.q[3 * i + 1], s.bending_max_rad + 1e-12);
      if (m.planar()) {
        EXPECT_EQ(p.q[3 * i + 2], 0.0);
      }
    }
  }
}

// The reported tip and error agree with FK of the reported configuration.
void expect_consistent(const RobotModel& m, const IkTrack& track) {
  for (const IkPoint& p : track.points) {
    const Eigen::Vector3d tip = tip_position(m, p.q);
    EXPECT_LE((tip - p.tip_mm).norm(), 1e-9);
    EXPECT_NEAR(p.error_mm, (p.target_mm - tip).norm(), 1e-9);
    EXPECT_GE(p.solve_us, 0.0);
  }
}

// A smooth random walk through in-bounds postures (reflecting at the bounds), and its tips.
Trajectory random_walk_path(const RobotModel& m, int points, std::mt19937& rng, double step,
                            std::vector<Configuration>* postures = nullptr) {
  Trajectory path;
  Configuration q = Configuration::Zero(3 * m.segment_count());
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < m.segment_count(); ++i) {
    const SegmentSpec& s = m.segments[static_cast<std::size_t>(i)];
    q[3 * i] = s.extension_min_mm + u(rng) * (s.extension_max_mm - s.extension_min_mm);
    q[3 * i + 1] = s.bending_min_rad + u(rng) * (s.bending_max_rad - s.bending_min_rad);
    q[3 * i + 2] = m.planar() ? 0.0 : (2 * u(rng) - 1) * kPi;
  }
  std::normal_distribution<double> n(0.0, step);
  for (int k = 0; k < points; ++k) {
    for (int i = 0; i < m.segment_count(); ++i) {
      const SegmentSpec& s = m.segments[static_cast<std::size_t>(i)];
      const auto reflect = [](double v, double lo, double hi) {
        if (v < lo) v = 2 * lo - v;
        if (v > hi) v = 2 * hi - v;
        return std::clamp(v, lo, hi);
      };
      q[3 * i] =
          reflect(q[3 * i] + n(rng) * s.length_mm * 0.05, s.extension_min_mm, s.extension_max_mm);
      q[3 * i + 1] = reflect(q[3 * i + 1] + n(rng), s.bending_min_rad, s.bending_max_rad);
      if (!m.planar()) q[3 * i + 2] += n(rng);
    }
    if (postures) postures->push_back(q);
    path.t_s.push_back(0.01 * k);
    path.p_mm.push_back(tip_position(m, q));
  }
  return path;
}

IkConfig options_for(IkSolverKind solver) {
  IkConfig o;
  o.solver = solver;
  return o;
}

TEST(IkSolver, SingleSegmentIkEqualsClosedFormForEverySolver) {
  const RobotModel m = single_segment();
  TrajectoryConfig spec;  // the rose flower, 25 mm at z = 60
  spec.points = scaled(400);
  const Trajectory path = sample_trajectory(spec).value();
  for (IkSolverKind solver : {IkSolverKind::Sqp, IkSolverKind::Dls, IkSolverKind::Analytic}) {
    const IkTrack track = solve_track(m, options_for(solver), path);
    ASSERT_EQ(track.points.size(), path.size());
    expect_in_bounds(m, track);
    expect_consistent(m, track);
    for (const IkPoint& p : track.points) {
      EXPECT_TRUE(p.converged) << to_string(solver) << " t=" << p.t_s << " err=" << p.error_mm;
      EXPECT_LE(p.error_mm, 1e-9);
      // Oracle: MATH.md section 4, independently: theta = 2 atan2(r, z), l = R theta
      const double r = std::hypot(p.target_mm.x(), p.target_mm.y()), z = p.target_mm.z();
      const double theta = r < 1e-12 ? 0.0 : 2 * std::atan2(r, z);
      const double l = r < 1e-12 ? z : (r * r + z * z) / (2 * r) * theta;
      EXPECT_NEAR(p.q[0], l - 64.4, 1e-7) << to_string(solver);
      EXPECT_NEAR(p.q[1], theta, 1e-7) << to_string(solver);
      if (theta > 1e-6) {
        const double dphi =
            std::remainder(p.q[2] - std::atan2(p.target_mm.y(), p.target_mm.x()), 2 * kPi);
        EXPECT_NEAR(dphi, 0.0, 1e-7) << to_string(solver);
      }
    }
  }
}

TEST(IkSolver, ClosedFormInvertsForwardKinematicsWithAndWithoutCompensation) {
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> dl(-6, 6), th(0.01, 2.4), ph(-kPi, kPi);
  for (bool compensate : {true, false}) {
    RobotModel m = single_segment(6);
    m.compensate_drift = compensate;
    for (int k = 0; k < 50; ++k) {
      Configuration q(3), qc;
      q << dl(rng), th(rng), ph(rng);
      ASSERT_TRUE(closed_form_ik(m, tip_position(m, q), q[2] + 0.1, &qc));
      EXPECT_LE((qc - q).norm(), 1e-9);
    }
  }
  // Planar, signed theta
  RobotModel p = single_segment(6);
  p.dimension = 2;
  p.segments[0].bending_min_rad = -2.4;
  Configuration q(3), qc;
  q << 3.0, -1.1, 0.0;
  ASSERT_TRUE(closed_form_ik(p, tip_position(p, q), 0.0, &qc));
  EXPECT_LE((qc - q).norm(), 1e-9);
}

struct MultiCase {
  const char* name;
  int segments, dimension;
  Convention conv;
  double bend_deg;
};

TEST(IkSolver, MultiSegmentIkReachesRandomReachableTargetsOnEveryPoint) {
  const MultiCase cases[] = {{"2seg-3d", 2, 3, Convention::Pcc, 140},
                             {"3seg-paper", 3, 3, Convention::Paper, 140},
                             {"4seg-planar", 4, 2, Convention::Pcc, 60}};
  for (const MultiCase& c : cases) {
    const RobotModel m = multi_segment(c.segments, c.dimension, c.conv, c.bend_deg);
    std::mt19937 rng(1234);
    const Trajectory path = random_walk_path(m, scaled(300), rng, 0.02);
    for (IkSolverKind solver : {IkSolverKind::Sqp, IkSolverKind::Dls}) {
      const IkTrack track = solve_track(m, options_for(solver), path);
      expect_in_bounds(m, track);
      expect_consistent(m, track);
      int failed = 0;
      for (const IkPoint& p : track.points) failed += !(p.converged && p.error_mm <= 1e-9);
      EXPECT_EQ(failed, 0) << c.name << " " << to_string(solver);
    }
  }
}

TEST(IkSolver, IndependentRandomTargetsAreReachedFromTheRestPosture) {
  // Each target alone (no useful warm start), generated from a random in-bounds posture
  const RobotModel m = multi_segment(2, 3, Convention::Pcc, 120);
  std::mt19937 rng(77);
  for (IkSolverKind solver : {IkSolverKind::Sqp, IkSolverKind::Dls}) {
    int failed = 0;
    for (int k = 0; k < scaled(60); ++k) {
      const Trajectory one = random_walk_path(m, 1, rng, 0.0);
      const IkTrack track = solve_track(m, options_for(solver), one);
      expect_in_bounds(m, track);
      failed += !track.points[0].converged;
    }
    EXPECT_EQ(failed, 0) << to_string(solver);
  }
}

TEST(IkSolver, TipAngleHoldsWhereRedundancyAllows) {
  // Postures of a 4-segment planar robot with sum theta = 30 deg: position and angle feasible
  const RobotModel m = multi_segment(4, 2, Convention::Pcc, 60);
  std::mt19937 rng(5);
  std::vector<Configuration> postures;
  Trajectory raw = random_walk_path(m, scaled(200), rng, 0.02, &postures);
  Trajectory path;
  for (std::size_t k = 0; k < postures.size(); ++k) {
    Configuration q = postures[k];
    const double excess = tip_angle_rad(m, q) - 30 * kDeg;
    // Spread the excess over the segments (stays within +-60 deg for these walks when possible)
    for (int i = 0; i < 4; ++i) q[3 * i + 1] -= excess / 4;
    bool ok = true;
    for (int i = 0; i < 4; ++i) ok = ok && std::abs(q[3 * i + 1]) <= 60 * kDeg;
    if (!ok) continue;
    path.t_s.push_back(raw.t_s[k]);
    path.p_mm.push_back(tip_position(m, q));
  }
  ASSERT_GT(path.size(), 20u);
  for (IkSolverKind solver : {IkSolverKind::Sqp, IkSolverKind::Dls}) {
    IkConfig o = options_for(solver);
    o.secondary = SecondaryTask::TipAngle;
    o.secondary_angle_rad = 30 * kDeg;
    const IkTrack track = solve_track(m, o, path);
    expect_in_bounds(m, track);
    for (const IkPoint& p : track.points) {
      EXPECT_TRUE(p.converged) << to_string(solver) << " err " << p.error_mm;
      EXPECT_TRUE(p.secondary_met) << to_string(solver) << " sec " << p.secondary_error;
      EXPECT_NEAR(tip_angle_rad(m, p.q), 30 * kDeg, 1e-9);
    }
  }
}

TEST(IkSolver, TipAngleYieldsToPositionWhereInfeasible) {
  // Each theta within +-30 deg: a total of 150 deg is impossible; the position still holds
  const RobotModel m = multi_segment(4, 2, Convention::Pcc, 30);
  std::mt19937 rng(6);
  const Trajectory path = random_walk_path(m, scaled(80), rng, 0.02);
  for (IkSolverKind solver : {IkSolverKind::Sqp, IkSolverKind::Dls}) {
    IkConfig o = options_for(solver);
    o.secondary = SecondaryTask::TipAngle;
    o.secondary_angle_rad = 150 * kDeg;
    const IkTrack track = solve_track(m, o, path);
    expect_in_bounds(m, track);
    for (const IkPoint& p : track.points) {
      EXPECT_TRUE(p.converged) << to_string(solver) << " err " << p.error_mm;
      EXPECT_FALSE(p.secondary_met);
      EXPECT_GE(p.secondary_error, 30 * kDeg - 1e-9);  // at most 120 deg reachable
      EXPECT_NEAR(p.secondary_error, std::abs(150 * kDeg - tip_angle_rad(m, p.q)), 1e-12);
    }
  }
}

TEST(IkSolver, TipDirectionHoldsOnSShapedPostures) {
  // PCC: segment 2 mirroring segment 1 (same theta, phi + pi) keeps the tip pointing along +z
  const RobotModel m = multi_segment(2, 3, Convention::Pcc, 120);
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(0, 1);
  Trajectory path;
  const int n = scaled(150);
  for (int k = 0; k < n; ++k) {
    const double s = static_cast<double>(k) / n;
    Configuration q(6);
    q << 2 * std::sin(3 * s), 0.3 + 0.5 * s, 2 * kPi * s, -1.0, 0.3 + 0.5 * s, 2 * kPi * s + kPi;
    path.t_s.push_back(s);
    path.p_mm.push_back(tip_position(m, q));
  }
  for (IkSolverKind solver : {IkSolverKind::Sqp, IkSolverKind::Dls}) {
    IkConfig o = options_for(solver);
    o.secondary = SecondaryTask::TipDirection;
    o.secondary_direction = Eigen::Vector3d::UnitZ();
    const IkTrack track = solve_track(m, o, path);
    expect_in_bounds(m, track);
    for (const IkPoint& p : track.points) {
      EXPECT_TRUE(p.converged) << to_string(solver) << " err " << p.error_mm;
      EXPECT_TRUE(p.secondary_met) << to_string(solver) << " sec " << p.secondary_error;
      EXPECT_LE((tip_direction(m, p.q) - Eigen::Vector3d::UnitZ()).norm(), 1e-8);
    }
  }
}

TEST(IkSolver, UnreachableTargetGivesClosestPostureFlaggedAndFinite) {
  const RobotModel m = single_segment();
  Trajectory path;
  path.t_s = {0.0, 1.0, 2.0};
  // Straight up beyond reach: the closest posture is straight at full extension (70.84 mm)
  path.p_mm = {{0, 0, 500}, {0, 0, 10}, {0, 0, -100}};
  for (IkSolverKind solver : {IkSolverKind::Sqp, IkSolverKind::Dls, IkSolverKind::Analytic}) {
    const IkTrack track = solve_track(m, options_for(solver), path);
    expect_in_bounds(m, track);
    expect_consistent(m, track);
    for (const IkPoint& p : track.points) {
      EXPECT_FALSE(p.converged) << to_string(solver);
      EXPECT_TRUE(std::isfinite(p.error_mm));
    }
    EXPECT_NEAR(track.points[0].error_mm, 500 - 70.84, 1e-6) << to_string(solver);
    EXPECT_NEAR(track.points[0].q[1], 0.0, 1e-6);
  }
}

TEST(IkSolver, PathCirclingTheBaseAxisDoesNotStall) {
  const RobotModel m = single_segment();
  TrajectoryConfig spec;
  spec.kind = TrajectoryKind::Circle;
  spec.centre_mm = {0, 0, 60};
  spec.radius_mm = 20;
  spec.turns = 3;
  spec.start_deg = 180;  // start at phi = pi: the first step crosses the +-pi seam
  spec.points = scaled(600);
  const Trajectory path = sample_trajectory(spec).value();
  for (IkSolverKind solver : {IkSolverKind::Sqp, IkSolverKind::Dls, IkSolverKind::Analytic}) {
    const IkTrack track = solve_track(m, options_for(solver), path);
    // On a circle about the base axis phi is the polar angle: it advances by one point spacing
    // per point (6 pi / (n - 1)); a stall or a seam jump shows as a step far from that.
    const double spacing = 6 * kPi / static_cast<double>(track.points.size() - 1);
    for (std::size_t k = 0; k < track.points.size(); ++k) {
      EXPECT_TRUE(track.points[k].converged) << to_string(solver) << " point " << k;
      if (k > 0) {
        EXPECT_LT(std::abs(track.points[k].q[2] - track.points[k - 1].q[2]), 1.5 * spacing);
      }
    }
    // phi unwrapped: three turns
    EXPECT_NEAR(track.points.back().q[2] - track.points.front().q[2], 6 * kPi, 1e-6)
        << to_string(solver);
  }
}

TEST(IkSolver, ThetaZeroStartDoesNotTrapAndAxisCrossingsSolve) {
  const RobotModel m = single_segment();
  // From the straight rest posture (theta = 0, phi = 0) to a target bending toward +y, then a
  // line through the base axis (exactly on it at the middle sample)
  Trajectory path;
  path.p_mm.push_back({0, 20, 60});
  for (int k = 0; k <= 20; ++k) path.p_mm.push_back({-10.0 + k, 0, 62});
  path.p_mm.push_back({0, -15, 61});
  for (std::size_t k = 0; k < path.p_mm.size(); ++k)
    path.t_s.push_back(0.1 * static_cast<double>(k));
  for (IkSolverKind solver : {IkSolverKind::Sqp, IkSolverKind::Dls, IkSolverKind::Analytic}) {
    const IkTrack track = solve_track(m, options_for(solver), path);
    expect_in_bounds(m, track);
    for (const IkPoint& p : track.points)
      EXPECT_TRUE(p.converged) << to_string(solver) << " " << p.target_mm.transpose();
  }
  // Multi-segment robot starting straight toward a lateral target
  const RobotModel m3 = multi_segment(3, 3, Convention::Paper, 140);
  Trajectory one;
  one.t_s = {0.0};
  one.p_mm = {{0.0, -60.0, 150.0}};
  for (IkSolverKind solver : {IkSolverKind::Sqp, IkSolverKind::Dls})
    EXPECT_TRUE(solve_track(m3, options_for(solver), one).points[0].converged) << to_string(solver);
}

TEST(IkSolver, ProgressIsReportedAtMostAboutAHundredTimes) {
  const RobotModel m = single_segment();
  TrajectoryConfig spec;
  spec.points = scaled(1150);
  const Trajectory path = sample_trajectory(spec).value();
  IkConfig o = options_for(IkSolverKind::Dls);
  int calls = 0;
  std::size_t last = 0, last_total = 0;
  o.on_progress = [&](std::size_t done, std::size_t total) {
    ++calls;
    EXPECT_GT(done, last);
    last = done;
    last_total = total;
  };
  solve_track(m, o, path);
  EXPECT_LE(calls, 101);
  EXPECT_GE(calls, 1);
  EXPECT_EQ(last, path.size());
  EXPECT_EQ(last_total, path.size());
}

TEST(IkSolver, ValidationRejectsMismatchedOptions) {
  IkConfig o;
  o.solver = IkSolverKind::Analytic;
  EXPECT_FALSE(validate_ik(multi_segment(2, 3, Convention::Pcc, 90), o).ok());
  EXPECT_TRUE(validate_ik(single_segment(), o).ok());
  o.solver = IkSolverKind::Sqp;
  o.secondary = SecondaryTask::TipAngle;
  EXPECT_FALSE(validate_ik(single_segment(), o).ok());
}

}  // namespace
}  // namespace softik::core
