// The bellows' input map (the authors' rows), the pressure schedule's interpolation, the delay
// line.
#include "core/actuator.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <numbers>

namespace softik::core {
namespace {

TEST(InputMap, HasTheCodesRowsAndFullRank) {
  const ActuatorConfig a;
  EXPECT_EQ(a.alpha_bending, 1.6e-8);
  const Eigen::MatrixXd H = input_map(a, 1, false);
  ASSERT_EQ(H.rows(), 3);
  ASSERT_EQ(H.cols(), 3);
  for (int i = 0; i < 3; ++i) {
    const double g = i * 2 * std::numbers::pi / 3;
    EXPECT_EQ(H(0, i), 2.34e-7);
    EXPECT_NEAR(H(1, i), 1.6e-8 * std::sin(g), 1e-24);
    EXPECT_NEAR(H(2, i), -1.6e-8 * std::cos(g), 1e-24);
    // Bellow i bends toward phi = gamma_i - 90 deg (-90, 30, 150 deg): sin(3 phi) = 1 there.
    const double phi = std::atan2(H(2, i), H(1, i));
    EXPECT_NEAR(std::sin(3 * phi), 1.0, 1e-12) << i;
  }
  EXPECT_EQ(Eigen::FullPivLU<Eigen::MatrixXd>(H).rank(), 3);
  // The printed paper's version (rows -a cos and +a cos) is rank 2.
  Eigen::MatrixXd printed = H;
  for (int i = 0; i < 3; ++i) printed(2, i) = -printed(1, i);
  EXPECT_EQ(Eigen::FullPivLU<Eigen::MatrixXd>(printed).rank(), 2);
  // Four segments: block diagonal, rank 12.
  EXPECT_EQ(Eigen::FullPivLU<Eigen::MatrixXd>(input_map(a, 4, false)).rank(), 12);
  // Planar robots with two bellows: one on each side of the bending plane.
  ActuatorConfig two = a;
  two.bellows = 2;
  const Eigen::MatrixXd P = input_map(two, 2, true);
  EXPECT_EQ(Eigen::FullPivLU<Eigen::MatrixXd>(P).rank(), 4);
  EXPECT_EQ(P(1, 0), 1.6e-8);
  EXPECT_EQ(P(1, 1), -1.6e-8);
}

TEST(PressureSchedule, InterpolatesLinearlyAndHoldsOutside) {
  PressureSchedule s;
  s.t_s = {1.0, 2.0, 4.0};
  s.u_pa = StateRows{Eigen::Vector2d(0, 10), Eigen::Vector2d(10, 10), Eigen::Vector2d(30, -10)};
  EXPECT_EQ(s.check(2), "");
  EXPECT_NE(s.check(3), "");
  Eigen::VectorXd u;
  s.at(0.0, u);
  EXPECT_EQ(u, Eigen::Vector2d(0, 10));
  s.at(1.5, u);
  EXPECT_DOUBLE_EQ(u[0], 5.0);
  s.at(3.0, u);
  EXPECT_DOUBLE_EQ(u[0], 20.0);
  EXPECT_DOUBLE_EQ(u[1], 0.0);
  s.at(1.25, u);  // backwards in time works too
  EXPECT_DOUBLE_EQ(u[0], 2.5);
  s.at(9.0, u);
  EXPECT_EQ(u, Eigen::Vector2d(30, -10));
  s.t_s[2] = 2.0;
  EXPECT_NE(s.check(2), "");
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

}  // namespace
}  // namespace softik::core
