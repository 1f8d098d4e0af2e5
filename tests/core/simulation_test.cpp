// End-to-end simulation on hand-made IK tracks: convergence, logs, saturation, failure handling,
// open-loop replay; the open-loop pressure schedule and initial conditions.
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
    // Extension within what 100 kPa gives (k_e(0) = 49.4: ~0.09 mm for the 64.4 mm segment).
    p.q << 0.05 * s, 0.6 * std::sin(M_PI * s), 2.0 * M_PI * s;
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
  // After the hold the tip sits on the final target (the feedforward is exact at rest).
  const double final_error = (log.tip_mm.back() - log.target_mm.back()).norm();
  EXPECT_LT(final_error, 0.05);
  const SimSummary s = summarize(log, cfg);
  EXPECT_LT(s.rms_error_mm, 2.0);
  // The energy balance checks the integrator where the model is conservative (mass conserved, no
  // stiffness asymmetry); in the authors' conventions it also shows the work the model's
  // non-conservative terms do (docs/MATH.md).
  SimulationConfig cons = cfg;
  cons.dynamics.mass_convention = MassConvention::Conserving;
  cons.dynamics.asymmetry = 0.0;
  Result<SimLog> rc = simulate(m, cons, track(m, T, 200));
  ASSERT_TRUE(rc.ok() && !rc.value().failed);
  EXPECT_LT(summarize(rc.value(), cons).energy_drift, 1e-3);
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

TEST(Simulation, PressureScheduleRunsOpenLoopWithoutATrack) {
  // Two rows 1 s apart: the pressures ramp linearly, then hold for hold_s; no IK track, so no
  // reference (q_d = q, target = tip) and the mode is "pressures".
  const RobotModel m = one_segment();
  SimulationConfig cfg;
  cfg.rate_hz = 200;
  cfg.hold_s = 0.5;
  cfg.controller.mode = ControllerMode::Pressures;
  cfg.pressures.t_s = {0.0, 1.0};
  cfg.pressures.u_pa = StateRows{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(20e3, 0, 10e3)};
  Result<SimLog> r = simulate(m, cfg, IkTrack{});
  ASSERT_TRUE(r.ok()) << r.error().message;
  const SimLog& log = r.value();
  ASSERT_FALSE(log.failed) << log.failure;
  EXPECT_EQ(log.mode, "pressures");
  EXPECT_FALSE(log.has_reference);
  EXPECT_EQ(log.size(), 301u);
  EXPECT_NEAR(log.u_pa[100][0], 10e3, 1e-9);  // t = 0.5 s: halfway
  EXPECT_NEAR(log.u_pa[100][2], 5e3, 1e-9);
  EXPECT_EQ(log.u_pa[300][0], 20e3);  // held after the last row
  EXPECT_EQ(log.q_d[150], log.q[150]);
  EXPECT_EQ(log.tip_mm[150], log.target_mm[150]);
  // Bellow 1 bends the segment toward phi = -90 deg, bellow 3 toward 150 deg: ky < 0 dominates.
  EXPECT_LT(log.q.back()[2], -1.0);
  // The regulator's dead time shifts the schedule.
  cfg.actuator.delay_s = 0.1;
  Result<SimLog> late = simulate(m, cfg, IkTrack{});
  ASSERT_TRUE(late.ok());
  EXPECT_NEAR(late.value().u_pa[120][0], 10e3, 1e-9);  // t = 0.6 s sees u(0.5 s)
  // A schedule whose columns do not match the bellows, or whose times do not increase: invalid.
  cfg.pressures.u_pa = StateRows{Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1)};
  EXPECT_EQ(simulate(m, cfg, IkTrack{}).error().kind, ErrorKind::InvalidInput);
  cfg.pressures.u_pa = StateRows{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1)};
  cfg.pressures.t_s = {0.0, 0.0};
  EXPECT_EQ(simulate(m, cfg, IkTrack{}).error().kind, ErrorKind::InvalidInput);
}

TEST(Simulation, InitialStateRatesAndCreepAreTheFirstRow) {
  // A release from a bent posture with zero input: the first row is the given state, and the
  // free oscillation settles on the gravity equilibrium (nearly straight, slightly compressed).
  const RobotModel m = one_segment();
  SimulationConfig cfg;
  cfg.rate_hz = 1000;
  cfg.controller.mode = ControllerMode::Pressures;
  cfg.pressures.t_s = {0.0, 3.0};
  cfg.pressures.u_pa = StateRows{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  cfg.initial_state = Eigen::Vector3d(0.0, 0.0, 4.6);
  cfg.initial_rates = Eigen::Vector3d(0.0, 1.0, 0.0);
  cfg.initial_creep = Eigen::Vector3d(0.0, 0.0, 1e-4);
  Result<SimLog> r = simulate(m, cfg, IkTrack{});
  ASSERT_TRUE(r.ok()) << r.error().message;
  const SimLog& log = r.value();
  ASSERT_FALSE(log.failed) << log.failure;
  EXPECT_EQ(log.q[0], cfg.initial_state);
  EXPECT_EQ(log.qd[0], cfg.initial_rates);
  EXPECT_EQ(log.lam[0], cfg.initial_creep);
  // It swings through zero and back.
  double lowest = 1e9;
  for (std::size_t i = 0; i < 200; ++i) lowest = std::min(lowest, log.q[i][2]);
  EXPECT_LT(lowest, -1.0);
  EXPECT_LT(log.q.back().tail(2).norm(), 0.05);
  EXPECT_LT(log.qd.back().norm(), 1e-3);
  // Energy: released from rest-ish, it only loses energy (balance closes).
  EXPECT_LT(log.energy_j.back(), log.energy_j.front());
  cfg.initial_state = Eigen::Vector2d(0.0, 1.0);
  EXPECT_EQ(simulate(m, cfg, IkTrack{}).error().kind, ErrorKind::InvalidInput);
}

}  // namespace
}  // namespace softik::core
