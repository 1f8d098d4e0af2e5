// Real-time factor of the PCC closed loop (simulated seconds per wall second).
//   build/<dir>/tests/bench/sim_bench --benchmark_min_time=1
// Goals (issue 3): >= 1000x for one segment at 1 kHz, >= 100x for the four-segment planar case.
#include <benchmark/benchmark.h>

#include <cmath>

#include "core/kinematics.hpp"
#include "core/simulation.hpp"

namespace {

using namespace softik::core;
using softik::Result;

// A posture path for `segments` segments over T seconds (no IK solve: the benchmark times only
// the simulation), targets from the FK.
IkTrack make_track(const RobotModel& m, double T, int points) {
  IkTrack tr;
  for (int i = 0; i < points; ++i) {
    IkPoint p;
    p.t_s = T * i / (points - 1);
    const double s = p.t_s / T;
    p.q = Configuration::Zero(3 * m.segment_count());
    for (int k = 0; k < m.segment_count(); ++k) {
      p.q[3 * k] = 2.0 * std::sin(2 * M_PI * s);
      p.q[3 * k + 1] = (m.planar() ? 0.4 : 0.5) * std::sin(2 * M_PI * s + k);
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
  const double T = 2.0;
  const IkTrack tr = make_track(m, T, 200);
  double simulated = 0, wall = 0;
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
  }
  state.counters["real_time_factor"] = simulated / wall;
  state.counters["us_per_step"] = 1e6 * wall / static_cast<double>(steps);
  state.counters["newton_per_step"] = static_cast<double>(newton) / static_cast<double>(steps);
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
