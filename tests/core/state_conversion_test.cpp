// (dL, theta, phi) <-> dynamics state (eps, kx, ky), and agreement of the kinematic FK with the
// dynamic model's own backbone.
#include <gtest/gtest.h>

#include <cmath>

#include "core/dynamics.hpp"
#include "core/kinematics.hpp"

namespace softik::core {
namespace {

RobotModel robot(int segments, bool planar, bool compensate = true) {
  RobotModel m;
  m.dimension = planar ? 2 : 3;
  m.compensate_drift = compensate;
  m.segments.assign(segments, SegmentSpec{});
  if (planar)
    for (auto& s : m.segments) s.bending_min_rad = -s.bending_max_rad;
  return m;
}

TEST(StateConversion, MatchesTheDefinitionsByHand) {
  const RobotModel m = robot(1, false);
  Configuration q(3);
  q << 3.0, 1.0, 0.5;  // dL mm, theta, phi
  const Eigen::VectorXd s = to_dynamics_state(m, q);
  const double L = 0.0644;  // curvature per rest length: theta / L, whatever the stretch
  EXPECT_NEAR(s[0], 3.0 / 64.4, 1e-15);
  EXPECT_NEAR(s[1], std::cos(0.5) / L, 1e-12);
  EXPECT_NEAR(s[2], std::sin(0.5) / L, 1e-12);
  // Without compensation L + dL is the chord sum; the arc is longer by c(theta, n); the
  // curvature per rest length does not change.
  const RobotModel raw = robot(1, false, false);
  const double c = (1.0 / 6) / (2 * std::sin(1.0 / 12));
  const Eigen::VectorXd r = to_dynamics_state(raw, q);
  EXPECT_NEAR(r[0], (67.4 * c - 64.4) / 64.4, 1e-12);
  EXPECT_NEAR(std::hypot(r[1], r[2]), 1.0 / L, 1e-9);
}

TEST(StateConversion, RoundTripsBothWays) {
  for (bool planar : {false, true}) {
    for (bool comp : {true, false}) {
      const RobotModel m = robot(3, planar, comp);
      Configuration q(9);
      q << 2.0, 0.8, planar ? 0.0 : 1.1, -4.0, planar ? -0.6 : 0.3, planar ? 0.0 : -2.0, 0.5,
          planar ? 0.2 : 0.0, 0.0;
      const Configuration back = from_dynamics_state(m, to_dynamics_state(m, q));
      for (int j = 0; j < 9; ++j) EXPECT_NEAR(back[j], q[j], 1e-11) << j << " planar " << planar;
    }
  }
}

TEST(StateConversion, KinematicTipEqualsTheDynamicBackboneTip) {
  // Compensated PCC kinematics and the dynamics' arc chain describe the same robot.
  for (bool planar : {false, true}) {
    const RobotModel m = robot(4, planar);
    PccDynamics dyn(m, DynamicsConfig{});  // the dynamics' backbone in its own coordinates
    Eigen::VectorXd s(dyn.dof());
    for (int j = 0; j < dyn.dof(); ++j)
      s[j] = (j % dyn.vars_per_segment() == 0) ? 0.01 * (j + 1) : 3.0 * std::sin(1.7 * j + 0.3);
    const Eigen::Vector3d fk = tip_position(m, from_dynamics_state(m, s));
    const Eigen::Vector3d dk = 1e3 * dyn.tip_position_m(s);
    EXPECT_LT((fk - dk).norm(), 1e-9)
        << "planar " << planar << " fk " << fk.transpose() << " dyn " << dk.transpose();
  }
}

TEST(StateConversion, TipOfADynamicsStateIsTheKinematicTip) {
  // The simulation logs tip_position_of_dynamics_state at every step; it must be the kinematic
  // model's tip (not the dynamic backbone's), for every convention and drift setting, to
  // rounding (it takes phi's cos and sin from the curvature, not atan2).
  for (bool planar : {false, true}) {
    for (bool comp : {true, false}) {
      for (Convention conv : {Convention::Pcc, Convention::Paper}) {
        for (int segments : {1, 2, 4}) {
          RobotModel m = robot(segments, planar, comp);
          m.convention = conv;
          const int vps = planar ? 2 : 3;
          for (int trial = 0; trial < 20; ++trial) {
            Eigen::VectorXd s(vps * segments);
            for (int j = 0; j < s.size(); ++j) {
              const double r = std::sin(12.9898 * (trial + 1) + 78.233 * (j + 1)) * 43758.5453;
              const double u = r - std::floor(r);  // in [0, 1)
              s[j] = (j % vps == 0) ? 0.2 * (u - 0.5) : 40.0 * (u - 0.5);
            }
            if (trial == 0) s.setZero();  // straight
            if (trial == 1)
              for (int j = 1; j < s.size(); j += vps) s[j] = 1e-9;  // nearly straight
            const Eigen::Vector3d a = tip_position(m, from_dynamics_state(m, s));
            const Eigen::Vector3d b = tip_position_of_dynamics_state(m, s);
            EXPECT_LE((a - b).norm(), 1e-12 * (1.0 + a.norm()))
                << "planar " << planar << " comp " << comp << " segments " << segments << " trial "
                << trial;
          }
        }
      }
    }
  }
}

}  // namespace
}  // namespace softik::core
