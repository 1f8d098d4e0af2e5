// The arc building blocks (core/arc.hpp): shape functions against their closed forms, the drift
// factor against the printed cosine form, derivatives against central differences, and the
// segment's local transform against the rotation product it stands for.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "core/arc.hpp"

namespace softik::core {
namespace {

TEST(Arc, DriftFactorSineFormMatchesCosineFormAndIsAccurateNearZero) {
  for (int n : {1, 2, 6, 100}) {
    for (double th : {0.3, 1.0, 2.4, -1.7}) {
      // The printed cosine form, in long double so its cancellation stays below 1e-13
      const long double x = static_cast<long double>(th) / n;
      const long double cosine_form = x / std::sqrt(2.0L - 2.0L * std::cos(x));
      EXPECT_NEAR(drift_factor(th, n), static_cast<double>(std::abs(cosine_form)), 1e-13);
    }
    EXPECT_EQ(drift_factor(0.0, n), 1.0);
  }
  // Near zero the series 1 + x^2/6 (x = theta/(2n)) is exact to rounding; the cosine form is not
  const double th = 1e-5;
  const double x = th / 12.0;
  const double series = 1.0 + x * x / 6.0;
  EXPECT_NEAR(drift_factor(th, 6), series, 1e-15);
  const double cosine_form = (th / 6) / std::sqrt(2.0 - 2.0 * std::cos(th / 6));
  EXPECT_GT(std::abs(cosine_form - series), 1e-12);
}

TEST(Arc, ShapeSeriesJoinsClosedFormSmoothly) {
  // Both sides of the series threshold agree with the closed form to rounding
  for (double t : {0.0099999, 0.0100001, -0.0099999}) {
    const ArcShape a = arc_shape(t);
    EXPECT_NEAR(a.g, static_cast<double>((1.0L - std::cos(static_cast<long double>(t))) / t),
                1e-16);
    EXPECT_NEAR(a.h, std::sin(t) / t, 1e-15);
    EXPECT_NEAR(a.dg, (t * std::sin(t) - (1 - std::cos(t))) / (t * t), 1e-9);
    EXPECT_NEAR(a.dh, (t * std::cos(t) - std::sin(t)) / (t * t), 1e-9);
  }
  EXPECT_NEAR(drift_factor_derivative(0.5, 6),
              (drift_factor(0.5 + 1e-6, 6) - drift_factor(0.5 - 1e-6, 6)) / 2e-6, 1e-9);
  EXPECT_NEAR(drift_factor_derivative(1e-4, 6),
              (drift_factor(1e-4 + 1e-6, 6) - drift_factor(1e-4 - 1e-6, 6)) / 2e-6, 1e-9);
}

TEST(Arc, SegmentLocalRotationIsTheConventionsProductAndDerivativesMatchFiniteDifferences) {
  const auto rz = [](double a) {
    return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  };
  const auto ry = [](double a) {
    return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix();
  };
  for (Convention conv : {Convention::Pcc, Convention::Paper}) {
    for (bool compensate : {true, false}) {
      RobotModel m;
      m.convention = conv;
      m.compensate_drift = compensate;
      m.segments.push_back(SegmentSpec{});
      const double dL = 2.5, theta = 1.1, phi = -0.7, h = 1e-6;
      SegmentLocal s, a, b;
      segment_local(m, 0, dL, theta, phi, true, &s);
      const Eigen::Matrix3d expected = conv == Convention::Pcc
                                           ? Eigen::Matrix3d(rz(phi) * ry(theta) * rz(-phi))
                                           : Eigen::Matrix3d(rz(phi) * ry(theta));
      EXPECT_LE((s.R - expected).norm(), 1e-14);
      segment_local(m, 0, dL, theta + h, phi, false, &a);
      segment_local(m, 0, dL, theta - h, phi, false, &b);
      EXPECT_LE((s.dR_dtheta - (a.R - b.R) / (2 * h)).norm(), 1e-8);
      EXPECT_LE((s.dp_dtheta - (a.p - b.p) / (2 * h)).norm(), 1e-7);
      EXPECT_NEAR(s.dl_dtheta, (a.arc_length_mm - b.arc_length_mm) / (2 * h), 1e-7);
      segment_local(m, 0, dL + h, theta, phi, false, &a);
      segment_local(m, 0, dL - h, theta, phi, false, &b);
      EXPECT_LE((s.dp_ddL - (a.p - b.p) / (2 * h)).norm(), 1e-8);
      EXPECT_NEAR(s.dl_ddL, (a.arc_length_mm - b.arc_length_mm) / (2 * h), 1e-8);
      segment_local(m, 0, dL, theta, phi + h, false, &a);
      segment_local(m, 0, dL, theta, phi - h, false, &b);
      EXPECT_LE((s.dR_dphi - (a.R - b.R) / (2 * h)).norm(), 1e-8);
      EXPECT_LE((s.dp_dphi - (a.p - b.p) / (2 * h)).norm(), 1e-7);
    }
  }
}

}  // namespace
}  // namespace softik::core
