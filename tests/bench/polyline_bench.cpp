// The path-error scan of a run's post-processing (report::tracking_metrics): one query per
// simulation step against the desired path of as many points. With the segment tree the cost
// per query grows like log n; the chunked scan it replaced grew like n (n^2 for a run).
//   build/release/tests/bench/polyline_bench
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "core/polyline_distance.hpp"

namespace {

std::vector<Eigen::Vector3d> flower(int n) {
  std::vector<Eigen::Vector3d> path;
  path.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double u = 2 * std::numbers::pi * i / n, r = 25 * std::cos(2 * u);
    path.push_back({r * std::cos(u), r * std::sin(u), 60});
  }
  return path;
}

// Build the tree over n points and query n tips 0.5 mm off the path (the whole scan of a run).
void BM_PathErrorScan(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const std::vector<Eigen::Vector3d> path = flower(n);
  for (auto _ : state) {
    const softik::core::PolylineDistance d(path);
    double worst = 0;
    for (int i = 0; i < n; ++i)
      worst = std::max(worst, d(path[static_cast<std::size_t>(i)] + Eigen::Vector3d(0.3, 0.4, 0),
                                static_cast<std::size_t>(i)));
    benchmark::DoNotOptimize(worst);
  }
  state.SetComplexityN(n);
  state.SetItemsProcessed(state.iterations() * n);
}
BENCHMARK(BM_PathErrorScan)
    ->RangeMultiplier(4)
    ->Range(1 << 12, 1 << 22)
    ->Complexity(benchmark::oNLogN)
    ->Unit(benchmark::kMillisecond);

// The same scan without the index (every segment for every query): the quadratic reference.
void BM_PathErrorScanBruteForce(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const std::vector<Eigen::Vector3d> path = flower(n);
  for (auto _ : state) {
    double worst = 0;
    for (int i = 0; i < n; ++i)
      worst = std::max(worst,
                       softik::core::polyline_distance_brute_force(
                           path, path[static_cast<std::size_t>(i)] + Eigen::Vector3d(0.3, 0.4, 0)));
    benchmark::DoNotOptimize(worst);
  }
  state.SetComplexityN(n);
}
BENCHMARK(BM_PathErrorScanBruteForce)
    ->RangeMultiplier(4)
    ->Range(1 << 10, 1 << 14)
    ->Complexity(benchmark::oNSquared)
    ->Unit(benchmark::kMillisecond);

// A simulation's targets: 200 trajectory samples interpolated at n control steps (what
// tracking_metrics indexes), queried at every step.
void BM_SimulationTargets(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const std::vector<Eigen::Vector3d> samples = flower(200);
  std::vector<Eigen::Vector3d> targets;
  targets.reserve(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    const double s = 199.0 * k / n;
    const std::size_t i = static_cast<std::size_t>(s);
    const double w = s - static_cast<double>(i);
    targets.push_back((1 - w) * samples[i] + w * samples[std::min<std::size_t>(i + 1, 199)]);
  }
  for (auto _ : state) {
    const softik::core::PolylineDistance d(targets);
    double worst = 0;
    for (int k = 0; k < n; ++k)
      worst = std::max(worst, d(targets[static_cast<std::size_t>(k)] + Eigen::Vector3d(0.3, 0.4, 0),
                                static_cast<std::size_t>(k)));
    benchmark::DoNotOptimize(worst);
  }
  state.SetComplexityN(n);
}
BENCHMARK(BM_SimulationTargets)
    ->RangeMultiplier(4)
    ->Range(1 << 14, 1 << 22)
    ->Complexity(benchmark::oN)
    ->Unit(benchmark::kMillisecond);

}  // namespace
