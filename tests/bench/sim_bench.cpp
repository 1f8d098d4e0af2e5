// Real-time factor of the PCC closed loop (simulated seconds per wall second).
//   build/<dir>/tests/bench/sim_bench --benchmark_min_time=1
// Goals (issues 3, 12): >= 1000x for one segment at 1 kHz, >= 100x for the four-segment planar
// case, with the authors' model as configured by default (creep on, their mass convention).
#include <benchmark/benchmark.h>

#include <malloc.h>

#include <cmath>

#include "core/kinematics.hpp"
#include "core/sim_summary.hpp"
#include "core/simulation.hpp"

namespace {

using namespace softik::core;
using softik::Result;

// simulate() runs thousands of times in this process. Without this, glibc gives the heap top back
// to the OS (trim) or unmaps a large block whenever an iteration frees its log (a few 100 kB,
// one buffer per column), and the next iteration page-faults it back in while its loop is timed:
// ~60 faults per run, ~0.1 us per step on this VM, more than the log's own cost. A run of the
// CLI touches its log once either way. Both limits are far above what one run allocates.
const bool kKeepHeap = [] {
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  return true;
}();

// A posture path for `segments` segments over T seconds (no IK solve: the benchmark times only
// the simulation), targets from the FK: per segment dL = extension_mm sin(2 pi s),
// theta = bend_rad sin(2 pi s + k), phi = 2 pi s (3D).
IkTrack make_track(const RobotModel& m, double T, int points, double bend_rad,
                   double extension_mm) {
  IkTrack tr;
  for (int i = 0; i < points; ++i) {
    IkPoint p;
    p.t_s = T * i / (points - 1);
    const double s = p.t_s / T;
    p.q = Configuration::Zero(3 * m.segment_count());
    for (int k = 0; k < m.segment_count(); ++k) {
      p.q[3 * k] = extension_mm * std::sin(2 * M_PI * s);
      p.q[3 * k + 1] = bend_rad * std::sin(2 * M_PI * s + k);
      p.q[3 * k + 2] = m.planar() ? 0.0 : 2 * M_PI * s;
    }
    p.target_mm = tip_position(m, p.q);
    tr.points.push_back(p);
  }
  return tr;
}

void run(benchmark::State& state, int segments, bool planar, double rate_hz) {
  RobotModel m;
  m.dimension = planar ? 2 : 3;
  m.segments.assign(segments, SegmentSpec{});
  if (planar)
    for (auto& s : m.segments) s.bending_min_rad = -s.bending_max_rad;
  SimulationConfig cfg;
  cfg.rate_hz = rate_hz;
  cfg.actuator.kind = planar ? ActuationKind::Direct : ActuationKind::Bellows;
  // The extension: 2 mm for the fully actuated planar robots; 0.05 mm under bellows, whose
  // elongation stiffness (k_e(0) = 49.4, the authors' model) gives ~0.09 mm at 100 kPa.
  double bend = planar ? 0.4 : 0.5, extension = planar ? 2.0 : 0.05;
  if (!planar && segments > 1) {
    // A stack of 3D segments standing up: the lowest bellows carry the side load of the three
    // segments above. 0.1 rad per segment, contracting first, started at rest on the reference
    // (the phase offsets make q_d(0) bent).
    bend = 0.1;
    extension = -0.05;
    cfg.start_at_reference = true;
  }
  const double T = 2.0;
  const IkTrack tr = make_track(m, T, 200, bend, extension);
  double simulated = 0, wall = 0, rms = 0, saturated = 0;
  long steps = 0, newton = 0;
  for (auto _ : state) {
    Result<SimLog> r = simulate(m, cfg, tr);
    if (!r.ok() || r.value().failed) {
      state.SkipWithError("simulation failed");
      return;
    }
    simulated += T;
    wall += r.value().wall_s;
    steps += static_cast<long>(r.value().size());
    newton += r.value().newton_iterations;
    benchmark::DoNotOptimize(r.value().q.back());
    rms = summarize(r.value(), cfg).rms_error_mm;
    saturated =
        static_cast<double>(r.value().saturated_steps) / static_cast<double>(r.value().size());
  }
  state.counters["real_time_factor"] = simulated / wall;
  state.counters["us_per_step"] = 1e6 * wall / static_cast<double>(steps);
  state.counters["newton_per_step"] = static_cast<double>(newton) / static_cast<double>(steps);
  // How well the timed robot follows its path (a saturated, falling robot times the wrong thing).
  state.counters["rms_error_mm"] = rms;
  state.counters["saturated_share"] = saturated;
}

void BM_OneSegment3dBellows1kHz(benchmark::State& s) { run(s, 1, false, 1000.0); }
void BM_FourSegmentPlanar1kHz(benchmark::State& s) { run(s, 4, true, 1000.0); }
void BM_FourSegmentPlanar250Hz(benchmark::State& s) { run(s, 4, true, 250.0); }
void BM_FourSegment3dBellows1kHz(benchmark::State& s) { run(s, 4, false, 1000.0); }

BENCHMARK(BM_OneSegment3dBellows1kHz)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FourSegmentPlanar1kHz)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FourSegmentPlanar250Hz)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FourSegment3dBellows1kHz)->Unit(benchmark::kMillisecond);

}  // namespace
