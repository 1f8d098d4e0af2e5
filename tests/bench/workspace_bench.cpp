// Workspace sampling speed (samples per second, the counter "items_per_second"). Run:
//   build/release/tests/bench/workspace_bench --benchmark_min_time=1 --benchmark_repetitions=5
//       (add --benchmark_report_aggregates_only=true for medians only)
// Kernel/*: one thread, the hot loop alone (sequence point -> configuration -> FK + position
// Jacobian + manipulability + inverse condition). Sampler/*/threads:T: core::compute_workspace
// with 1,000,000 samples (grids, voxels, statistics; rows = 0), T worker threads.
// RunStage/*: what `softik run` adds for the path against the workspace (stage "workspace").
// Command/default: `softik workspace` on the built-in scene end to end (process start, images,
// CSV, report), the binary found beside this one (../../app/softik).
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <string>

#include "app/pipeline.hpp"
#include "core/workspace.hpp"

namespace softik::core {
namespace {

RobotModel one_segment_3d() {
  RobotModel m;  // 64.4 mm, +-6.44 mm, 0..140 deg, 6 links: the default scene's robot
  m.links = 6;
  m.segments.push_back(SegmentSpec{});
  return m;
}

RobotModel four_planar() {
  RobotModel m;  // scenes/paper/fig6-circle-4seg.toml
  m.dimension = 2;
  m.links = 6;
  for (int i = 0; i < 4; ++i) {
    SegmentSpec s;
    s.bending_min_rad = -std::numbers::pi / 2;
    s.bending_max_rad = std::numbers::pi / 2;
    m.segments.push_back(s);
  }
  return m;
}

RobotModel two_segments_3d() {
  RobotModel m = one_segment_3d();
  m.segments.push_back(SegmentSpec{});
  return m;
}

void kernel_loop(benchmark::State& state, const RobotModel& m) {
  const WorkspaceKernel kernel(m);
  const LowDiscrepancySequence seq(kernel.space().dimension());
  WorkspaceKernel::Scratch scratch = kernel.make_scratch();
  std::vector<double> u(static_cast<std::size_t>(seq.dimension())),
      q(static_cast<std::size_t>(3 * m.segment_count()));
  std::uint64_t n = 0;
  double sink = 0.0;
  for (auto _ : state) {
    seq.point(n++, u.data());
    kernel.configuration(u.data(), q.data());
    const TipSample s = kernel.evaluate(q.data(), scratch);
    sink += s.tip_mm.x() + s.dexterity.manipulability + s.dexterity.inverse_condition;
  }
  benchmark::DoNotOptimize(sink);
  state.SetItemsProcessed(state.iterations());
}

void BM_Kernel_OneSegment3d(benchmark::State& state) { kernel_loop(state, one_segment_3d()); }
void BM_Kernel_FourPlanar(benchmark::State& state) { kernel_loop(state, four_planar()); }
void BM_Kernel_TwoSegments3d(benchmark::State& state) { kernel_loop(state, two_segments_3d()); }

void sampler(benchmark::State& state, const RobotModel& m) {
  WorkspaceOptions o;
  o.samples = 1'000'000;
  o.rows = 0;
  o.threads = static_cast<int>(state.range(0));
  double sampling_s = 0.0;
  for (auto _ : state) {
    const Workspace ws = compute_workspace(m, o);
    sampling_s += ws.sampling_s;
    benchmark::DoNotOptimize(ws.volume_mm3 + ws.area_mm2);
  }
  state.SetItemsProcessed(state.iterations() * o.samples);
  // The sampling pass alone (without the measures), samples per second
  state.counters["sampling_per_s"] =
      static_cast<double>(state.iterations() * o.samples) / sampling_s;
}

void BM_Sampler_OneSegment3d(benchmark::State& state) { sampler(state, one_segment_3d()); }
void BM_Sampler_FourPlanar(benchmark::State& state) { sampler(state, four_planar()); }

// What a run adds for the path against the workspace (app/pipeline.cpp, stage "workspace"): the
// workspace sampled with app::run_workspace_options (200,000 samples, coarse cells, no rows, no
// voxels), 2 threads, then the reach of 300 targets and the dexterity of 300 postures.
void run_stage(benchmark::State& state, const RobotModel& m) {
  app::Scene scene;
  scene.robot = m;
  const WorkspaceOptions o = app::run_workspace_options(scene);
  std::vector<Eigen::Vector3d> targets;
  std::vector<Configuration> postures;
  for (int i = 0; i < 300; ++i) {
    Configuration q = Configuration::Zero(3 * m.segment_count());
    for (int k = 0; k < m.segment_count(); ++k) {
      q[3 * k + 1] = 0.3 + 0.3 * std::sin(0.05 * i + k);
      q[3 * k + 2] = 0.02 * i;
    }
    postures.push_back(q);
    targets.emplace_back(20.0 * std::cos(0.02 * i), 20.0 * std::sin(0.02 * i), 60.0);
  }
  for (auto _ : state) {
    const Workspace ws = compute_workspace(m, o);
    const std::vector<Reach> r = reach_of(ws, targets);
    const std::vector<Dexterity> d = dexterity_along(m, postures, DexterityScale::Strain);
    benchmark::DoNotOptimize(r.data());
    benchmark::DoNotOptimize(d.data());
  }
  state.SetItemsProcessed(state.iterations() * o.samples);
}

void BM_RunStage_OneSegment3d(benchmark::State& state) { run_stage(state, one_segment_3d()); }
void BM_RunStage_TwoSegments3d(benchmark::State& state) { run_stage(state, two_segments_3d()); }
void BM_RunStage_FourPlanar(benchmark::State& state) { run_stage(state, four_planar()); }

void BM_Command_Default(benchmark::State& state) {
  char self[4096];
  const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  if (n <= 0) {
    state.SkipWithError("cannot find this executable");
    return;
  }
  self[n] = '\0';
  const std::filesystem::path bin = std::filesystem::path(self).parent_path() / "../../app/softik";
  const std::filesystem::path out =
      std::filesystem::temp_directory_path() / "softik-workspace-bench";
  const std::string cmd =
      "'" + bin.string() + "' workspace -o '" + out.string() + "' >/dev/null 2>&1";
  for (auto _ : state)
    if (std::system(cmd.c_str()) != 0) {
      state.SkipWithError(("failed: " + cmd).c_str());
      break;
    }
  std::filesystem::remove_all(out);
}

BENCHMARK(BM_Kernel_OneSegment3d);
BENCHMARK(BM_Kernel_FourPlanar);
BENCHMARK(BM_Kernel_TwoSegments3d);
BENCHMARK(BM_Sampler_OneSegment3d)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_Sampler_FourPlanar)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_RunStage_OneSegment3d)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RunStage_TwoSegments3d)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RunStage_FourPlanar)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Command_Default)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

}  // namespace
}  // namespace softik::core
