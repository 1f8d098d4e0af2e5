// The arc of core/dynamics_arc.hpp: its functions E1..E3, Gauss-Legendre nodes, and the arc point
// (position, tangent, rotation, Jacobian columns) against the circle's closed form and finite
// differences.
#include "core/dynamics_arc.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace softik::core {
namespace {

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

TEST(ArcPoint, IsTheCircularArcOfTheRestLengthCurvature) {
  // q = (eps, kx, ky), curvature per rest length: at rest position s the arc has turned by
  // s |kappa| and has length (1 + eps) s: p = (1 + eps) (s / a) [cos phi (1 - cos a),
  // sin phi (1 - cos a), sin a], a = s |kappa|, t = [cos phi sin a, sin phi sin a, cos a].
  for (double s : {0.01, 0.064}) {
    for (const auto& k :
         {std::array<double, 3>{0.05, 12.0, -7.0}, std::array<double, 3>{-0.1, -30.0, 25.0},
          std::array<double, 3>{0.02, 1e-9, 0.0}}) {
      ArcPoint<double> ap;
      arc_point(s, k[0], k[1], k[2], ap, true, true);
      const double r = std::hypot(k[1], k[2]), a = s * r, phi = std::atan2(k[2], k[1]);
      const double f = 1.0 + k[0];
      const double g = (a > 1e-6) ? (1 - std::cos(a)) / a : a / 2;
      const double hh = (a > 1e-6) ? std::sin(a) / a : 1.0;
      EXPECT_NEAR(ap.p[0], f * s * std::cos(phi) * g, 1e-15);
      EXPECT_NEAR(ap.p[1], f * s * std::sin(phi) * g, 1e-15);
      EXPECT_NEAR(ap.p[2], f * s * hh, 1e-15);
      EXPECT_NEAR(ap.t[0], std::cos(phi) * std::sin(a), 1e-14);
      EXPECT_NEAR(ap.t[1], std::sin(phi) * std::sin(a), 1e-14);
      EXPECT_NEAR(ap.t[2], std::cos(a), 1e-14);
      // R e_z = t, R orthonormal.
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(ap.R[i][2], ap.t[i], 1e-15);
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
          double d = 0;
          for (int c = 0; c < 3; ++c) d += ap.R[i][c] * ap.R[j][c];
          EXPECT_NEAR(d, i == j ? 1.0 : 0.0, 1e-14);
        }
    }
  }
}

TEST(ArcPoint, JacobianColumnsAreTheDerivativesOfPositionAndRotation) {
  // jp = dp/dq by central differences; jw = the spatial angular velocity of R per unit rate,
  // (dR/dq R^T) as a vector. The Dual evaluation carries the same values and the rates along qd.
  const double s = 0.05;
  const double q[3] = {0.04, 18.0, -11.0}, qd[3] = {0.3, -20.0, 35.0};
  ArcPoint<double> ap;
  arc_point(s, q[0], q[1], q[2], ap, true, true);
  for (int j = 0; j < 3; ++j) {
    const double h = 1e-6 * (1 + std::abs(q[j]));
    double qp[3] = {q[0], q[1], q[2]}, qm[3] = {q[0], q[1], q[2]};
    qp[j] += h;
    qm[j] -= h;
    ArcPoint<double> a, b;
    arc_point(s, qp[0], qp[1], qp[2], a, true, true);
    arc_point(s, qm[0], qm[1], qm[2], b, true, true);
    for (int r = 0; r < 3; ++r) EXPECT_NEAR(ap.jp[j][r], (a.p[r] - b.p[r]) / (2 * h), 1e-9) << j;
    // W = dR/dq R^T, w = (W21, W02, W10).
    double W[3][3];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        W[r][c] = 0;
        for (int k = 0; k < 3; ++k) W[r][c] += (a.R[r][k] - b.R[r][k]) / (2 * h) * ap.R[c][k];
      }
    EXPECT_NEAR(ap.jw[j][0], W[2][1], 1e-8) << j;
    EXPECT_NEAR(ap.jw[j][1], W[0][2], 1e-8) << j;
    EXPECT_NEAR(ap.jw[j][2], W[1][0], 1e-8) << j;
  }
  ArcPoint<Dual> ad;
  arc_point(s, Dual{q[0], qd[0]}, Dual{q[1], qd[1]}, Dual{q[2], qd[2]}, ad, true, true);
  for (int r = 0; r < 3; ++r) {
    double v = 0;
    for (int j = 0; j < 3; ++j) v += ap.jp[j][r] * qd[j];
    EXPECT_NEAR(ad.p[r].v, ap.p[r], 1e-17);
    EXPECT_NEAR(ad.p[r].d, v, 1e-14);
  }
}

TEST(ArcPoint, PlanarArcIsTheSpatialArcWithoutSideCurvature) {
  for (double s : {0.02, 0.064}) {
    ArcPoint<double> a3;
    ArcPoint2<double> a2;
    arc_point(s, 0.03, -14.0, 0.0, a3, true, true);
    arc_point2(s, 0.03, -14.0, a2, true);
    EXPECT_EQ(a2.p[0], a3.p[0]);
    EXPECT_EQ(a2.p[1], a3.p[2]);
    EXPECT_EQ(a2.t[0], a3.t[0]);
    EXPECT_EQ(a2.jp[1][0], a3.jp[1][0]);
    EXPECT_EQ(a2.jp[0][1], a3.jp[0][2]);
    EXPECT_EQ(a2.jw[1], a3.jw[1][1]);
    EXPECT_EQ(a2.jw[0], 0.0);
    EXPECT_EQ(a2.R[0][1], a3.R[0][2]);
  }
}

}  // namespace
}  // namespace softik::core
