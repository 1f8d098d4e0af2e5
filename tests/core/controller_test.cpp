// Reference interpolation, the control law's feedforward, delay line, closed-loop convergence.
#include "core/controller.hpp"

#include <gtest/gtest.h>

#include "core/actuator.hpp"
#include "core/integrator.hpp"
#include "core/kinematics.hpp"
#include "core/simulation.hpp"

namespace softik::core {
namespace {

TEST(Reference, InterpolatesLinearlyAndClampsOutsideItsSpan) {
  std::vector<double> t = {0.0, 1.0, 3.0};
  std::vector<Eigen::VectorXd> q = {Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 2), Eigen::Vector2d(3, 2)};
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
  ControllerParams c;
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
        ControllerParams c;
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

TEST(DelayLine, DelaysByTheGivenNumberOfSteps) {
  DelayLine d(3, Eigen::VectorXd::Zero(1));
  for (int k = 1; k <= 10; ++k) {
    const double out = d.push(Eigen::VectorXd::Constant(1, k))[0];
    EXPECT_EQ(out, k > 3 ? k - 3 : 0) << k;
  }
  DelayLine none(0, Eigen::VectorXd::Zero(1));
  EXPECT_EQ(none.push(Eigen::VectorXd::Constant(1, 7))[0], 7);
}

TEST(ClosedLoop, ModelBasedPdConvergesToAConstantReference) {
  RobotModel m;
  m.segments.assign(1, SegmentSpec{});
  PccDynamics dyn(m, DynamicsParams{});
  ImplicitMidpoint integ(dyn);
  ControllerParams c;
  const Eigen::VectorXd qr = Eigen::Vector3d(0.03, 10.0, -6.0), z = Eigen::VectorXd::Zero(3);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(3), qd = z, tau;
  DynamicsTerms tq, tr;
  dyn.evaluate(qr, z, false, tr);
  // The slowest closed-loop pole is the strain's: s^2 + (kv + R/M) s + kp, about -2.4 1/s.
  for (int k = 0; k < 4000; ++k) {
    dyn.evaluate(q, qd, false, tq);
    control_law(c, q, qd, qr, z, z, tq.M, tr.K + tr.G, tau);
    ASSERT_TRUE(integ.step(2e-3, tau, q, qd).ok);
  }
  EXPECT_LT((q - qr).norm(), 1e-6 * qr.norm());
}

// One 3D segment circling its bending plane at 1 Hz under bellows, from rest at the reference: the
// static feedforward leaves the PD terms to supply the motion's damping and Coriolis forces, so
// the tip lags; feeding the reference's whole inverse dynamics forward makes the reference a
// solution of the model, leaving only the reference's interpolation and the zero-order hold.
TEST(ClosedLoop, FullFeedforwardRemovesTheLagOfAFastCircle) {
  RobotModel m;
  m.segments.assign(1, SegmentSpec{});
  IkTrack track;
  const int points = 501;
  for (int i = 0; i < points; ++i) {
    IkPoint p;
    p.t_s = 2.0 * i / (points - 1);
    p.q = Configuration(3);
    p.q << 2.0, 0.6, 2.0 * M_PI * p.t_s;
    p.target_mm = p.tip_mm = tip_position(m, p.q);
    p.converged = true;
    track.points.push_back(p);
  }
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
  EXPECT_GT(e_static, 1.0);  // mm: the lag the paper's law shows
  EXPECT_LT(e_full, 0.2);
  EXPECT_LT(e_full, 0.1 * e_static);
  // Without the reference's rates there is nothing to feed forward: refused, not ignored.
  cfg.controller.reference_rates = false;
  EXPECT_FALSE(simulate(m, cfg, track).ok());
}

}  // namespace
}  // namespace softik::core
