// The IK's global fallback: the two failing cases, random smooth reachable paths, the
// global closest posture for targets outside the workspace (against dense sampling), and the
// local solve left bitwise untouched where the fallback does not run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <string>

#include "core/ik_global.hpp"
#include "core/ik_solver.hpp"
#include "core/kinematics.hpp"
#include "ik_test_paths.hpp"

namespace softik::core {
namespace {

using test_paths::PosturePath;
using test_paths::smooth_posture_path;
using test_paths::SplitMix64;

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

bool sanitized() { return std::getenv("SOFTIK_SANITIZED") != nullptr; }
int scaled(int n) { return sanitized() ? std::max(10, n / 8) : n; }

IkConfig options(IkSolverKind solver, GlobalSearch global) {
  IkConfig o;
  o.solver = solver;
  o.global = global;
  return o;
}

// Every point reached, in bounds, and consistent with forward kinematics.
void expect_all_reached(const RobotModel& m, const IkTrack& track, const std::string& what) {
  int failed = 0;
  for (const IkPoint& p : track.points) {
    ASSERT_TRUE(p.q.allFinite()) << what;
    const double error = (tip_position(m, p.q) - p.target_mm).norm();
    if (!(p.converged && error <= 1e-9 && p.reason == IkReason::Converged)) {
      if (failed < 5)
        ADD_FAILURE() << what << ": t = " << p.t_s << " error " << error << " reason "
                      << to_string(p.reason);
      ++failed;
    }
    for (int i = 0; i < m.segment_count(); ++i) {
      const SegmentSpec& s = m.segments[static_cast<std::size_t>(i)];
      EXPECT_GE(p.q[3 * i], s.extension_min_mm - 1e-12) << what;
      EXPECT_LE(p.q[3 * i], s.extension_max_mm + 1e-12) << what;
      EXPECT_GE(p.q[3 * i + 1], s.bending_min_rad - 1e-12) << what;
      EXPECT_LE(p.q[3 * i + 1], s.bending_max_rad + 1e-12) << what;
    }
  }
  EXPECT_EQ(failed, 0) << what << ": " << failed << " of " << track.points.size()
                       << " points missed";
}

int unconverged(const IkTrack& track) {
  int n = 0;
  for (const IkPoint& p : track.points) n += !p.converged;
  return n;
}

// The R_d sequence: every point in [0, 1)^d; in 1D and 2D its discrepancy is far below that of
// uniform random points (which spread by ~1/sqrt(N)); in 2D and 6D its first 64 points keep
// about twice the smallest mutual distance random points would (measured: 0.079 and 0.40 for
// R_d against ~0.01 and ~0.19 for random points).
TEST(IkGlobal, LowDiscrepancyPointsSpreadEvenlyAndApart) {
  for (int dim : {1, 2, 6, 12, 18}) {
    std::vector<double> x(static_cast<std::size_t>(dim));
    for (long k = 0; k < 4096; ++k) {
      low_discrepancy_point(k, dim, x.data());
      for (double v : x) {
        ASSERT_GE(v, 0.0);
        ASSERT_LT(v, 1.0);
      }
    }
  }
  // Star discrepancy of each coordinate (1D, 2D): max over a of |#{x < a} / N - a|
  for (int dim : {1, 2}) {
    const int n = 1024;
    std::vector<std::vector<double>> coord(static_cast<std::size_t>(dim));
    std::vector<double> x(static_cast<std::size_t>(dim));
    for (long k = 0; k < n; ++k) {
      low_discrepancy_point(k, dim, x.data());
      for (int j = 0; j < dim; ++j)
        coord[static_cast<std::size_t>(j)].push_back(x[static_cast<std::size_t>(j)]);
    }
    for (auto& c : coord) {
      std::sort(c.begin(), c.end());
      double d = 0.0;
      for (int i = 0; i < n; ++i)
        d = std::max({d, std::abs((i + 1.0) / n - c[static_cast<std::size_t>(i)]),
                      std::abs(static_cast<double>(i) / n - c[static_cast<std::size_t>(i)])});
      EXPECT_LT(d, 0.006) << dim;
    }
  }
  // Two-dimensional boxes [0, a) x [0, b): counts within a few points of 1024 a b
  std::vector<double> p(2);
  for (double a : {0.3, 0.5, 0.77})
    for (double b : {0.2, 0.6}) {
      int inside = 0;
      for (long k = 0; k < 1024; ++k) {
        low_discrepancy_point(k, 2, p.data());
        inside += p[0] < a && p[1] < b;
      }
      EXPECT_NEAR(inside, 1024 * a * b, 5.0);
    }
  // Smallest mutual distance of the first 64 points
  for (auto [dim, bound] : {std::pair{2, 0.06}, std::pair{6, 0.35}}) {
    std::vector<Eigen::VectorXd> pts;
    for (long k = 0; k < 64; ++k) {
      Eigen::VectorXd v(dim);
      low_discrepancy_point(k, dim, v.data());
      pts.push_back(v);
    }
    double closest = 1e300;
    for (std::size_t a = 0; a < pts.size(); ++a)
      for (std::size_t b = 0; b < a; ++b) closest = std::min(closest, (pts[a] - pts[b]).norm());
    EXPECT_GT(closest, bound) << dim;
  }
}

// The first case: a smooth path of 500 points from in-bounds postures of four planar
// segments (64.4 mm, extension [-6, 6] mm, bending [-120, 120] deg, 4 links).
TEST(IkGlobal, FourPlanarSegmentsWideBendingReachEveryPointOfASmoothReachablePath) {
  const RobotModel m = test_paths::four_planar_wide();
  const PosturePath gen = smooth_posture_path(m, scaled(500), test_paths::kFourPlanarSeed);
  for (IkSolverKind solver : {IkSolverKind::Sqp, IkSolverKind::Dls}) {
    const IkTrack local = solve_track(m, options(solver, GlobalSearch::Off), gen.path);
    if (!sanitized()) {
      EXPECT_GT(unconverged(local), 20)
          << to_string(solver) << ": the local method alone should miss this path";
    }
    const IkTrack track = solve_track(m, options(solver, GlobalSearch::Auto), gen.path);
    expect_all_reached(m, track, std::string("4 planar ") + to_string(solver));
    int fallback = 0;
    for (const IkPoint& p : track.points) fallback += p.restarts > 0;
    if (!sanitized()) {
      EXPECT_GT(fallback, 0);  // (the sanitizers' shorter path may not need it)
    }
    EXPECT_LT(fallback, static_cast<int>(track.points.size()) / 4)
        << "the fallback should be the exception";
  }
}

// The second case: three planar segments (45 mm, extension +-4.5 mm, bending +-140 deg)
// whose first waypoint (120, 0) mm lies 1.5 mm inside the straight posture's reach: only an
// S-bend gets there from the straight start.
TEST(IkGlobal, SBendFromTheStraightStartReachesAnAxialWaypoint) {
  const RobotModel m = test_paths::planar_robot(3, 45.0, 4.5, 140.0);
  Trajectory path;
  for (int k = 0; k <= 40; ++k) {
    const double s = k / 40.0;
    path.t_s.push_back(s);
    path.p_mm.push_back(Eigen::Vector3d(120.0 - 20.0 * s, 35.0 * std::sin(0.5 * kPi * s), 0.0));
  }
  for (IkSolverKind solver : {IkSolverKind::Sqp, IkSolverKind::Dls}) {
    const IkTrack local = solve_track(m, options(solver, GlobalSearch::Off), path);
    EXPECT_FALSE(local.points[0].converged)
        << to_string(solver) << ": the straight start should stall";
    const IkTrack track = solve_track(m, options(solver, GlobalSearch::Auto), path);
    expect_all_reached(m, track, std::string("S-bend ") + to_string(solver));
    EXPECT_GT(track.points[0].restarts, 0);
    // An S-bend: the bends change sign along the robot
    const Configuration& q = track.points[0].q;
    EXPECT_TRUE(q[1] * q[4] < 0.0 || q[4] * q[7] < 0.0) << q.transpose();
  }
}

struct RandomRobot {
  int segments, dimension;
};

RobotModel wide_robot(const RandomRobot& r, std::uint64_t seed) {
  SplitMix64 rng{seed};
  RobotModel m;
  m.dimension = r.dimension;
  m.links = 2 + static_cast<int>(rng.next() % 6);
  for (int i = 0; i < r.segments; ++i) {
    SegmentSpec s;
    s.length_mm = rng.uniform(40.0, 80.0);
    s.extension_min_mm = -0.2 * s.length_mm;
    s.extension_max_mm = 0.2 * s.length_mm;
    s.bending_min_rad = r.dimension == 2 ? -150 * kDeg : 0.0;
    s.bending_max_rad = 150 * kDeg;
    m.segments.push_back(s);
  }
  return m;
}

TEST(IkGlobal, RandomSmoothReachablePathsReachEveryPointIn2dAnd3dWithTwoToSixSegments) {
  int fallback_points = 0;
  for (int dimension : {2, 3})
    for (int segments = 2; segments <= 6; ++segments) {
      const std::uint64_t seed = 1000 * dimension + segments;
      const RobotModel m = wide_robot({segments, dimension}, seed);
      const PosturePath gen = smooth_posture_path(m, scaled(200), seed, 1.5);
      const IkTrack track =
          solve_track(m, options(IkSolverKind::Sqp, GlobalSearch::Auto), gen.path);
      expect_all_reached(
          m, track, std::to_string(dimension) + "D, " + std::to_string(segments) + " segments");
      for (const IkPoint& p : track.points) fallback_points += p.restarts > 0;
    }
  EXPECT_GT(fallback_points, 0) << "the paths should need the fallback somewhere";
}

// Dense sampling: the best of `samples` in-bounds postures (deterministic), refined by the local
// closest-posture solve from there. Returns its distance to the target (mm).
double sampled_closest_mm(const RobotModel& m, const Eigen::Vector3d& target, int samples) {
  SplitMix64 rng{42};
  Configuration best, q(3 * m.segment_count());
  double best_error = 1e300;
  for (int k = 0; k < samples; ++k) {
    for (int i = 0; i < m.segment_count(); ++i) {
      const SegmentSpec& s = m.segments[static_cast<std::size_t>(i)];
      q[3 * i] = rng.uniform(s.extension_min_mm, s.extension_max_mm);
      q[3 * i + 1] = rng.uniform(s.bending_min_rad, s.bending_max_rad);
      q[3 * i + 2] = m.planar() ? 0.0 : rng.uniform(-kPi, kPi);
    }
    const double e = (tip_position(m, q) - target).norm();
    if (e < best_error) {
      best_error = e;
      best = q;
    }
  }
  Trajectory one;
  one.t_s = {0.0};
  one.p_mm = {target};
  const IkTrack refined = solve_track(m, options(IkSolverKind::Sqp, GlobalSearch::Off), one, best);
  return std::min(best_error, refined.points[0].error_mm);
}

TEST(IkGlobal, OutsideTheWorkspaceTheClosestPostureIsTheGlobalClosest) {
  RobotModel spatial = wide_robot({2, 3}, 7);
  for (auto& s : spatial.segments) s.bending_max_rad = 120 * kDeg;
  RobotModel planar = wide_robot({3, 2}, 8);
  for (auto& s : planar.segments) {
    s.bending_min_rad = -100 * kDeg;
    s.bending_max_rad = 100 * kDeg;
  }
  struct Target {
    const RobotModel* robot;
    Eigen::Vector3d p;
  };
  const Target targets[] = {{&spatial, {0, 0, -80}},     {&spatial, {0, 0, 500}},
                            {&spatial, {300, -100, 20}}, {&spatial, {-250, 60, 0}},
                            {&planar, {-150, 0, 0}},     {&planar, {-200, 10, 0}},
                            {&planar, {400, 300, 0}},    {&planar, {-60, -180, 0}}};
  const int samples = sanitized() ? 10000 : 100000;
  int local_worse = 0;  // targets where the local method alone misses the global closest
  for (const Target& t : targets) {
    const double reference = sampled_closest_mm(*t.robot, t.p, samples);
    ASSERT_GT(reference, 1e-3) << "target " << t.p.transpose()
                               << " should be outside the workspace";
    Trajectory one;
    one.t_s = {0.0};
    one.p_mm = {t.p};
    for (IkSolverKind solver : {IkSolverKind::Sqp, IkSolverKind::Dls}) {
      const IkPoint p = solve_track(*t.robot, options(solver, GlobalSearch::Auto), one).points[0];
      EXPECT_FALSE(p.converged);
      EXPECT_EQ(p.reason, IkReason::OutsideWorkspace)
          << to_string(p.reason) << " " << to_string(solver) << " target " << t.p.transpose()
          << " q " << p.q.transpose();
      EXPECT_LE(p.error_mm, reference + 1e-6) << to_string(solver) << " target " << t.p.transpose();
      EXPECT_NEAR(p.error_mm, (tip_position(*t.robot, p.q) - t.p).norm(), 1e-12);
    }
    local_worse += solve_track(*t.robot, options(IkSolverKind::Sqp, GlobalSearch::Off), one)
                       .points[0]
                       .error_mm > reference + 1e-3;
  }
  EXPECT_GT(local_worse, 0);
}

// Paths the local solve handles alone: auto (no fallback triggered) gives the very same bits.
TEST(IkGlobal, WithoutTheFallbackTriggeredAutoReturnsTheLocalSolvesPosturesBitwise) {
  struct Case {
    RobotModel robot;
    Trajectory path;
    SecondaryTask secondary;
  };
  std::vector<Case> cases;
  {
    RobotModel m;
    m.segments.assign(1, SegmentSpec{});
    TrajectoryConfig spec;
    spec.points = scaled(300);
    cases.push_back({m, sample_trajectory(spec).value(), SecondaryTask::None});
  }
  for (int segments : {2, 3}) {
    RobotModel m = wide_robot({segments, 3}, 50 + segments);
    for (auto& s : m.segments) s.bending_max_rad = 90 * kDeg;
    cases.push_back(
        {m, smooth_posture_path(m, scaled(300), 60 + segments, 1.0).path, SecondaryTask::None});
  }
  {
    RobotModel m = test_paths::four_planar_wide();
    for (auto& s : m.segments) {
      s.bending_min_rad = -60 * kDeg;
      s.bending_max_rad = 60 * kDeg;
    }
    cases.push_back(
        {m, smooth_posture_path(m, scaled(300), 77, 1.0).path, SecondaryTask::TipAngle});
  }
  int compared = 0;
  for (const Case& c : cases)
    for (IkSolverKind solver : {IkSolverKind::Sqp, IkSolverKind::Dls}) {
      IkConfig off = options(solver, GlobalSearch::Off),
               autom = options(solver, GlobalSearch::Auto);
      off.secondary = autom.secondary = c.secondary;
      const IkTrack a = solve_track(c.robot, off, c.path);
      const IkTrack b = solve_track(c.robot, autom, c.path);
      ASSERT_EQ(a.points.size(), b.points.size());
      for (std::size_t k = 0; k < a.points.size(); ++k) {
        if (b.points[k].restarts > 0) break;  // from here on the two may differ
        ++compared;
        for (int j = 0; j < a.points[k].q.size(); ++j)
          ASSERT_EQ(a.points[k].q[j], b.points[k].q[j]) << "point " << k;
        ASSERT_EQ(a.points[k].error_mm, b.points[k].error_mm);
        ASSERT_EQ(a.points[k].iterations, b.points[k].iterations);
      }
    }
  EXPECT_GT(compared, 8 * scaled(300) * 9 / 10);  // nearly every point compared
}

TEST(IkGlobal, AlwaysReachesEveryPointAndNeverMovesFartherThanTheLocalSolve) {
  const RobotModel m = wide_robot({3, 3}, 91);
  const PosturePath gen = smooth_posture_path(m, scaled(60), 92, 1.0);
  const IkTrack local = solve_track(m, options(IkSolverKind::Sqp, GlobalSearch::Off), gen.path);
  const IkTrack always = solve_track(m, options(IkSolverKind::Sqp, GlobalSearch::Always), gen.path);
  expect_all_reached(m, always, "always");
  for (const IkPoint& p : always.points) EXPECT_GT(p.restarts, 0);
  // The first point: both start from the rest posture; the chosen one is at least as near
  ik_detail::Layout layout(m);
  Eigen::VectorXd rest(layout.m), xa(layout.m), xl(layout.m);
  layout.to_x(Configuration::Zero(9), &rest);
  layout.to_x(always.points[0].q, &xa);
  layout.to_x(local.points[0].q, &xl);
  if (local.points[0].converged) {
    EXPECT_LE(ik_detail::posture_distance(layout, xa, rest),
              ik_detail::posture_distance(layout, xl, rest) + 1e-9);
  }
}

TEST(IkGlobal, ValidationRejectsANegativeBudget) {
  RobotModel m;
  m.segments.assign(2, SegmentSpec{});
  IkConfig o;
  o.restarts = -1;
  EXPECT_FALSE(validate_ik(m, o).ok());
  o.restarts = 0;
  EXPECT_TRUE(validate_ik(m, o).ok());
  o.restart_solutions = 0;
  EXPECT_FALSE(validate_ik(m, o).ok());
}

}  // namespace
}  // namespace softik::core
