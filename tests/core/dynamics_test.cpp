// PCC dynamics: structure of M and C, energies, forces vs finite differences, conservation laws,
// static balances solved independently.
#include "core/dynamics.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>
#include <vector>

#include "core/actuator.hpp"
#include "core/integrator.hpp"

namespace softik::core {
namespace {

RobotModel robot(int segments, bool planar) {
  RobotModel m;
  m.dimension = planar ? 2 : 3;
  m.segments.assign(segments, SegmentSpec{});
  return m;
}

// A state with sizeable strain and curvature (1/m), reproducible.
Eigen::VectorXd random_state(int n, int vps, unsigned seed, double kscale = 15.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  Eigen::VectorXd q(n);
  for (int j = 0; j < n; ++j) q[j] = (j % vps == 0) ? 0.08 * d(rng) : kscale * d(rng);
  return q;
}

double total_energy(const PccDynamics& dyn, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  DynamicsTerms t;
  dyn.evaluate(q, qd, false, t);
  return t.kinetic + t.gravity_energy + t.elastic_energy;
}

TEST(ArcFunctions, SeriesAndClosedFormAgreeAndDerivativesMatchFiniteDifferences) {
  // E1 = sin x / x, E2 = (1 - cos x)/x^2, E3 = (x - sin x)/x^3 at x = sqrt(u).
  for (double u : {1e-4, 0.3, 0.999999, 1.000001, 4.0, 30.0}) {
    std::array<std::array<double, 3>, 3> e, ep, em;
    arc_functions(u, e);
    const double x = std::sqrt(u);
    if (u > 1e-3) {
      EXPECT_NEAR(e[0][0], std::sin(x) / x, 1e-14);
      EXPECT_NEAR(e[1][0], (1 - std::cos(x)) / u, 1e-13);
      EXPECT_NEAR(e[2][0], (x - std::sin(x)) / (u * x), 1e-12);
    } else {
      EXPECT_NEAR(e[0][0], 1.0 - u / 6, 1e-9);
      EXPECT_NEAR(e[1][0], 0.5 - u / 24, 1e-9);
      EXPECT_NEAR(e[2][0], 1.0 / 6 - u / 120, 1e-9);
    }
    const double h = 1e-6 * std::max(1.0, u);
    arc_functions(u + h, ep);
    arc_functions(u - h, em);
    const double hh = 2 * h;
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(e[k][1], (ep[k][0] - em[k][0]) / hh, 1e-8) << "k=" << k << " u=" << u;
      EXPECT_NEAR(e[k][2], (ep[k][1] - em[k][1]) / hh, 1e-7) << "k=" << k << " u=" << u;
    }
  }
}

TEST(GaussLegendre, IntegratesPolynomialsOfDegree2nMinus1Exactly) {
  std::vector<double> x, w;
  for (int n = 1; n <= 8; ++n) {
    gauss_legendre_01(n, x, w);
    for (int k = 0; k <= 2 * n - 1; ++k) {
      double s = 0;
      for (int i = 0; i < n; ++i) s += w[i] * std::pow(x[i], k);
      EXPECT_NEAR(s, 1.0 / (k + 1), 1e-14) << "n=" << n << " k=" << k;
    }
  }
}

TEST(PccDynamics, StraightSegmentMassMatrixMatchesClosedForm) {
  // Straight, unstretched: eps moves every slice along z by sigma l0 per unit strain,
  // M_ee = m l0^2 / 3; a curvature moves slice sigma sideways by (sigma l0)^2 / 2 and turns it
  // by sigma l0: M_kk = m l0^4 / 20 + m r^2/4 l0^2/3; no coupling.
  DynamicsParams p;
  PccDynamics dyn(robot(1, false), p);
  DynamicsTerms t;
  dyn.evaluate(Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(3), true, t);
  const double m = 0.0173, l0 = 0.0644, r = 0.013;
  EXPECT_NEAR(t.M(0, 0), m * l0 * l0 / 3, 1e-15);
  const double mk = m * std::pow(l0, 4) / 20 + m * r * r / 4 * l0 * l0 / 3;
  EXPECT_NEAR(t.M(1, 1), mk, 1e-16);
  EXPECT_NEAR(t.M(2, 2), mk, 1e-16);
  EXPECT_NEAR(t.M(0, 1), 0.0, 1e-18);
  EXPECT_NEAR(t.M(1, 2), 0.0, 1e-18);
  // Gravity along -z on a straight rod: dV/deps = m g l0 / 2.
  EXPECT_NEAR(t.G[0], m * 9.81 * l0 / 2, 1e-12);
}

TEST(PccDynamics, MassMatrixIsSymmetricPositiveDefinite) {
  for (bool planar : {false, true}) {
    for (int segs : {1, 2, 4}) {
      PccDynamics dyn(robot(segs, planar), DynamicsParams{});
      const int n = dyn.dof();
      for (unsigned seed = 1; seed <= 5; ++seed) {
        const Eigen::VectorXd q = random_state(n, dyn.vars_per_segment(), seed);
        DynamicsTerms t;
        dyn.evaluate(q, Eigen::VectorXd::Zero(n), false, t);
        EXPECT_LT((t.M - t.M.transpose()).norm(), 1e-15 * t.M.norm());
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(t.M);
        EXPECT_GT(es.eigenvalues().minCoeff(), 0.0) << "segments " << segs << " planar " << planar;
      }
    }
  }
}

TEST(PccDynamics, MdotMinusTwoCIsSkewSymmetric) {
  for (bool planar : {false, true}) {
    PccDynamics dyn(robot(3, planar), DynamicsParams{});
    const int n = dyn.dof();
    const Eigen::VectorXd q = random_state(n, dyn.vars_per_segment(), 7);
    const Eigen::VectorXd qd = random_state(n, dyn.vars_per_segment(), 8, 50.0);
    DynamicsTerms t, tp, tm;
    dyn.evaluate(q, qd, true, t);
    const double d = 1e-6;
    dyn.evaluate(q + d * qd, qd, false, tp);
    dyn.evaluate(q - d * qd, qd, false, tm);
    const Eigen::MatrixXd Mdot = (tp.M - tm.M) / (2 * d);
    const Eigen::MatrixXd S = Mdot - 2 * t.C;
    EXPECT_LT((S + S.transpose()).norm(), 1e-6 * Mdot.norm()) << "planar " << planar;
    EXPECT_GT(Mdot.norm(), 0.0);
  }
}

TEST(PccDynamics, PartialEvaluationsMatchTheFullTerms) {
  // evaluate_parts' O(n) momentum M qd and Coriolis force C^T qd (what the integrator uses) are
  // the full M and C applied to qd, with a payload too; G, K and the energies do not depend on
  // the parts asked for.
  for (bool planar : {false, true}) {
    DynamicsParams p;
    p.payload_kg = 0.01;
    PccDynamics dyn(robot(3, planar), p);
    const int n = dyn.dof();
    const Eigen::VectorXd q = random_state(n, dyn.vars_per_segment(), 17);
    const Eigen::VectorXd qd = random_state(n, dyn.vars_per_segment(), 18, 50.0);
    DynamicsTerms full, part, forces;
    dyn.evaluate(q, qd, true, full);
    dyn.evaluate_parts(q, qd, PccDynamics::kMomentum | PccDynamics::kCoriolisForce, part);
    dyn.evaluate_parts(q, qd, 0u, forces);
    DynamicsTerms bare;
    dyn.evaluate_parts(q, qd, PccDynamics::kForcesOnly, bare);
    EXPECT_EQ(bare.K, full.K);
    EXPECT_LE((bare.G - full.G).norm(), 1e-14 * full.G.norm());
    EXPECT_TRUE(std::isnan(bare.elastic_energy) && std::isnan(bare.gravity_energy));
    const Eigen::VectorXd mqd = full.M * qd, cqd = full.C.transpose() * qd;
    EXPECT_LT((part.Mqd - mqd).norm(), 1e-13 * mqd.norm()) << "planar " << planar;
    EXPECT_LT((part.Cqd - cqd).norm(), 1e-12 * cqd.norm()) << "planar " << planar;
    EXPECT_GT(cqd.norm(), 0.0);
    for (const DynamicsTerms* t : {&part, &forces}) {
      EXPECT_LE((t->G - full.G).norm(), 1e-14 * full.G.norm());  // planar: G = 0 (gravity along -z)
      EXPECT_EQ(t->K, full.K);
      EXPECT_NEAR(t->gravity_energy, full.gravity_energy, 1e-15 * std::abs(full.gravity_energy));
      EXPECT_EQ(t->elastic_energy, full.elastic_energy);
    }
  }
}

TEST(PccDynamics, PlanarSweepAgreesWithTheSpatialSweepAtZeroSideCurvature) {
  // Planar robots evaluate M, G, K, M qd and C^T qd with a 2D sweep of the bending plane; it must
  // agree with the 3D sweep (a spatial robot with ky = 0 and the planar robot's gravity in its
  // local frame, and the planar robot's own 3D path, taken when C is asked for) to rounding.
  DynamicsParams p;
  p.payload_kg = 0.01;
  p.gravity_mps2 = Eigen::Vector3d(1.0, -2.0, -9.81);  // world; in-plane parts act
  const int segs = 3;
  PccDynamics planar(robot(segs, true), p);
  DynamicsParams p3 = p;
  // Planar local frame: x = world Y, y = world Z, z = world X.
  p3.gravity_mps2 = Eigen::Vector3d(p.gravity_mps2.y(), p.gravity_mps2.z(), p.gravity_mps2.x());
  PccDynamics spatial(robot(segs, false), p3);
  const Eigen::VectorXd q2 = random_state(2 * segs, 2, 31);
  const Eigen::VectorXd qd2 = random_state(2 * segs, 2, 32, 50.0);
  Eigen::VectorXd q3 = Eigen::VectorXd::Zero(3 * segs), qd3 = Eigen::VectorXd::Zero(3 * segs);
  for (int s = 0; s < segs; ++s) {
    q3.segment(3 * s, 2) = q2.segment(2 * s, 2);
    qd3.segment(3 * s, 2) = qd2.segment(2 * s, 2);
  }
  const unsigned parts = PccDynamics::kMass | PccDynamics::kMomentum | PccDynamics::kCoriolisForce;
  DynamicsTerms t2, t3, own3d;
  planar.evaluate_parts(q2, qd2, parts, t2);
  spatial.evaluate_parts(q3, qd3, parts, t3);
  planar.evaluate(q2, qd2, true, own3d);  // the Coriolis matrix: 3D sweep with vps = 2
  std::vector<int> idx;  // planar index i -> spatial index
  for (int s = 0; s < segs; ++s) idx.insert(idx.end(), {3 * s, 3 * s + 1});
  const int n = 2 * segs;
  Eigen::MatrixXd M3(n, n);
  Eigen::VectorXd G3(n), K3(n), Mqd3(n), Cqd3(n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) M3(i, j) = t3.M(idx[i], idx[j]);
    G3[i] = t3.G[idx[i]];
    K3[i] = t3.K[idx[i]];
    Mqd3[i] = t3.Mqd[idx[i]];
    Cqd3[i] = t3.Cqd[idx[i]];
  }
  const double tol = 1e-12;
  EXPECT_LE((t2.M - M3).norm(), tol * M3.norm());
  EXPECT_LE((t2.M - own3d.M).norm(), tol * M3.norm());
  EXPECT_LE((t2.G - G3).norm(), tol * G3.norm());
  EXPECT_GT(G3.norm(), 0.0);
  EXPECT_LE((t2.K - K3).norm(), tol * K3.norm());
  EXPECT_LE((t2.Mqd - Mqd3).norm(), tol * Mqd3.norm());
  EXPECT_LE((t2.Cqd - Cqd3).norm(), tol * Cqd3.norm());
  EXPECT_LE((t2.Cqd - own3d.C.transpose() * qd2).norm(), 1e-11 * Cqd3.norm());
  EXPECT_NEAR(t2.gravity_energy, t3.gravity_energy, tol * std::abs(t3.gravity_energy));
  EXPECT_NEAR(t2.elastic_energy, t3.elastic_energy, tol * std::abs(t3.elastic_energy));
  EXPECT_NEAR(t2.kinetic, t3.kinetic, tol * t3.kinetic);
  // In-plane motion has no side momentum (mirror symmetry y -> -y of the spatial robot); its
  // side gravity force is the out-of-plane load the planar model leaves out.
  for (int s = 0; s < segs; ++s) EXPECT_NEAR(t3.Mqd[3 * s + 2], 0.0, 1e-14 * Mqd3.norm());
}

TEST(PccDynamics, OneSegmentKernelMatchesTheGenericSweep) {
  // One 3D segment is evaluated four quadrature points at a time (dynamics.cpp,
  // one_segment_chunk); asking for the Coriolis matrix takes the generic sweep instead (Dual
  // numbers through arc_point, point by point). Both must agree to rounding for every part, at
  // small and large bending (the lanes' series of 9 and 13 terms, and the closed forms for
  // u = (sigma theta)^2 >= 1), at zero curvature, under compression and with a payload.
  const unsigned kinds[] = {PccDynamics::kMass | PccDynamics::kMomentum | PccDynamics::kCoriolisForce,
                            PccDynamics::kMomentum | PccDynamics::kCoriolisForce |
                                PccDynamics::kForcesOnly,
                            PccDynamics::kMass, 0u, PccDynamics::kForcesOnly};
  const unsigned full = PccDynamics::kMass | PccDynamics::kMomentum | PccDynamics::kCoriolisForce |
                      PccDynamics::kCoriolisMatrix;
  int lanes_closed_form = 0;
  for (double payload : {0.0, 0.02}) {
    for (int quadrature : {4, 3, 6}) {
      DynamicsParams p;
      p.payload_kg = payload;
      p.quadrature_points = quadrature;
      p.gravity_mps2 = Eigen::Vector3d(0.5, -1.0, -9.81);
      PccDynamics dyn(robot(1, false), p);
      // (eps, kx, ky) in 1/m: theta = l kappa from 0 to ~2.6 rad (l ~ 64 mm).
      const std::vector<Eigen::Vector3d> states = {
          {0.0, 0.0, 0.0},   {0.02, 3.0, -1.0},  {-0.05, -6.0, 4.0}, {0.08, 10.0, 12.0},
          {0.01, -25.0, 30.0}, {-0.2, 0.0, 9.0}, {0.3, 1e-9, 0.0}};
      for (std::size_t i = 0; i < states.size(); ++i) {
        const Eigen::VectorXd q = states[i];
        const Eigen::VectorXd qd = Eigen::Vector3d(0.7, -40.0 + 10.0 * i, 25.0);
        const double l = dyn.rest_length_m(0) * (1.0 + q[0]);
        if (l * l * q.tail(2).squaredNorm() >= 1.0) ++lanes_closed_form;
        DynamicsTerms ref, t;
        dyn.evaluate_parts(q, qd, full, ref);
        for (unsigned parts : kinds) {
          dyn.evaluate_parts(q, qd, parts, t);
          const auto where = ::testing::Message() << "state " << i << " parts " << parts
                                                  << " payload " << payload << " points "
                                                  << quadrature;
          const double tol = 1e-14;
          EXPECT_LE((t.G - ref.G).norm(), tol * ref.G.norm()) << where;
          EXPECT_EQ(t.K, ref.K) << where;
          if (parts & PccDynamics::kMass) {
            EXPECT_LE((t.M - ref.M).norm(), tol * ref.M.norm()) << where;
            EXPECT_EQ(t.M, t.M.transpose()) << where;
          }
          if (parts & PccDynamics::kMomentum) {
            EXPECT_LE((t.Mqd - ref.Mqd).norm(), tol * ref.Mqd.norm()) << where;
          }
          if (parts & PccDynamics::kCoriolisForce) {
            EXPECT_LE((t.Cqd - ref.Cqd).norm(), 1e-13 * ref.Cqd.norm() + 1e-300) << where;
            // and C^T qd from the generic Coriolis matrix.
            EXPECT_LE((t.Cqd - ref.C.transpose() * qd).norm(), 1e-12 * ref.Cqd.norm() + 1e-300)
                << where;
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
  EXPECT_GT(lanes_closed_form, 0);  // the closed-form lanes were exercised
}

TEST(PccDynamics, ElasticJacobianMatchesFiniteDifferencesOfTheElasticForce) {
  // Closed-form Hessian of U_e (with the bending asymmetry) against central differences of K.
  for (bool planar : {false, true}) {
    PccDynamics dyn(robot(2, planar), DynamicsParams{});
    const int n = dyn.dof();
    for (unsigned seed : {41u, 42u, 43u}) {
      Eigen::VectorXd q = random_state(n, dyn.vars_per_segment(), seed);
      if (seed == 43) q.segment(1, dyn.vars_per_segment() - 1).setConstant(1e-3);  // near straight
      Eigen::MatrixXd H, fd(n, n);
      dyn.elastic_jacobian(q, H);
      Eigen::VectorXd Kp, Km;
      for (int j = 0; j < n; ++j) {
        const double h = 1e-6 * (1 + std::abs(q[j]));
        Eigen::VectorXd e = Eigen::VectorXd::Zero(n);
        e[j] = h;
        dyn.elastic(q + e, Kp);
        dyn.elastic(q - e, Km);
        fd.col(j) = (Kp - Km) / (2 * h);
      }
      EXPECT_LT((H - fd).norm(), 1e-6 * fd.norm()) << "planar " << planar << " seed " << seed;
      EXPECT_LT((H - H.transpose()).norm(), 1e-14 * H.norm());
    }
    // Straight: isotropic bending stiffness l0^2 A k_b(0).
    Eigen::MatrixXd H0;
    dyn.elastic_jacobian(Eigen::VectorXd::Zero(n), H0);
    const double l0 = 0.0644;
    EXPECT_NEAR(H0(1, 1), l0 * l0 * (0.0131 - 0.0123), 1e-15);
    EXPECT_NEAR(H0(0, 0), l0 * l0 * (223.4 - 174.0), 1e-12);
  }
}

TEST(PccDynamics, CoriolisForceMatchesLagrangianDerivative) {
  // C qd = Mdot qd - 1/2 d/dq (qd^T M qd), both by finite differences of M.
  PccDynamics dyn(robot(2, false), DynamicsParams{});
  const int n = dyn.dof();
  const Eigen::VectorXd q = random_state(n, 3, 11);
  const Eigen::VectorXd qd = random_state(n, 3, 12, 40.0);
  DynamicsTerms t, tp, tm;
  dyn.evaluate(q, qd, true, t);
  const double d = 1e-6;
  dyn.evaluate(q + d * qd, qd, false, tp);
  dyn.evaluate(q - d * qd, qd, false, tm);
  Eigen::VectorXd expected = (tp.M - tm.M) / (2 * d) * qd;
  for (int j = 0; j < n; ++j) {
    Eigen::VectorXd e = Eigen::VectorXd::Zero(n);
    e[j] = d * (1 + std::abs(q[j]));
    dyn.evaluate(q + e, qd, false, tp);
    dyn.evaluate(q - e, qd, false, tm);
    expected[j] -= 0.5 * (qd.dot(tp.M * qd) - qd.dot(tm.M * qd)) / (2 * e[j]);
  }
  EXPECT_LT((t.C * qd - expected).norm(), 1e-6 * expected.norm());
}

TEST(PccDynamics, GravityAndElasticForcesAreGradientsOfTheirEnergies) {
  DynamicsParams p;
  p.payload_kg = 0.01;
  p.gravity_mps2 = Eigen::Vector3d(1.0, -2.0, -9.81);
  for (bool planar : {false, true}) {
    PccDynamics dyn(robot(3, planar), p);
    const int n = dyn.dof();
    for (unsigned seed : {3u, 4u}) {
      Eigen::VectorXd q = random_state(n, dyn.vars_per_segment(), seed);
      if (seed == 4) q.segment(1, dyn.vars_per_segment() - 1).setConstant(1e-4);  // near straight
      DynamicsTerms t, tp, tm;
      dyn.evaluate(q, Eigen::VectorXd::Zero(n), false, t);
      for (int j = 0; j < n; ++j) {
        const double h = 1e-6 * (1 + std::abs(q[j]));
        Eigen::VectorXd e = Eigen::VectorXd::Zero(n);
        e[j] = h;
        dyn.evaluate(q + e, Eigen::VectorXd::Zero(n), false, tp);
        dyn.evaluate(q - e, Eigen::VectorXd::Zero(n), false, tm);
        const double g_fd = (tp.gravity_energy - tm.gravity_energy) / (2 * h);
        const double k_fd = (tp.elastic_energy - tm.elastic_energy) / (2 * h);
        EXPECT_NEAR(t.G[j], g_fd, 1e-7 * (1e-3 + std::abs(g_fd))) << j;
        EXPECT_NEAR(t.K[j], k_fd, 1e-6 * (1e-6 + std::abs(k_fd))) << j;
      }
    }
  }
}

TEST(PccDynamics, ElasticEnergiesMatchQuadratureOfTheirStiffnessesDownToTinyStrains) {
  // U = int_0^x k(s) s ds for the elongation (x = l0 eps) and, without asymmetry, the bending
  // (x = l0 |kappa|) against a 20-panel 8-point Gauss-Legendre sum of the published k(s), from
  // strains where the closed form cancels (ln cosh y ~ y^2/2 from |y| + ln(...) - ln 2) to large
  // ones: relative 1e-13.
  DynamicsParams p;
  p.asymmetry = 0.0;
  PccDynamics dyn(robot(1, false), p);
  const double l0 = dyn.rest_length_m(0);
  std::vector<double> nodes, weights;
  gauss_legendre_01(8, nodes, weights);
  auto quad = [&](const std::array<double, 3>& c, double x) {
    double sum = 0.0;
    const int panels = 20;
    for (int k = 0; k < panels; ++k)
      for (std::size_t g = 0; g < nodes.size(); ++g) {
        const double s = x * (k + nodes[g]) / panels;
        const double th = std::tanh(c[2] * s);
        sum += weights[g] * x / panels * (c[0] + c[1] * (th * th - 1.0)) * s;
      }
    return sum;
  };
  for (double x : {1e-7, 1e-6, 3e-6, 1e-5, 1e-4, 3e-4, 1e-3, 5e-3, 2e-2, -4e-6, -2e-3}) {
    Eigen::VectorXd q = Eigen::Vector3d(x / l0, 0.0, 0.0), K;
    double u = 0.0;
    dyn.elastic(q, K, &u);
    const double expect = quad(p.elongation, x);
    EXPECT_NEAR(u, expect, 1e-13 * std::abs(expect)) << "elongation x = " << x << " m";
  }
  for (double beta : {1e-6, 1e-4, 5e-4, 2e-3, 1e-2, 0.05, 0.14, 0.3, 1.0, 2.5}) {
    Eigen::VectorXd q = Eigen::Vector3d(0.0, 0.6 * beta / l0, -0.8 * beta / l0), K;
    double u = 0.0;
    dyn.elastic(q, K, &u);
    const double expect = quad(p.bending, beta);
    EXPECT_NEAR(u, expect, 1e-13 * std::abs(expect)) << "bending beta = " << beta << " rad";
  }
}

TEST(PccDynamics, ElasticForceIsLinearNearRestWithPublishedSmallStrainStiffness) {
  // tanh^2 ~ 0 near rest: K_eps = l0^2 (a1 - a2) eps, K_k = l0^2 (a4 - a5) k (no asymmetry).
  DynamicsParams p;
  p.asymmetry = 0.0;
  PccDynamics dyn(robot(1, false), p);
  Eigen::VectorXd q(3), K;
  q << 1e-5, 1e-3, -2e-3;
  dyn.elastic(q, K);
  const double l0 = 0.0644;
  EXPECT_NEAR(K[0], l0 * l0 * (223.4 - 174.0) * q[0], 1e-7 * std::abs(K[0]));
  EXPECT_NEAR(K[1], l0 * l0 * (0.0131 - 0.0123) * q[1], 1e-6 * std::abs(K[1]));
  EXPECT_NEAR(K[2], l0 * l0 * (0.0131 - 0.0123) * q[2], 1e-6 * std::abs(K[2]));
  // Finite at zero curvature, zero force at rest.
  dyn.elastic(Eigen::VectorXd::Zero(3), K);
  EXPECT_EQ(K.norm(), 0.0);
}

TEST(PccDynamics, TipOfTheDynamicBackboneIsTheCircularArc) {
  // One segment: tip = (l/theta)[cos phi (1 - cos theta), sin phi (1 - cos theta), sin theta].
  PccDynamics dyn(robot(1, false), DynamicsParams{});
  const double l0 = 0.0644, eps = 0.05, theta = 1.2, phi = 0.7;
  const double l = l0 * (1 + eps);
  Eigen::VectorXd q(3);
  q << eps, std::cos(phi) * theta / l, std::sin(phi) * theta / l;
  const Eigen::Vector3d p = dyn.tip_position_m(q);
  EXPECT_NEAR(p[0], l / theta * std::cos(phi) * (1 - std::cos(theta)), 1e-15);
  EXPECT_NEAR(p[1], l / theta * std::sin(phi) * (1 - std::cos(theta)), 1e-15);
  EXPECT_NEAR(p[2], l / theta * std::sin(theta), 1e-15);
  // Planar: base tangent +X, positive k bends toward +Y.
  PccDynamics planar(robot(1, true), DynamicsParams{});
  Eigen::VectorXd qp(2);
  qp << eps, theta / l;
  const Eigen::Vector3d pp = planar.tip_position_m(qp);
  EXPECT_NEAR(pp[0], l / theta * std::sin(theta), 1e-15);
  EXPECT_NEAR(pp[1], l / theta * (1 - std::cos(theta)), 1e-15);
  EXPECT_EQ(pp[2], 0.0);
}

TEST(InputMap, HasFullRankWithTheErratumFixed) {
  ActuatorParams a;
  const Eigen::MatrixXd H = input_map(a, 1, false);
  ASSERT_EQ(H.rows(), 3);
  ASSERT_EQ(H.cols(), 3);
  // Row 3 is a_k sin(gamma): [0, a_k sin 120, a_k sin 240].
  EXPECT_NEAR(H(2, 1), 1.61e-8 * std::sqrt(3.0) / 2, 1e-20);
  Eigen::FullPivLU<Eigen::MatrixXd> lu(H);
  EXPECT_EQ(lu.rank(), 3);
  // The printed version (row 3 = +a_k cos) is rank 2: rows 2 and 3 are opposite.
  Eigen::MatrixXd printed = H;
  for (int i = 0; i < 3; ++i) printed(2, i) = -H(1, i);
  EXPECT_EQ(Eigen::FullPivLU<Eigen::MatrixXd>(printed).rank(), 2);
  // Four segments: block diagonal, rank 12.
  EXPECT_EQ(Eigen::FullPivLU<Eigen::MatrixXd>(input_map(a, 4, false)).rank(), 12);
}

TEST(Integrator, SmallDecompositionsSolveLikeEigens) {
  // The integrator's plain-loop LU (with row pivoting: a zero leading entry) and Cholesky.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  for (int n : {1, 3, 8, 12}) {
    Eigen::MatrixXd A(n, n), B(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) A(i, j) = d(rng), B(i, j) = d(rng);
    A(0, 0) = 0.0;
    if (n == 1) A(0, 0) = 0.5;
    const Eigen::MatrixXd S = B * B.transpose() + n * Eigen::MatrixXd::Identity(n, n);
    Eigen::VectorXd b(n), x;
    for (int i = 0; i < n; ++i) b[i] = d(rng);
    SmallLu lu;
    lu.compute(A);
    lu.solve(b, x);
    EXPECT_LT((A * x - b).norm(), 1e-12 * (1 + b.norm())) << n;
    EXPECT_LT((x - A.partialPivLu().solve(b)).norm(), 1e-10 * x.norm()) << n;
    SmallLlt llt;
    llt.compute(S);
    llt.solve(b, x);
    EXPECT_LT((x - S.llt().solve(b)).norm(), 1e-13 * x.norm()) << n;
  }
  // Not positive definite: non-finite, which the step reports as a failure.
  SmallLlt llt;
  Eigen::VectorXd x;
  llt.compute(-Eigen::MatrixXd::Identity(2, 2));
  llt.solve(Eigen::VectorXd::Ones(2), x);
  EXPECT_FALSE(x.allFinite());
}

TEST(Integrator, ConservesEnergyWithoutDampingInputAndGravity) {
  DynamicsParams p;
  p.gravity_mps2.setZero();
  p.damping_elongation = p.damping_bending = 0.0;
  PccDynamics dyn(robot(2, false), p);
  ImplicitMidpoint integ(dyn);
  Eigen::VectorXd q(6), qd(6), tau = Eigen::VectorXd::Zero(6);
  q << 0.05, 12.0, -5.0, -0.03, 8.0, 9.0;
  qd << 0.2, -30.0, 20.0, 0.1, 10.0, -15.0;
  const double e0 = total_energy(dyn, q, qd);
  double worst = 0.0;
  const double h = 1e-3;
  for (int k = 0; k < 10000; ++k) {
    ASSERT_TRUE(integ.step(h, tau, q, qd).ok) << k;
    if (k % 50 == 0) worst = std::max(worst, std::abs(total_energy(dyn, q, qd) - e0) / e0);
  }
  worst = std::max(worst, std::abs(total_energy(dyn, q, qd) - e0) / e0);
  RecordProperty("relative_energy_drift_10s", std::to_string(worst));
  std::printf("relative energy drift over 10 s at 1 kHz: %.3e\n", worst);
  // Implicit midpoint on the canonical form: bounded O((h w)^2) energy error, no secular drift.
  EXPECT_LT(worst, 2.5e-4);
}

TEST(Integrator, EnergyNeverIncreasesWithDamping) {
  DynamicsParams p;  // gravity and published damping
  for (bool planar : {false, true}) {
    PccDynamics dyn(robot(2, planar), p);
    ImplicitMidpoint integ(dyn);
    const int n = dyn.dof();
    Eigen::VectorXd q = random_state(n, dyn.vars_per_segment(), 21);
    Eigen::VectorXd qd = random_state(n, dyn.vars_per_segment(), 22, 30.0);
    Eigen::VectorXd tau = Eigen::VectorXd::Zero(n);
    double e = total_energy(dyn, q, qd);
    for (int k = 0; k < 2000; ++k) {
      ASSERT_TRUE(integ.step(2e-3, tau, q, qd).ok);
      const double e1 = total_energy(dyn, q, qd);
      EXPECT_LE(e1, e + 1e-12 * std::abs(e)) << "step " << k;
      e = e1;
    }
  }
}

TEST(Integrator, EqualPressuresWithoutGravityExtendStraightToTheElongationBalance) {
  DynamicsParams p;
  p.gravity_mps2.setZero();
  PccDynamics dyn(robot(1, false), p);
  ActuatorParams a;
  const double pressure = 60e3;
  const Eigen::VectorXd tau = input_map(a, 1, false) * Eigen::VectorXd::Constant(3, pressure);
  // Independent balance: l0 x k_e(x) = 3 a_e P, x = l0 eps, by bisection.
  const double l0 = 0.0644, rhs = 3 * 2.34e-7 * pressure;
  auto f = [&](double x) {
    const double th = std::tanh(-45.55 * x);
    return l0 * x * (223.4 + 174.0 * (th * th - 1)) - rhs;
  };
  double lo = 0.0, hi = 0.05;
  for (int i = 0; i < 200; ++i) (f(0.5 * (lo + hi)) > 0 ? hi : lo) = 0.5 * (lo + hi);
  const double eps_expected = 0.5 * (lo + hi) / l0;
  ImplicitMidpoint integ(dyn);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(3), qd = Eigen::VectorXd::Zero(3);
  for (int k = 0; k < 3000; ++k) ASSERT_TRUE(integ.step(1e-3, tau, q, qd).ok);
  EXPECT_NEAR(q[0], eps_expected, 1e-9);
  EXPECT_GT(q[0], 0.05);
  EXPECT_LT(std::hypot(q[1], q[2]), 1e-9);  // stays straight
}

TEST(Integrator, ConstantPressureEquilibriumSolvesStaticBalance) {
  // Gravity sideways (robot mounted on a wall) and unequal pressures; the simulated rest state
  // must solve K(q) + G(q) = H u, found here by Newton with a finite-difference Jacobian.
  DynamicsParams p;
  p.gravity_mps2 = Eigen::Vector3d(-9.81, 0, 0);
  PccDynamics dyn(robot(1, false), p);
  ActuatorParams a;
  Eigen::Vector3d u(80e3, 10e3, -20e3);
  const Eigen::VectorXd tau = input_map(a, 1, false) * u;
  auto residual = [&](const Eigen::VectorXd& q) {
    DynamicsTerms t;
    dyn.evaluate(q, Eigen::VectorXd::Zero(3), false, t);
    return Eigen::VectorXd(t.K + t.G - tau);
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
  ASSERT_LT(residual(qs).norm(), 1e-12);
  ImplicitMidpoint integ(dyn);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(3), qd = Eigen::VectorXd::Zero(3);
  for (int k = 0; k < 6000; ++k) ASSERT_TRUE(integ.step(1e-3, tau, q, qd).ok);
  EXPECT_NEAR(q[0], qs[0], 1e-8);
  EXPECT_NEAR(q[1], qs[1], 1e-6 * std::abs(qs[1]));
  EXPECT_NEAR(q[2], qs[2], 1e-6 * std::abs(qs[2]) + 1e-8);
}

}  // namespace
}  // namespace softik::core
