// PCC dynamics: M, C qd and G in both mass conventions against closed forms, finite differences of
// M and V_g (the Lagrangian identities, with the code's frozen density), the one-segment kernel
// against the generic sweep, planar against spatial, the backbone against the circular arc.
// (Parity with the authors' code: authors_parity_test.cpp.)
#include "core/dynamics.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>
#include <vector>

namespace softik::core {
namespace {

RobotModel robot(int segments, bool planar) {
  RobotModel m;
  m.dimension = planar ? 2 : 3;
  m.segments.assign(segments, SegmentSpec{});
  return m;
}

DynamicsConfig conserving() {
  DynamicsConfig p;
  p.mass_convention = MassConvention::Conserving;
  return p;
}

// A state with sizeable strain and curvature (1/m), reproducible.
Eigen::VectorXd random_state(int n, int vps, unsigned seed, double kscale = 15.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  Eigen::VectorXd q(n);
  for (int j = 0; j < n; ++j) q[j] = (j % vps == 0) ? 0.08 * d(rng) : kscale * d(rng);
  return q;
}

Eigen::MatrixXd mass_matrix(const PccDynamics& dyn, const Eigen::VectorXd& q) {
  DynamicsData d(dyn);
  dyn.evaluate(q, Eigen::VectorXd(), PccDynamics::kMass, d);
  return d.M;
}

TEST(PccDynamics, StraightSegmentMassMatrixMatchesClosedFormInBothConventions) {
  // Straight, stretched by eps: eps moves slice s along z by s per unit strain; a curvature moves
  // it sideways by (1 + eps) s^2 / 2 and turns it by s (rest arc position s in [0, l0]):
  //   M_ee = m_c l0^2 / 3,  M_kk = m_c [(1 + eps)^2 l0^4 / 20 + rho r^2/4 l0^2 / 3],
  // with the body mass m_c = m0 (conserving) or m0 / (1 + eps) (the code) and the inertia factor
  // rho = 1 (conserving) or 1 / (l0 (1 + eps)) (the code). G_eps = m_c g l0 / 2.
  const double l0 = 0.0644, r = 0.013, eps = 0.05;
  const double m0 = 0.017 / 0.064 * l0;
  for (MassConvention mc : {MassConvention::Code, MassConvention::Conserving}) {
    DynamicsConfig p;
    p.mass_convention = mc;
    PccDynamics dyn(robot(1, false), p);
    DynamicsData d(dyn);
    for (bool generic : {false, true}) {
      const Eigen::VectorXd q = Eigen::Vector3d(eps, 0.0, 0.0);
      if (generic) {
        dyn.evaluate_generic(q, Eigen::VectorXd(), PccDynamics::kMass, d);
      } else {
        dyn.evaluate(q, Eigen::VectorXd(), PccDynamics::kMass, d);
      }
      const bool code = mc == MassConvention::Code;
      const double mc_ = code ? m0 / (1 + eps) : m0;
      const double rho = code ? 1.0 / (l0 * (1 + eps)) : 1.0;
      EXPECT_NEAR(d.M(0, 0), mc_ * l0 * l0 / 3, 1e-15 * d.M(0, 0));
      const double mk =
          mc_ * ((1 + eps) * (1 + eps) * std::pow(l0, 4) / 20 + rho * r * r / 4 * l0 * l0 / 3);
      EXPECT_NEAR(d.M(1, 1), mk, 1e-14 * mk);
      EXPECT_NEAR(d.M(2, 2), mk, 1e-14 * mk);
      EXPECT_NEAR(d.M(0, 1), 0.0, 1e-20);
      EXPECT_NEAR(d.M(1, 2), 0.0, 1e-20);
      EXPECT_NEAR(d.G[0], mc_ * 9.81 * l0 / 2, 1e-14);
      EXPECT_NEAR(d.gravity_energy, mc_ * 9.81 * (1 + eps) * l0 / 2, 1e-15);
    }
  }
}

TEST(PccDynamics, MassMatrixIsSymmetricPositiveDefinite) {
  for (MassConvention mc : {MassConvention::Code, MassConvention::Conserving}) {
    for (bool planar : {false, true}) {
      for (int segs : {1, 2, 4}) {
        DynamicsConfig p;
        p.mass_convention = mc;
        PccDynamics dyn(robot(segs, planar), p);
        for (unsigned seed = 1; seed <= 5; ++seed) {
          const Eigen::MatrixXd M =
              mass_matrix(dyn, random_state(dyn.dof(), dyn.vars_per_segment(), seed));
          EXPECT_LT((M - M.transpose()).norm(), 1e-15 * M.norm());
          Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(M);
          EXPECT_GT(es.eigenvalues().minCoeff(), 0.0)
              << "segments " << segs << " planar " << planar;
        }
      }
    }
  }
}

// C qd of a kinetic energy 1/2 qd^T Mf(q) qd: Mf-dot qd - 1/2 d/dq (qd^T Mf qd), by central
// differences of Mf.
template <class MassOf>
Eigen::VectorXd lagrangian_coriolis(MassOf&& Mf, const Eigen::VectorXd& q,
                                    const Eigen::VectorXd& qd) {
  const int n = static_cast<int>(q.size());
  const double d = 1e-6;
  Eigen::VectorXd c = (Mf(q + d * qd) - Mf(q - d * qd)) / (2 * d) * qd;
  for (int j = 0; j < n; ++j) {
    Eigen::VectorXd e = Eigen::VectorXd::Zero(n);
    e[j] = d * (1 + std::abs(q[j]));
    c[j] -= 0.5 * (qd.dot(Mf(q + e) * qd) - qd.dot(Mf(q - e) * qd)) / (2 * e[j]);
  }
  return c;
}

TEST(PccDynamics, CoriolisForceIsTheLagrangianOneWithTheDensityFrozen) {
  // Conserving: C qd of the true kinetic energy. The code's convention: the body mass and slice
  // inertia scale with 1 / (1 + eps) and 1 / (l0 (1 + eps)); its C qd is that of the kinetic
  // energy with those factors frozen at the current strain: Mf(q') = f_m (M_t(q') + f_r M_r(q')),
  // M_t the translational part (radius 0) and M_r the rotational part of the conserving M.
  for (bool planar : {false, true}) {
    for (int segs : {1, 3}) {
      const RobotModel m = robot(segs, planar);
      PccDynamics cons(m, conserving());
      DynamicsConfig flat = conserving();
      flat.radius_m = 0.0;
      PccDynamics trans(m, flat);
      PccDynamics code(m, DynamicsConfig{});
      const int n = cons.dof(), vps = cons.vars_per_segment();
      const Eigen::VectorXd q = random_state(n, vps, 11 + segs);
      const Eigen::VectorXd qd = random_state(n, vps, 12 + segs, 40.0);
      DynamicsData d(cons);
      cons.evaluate(q, qd, PccDynamics::kCoriolis, d);
      const Eigen::VectorXd c_cons = d.Cqd;
      const Eigen::VectorXd expect_cons = lagrangian_coriolis(
          [&](const Eigen::VectorXd& x) { return mass_matrix(cons, x); }, q, qd);
      EXPECT_LT((c_cons - expect_cons).norm(), 1e-6 * expect_cons.norm()) << planar << segs;
      // The code's frozen factors: with one segment they scale M's translational and rotational
      // parts as a whole.
      if (segs == 1) {
        const double eps = q[0], l0 = cons.rest_length_m(0);
        const double fm = 1.0 / (1.0 + eps), fr = 1.0 / (l0 * (1.0 + eps));
        auto Mf = [&](const Eigen::VectorXd& x) {
          const Eigen::MatrixXd Mt = mass_matrix(trans, x);
          return Eigen::MatrixXd(fm * (Mt + fr * (mass_matrix(cons, x) - Mt)));
        };
        DynamicsData dc(code);
        code.evaluate(q, qd, PccDynamics::kCoriolis, dc);
        const Eigen::VectorXd expect_code = lagrangian_coriolis(Mf, q, qd);
        EXPECT_LT((dc.Cqd - expect_code).norm(), 1e-6 * expect_code.norm()) << planar;
        // ... and the same M at q.
        EXPECT_LT((mass_matrix(code, q) - Mf(q)).norm(), 1e-14 * Mf(q).norm());
      }
    }
  }
}

TEST(PccDynamics, GravityForceIsTheGradientOfItsEnergyWhenMassIsConserved) {
  DynamicsConfig p = conserving();
  p.payload_kg = 0.01;
  p.gravity_mps2 = Eigen::Vector3d(1.0, -2.0, -9.81);
  for (bool planar : {false, true}) {
    PccDynamics dyn(robot(3, planar), p);
    PccDynamics code(robot(3, planar), [&] {
      DynamicsConfig c = p;
      c.mass_convention = MassConvention::Code;
      c.payload_kg = 0.0;
      return c;
    }());
    PccDynamics cons_np(robot(3, planar), [&] {
      DynamicsConfig c = p;
      c.payload_kg = 0.0;
      return c;
    }());
    const int n = dyn.dof();
    DynamicsData d(dyn), dp(dyn), dm(dyn);
    for (unsigned seed : {3u, 4u}) {
      Eigen::VectorXd q = random_state(n, dyn.vars_per_segment(), seed);
      if (seed == 4) q.segment(1, dyn.vars_per_segment() - 1).setConstant(1e-4);  // near straight
      dyn.evaluate(q, Eigen::VectorXd(), 0u, d);
      for (int j = 0; j < n; ++j) {
        const double h = 1e-6 * (1 + std::abs(q[j]));
        Eigen::VectorXd e = Eigen::VectorXd::Zero(n);
        e[j] = h;
        dyn.evaluate(q + e, Eigen::VectorXd(), 0u, dp);
        dyn.evaluate(q - e, Eigen::VectorXd(), 0u, dm);
        const double g_fd = (dp.gravity_energy - dm.gravity_energy) / (2 * h);
        EXPECT_NEAR(d.G[j], g_fd, 1e-7 * (1e-3 + std::abs(g_fd))) << j;
      }
      // One segment at a time, the code's G is the conserving one with the segment's mass scaled
      // by 1 / (1 + eps): here all segments at once only when the strains are equal.
      Eigen::VectorXd qe = q;
      for (int s = 0; s < 3; ++s) qe[s * dyn.vars_per_segment()] = 0.04;
      DynamicsData dc(code), dn(cons_np);
      code.evaluate(qe, Eigen::VectorXd(), 0u, dc);
      cons_np.evaluate(qe, Eigen::VectorXd(), 0u, dn);
      EXPECT_LT((dc.G - dn.G / 1.04).norm(), 1e-14 * dn.G.norm());
    }
  }
}

TEST(PccDynamics, PartialEvaluationsMatchTheFullTerms) {
  // M w (O(n) per point) is M times w; G, K q and the energies do not depend on the parts asked
  // for; kForcesOnly leaves the energies NaN.
  for (bool planar : {false, true}) {
    for (int segs : {1, 3}) {
      DynamicsConfig p;
      p.payload_kg = 0.01;
      PccDynamics dyn(robot(segs, planar), p);
      const int n = dyn.dof();
      const Eigen::VectorXd q = random_state(n, dyn.vars_per_segment(), 17);
      const Eigen::VectorXd qd = random_state(n, dyn.vars_per_segment(), 18, 50.0);
      const Eigen::VectorXd w = random_state(n, dyn.vars_per_segment(), 19, 3.0);
      DynamicsData full(dyn), part(dyn), bare(dyn);
      dyn.evaluate(q, qd, PccDynamics::kMass | PccDynamics::kCoriolis, full);
      dyn.evaluate(q, qd, PccDynamics::kMassTimes | PccDynamics::kCoriolis, part, &w);
      dyn.evaluate(q, qd, PccDynamics::kForcesOnly, bare);
      const Eigen::VectorXd mw = full.M * w;
      EXPECT_LT((part.Mw - mw).norm(), 1e-14 * mw.norm()) << planar << segs;
      EXPECT_LT((part.Cqd - full.Cqd).norm(), 1e-14 * full.Cqd.norm());
      EXPECT_GT(full.Cqd.norm(), 0.0);
      EXPECT_EQ(bare.Kq, full.Kq);
      EXPECT_LE((bare.G - full.G).norm(), 1e-14 * full.G.norm() + 1e-300);
      EXPECT_TRUE(std::isnan(bare.elastic_energy) && std::isnan(bare.gravity_energy));
      EXPECT_EQ(part.elastic_energy, full.elastic_energy);
      EXPECT_NEAR(part.gravity_energy, full.gravity_energy, 1e-15 * std::abs(full.gravity_energy));
      EXPECT_NEAR(full.kinetic, 0.5 * qd.dot(full.M * qd), 1e-14 * full.kinetic);
    }
  }
}

TEST(PccDynamics, OneSegmentKernelMatchesTheGenericSweep) {
  // One 3D segment is evaluated four quadrature points at a time (dynamics_one_segment.cpp);
  // evaluate_generic takes the Dual sweep point by point. Both must agree to rounding for every
  // part, at small and large bending (the lanes' series of 9 and 13 terms, and the closed forms
  // for u = (s |kappa|)^2 >= 1), at zero curvature, under compression, with a payload, in both
  // mass conventions.
  const unsigned kinds[] = {
      PccDynamics::kMass | PccDynamics::kCoriolis,
      PccDynamics::kCoriolis | PccDynamics::kForcesOnly,
      PccDynamics::kMassTimes | PccDynamics::kCoriolis | PccDynamics::kForcesOnly,
      PccDynamics::kMass,
      0u,
      PccDynamics::kForcesOnly};
  int lanes_closed_form = 0;
  for (MassConvention mc : {MassConvention::Code, MassConvention::Conserving}) {
    for (double payload : {0.0, 0.02}) {
      for (int quadrature : {4, 3, 6, 8}) {
        DynamicsConfig p;
        p.mass_convention = mc;
        p.payload_kg = payload;
        p.quadrature_points = quadrature;
        p.gravity_mps2 = Eigen::Vector3d(0.5, -1.0, -9.81);
        PccDynamics dyn(robot(1, false), p);
        DynamicsData ref(dyn), t(dyn);
        // (eps, kx, ky) in 1/m per rest length: theta = l0 |kappa| from 0 to ~3 rad.
        const std::vector<Eigen::Vector3d> states = {
            {0.0, 0.0, 0.0},     {0.02, 3.0, -1.0}, {-0.05, -6.0, 4.0}, {0.08, 10.0, 12.0},
            {0.01, -25.0, 30.0}, {-0.2, 0.0, 9.0},  {0.3, 1e-9, 0.0}};
        for (std::size_t i = 0; i < states.size(); ++i) {
          const Eigen::VectorXd q = states[i];
          const Eigen::VectorXd qd = Eigen::Vector3d(0.7, -40.0 + 10.0 * i, 25.0);
          const Eigen::VectorXd w = Eigen::Vector3d(-0.2, 3.0, 1.5);
          const double l0 = dyn.rest_length_m(0);
          if (l0 * l0 * q.tail(2).squaredNorm() >= 1.0) ++lanes_closed_form;
          for (unsigned parts : kinds) {
            dyn.evaluate_generic(q, qd, parts, ref, &w);
            dyn.evaluate(q, qd, parts, t, &w);
            const auto where = ::testing::Message()
                               << "state " << i << " parts " << parts << " payload " << payload
                               << " points " << quadrature << " code "
                               << (mc == MassConvention::Code);
            const double tol = 1e-14;
            EXPECT_LE((t.G - ref.G).norm(), tol * ref.G.norm()) << where;
            EXPECT_EQ(t.Kq, ref.Kq) << where;
            if (parts & PccDynamics::kMass) {
              EXPECT_LE((t.M - ref.M).norm(), tol * ref.M.norm()) << where;
              EXPECT_EQ(t.M, t.M.transpose()) << where;
            }
            if (parts & PccDynamics::kMassTimes) {
              EXPECT_LE((t.Mw - ref.Mw).norm(), tol * ref.Mw.norm()) << where;
            }
            if (parts & PccDynamics::kCoriolis) {
              EXPECT_LE((t.Cqd - ref.Cqd).norm(), 1e-13 * ref.Cqd.norm() + 1e-300) << where;
            }
            if (!(parts & PccDynamics::kForcesOnly)) {
              EXPECT_NEAR(t.gravity_energy, ref.gravity_energy, tol * std::abs(ref.gravity_energy))
                  << where;
              EXPECT_EQ(t.elastic_energy, ref.elastic_energy) << where;
            }
          }
        }
      }
    }
  }
  EXPECT_GT(lanes_closed_form, 0);  // the closed-form lanes were exercised
}

TEST(PccDynamics, PlanarSweepAgreesWithTheSpatialSweepAtZeroSideCurvature) {
  // Planar robots evaluate M, M w, G, K q and C qd with a 2D sweep of the bending plane; it must
  // agree with the 3D sweep of a spatial robot with ky = 0 and the planar robot's gravity in its
  // local frame, to rounding.
  for (MassConvention mc : {MassConvention::Code, MassConvention::Conserving}) {
    DynamicsConfig p;
    p.mass_convention = mc;
    p.payload_kg = 0.01;
    p.gravity_mps2 = Eigen::Vector3d(1.0, -2.0, -9.81);  // world; in-plane parts act
    const int segs = 3;
    PccDynamics planar(robot(segs, true), p);
    DynamicsConfig p3 = p;
    // Planar local frame: x = world Y, y = world Z, z = world X.
    p3.gravity_mps2 = Eigen::Vector3d(p.gravity_mps2.y(), p.gravity_mps2.z(), p.gravity_mps2.x());
    PccDynamics spatial(robot(segs, false), p3);
    const Eigen::VectorXd q2 = random_state(2 * segs, 2, 31);
    const Eigen::VectorXd qd2 = random_state(2 * segs, 2, 32, 50.0);
    const Eigen::VectorXd w2 = random_state(2 * segs, 2, 33, 5.0);
    Eigen::VectorXd q3 = Eigen::VectorXd::Zero(3 * segs), qd3 = q3, w3 = q3;
    for (int s = 0; s < segs; ++s) {
      q3.segment(3 * s, 2) = q2.segment(2 * s, 2);
      qd3.segment(3 * s, 2) = qd2.segment(2 * s, 2);
      w3.segment(3 * s, 2) = w2.segment(2 * s, 2);
    }
    const unsigned parts = PccDynamics::kMass | PccDynamics::kMassTimes | PccDynamics::kCoriolis;
    DynamicsData t2(planar), t3(spatial);
    planar.evaluate(q2, qd2, parts, t2, &w2);
    spatial.evaluate(q3, qd3, parts, t3, &w3);
    const int n = 2 * segs;
    std::vector<int> idx;  // planar index i -> spatial index
    for (int s = 0; s < segs; ++s) idx.insert(idx.end(), {3 * s, 3 * s + 1});
    Eigen::MatrixXd M3(n, n);
    Eigen::VectorXd G3(n), K3(n), Mw3(n), C3(n);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) M3(i, j) = t3.M(idx[i], idx[j]);
      G3[i] = t3.G[idx[i]];
      K3[i] = t3.Kq[idx[i]];
      Mw3[i] = t3.Mw[idx[i]];
      C3[i] = t3.Cqd[idx[i]];
    }
    const double tol = 1e-12;
    EXPECT_LE((t2.M - M3).norm(), tol * M3.norm());
    EXPECT_LE((t2.G - G3).norm(), tol * G3.norm());
    EXPECT_GT(G3.norm(), 0.0);
    EXPECT_LE((t2.Kq - K3).norm(), tol * K3.norm());
    EXPECT_LE((t2.Mw - Mw3).norm(), tol * Mw3.norm());
    EXPECT_LE((t2.Cqd - C3).norm(), tol * C3.norm());
    EXPECT_NEAR(t2.gravity_energy, t3.gravity_energy, tol * std::abs(t3.gravity_energy));
    EXPECT_NEAR(t2.elastic_energy, t3.elastic_energy, tol * std::abs(t3.elastic_energy));
    EXPECT_NEAR(t2.kinetic, t3.kinetic, tol * t3.kinetic);
    // In-plane motion has no side Coriolis force (mirror symmetry y -> -y of the spatial robot).
    for (int s = 0; s < segs; ++s) EXPECT_NEAR(t3.Cqd[3 * s + 2], 0.0, 1e-14 * C3.norm());
  }
}

TEST(PccDynamics, TipOfTheDynamicBackboneIsTheCircularArc) {
  // One segment: tip = (l/theta)[cos phi (1 - cos theta), sin phi (1 - cos theta), sin theta] with
  // l = l0 (1 + eps) and theta = l0 |kappa| (curvature per rest length).
  PccDynamics dyn(robot(1, false), DynamicsConfig{});
  const double l0 = 0.0644, eps = 0.05, theta = 1.2, phi = 0.7;
  const double l = l0 * (1 + eps);
  Eigen::VectorXd q(3);
  q << eps, std::cos(phi) * theta / l0, std::sin(phi) * theta / l0;
  const Eigen::Vector3d p = dyn.tip_position_m(q);
  EXPECT_NEAR(p[0], l / theta * std::cos(phi) * (1 - std::cos(theta)), 1e-15);
  EXPECT_NEAR(p[1], l / theta * std::sin(phi) * (1 - std::cos(theta)), 1e-15);
  EXPECT_NEAR(p[2], l / theta * std::sin(theta), 1e-15);
  // Planar: base tangent +X, positive k bends toward +Y.
  PccDynamics planar(robot(1, true), DynamicsConfig{});
  Eigen::VectorXd qp(2);
  qp << eps, theta / l0;
  const Eigen::Vector3d pp = planar.tip_position_m(qp);
  EXPECT_NEAR(pp[0], l / theta * std::sin(theta), 1e-15);
  EXPECT_NEAR(pp[1], l / theta * (1 - std::cos(theta)), 1e-15);
  EXPECT_EQ(pp[2], 0.0);
}

TEST(PccDynamics, CreepDiagonalsAndStorage) {
  DynamicsConfig p;
  PccDynamics dyn(robot(2, false), p);
  const Eigen::VectorXd g1 = dyn.creep_decay(), g2 = dyn.creep_coupling(), k = dyn.creep_gain();
  const double e1[6] = {321, 26.356, 26.356, 321, 26.356, 26.356};
  const double e2[6] = {0.522, 0.0018193, 0.0018193, 0.522, 0.0018193, 0.0018193};
  const double ek[6] = {0.523, 0.0153, 0.0153, 0.523, 0.0153, 0.0153};
  for (int j = 0; j < 6; ++j) {
    EXPECT_EQ(g1[j], e1[j]);
    EXPECT_EQ(g2[j], e2[j]);
    EXPECT_EQ(k[j], ek[j]);
  }
  Eigen::VectorXd lam(6);
  lam << 1e-3, 2e-3, -1e-3, 0, 0, 4e-3;
  double s = 0;
  for (int j = 0; j < 6; ++j) s += 0.5 * ek[j] / e2[j] * lam[j] * lam[j];
  EXPECT_NEAR(dyn.creep_energy(lam), s, 1e-15 * s);
  p.creep = false;
  PccDynamics off(robot(2, false), p);
  EXPECT_EQ(off.creep_gain().norm(), 0.0);
  EXPECT_EQ(off.creep_energy(lam), 0.0);
}

}  // namespace
}  // namespace softik::core
