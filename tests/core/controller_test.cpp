// Reference interpolation, the control law and its feedforward, the reference's creep, closed-loop
// convergence and tracking with the defaults.
#include "core/controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/actuator.hpp"
#include "core/integrator.hpp"
#include "core/kinematics.hpp"
#include "core/simulation.hpp"

namespace softik::core {
namespace {

TEST(Reference, InterpolatesLinearlyAndClampsOutsideItsSpan) {
  std::vector<double> t = {0.0, 1.0, 3.0};
  std::vector<Eigen::VectorXd> q = {Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 2),
                                    Eigen::Vector2d(3, 2)};
  Reference ref(t, q);
  Eigen::VectorXd a, b, c;
  ref.at(0.5, a, b, c);
  EXPECT_DOUBLE_EQ(a[0], 0.5);
  EXPECT_DOUBLE_EQ(a[1], 1.0);
  ref.at(2.0, a, b, c);
  EXPECT_DOUBLE_EQ(a[0], 2.0);
  // Rates: central differences at the samples, interpolated: at t=1 (3-0)/3 = 1 and (2-0)/3.
  ref.at(1.0, a, b, c);
  EXPECT_DOUBLE_EQ(b[0], 1.0);
  EXPECT_NEAR(b[1], 2.0 / 3.0, 1e-15);
  ref.at(5.0, a, b, c);
  EXPECT_DOUBLE_EQ(a[0], 3.0);
  EXPECT_EQ(b.norm(), 0.0);
  ref.at(-1.0, a, b, c);
  EXPECT_EQ(a.norm(), 0.0);
}

TEST(ControlLaw, AtTheReferenceAtRestItIsTheStaticFeedforward) {
  ControllerConfig c;
  c.reference_rates = false;
  c.feedforward = Feedforward::Static;
  Eigen::VectorXd q = Eigen::Vector3d(0.02, 3, -1), z = Eigen::VectorXd::Zero(3), tau;
  Eigen::MatrixXd M = Eigen::Matrix3d::Identity();
  Eigen::VectorXd K = Eigen::Vector3d(1, 2, 3), G = Eigen::Vector3d(-1, 0.5, 0);
  control_law(c, q, z, q, z, z, M, K + G, tau);
  EXPECT_EQ((tau - (K + G)).norm(), 0.0);
  // Stable signs: a positive error gives a positive push (kp (q_d - q)), motion is damped.
  Eigen::VectorXd q2 = q;
  q2[1] -= 0.1;
  control_law(c, q2, z, q, z, z, M, K + G, tau);
  EXPECT_NEAR(tau[1] - (K + G)[1], c.kp * 0.1, 1e-9);
  control_law(c, q, Eigen::Vector3d(0, 1, 0), q, z, z, M, K + G, tau);
  EXPECT_NEAR(tau[1] - (K + G)[1], -c.kv, 1e-12);
}

TEST(ControlLaw, EqualsTheLawsEigenExpressionsToTheBit) {
  // control_law runs plain loops; they must sum in Eigen's order (the simulation's results are
  // compared to the bit with the expression form it replaced).
  Eigen::VectorXd q(4), qd(4), qr(4), qdr(4), qddr(4), ff(4), tau;
  q << 0.01, 3.1, -2.2, 0.7;
  qd << -0.3, 1.7, 0.2, -4.1;
  qr << 0.02, 2.9, -2.0, 0.75;
  qdr << 0.1, -0.9, 1.3, 0.4;
  qddr << 2.5, -0.7, 0.3, 9.1;
  ff << 1.5, -0.25, 3.75, 0.1;
  Eigen::MatrixXd M(4, 4);
  M << 2.1, 0.3, -0.7, 0.11, 0.3, 1.9, 0.2, -0.4, -0.7, 0.2, 3.3, 0.6, 0.11, -0.4, 0.6, 1.2;
  for (ControllerMode mode : {ControllerMode::Model, ControllerMode::Pd}) {
    for (bool rates : {false, true}) {
      for (Feedforward f : {Feedforward::Static, Feedforward::Full}) {
        ControllerConfig c;
        c.mode = mode;
        c.kp = 1000.0 / 3.0;
        c.kv = 5.1;
        c.reference_rates = rates;
        c.feedforward = f;
        Eigen::VectorXd expected;
        if (mode == ControllerMode::Model) {
          Eigen::VectorXd a = c.kp * (qr - q) - c.kv * qd;
          if (rates) a += c.kv * qdr + qddr;
          expected.noalias() = M * a;
        } else {
          expected = c.kp * (qr - q) - c.kv * qd;
          if (rates) expected += c.kv * qdr;
          if (f == Feedforward::Full) expected.noalias() += M * qddr;
        }
        expected += ff;
        control_law(c, q, qd, qr, qdr, qddr, M, ff, tau);
        EXPECT_EQ(tau, expected) << static_cast<int>(mode) << rates << static_cast<int>(f);
      }
    }
  }
}

TEST(Feedforward, IsTheReferencesInverseDynamics) {
  // Static: K(q_d) q_d + G(q_d); full: + C(q_d, qd_d) qd_d + R qd_d - Klm lam_d.
  RobotModel m;
  m.segments.assign(1, SegmentSpec{});
  PccDynamics dyn(m, DynamicsConfig{});
  DynamicsData d(dyn), ref(dyn);
  const Eigen::VectorXd qr = Eigen::Vector3d(0.01, 8.0, -3.0),
                        qdr = Eigen::Vector3d(0.2, -20.0, 15.0);
  const Eigen::VectorXd lam = Eigen::Vector3d(1e-3, -2e-3, 4e-3);
  dyn.evaluate(qr, qdr, PccDynamics::kCoriolis, ref);
  ControllerConfig c;
  Eigen::VectorXd ff;
  c.feedforward = Feedforward::Static;
  reference_feedforward(c, dyn, qr, qdr, lam, d, ff);
  EXPECT_LT((ff - (ref.Kq + ref.G)).norm(), 1e-15 * ff.norm());
  c.feedforward = Feedforward::Full;
  reference_feedforward(c, dyn, qr, qdr, lam, d, ff);
  const Eigen::VectorXd expect = ref.Kq + ref.G + ref.Cqd +
                                 dyn.damping_diagonal().cwiseProduct(qdr) -
                                 dyn.creep_gain().cwiseProduct(lam);
  EXPECT_LT((ff - expect).norm(), 1e-15 * expect.norm());
}

TEST(ReferenceCreep, FollowsTheCreepEquationOfTheReferenceMotion) {
  // lam_d' = -g1 lam_d - g2 qd_d from 0: for a constant rate v, lam_d = -g2 v (1 - e^(-g1 t))/g1,
  // to the trapezoid's second order.
  RobotModel m;
  m.segments.assign(1, SegmentSpec{});
  PccDynamics dyn(m, DynamicsConfig{});
  ReferenceCreep rc(dyn);
  const Eigen::VectorXd v = Eigen::Vector3d(0.1, 5.0, -3.0);
  const double h = 1e-3;
  Eigen::VectorXd lam;
  for (int k = 0; k <= 100; ++k) lam = rc.at(k * h, v);
  const double g1[3] = {321, 26.356, 26.356}, g2[3] = {0.522, 0.0018193, 0.0018193};
  for (int j = 0; j < 3; ++j) {
    const double exact = -g2[j] * v[j] * (1 - std::exp(-g1[j] * 0.1)) / g1[j];
    EXPECT_NEAR(lam[j], exact, 1e-3 * std::abs(exact)) << j;
  }
}

TEST(ClosedLoop, ModelBasedPdConvergesToAConstantReference) {
  RobotModel m;
  m.segments.assign(1, SegmentSpec{});
  PccDynamics dyn(m, DynamicsConfig{});
  Trapezoidal integ(dyn);
  // The paper's 4-segment gains: the slowest closed-loop pole is the strain's,
  // s^2 + (kv + R/M) s + kp (the Model law leaves the damping R uncompensated at rest), ~ -2.3 1/s.
  ControllerConfig c;
  c.kp = 1000;
  c.kv = 5;
  const Eigen::VectorXd qr = Eigen::Vector3d(0.03, 10.0, -6.0), z = Eigen::VectorXd::Zero(3);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(3), qd = z, lam = z, tau, ff;
  DynamicsData tq(dyn), tr(dyn);
  reference_feedforward(c, dyn, qr, z, z, tr, ff);
  for (int k = 0; k < 4000; ++k) {
    dyn.evaluate(q, qd, PccDynamics::kMass, tq);
    control_law(c, q, qd, qr, z, z, tq.M, ff, tau);
    ASSERT_TRUE(integ.step(2e-3, tau, q, qd, lam).ok);
  }
  EXPECT_LT((q - qr).norm(), 1e-6 * qr.norm());
}

// The one-segment robot tracing X = 20 cos(2 pi t), Y = 20 sin(2 pi t), Z = 60 mm (1 Hz), its
// postures from the single-segment closed-form IK (MATH.md section 4).
IkTrack circle_track(const RobotModel& m, double T, int points) {
  IkTrack track;
  for (int i = 0; i < points; ++i) {
    IkPoint p;
    p.t_s = T * i / (points - 1);
    const double r = 20.0, z = 60.0;
    const double theta = 2.0 * std::atan2(r, z), R = (r * r + z * z) / (2 * r);
    p.q = Configuration(3);
    p.q << R * theta - m.segments[0].length_mm, theta, 2.0 * M_PI * p.t_s;
    p.target_mm =
        Eigen::Vector3d(r * std::cos(2 * M_PI * p.t_s), r * std::sin(2 * M_PI * p.t_s), z);
    p.tip_mm = tip_position(m, p.q);
    p.converged = true;
    track.points.push_back(p);
  }
  return track;
}

TEST(ClosedLoop, DefaultsTrackA1HzCircleWithinOnePercentOfTheLength) {
  // ControllerConfig' defaults (full feedforward with the reference's rates, kp 400, kv 40) on
  // the default model (the authors', creep on) at the default 1 kHz, three bellows: a 1 Hz
  // circle of 20 mm radius, started at rest on the reference, stays within 1 % of the robot's
  // maximum length (70.84 mm) once the start transient is over (the second loop), with no
  // saturated pressure.
  RobotModel m;
  m.segments.assign(1, SegmentSpec{});
  const IkTrack track = circle_track(m, 2.0, 501);
  ASSERT_LT((track.points[7].tip_mm - track.points[7].target_mm).norm(), 1e-9);
  SimulationConfig cfg;
  cfg.start_at_reference = true;
  Result<SimLog> r = simulate(m, cfg, track);
  ASSERT_TRUE(r.ok());
  const SimLog& log = r.value();
  ASSERT_FALSE(log.failed) << log.failure;
  EXPECT_EQ(log.saturated_steps, 0);
  double worst = 0.0, steady = 0.0, peak_pa = 0.0;
  for (std::size_t i = 0; i < log.size(); ++i) {
    const double e = (log.tip_mm[i] - log.target_mm[i]).norm();
    worst = std::max(worst, e);
    if (i >= log.size() / 2) steady = std::max(steady, e);
    peak_pa = std::max(peak_pa, log.u_pa[i].cwiseAbs().maxCoeff());
  }
  std::printf(
      "1 Hz circle, defaults: max error %.4f mm (start transient: at rest on a reference "
      "moving at 126 mm/s), %.4f mm over the second half (%.3f %% of %.2f mm), peak |u| "
      "%.1f kPa\n",
      worst, steady, 100 * steady / log.max_length_mm, log.max_length_mm, peak_pa * 1e-3);
  EXPECT_LT(steady, 0.01 * log.max_length_mm);
}

// Feeding the reference's whole inverse dynamics forward (damping, Coriolis and creep forces of
// the motion) makes the reference a solution of the model, leaving only the reference's
// interpolation and the zero-order hold; the paper's static law lags.
TEST(ClosedLoop, FullFeedforwardRemovesTheLagOfAFastCircle) {
  RobotModel m;
  m.segments.assign(1, SegmentSpec{});
  const IkTrack track = circle_track(m, 2.0, 501);
  SimulationConfig cfg;
  cfg.rate_hz = 250;
  cfg.start_at_reference = true;
  cfg.controller.kp = 400;
  cfg.controller.kv = 40;
  cfg.controller.reference_rates = true;
  auto steady_max = [&](Feedforward ff) {
    cfg.controller.feedforward = ff;
    Result<SimLog> r = simulate(m, cfg, track);
    EXPECT_TRUE(r.ok() && !r.value().failed);
    const SimLog& log = r.value();
    EXPECT_EQ(log.saturated_steps, 0);
    double worst = 0.0;
    for (std::size_t i = log.size() / 2; i < log.size(); ++i)
      worst = std::max(worst, (log.tip_mm[i] - log.target_mm[i]).norm());
    return worst;
  };
  const double e_static = steady_max(Feedforward::Static);
  const double e_full = steady_max(Feedforward::Full);
  std::printf("1 Hz circle at 250 Hz, second half: static %.3f mm, full %.4f mm\n", e_static,
              e_full);
  EXPECT_GT(e_static, 1.0);  // mm: the lag the paper's law shows
  EXPECT_LT(e_full, 0.3);    // measured 0.22 mm: the zero-order hold of 4 ms
  EXPECT_LT(e_full, 0.1 * e_static);
  // Without the reference's rates there is nothing to feed forward: refused, not ignored.
  cfg.controller.reference_rates = false;
  EXPECT_FALSE(simulate(m, cfg, track).ok());
}

}  // namespace
}  // namespace softik::core
