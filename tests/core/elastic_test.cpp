// The authors' secant elastic force (core/elastic.hpp): its forms by hand at chosen postures, its
// Jacobian against finite differences, and that without the asymmetry it is the gradient of U_e.
#include "core/elastic.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "core/dynamics_arc.hpp"

namespace softik::core {
namespace {

constexpr double kL0 = 0.064;

// The code's formulas, written out independently (Model.m, nonlinearStiffnessMat with one link).
Eigen::Vector3d code_force(const DynamicsConfig& p, double eps, double kx, double ky) {
  const double e = kL0 * eps, beta = kL0 * std::hypot(kx, ky), phi = std::atan2(ky, kx);
  const auto& a = p.elongation;
  const auto& b = p.bending;
  const double kee = a[0] + a[1] * (std::pow(std::tanh(a[2] * e), 2) - 1);
  // faxi(x, a) = -(0.5 cos(w pi x + pi/2) + 0.5) a + (1 + a), w = 1 / (2 pi / 6), a = kp beta.
  const double w = 1.0 / (2 * std::numbers::pi / 6), aa = 2 * p.asymmetry * beta;
  const double fax =
      -(0.5 * std::cos(w * std::numbers::pi * phi + std::numbers::pi / 2) + 0.5) * aa + (1 + aa);
  const double kbb = fax * (b[0] + b[1] * (std::pow(std::tanh(b[2] * beta), 2) - 1));
  return {kee * eps, kbb * kL0 * kx, kbb * kL0 * ky};
}

TEST(SecantElastic, IsTheCodesFormAcrossTheLobes) {
  const DynamicsConfig p;
  for (double phi_deg : {-90.0, -30.0, 0.0, 30.0, 90.0, 150.0, 200.0}) {
    for (double beta : {1e-4, 0.3, 1.2, 2.5}) {
      for (double eps : {-0.08, 0.0, 0.05}) {
        const double r = beta / kL0, phi = phi_deg * std::numbers::pi / 180;
        const double kx = r * std::cos(phi), ky = r * std::sin(phi);
        double F[3];
        secant_elastic_force(p, kL0, eps, kx, ky, 3, F, nullptr, nullptr);
        const Eigen::Vector3d c = code_force(p, eps, kx, ky);
        for (int i = 0; i < 3; ++i)
          EXPECT_NEAR(F[i], c[i], 1e-13 * (std::abs(c[i]) + 1e-9))
              << phi_deg << " " << beta << " " << eps;
      }
    }
  }
  // Along a bellow (phi = -90 deg, sin 3 phi = 1) the asymmetry doubles its term: A = 1 + 2 c beta;
  // between two (phi = 90 deg, sin 3 phi = -1) it vanishes: A = 1.
  double up[3], down[3];
  const double beta = 0.5, r = beta / kL0;
  secant_elastic_force(p, kL0, 0.0, 0.0, -r, 3, down, nullptr, nullptr);
  secant_elastic_force(p, kL0, 0.0, 0.0, r, 3, up, nullptr, nullptr);
  EXPECT_NEAR(down[2] / -up[2], 1 + 2 * p.asymmetry * beta, 1e-14);
}

TEST(SecantElastic, IsLinearNearRestWithThePublishedSmallStrainStiffness) {
  // tanh^2 ~ 0 near rest: F_eps = (a1 - a2) eps (no l0 factor), F_k = l0 (a4 - a5) kappa.
  DynamicsConfig p;
  p.asymmetry = 0.0;
  double F[3];
  secant_elastic_force(p, kL0, 1e-6, 1e-4, -2e-4, 3, F, nullptr, nullptr);
  EXPECT_NEAR(F[0], (223.4 - 174.0) * 1e-6, 1e-12 * 49.4);
  EXPECT_NEAR(F[1], kL0 * (0.0131 - 0.0123) * 1e-4, 1e-9 * kL0 * 8e-4 * 1e-4);
  EXPECT_NEAR(F[2], kL0 * (0.0131 - 0.0123) * -2e-4, 1e-9 * kL0 * 8e-4 * 2e-4);
  secant_elastic_force(p, kL0, 0.0, 0.0, 0.0, 3, F, nullptr, nullptr);
  EXPECT_EQ(F[0], 0.0);
  EXPECT_EQ(F[1], 0.0);
}

TEST(SecantElastic, JacobianMatchesFiniteDifferences) {
  const DynamicsConfig p;  // with the asymmetry
  const double states[][3] = {
      {0.02, 12.0, -9.0}, {-0.06, -30.0, 4.0}, {0.01, 1e-3, 2e-3}, {0.0, 0.0, 25.0}};
  for (const auto& q : states) {
    double J[9], F[3];
    secant_elastic_force(p, kL0, q[0], q[1], q[2], 3, F, nullptr, J);
    for (int j = 0; j < 3; ++j) {
      const double h = 1e-6 * (1 + std::abs(q[j]));
      double qp[3] = {q[0], q[1], q[2]}, qm[3] = {q[0], q[1], q[2]}, Fp[3], Fm[3];
      qp[j] += h;
      qm[j] -= h;
      secant_elastic_force(p, kL0, qp[0], qp[1], qp[2], 3, Fp, nullptr, nullptr);
      secant_elastic_force(p, kL0, qm[0], qm[1], qm[2], 3, Fm, nullptr, nullptr);
      for (int i = 0; i < 3; ++i) {
        const double fd = (Fp[i] - Fm[i]) / (2 * h);
        EXPECT_NEAR(J[3 * i + j], fd, 1e-6 * (std::abs(fd) + 1e-6 * std::abs(J[3 * i + i])))
            << i << j;
      }
    }
  }
  // Planar: the 3D Jacobian's (eps, kx) block at ky = 0.
  double J2[4], J3[9], F2[2], F3[3];
  secant_elastic_force(p, kL0, 0.03, -14.0, 0.0, 2, F2, nullptr, J2);
  secant_elastic_force(p, kL0, 0.03, -14.0, 0.0, 3, F3, nullptr, J3);
  EXPECT_EQ(F2[0], F3[0]);
  EXPECT_EQ(F2[1], F3[1]);
  EXPECT_EQ(J2[0], J3[0]);
  EXPECT_EQ(J2[3], J3[4]);
}

TEST(SecantElastic, WithoutTheAsymmetryItIsTheGradientOfItsEnergy) {
  // F_eps depends on eps alone and F_kappa is radial: F = dU/dq with
  // U = I_e(l0 eps)/l0^2 + I_b(l0 |kappa|)/l0, even with the tanh stiffening.
  DynamicsConfig p;
  p.asymmetry = 0.0;
  const double states[][3] = {{0.03, 10.0, -5.0}, {-0.07, -25.0, 30.0}, {0.001, 0.1, 0.2}};
  for (const auto& q : states) {
    double F[3], u;
    secant_elastic_force(p, kL0, q[0], q[1], q[2], 3, F, &u, nullptr);
    for (int j = 0; j < 3; ++j) {
      const double h = 1e-6 * (1 + std::abs(q[j]));
      double qp[3] = {q[0], q[1], q[2]}, qm[3] = {q[0], q[1], q[2]}, Fx[3], up, um;
      qp[j] += h;
      qm[j] -= h;
      secant_elastic_force(p, kL0, qp[0], qp[1], qp[2], 3, Fx, &up, nullptr);
      secant_elastic_force(p, kL0, qm[0], qm[1], qm[2], 3, Fx, &um, nullptr);
      const double fd = (up - um) / (2 * h);
      EXPECT_NEAR(F[j], fd, 1e-7 * (std::abs(fd) + 1e-9)) << j;
    }
  }
  // With it, the secant force has a curl (it is not a gradient): the work around a small loop
  // in the curvature plane does not vanish.
  DynamicsConfig a;
  const double r = 20.0, loop = 2.0;
  double work = 0.0;
  const int steps = 4000;
  for (int i = 0; i < steps; ++i) {
    const double t0 = 2 * std::numbers::pi * i / steps, t1 = 2 * std::numbers::pi * (i + 1) / steps;
    const double tm = 0.5 * (t0 + t1);
    double F[3];
    secant_elastic_force(a, kL0, 0.0, r + loop * std::cos(tm), loop * std::sin(tm), 3, F, nullptr,
                         nullptr);
    work +=
        F[1] * loop * (std::cos(t1) - std::cos(t0)) + F[2] * loop * (std::sin(t1) - std::sin(t0));
  }
  EXPECT_GT(std::abs(work), 1e-8);
}

TEST(SecantElastic, EnergyIntegralsMatchQuadratureOfTheirStiffnessesDownToTinyStrains) {
  // I(x) = int_0^x k(s) s ds for the elongation and bending stiffness against a 20-panel 8-point
  // Gauss-Legendre sum of k(s) s, from strains where the closed form cancels (ln cosh y ~ y^2/2
  // from |y| + ln(...) - ln 2) to large ones: relative 1e-13; and U_e's scaling
  // I_e(l0 eps)/l0^2 + I_b(l0 |kappa|)/l0.
  const DynamicsConfig p;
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
    double k, u;
    tanh_stiffness(x, p.elongation, k, nullptr, &u);
    const double expect = quad(p.elongation, x);
    EXPECT_NEAR(u, expect, 1e-13 * std::abs(expect)) << "elongation x = " << x << " m";
  }
  for (double beta : {1e-6, 1e-4, 5e-4, 2e-3, 1e-2, 0.05, 0.14, 0.3, 1.0, 2.5}) {
    double k, u;
    tanh_stiffness(beta, p.bending, k, nullptr, &u);
    const double expect = quad(p.bending, beta);
    EXPECT_NEAR(u, expect, 1e-13 * std::abs(expect)) << "bending beta = " << beta << " rad";
  }
  DynamicsConfig sym;
  sym.asymmetry = 0.0;
  double F[3], u;
  secant_elastic_force(sym, kL0, 0.05, 0.0, 0.6 / kL0, 3, F, &u, nullptr);
  EXPECT_NEAR(u, quad(sym.elongation, kL0 * 0.05) / (kL0 * kL0) + quad(sym.bending, 0.6) / kL0,
              1e-12 * u);
}

}  // namespace
}  // namespace softik::core
