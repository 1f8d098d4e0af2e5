// Microseconds per IK point along a trajectory (warm start from the previous point), per solver.
// Cases mirror scenes/paper (MATH.md section 10), plus the global fallback (issue 11's four planar
// segments with wide bending on a reachable path the local method alone misses) and obstacles
// (two segments around three obstacles). Run:
//   build/release/tests/bench/ik_bench --benchmark_min_time=0.5
// The counter us_per_point is the mean over the whole track; the figure to compare with the
// goals is its median over repetitions (--benchmark_repetitions=5
// --benchmark_report_aggregates_only=true).
#include <benchmark/benchmark.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <string>

#include "core/ik_solver.hpp"
#include "core/trajectory.hpp"
#include "tests/core/ik_test_paths.hpp"

namespace softik::core {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct Case {
  RobotModel robot;
  TrajectoryConfig path;
  IkConfig ik;
  std::optional<Trajectory> points;  // a fixed path instead of `path`
};

SegmentSpec segment(double length, double ext, double bend_min_deg, double bend_max_deg) {
  SegmentSpec s;
  s.length_mm = length;
  s.extension_min_mm = -ext;
  s.extension_max_mm = ext;
  s.bending_min_rad = bend_min_deg * kDeg;
  s.bending_max_rad = bend_max_deg * kDeg;
  return s;
}

// Fig. 4: one 64.4 mm segment, the four-petal rose flower, 1150 points.
Case one_segment(int links) {
  Case c;
  c.robot.links = links;
  c.robot.segments = {segment(64.4, 6.44, 0, 140)};
  c.path.points = 1150;
  return c;
}

// Fig. 5: two segments 3D, x = 25 + 20 cos t, y = 20 sin t, z = 105 + 10 sin 2t.
Case two_segments() {
  Case c;
  c.robot.segments = {segment(64.4, 6.44, 0, 140), segment(64.4, 6.44, 0, 140)};
  c.path.kind = TrajectoryKind::Expression;
  c.path.points = 1000;
  c.path.x_expr = "25 + 20*cos(t)";
  c.path.y_expr = "20*sin(t)";
  c.path.z_expr = "105 + 10*sin(2*t)";
  return c;
}

// The authors' code: three 65 mm segments, paper chaining, their four-petal flower.
Case authors_flower() {
  Case c;
  c.robot.convention = Convention::Paper;
  c.robot.segments = {segment(65, 6.5, 0, 140), segment(65, 6.5, 0, 140), segment(65, 6.5, 0, 140)};
  c.path.flower_style = FlowerStyle::Authors;
  c.path.points = 1000;
  c.path.centre_mm = {100, 100, 100};
  c.path.radius_mm = 30;
  c.path.depth_mm = 15;
  return c;
}

// Fig. 6: four planar segments, circle (175 + 50 cos t, 100 + 50 sin t), tip angle 30 deg.
Case four_planar(bool tip_angle) {
  Case c;
  c.robot.dimension = 2;
  c.robot.segments.assign(4, segment(64.4, 6.44, -90, 90));
  c.path.kind = TrajectoryKind::Expression;
  c.path.points = 500;
  c.path.x_expr = "175 + 50*cos(t)";
  c.path.y_expr = "100 + 50*sin(t)";
  c.path.z_expr = "0";
  if (tip_angle) {
    c.ik.secondary = SecondaryTask::TipAngle;
    c.ik.secondary_angle_rad = 30 * kDeg;
  }
  return c;
}

// Issue 11: four planar segments (64.4 mm, dL [-6, 6] mm, theta [-120, 120] deg, 4 links) on a
// 500-point path made from in-bounds postures; the local method alone misses 81 points in a row.
Case four_planar_wide_fallback() {
  Case c;
  c.robot = test_paths::four_planar_wide();
  c.points = test_paths::smooth_posture_path(c.robot, 500, test_paths::kFourPlanarSeed).path;
  return c;
}

// Two segments (radius 6.5 mm) on a loop behind a sphere, beside a capsule bar and a box,
// clearance 2 mm; 1000 points.
Case two_segment_obstacles() {
  Case c;
  c.robot.radius_mm = 6.5;
  c.robot.segments = {segment(64.4, 6.44, 0, 140), segment(64.4, 6.44, 0, 140)};
  c.ik.obstacles = {Obstacle::sphere({40, 0, 50}, 10.0),
                    Obstacle::capsule({70, -40, 20}, {70, 40, 20}, 4.0),
                    Obstacle::box({-30, 0, 60}, {10, 40, 60})};
  c.ik.clearance_mm = 2.0;
  Trajectory t;
  for (int k = 0; k < 1000; ++k) {
    const double s = 2 * std::numbers::pi * k / 1000;
    t.t_s.push_back(0.01 * k);
    t.p_mm.push_back(Eigen::Vector3d(62.0 + 6.0 * std::cos(s), 25.0 * std::sin(s),
                                     52.0 + 12.0 * std::cos(2 * s)));
  }
  c.points = t;
  return c;
}

void run(benchmark::State& state, Case c, IkSolverKind solver) {
  c.ik.solver = solver;
  const Result<Trajectory> path =
      c.points ? Result<Trajectory>(*c.points) : sample_trajectory(c.path);
  if (!path.ok()) {
    state.SkipWithError(path.error().message.c_str());
    return;
  }
  const Trajectory& p = path.value();
  std::size_t converged = 0, secondary = 0, fallback = 0;
  double max_error = 0.0, min_clearance = std::numeric_limits<double>::infinity();
  for (auto _ : state) {
    IkTrack track = solve_track(c.robot, c.ik, p);
    benchmark::DoNotOptimize(track.points.data());
    converged = secondary = fallback = 0;
    max_error = 0.0;
    min_clearance = std::numeric_limits<double>::infinity();
    for (const IkPoint& pt : track.points) {
      converged += pt.converged;
      secondary += pt.secondary_met;
      fallback += pt.restarts > 0;
      max_error = std::max(max_error, pt.error_mm);
      if (!std::isnan(pt.clearance_mm)) min_clearance = std::min(min_clearance, pt.clearance_mm);
    }
  }
  const double points = static_cast<double>(p.size());
  state.counters["us_per_point"] = benchmark::Counter(
      points * 1e-6, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["converged"] = static_cast<double>(converged) / points;
  state.counters["secondary_met"] = static_cast<double>(secondary) / points;
  state.counters["max_error_mm"] = max_error;
  if (c.points) state.counters["fallback_points"] = static_cast<double>(fallback);
  if (!c.ik.obstacles.empty()) state.counters["min_clearance_mm"] = min_clearance;
}

void register_all() {
  const std::pair<const char*, IkSolverKind> solvers[] = {
      {"sqp", IkSolverKind::Sqp}, {"dls", IkSolverKind::Dls}, {"analytic", IkSolverKind::Analytic}};
  for (const auto& [name, solver] : solvers) {
    for (int links : {1, 6, 100})
      benchmark::RegisterBenchmark(
          ("ik/1seg_n" + std::to_string(links) + "/" + name).c_str(),
          [links, solver = solver](benchmark::State& s) { run(s, one_segment(links), solver); })
          ->Unit(benchmark::kMillisecond);
    if (solver == IkSolverKind::Analytic) continue;  // closed form: one segment only
    benchmark::RegisterBenchmark(
        (std::string("ik/2seg_3d/") + name).c_str(),
        [solver = solver](benchmark::State& s) { run(s, two_segments(), solver); })
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(
        (std::string("ik/authors_3seg_flower/") + name).c_str(),
        [solver = solver](benchmark::State& s) { run(s, authors_flower(), solver); })
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(
        (std::string("ik/4seg_planar/") + name).c_str(),
        [solver = solver](benchmark::State& s) { run(s, four_planar(false), solver); })
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(
        (std::string("ik/4seg_planar_tip30/") + name).c_str(),
        [solver = solver](benchmark::State& s) { run(s, four_planar(true), solver); })
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(
        (std::string("ik/4seg_planar_wide_fallback/") + name).c_str(),
        [solver = solver](benchmark::State& s) { run(s, four_planar_wide_fallback(), solver); })
        ->Unit(benchmark::kMillisecond);
  }
  benchmark::RegisterBenchmark("ik/2seg_3_obstacles/sqp", [](benchmark::State& s) {
    run(s, two_segment_obstacles(), IkSolverKind::Sqp);
  })->Unit(benchmark::kMillisecond);
}

const int registered = (register_all(), 0);

}  // namespace
}  // namespace softik::core
