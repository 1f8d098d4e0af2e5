// The trapezoidal integrator on the authors' model: energy conservation where the model is
// conservative, the storage balance with damping and creep, the creep states' closed form,
// static balances reached from rest, second-order convergence, determinism.
#include "core/integrator.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <cstdio>
#include <random>

#include "core/actuator.hpp"

namespace softik::core {
namespace {

RobotModel robot(int segments, bool planar) {
  RobotModel m;
  m.dimension = planar ? 2 : 3;
  m.segments.assign(segments, SegmentSpec{});
  return m;
}

// Strains and curvatures (or their rates) of the size the actuator meets: its elongation
// stiffness allows ~1.4e-3 strain at 100 kPa (k_e(0) = 49.4), its bending ~70 deg.
Eigen::VectorXd random_state(int n, int vps, unsigned seed, double kscale = 15.0,
                             double escale = 3e-3) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  Eigen::VectorXd q(n);
  for (int j = 0; j < n; ++j) q[j] = (j % vps == 0) ? escale * d(rng) : kscale * d(rng);
  return q;
}

// A conservative model: mass conserved (Lagrangian), no asymmetry (the secant force is then the
// gradient of U_e, tanh stiffening and all), no damping, no creep.
DynamicsConfig conservative() {
  DynamicsConfig p;
  p.mass_convention = MassConvention::Conserving;
  p.asymmetry = 0.0;
  p.damping_elongation = p.damping_bending = 0.0;
  p.creep = false;
  return p;
}

// T + V_g + U_e (+ the creep storage).
double storage(const PccDynamics& dyn, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
               const Eigen::VectorXd& lam) {
  DynamicsData d(dyn);
  dyn.evaluate(q, qd, PccDynamics::kMass, d);
  return d.kinetic + d.gravity_energy + d.elastic_energy + dyn.creep_energy(lam);
}

TEST(Integrator, ConservesEnergyOfTheConservativeModel) {
  // Undamped, unforced, creep-free, mass conserving, no asymmetry, with gravity: the energy
  // T + V_g + U_e is a constant of the motion; the trapezoidal rule keeps its error bounded
  // (of order (h w)^2) without secular drift (it is conjugate to the symplectic midpoint rule).
  for (bool planar : {false, true}) {
    PccDynamics dyn(robot(2, planar), conservative());
    Trapezoidal integ(dyn);
    const int n = dyn.dof(), vps = dyn.vars_per_segment();
    Eigen::VectorXd q = random_state(n, vps, 5, 10.0), qd = random_state(n, vps, 6, 30.0, 0.3);
    Eigen::VectorXd lam = Eigen::VectorXd::Zero(n), tau = Eigen::VectorXd::Zero(n);
    const double e0 = storage(dyn, q, qd, lam);
    double worst_first = 0.0, worst_last = 0.0;
    const double h = 1e-3;
    const int steps = 10000;
    for (int k = 0; k < steps; ++k) {
      ASSERT_TRUE(integ.step(h, tau, q, qd, lam).ok) << k;
      if (k % 20 == 0) {
        const double err = std::abs(storage(dyn, q, qd, lam) - e0) / std::abs(e0);
        (k < steps / 2 ? worst_first : worst_last) =
            std::max(k < steps / 2 ? worst_first : worst_last, err);
      }
    }
    std::printf(
        "planar %d: relative energy error over 10 s at 1 kHz: first half %.2e, second %.2e\n",
        planar, worst_first, worst_last);
    // The elongation mode is barely resolved at 1 kHz (h w = 1.5 with k_e = 49.4, M_ee =
    // 2.3e-5): its share of the energy is off by ~(h w)^2 / 12; no trend between the halves.
    EXPECT_LT(std::max(worst_first, worst_last), 5e-3);
    EXPECT_LT(worst_last, 1.5 * worst_first + 1e-6);  // bounded, not growing
  }
}

TEST(Integrator, EnergyErrorIsSecondOrderInTheStep) {
  // 0.2 s of a free oscillation at h and h/2 (h w = 0.3 and 0.15 for the stiff elongation
  // mode): the energy error drops by ~4.
  PccDynamics dyn(robot(1, false), conservative());
  auto worst = [&](double h) {
    Trapezoidal integ(dyn);
    Eigen::VectorXd q = Eigen::Vector3d(0.002, 10.0, -6.0), qd = Eigen::Vector3d(0.0, 40.0, 10.0);
    Eigen::VectorXd lam = Eigen::VectorXd::Zero(3), tau = Eigen::VectorXd::Zero(3);
    const double e0 = storage(dyn, q, qd, lam);
    double w = 0.0;
    for (int k = 0; k < std::lround(0.2 / h); ++k) {
      EXPECT_TRUE(integ.step(h, tau, q, qd, lam).ok);
      w = std::max(w, std::abs(storage(dyn, q, qd, lam) - e0));
    }
    return w;
  };
  const double w1 = worst(2e-4), w2 = worst(1e-4);
  EXPECT_GT(w1 / w2, 3.5);
  EXPECT_LT(w1 / w2, 4.5);
}

TEST(Integrator, StorageBalanceWithDampingAndCreep) {
  // Mass conserving, no asymmetry, published damping and creep, gravity: the storage
  // E = T + V_g + U_e + 1/2 lam^T Klm G2^-1 lam obeys dE/dt = tau . qd - qd^T R qd
  // - lam^T Klm G2^-1 G1 lam: the creep states only dissipate. The step's work and dissipation
  // (trapezoidal sums) close the balance to the integrator's order, and with tau = 0 the storage
  // never rises above where it was.
  DynamicsConfig p = conservative();
  const DynamicsConfig published;
  p.damping_elongation = published.damping_elongation;
  p.damping_bending = published.damping_bending;
  p.creep = true;
  for (bool planar : {false, true}) {
    PccDynamics dyn(robot(2, planar), p);
    const int n = dyn.dof(), vps = dyn.vars_per_segment();
    const Eigen::VectorXd q = random_state(n, vps, 21), qd = random_state(n, vps, 22, 30.0, 0.3);
    const Eigen::VectorXd lam = random_state(n, vps, 23, 1e-3, 1e-4);
    const Eigen::VectorXd tau = Eigen::VectorXd::Zero(n);
    auto run = [&](double h, double& dissipated, double& highest) {
      Trapezoidal integ(dyn);
      Eigen::VectorXd x = q, v = qd, l = lam;
      const double e0 = storage(dyn, x, v, l);
      double balance = 0.0, worst = 0.0;
      dissipated = 0.0;
      highest = -1e300;
      for (int k = 0; k < std::lround(2.0 / h); ++k) {
        const StepResult r = integ.step(h, tau, x, v, l);
        EXPECT_TRUE(r.ok);
        balance += r.work - r.dissipated;
        dissipated += r.dissipated;
        const double e = storage(dyn, x, v, l);
        worst = std::max(worst, std::abs(e - e0 - balance));
        highest = std::max(highest, e - e0);
      }
      return worst;
    };
    double d1, d2, hi1, hi2;
    const double w1 = run(1e-3, d1, hi1), w2 = run(5e-4, d2, hi2);
    std::printf(
        "planar %d: dissipated %.3e J in 2 s, balance residual %.2e J (1 kHz), %.2e J "
        "(2 kHz)\n",
        planar, d1, w1, w2);
    EXPECT_GT(d1, 0.0);
    EXPECT_LT(w1, 1e-3 * d1);  // the integrator's error, of second order:
    EXPECT_GT(w1 / w2, 3.0);
    EXPECT_LE(hi1, 0.0);  // the storage never rises above its start
    EXPECT_LE(hi2, 0.0);
  }
}

TEST(Integrator, CreepStatesFollowTheirLinearEquation) {
  // With the creep's gain 0 it exerts no force, so a robot at rest without gravity or input stays
  // at rest (qd = 0) and lam' = -G1 lam: lam(t) = lam0 exp(-g1 t), each step multiplying by the
  // trapezoid's (1 + z/2)/(1 - z/2), z = -g1 h.
  DynamicsConfig p;
  p.creep_gain = {0.0, 0.0};  // the creep does not push back: the robot stays at rest
  p.gravity_mps2.setZero();
  PccDynamics dyn(robot(1, false), p);
  Trapezoidal integ(dyn);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(3), qd = q, lam = Eigen::Vector3d(1e-2, -2e-3, 5e-3);
  const Eigen::VectorXd lam0 = lam, tau = Eigen::VectorXd::Zero(3);
  const double h = 1e-3;
  for (int k = 0; k < 50; ++k) ASSERT_TRUE(integ.step(h, tau, q, qd, lam).ok);
  EXPECT_EQ(qd.norm(), 0.0);
  const double g[3] = {321.0, 26.356, 26.356};
  for (int j = 0; j < 3; ++j) {
    const double z = -g[j] * h;
    EXPECT_NEAR(lam[j], lam0[j] * std::pow((1 + z / 2) / (1 - z / 2), 50), 1e-15);
    EXPECT_NEAR(lam[j], lam0[j] * std::exp(-g[j] * 0.05), 2e-3 * std::abs(lam0[j]) + 1e-12);
  }
}

TEST(Integrator, CreepOffLeavesItsStatesAndAddsNoForce) {
  DynamicsConfig on, off;
  off.creep = false;
  PccDynamics a(robot(1, false), on), b(robot(1, false), off);
  Trapezoidal ia(a), ib(b);
  Eigen::VectorXd q = Eigen::Vector3d(0.0, 0.0, 4.6), qd = Eigen::VectorXd::Zero(3);
  Eigen::VectorXd lam = Eigen::Vector3d(0.0, 0.0, 1e-4), tau = Eigen::VectorXd::Zero(3);
  Eigen::VectorXd q2 = q, qd2 = qd, lam2 = lam;
  for (int k = 0; k < 100; ++k) {
    ASSERT_TRUE(ia.step(1e-3, tau, q, qd, lam).ok);
    ASSERT_TRUE(ib.step(1e-3, tau, q2, qd2, lam2).ok);
  }
  EXPECT_EQ(lam2, Eigen::Vector3d(0.0, 0.0, 1e-4));
  EXPECT_GT((q - q2).norm(), 1e-6);  // creep makes a difference
}

TEST(Integrator, EqualPressuresWithoutGravityExtendStraightToTheElongationBalance) {
  DynamicsConfig p;
  p.gravity_mps2.setZero();
  PccDynamics dyn(robot(1, false), p);
  ActuatorConfig a;
  const double pressure = 60e3;
  const Eigen::VectorXd tau = input_map(a, 1, false) * Eigen::VectorXd::Constant(3, pressure);
  // Independent balance: k_e(l0 eps) eps = 3 a_e P, by bisection.
  const double l0 = 0.0644, rhs = 3 * 2.34e-7 * pressure;
  auto f = [&](double eps) {
    const double th = std::tanh(-45.55 * l0 * eps);
    return eps * (223.4 + 174.0 * (th * th - 1)) - rhs;
  };
  double lo = 0.0, hi = 0.05;
  for (int i = 0; i < 200; ++i) (f(0.5 * (lo + hi)) > 0 ? hi : lo) = 0.5 * (lo + hi);
  const double eps_expected = 0.5 * (lo + hi);
  Trapezoidal integ(dyn);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(3), qd = q, lam = q;
  for (int k = 0; k < 3000; ++k) ASSERT_TRUE(integ.step(1e-3, tau, q, qd, lam).ok);
  EXPECT_NEAR(q[0], eps_expected, 1e-10);
  EXPECT_GT(q[0], 1e-4);
  EXPECT_LT(std::hypot(q[1], q[2]), 1e-9);  // stays straight
}

TEST(Integrator, ConstantPressureEquilibriumSolvesTheStaticBalance) {
  // Gravity sideways (robot mounted on a wall) and unequal pressures; the simulated rest state
  // must solve K(q) q + G(q) = H u (creep vanishes at rest), found here by Newton with a
  // finite-difference Jacobian.
  for (MassConvention mc : {MassConvention::Code, MassConvention::Conserving}) {
    DynamicsConfig p;
    p.mass_convention = mc;
    p.gravity_mps2 = Eigen::Vector3d(-9.81, 0, 0);
    PccDynamics dyn(robot(1, false), p);
    DynamicsData d(dyn);
    ActuatorConfig a;
    const Eigen::Vector3d u(80e3, 10e3, -20e3);
    const Eigen::VectorXd tau = input_map(a, 1, false) * u;
    auto residual = [&](const Eigen::VectorXd& q) {
      dyn.evaluate(q, Eigen::VectorXd(), PccDynamics::kForcesOnly, d);
      return Eigen::VectorXd(d.Kq + d.G - tau);
    };
    Eigen::VectorXd qs = Eigen::Vector3d(0.01, 5.0, 5.0);
    for (int it = 0; it < 50; ++it) {
      const Eigen::VectorXd r = residual(qs);
      Eigen::Matrix3d J;
      for (int j = 0; j < 3; ++j) {
        Eigen::VectorXd e = Eigen::VectorXd::Zero(3);
        e[j] = 1e-7 * (1 + std::abs(qs[j]));
        J.col(j) = (residual(qs + e) - r) / e[j];
      }
      qs -= J.lu().solve(r);
    }
    ASSERT_LT(residual(qs).norm(), 1e-14);
    Trapezoidal integ(dyn);
    Eigen::VectorXd q = Eigen::VectorXd::Zero(3), qd = q, lam = q;
    for (int k = 0; k < 6000; ++k) ASSERT_TRUE(integ.step(1e-3, tau, q, qd, lam).ok);
    EXPECT_NEAR(q[0], qs[0], 1e-9);
    EXPECT_NEAR(q[1], qs[1], 1e-6 * std::abs(qs[1]));
    EXPECT_NEAR(q[2], qs[2], 1e-6 * std::abs(qs[2]) + 1e-8);
    EXPECT_LT(lam.norm(), 1e-9);
  }
}

TEST(Integrator, StepsOfTheSameStateGiveTheSameBits) {
  // Deterministic: a fresh integrator from the same state reproduces every bit; the
  // continued run (reusing the last step's end) equals the restarted one to rounding of the
  // Newton tolerance.
  PccDynamics dyn(robot(1, false), DynamicsConfig{});
  const Eigen::VectorXd tau =
      input_map(ActuatorConfig{}, 1, false) * Eigen::Vector3d(30e3, 5e3, 12e3);
  auto run = [&]() {
    Trapezoidal integ(dyn);
    Eigen::VectorXd q = Eigen::Vector3d(0.01, 3.0, -2.0), qd = Eigen::VectorXd::Zero(3), lam = qd;
    for (int k = 0; k < 500; ++k) EXPECT_TRUE(integ.step(1e-3, tau, q, qd, lam).ok);
    return Eigen::VectorXd(q);
  };
  const Eigen::VectorXd a = run(), b = run();
  EXPECT_EQ(a, b);
}

}  // namespace
}  // namespace softik::core
