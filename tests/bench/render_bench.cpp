// Frames per second of the full render pipeline (draw list -> GL draw -> MSAA resolve -> readback
// -> RGBA->YUV420 -> x264 -> MP4), drawing and encoding on separate threads.
//   build/release/tests/bench/render_bench --benchmark_min_time=2
// The scene is a three-segment robot (6 links each) swinging for 120 frames with a 1 kHz simulated
// tip path, ghost, backbone and the plot panel, with everything a frame has by default: the layout
// pass (computed once for a still camera), ground shadows of the robot and paths, mitred ribbons
// for the trails, the target ring; PNG writing is excluded (key_frames = 0). Compare with another
// build in one run, alternating: A B A B (the machine is shared).
// The CPU column is the whole process (llvmpipe's and x264's threads included) and cpu_ms is its
// CPU time per frame: on a machine shared with other work the wall-clock fps is noisy, the CPU
// cost much less so (two cores: wall fps is at best 2000 / cpu_ms).
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <ctime>
#include <filesystem>

#include "core/kinematics.hpp"
#include "render/animation.hpp"
#include "render/frame_renderer.hpp"
#include "render/movie.hpp"

namespace {

using softik::core::Configuration;

// Torsion-free chained rigid links (MATH.md 2, 5), a stand-in when core's FK is a placeholder.
std::vector<Eigen::Vector3d> bench_nodes(const softik::core::RobotModel& m,
                                         const Configuration& q) {
  std::vector<Eigen::Vector3d> nodes{Eigen::Vector3d::Zero()};
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (int k = 0; k < m.segment_count(); ++k) {
    const double L = m.segments[k].length_mm + q[3 * k], th = q[3 * k + 1], ph = q[3 * k + 2];
    const int n = m.links;
    for (int j = 1; j <= n; ++j) {
      const double a = (2 * j - 1) * th / (2 * n);
      const Eigen::Vector3d u(std::cos(ph) * std::sin(a), std::sin(ph) * std::sin(a), std::cos(a));
      p += R * (u * L / n);
      nodes.push_back(p);
    }
    const Eigen::Matrix3d Rz = Eigen::AngleAxisd(ph, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    R = R * Rz * Eigen::AngleAxisd(th, Eigen::Vector3d::UnitY()).toRotationMatrix() *
        Rz.transpose();
  }
  return nodes;
}

softik::render::AnimationInput bench_input() {
  softik::render::AnimationInput in;
  in.scene_name = "render-bench";
  in.title = "Three segments, swinging (benchmark)";
  in.robot.links = 6;
  in.robot.segments.resize(3);
  const double T = 4.0;
  auto q_at = [](double t) {
    Configuration q(9);
    for (int k = 0; k < 3; ++k) {
      q[3 * k] = 3 * std::sin(t + k);
      q[3 * k + 1] = 0.6 + 0.4 * std::sin(1.3 * t + k);
      q[3 * k + 2] = 0.8 * t + 2.1 * k;
    }
    return q;
  };
  const auto fk = [m = in.robot](const Configuration& q) {
    const auto core_nodes = softik::core::link_nodes(m, q);
    return core_nodes.empty() ? bench_nodes(m, q) : core_nodes;
  };
  for (int i = 0; i <= 400; ++i) {
    const double t = T * i / 400;
    const Configuration q = q_at(t);
    in.path_t_s.push_back(t);
    in.path_mm.push_back(fk(q).back());
    in.ik_t_s.push_back(t);
    in.ik_q.push_back(q);
    in.ik_tip_mm.push_back(fk(q).back());
    in.ik_error_mm.push_back(1e-3 * std::abs(std::sin(5 * t)));
  }
  for (int i = 0; i <= 4000; ++i) {
    const double t = T * i / 4000;
    Configuration q = q_at(t - 0.05);
    in.sim_t_s.push_back(t);
    in.sim_q.push_back(q);
    in.sim_tip_mm.push_back(fk(q).back());
    in.sim_error_mm.push_back((fk(q).back() - fk(q_at(t)).back()).norm());
    in.sim_pressure_pa.push_back(
        Eigen::Vector3d(2e4 + 1e4 * std::sin(t), 2e4, 2e4 - 1e4 * std::sin(t)));
  }
  in.link_nodes = fk;
  in.backbone = fk;
  return in;
}

// CPU time of the whole process so far (all threads), ms.
double process_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

void BM_RenderPipeline(benchmark::State& state) {
  softik::render::RenderConfig s;
  s.width = static_cast<int>(state.range(0));
  s.height = static_cast<int>(state.range(1));
  s.msaa = static_cast<int>(state.range(2));
  s.fps = 30;
  s.key_frames = 0;
  const softik::render::Animation anim(bench_input(), s);
  auto renderer = softik::render::FrameRenderer::create(s.msaa, s.height);
  if (!renderer.ok()) {
    state.SkipWithError(renderer.error().message.c_str());
    return;
  }
  const auto dir = std::filesystem::temp_directory_path() / "softik-render-bench";
  std::filesystem::create_directories(dir);
  int frames = 0;
  const double cpu0 = process_cpu_ms();
  for (auto _ : state) {
    auto out = softik::render::render_movie(*renderer.value(), anim, s, dir, {}, /*stills=*/false);
    if (!out.ok()) {
      state.SkipWithError(out.error().message.c_str());
      return;
    }
    frames += out.value().frames;
  }
  state.counters["fps"] = benchmark::Counter(frames, benchmark::Counter::kIsRate);
  state.counters["frames"] = anim.frame_count();
  state.counters["cpu_ms"] = (process_cpu_ms() - cpu0) / std::max(frames, 1);
}
BENCHMARK(BM_RenderPipeline)
    ->Args({1280, 720, 4})
    ->Args({1280, 720, 1})
    ->Args({1920, 1080, 4})
    ->Args({1920, 1080, 1})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime()
    ->Iterations(2);

// The GL part alone (draw, resolve, readback into one reused image), no encoding.
void BM_DrawReadback(benchmark::State& state) {
  softik::render::RenderConfig s;
  s.width = static_cast<int>(state.range(0));
  s.height = static_cast<int>(state.range(1));
  s.msaa = static_cast<int>(state.range(2));
  s.fps = 30;
  const softik::render::Animation anim(bench_input(), s);
  auto renderer = softik::render::FrameRenderer::create(s.msaa, s.height);
  if (!renderer.ok()) {
    state.SkipWithError(renderer.error().message.c_str());
    return;
  }
  softik::media::Image img;
  int frames = 0;
  const double cpu0 = process_cpu_ms();
  for (auto _ : state) {
    for (int i = 0; i < anim.frame_count(); ++i) {
      if (softik::Status st = renderer.value()->render(anim.frame(i), img); !st.ok()) {
        state.SkipWithError(st.error().message.c_str());
        return;
      }
    }
    frames += anim.frame_count();
  }
  state.counters["fps"] = benchmark::Counter(frames, benchmark::Counter::kIsRate);
  state.counters["cpu_ms"] = (process_cpu_ms() - cpu0) / std::max(frames, 1);
}
BENCHMARK(BM_DrawReadback)
    ->Args({1280, 720, 4})
    ->Args({1920, 1080, 4})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime()
    ->Iterations(1);

}  // namespace
