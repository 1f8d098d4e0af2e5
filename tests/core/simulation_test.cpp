// End-to-end simulation on hand-made IK tracks: convergence, logs, saturation, failure handling,
// open-loop replay.
#include "core/simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "core/kinematics.hpp"
#include "core/sim_summary.hpp"

namespace softik::core {
namespace {

RobotModel one_segment() {
  RobotModel m;
  m.segments.assign(1, SegmentSpec{});
  return m;
}

// A slow bend-and-turn posture path of duration T (s), its targets from the FK.
IkTrack track(const RobotModel& m, double T, int points) {
  IkTrack tr;
  for (int i = 0; i < points; ++i) {
    IkPoint p;
    p.t_s = T * i / (points - 1);
    const double s = p.t_s / T;
    p.q = Configuration(3);
    p.q << 2.0 * s, 0.6 * std::sin(M_PI * s), 2.0 * M_PI * s;
    p.target_mm = tip_position(m, p.q);
    p.tip_mm = p.target_mm;
    p.converged = true;
    tr.points.push_back(p);
  }
  return tr;
}

TEST(Simulation, ClosedLoopTracksASlowPathAndRowsMatchTheRate) {
  const RobotModel m = one_segment();
  SimulationConfig cfg;
  cfg.rate_hz = 500;
  cfg.hold_s = 2.0;
  cfg.start_at_reference = true;
  cfg.controller.reference_rates = true;
  const bool sanitized = std::getenv("SOFTIK_SANITIZED") != nullptr;
  const double T = sanitized ? 2.0 : 4.0;
  Result<SimLog> r = simulate(m, cfg, track(m, T, 200));
  ASSERT_TRUE(r.ok());
  const SimLog& log = r.value();
  ASSERT_FALSE(log.failed) << log.failure;
  EXPECT_EQ(log.size(), static_cast<std::size_t>(std::llround((T + 2.0) * 500)) + 1);
  EXPECT_EQ(log.bellows, 3);
  EXPECT_NEAR(log.t_s[1] - log.t_s[0], 2e-3, 1e-15);
  // Pressures respect the regulator range.
  for (const auto& u : log.u_pa) EXPECT_LE(u.cwiseAbs().maxCoeff(), 100e3 + 1e-9);
  // After the hold the tip sits on the final target (static feedforward is exact).
  const double final_error = (log.tip_mm.back() - log.target_mm.back()).norm();
  EXPECT_LT(final_error, 0.05);
  const SimSummary s = summarize(log, cfg);
  EXPECT_LT(s.rms_error_mm, 2.0);
  EXPECT_LT(s.energy_drift, 1e-3);  // energy balance of the integrator
  EXPECT_NEAR(log.max_length_mm, 64.4 + 6.44, 1e-12);
}

TEST(Simulation, DivergenceEndsCleanlyKeepingTheRowsComputed) {
  // A direct-actuated loop far too stiff for its 20 Hz zero-order hold blows up.
  const RobotModel m = one_segment();
  SimulationConfig cfg;
  cfg.rate_hz = 20;
  cfg.actuator.kind = ActuationKind::Direct;
  cfg.controller.kp = 1e7;
  cfg.controller.kv = 0;
  cfg.controller.mode = ControllerMode::Model;
  Result<SimLog> r = simulate(m, cfg, track(m, 20.0, 50));
  ASSERT_TRUE(r.ok());
  const SimLog& log = r.value();
  EXPECT_TRUE(log.failed);
  EXPECT_FALSE(log.failure.empty());
  EXPECT_GT(log.size(), 0u);
  EXPECT_LT(log.size(), 401u);
  for (const auto& q : log.q) EXPECT_TRUE(q.allFinite());
}

TEST(Simulation, EmptyTrackIsInvalidInput) {
  Result<SimLog> r = simulate(one_segment(), SimulationConfig{}, IkTrack{});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().kind, ErrorKind::InvalidInput);
}

TEST(Simulation, OpenLoopReplayReproducesTheClosedLoopAndDegradesWithRegulatorDelay) {
  const RobotModel m = one_segment();
  SimulationConfig cfg;
  cfg.rate_hz = 250;
  cfg.controller.kp = 400;
  cfg.controller.kv = 20;
  const IkTrack tr = track(m, 3.0, 100);
  Result<SimLog> closed = simulate(m, cfg, tr);
  SimulationConfig rep = cfg;
  rep.controller.mode = ControllerMode::Replay;
  Result<SimLog> open = simulate(m, rep, tr);
  ASSERT_TRUE(closed.ok() && open.ok());
  ASSERT_EQ(closed.value().size(), open.value().size());
  // Same robot, same inputs: the same motion, to rounding.
  for (std::size_t k = 0; k < closed.value().size(); ++k)
    ASSERT_LT((closed.value().q[k] - open.value().q[k]).norm(), 1e-9) << k;
  EXPECT_EQ(open.value().mode, "replay");
  // A 120 ms regulator lag on the real robot: the open loop cannot correct it.
  rep.actuator.delay_s = 0.12;
  Result<SimLog> late = simulate(m, rep, tr);
  ASSERT_TRUE(late.ok());
  EXPECT_GT(summarize(late.value(), rep).rms_error_mm,
            2.0 * summarize(open.value(), rep).rms_error_mm);
}

}  // namespace
}  // namespace softik::core
