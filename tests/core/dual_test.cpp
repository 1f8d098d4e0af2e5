// Dual numbers: the derivative part of a computation is the derivative of its value part.
#include "core/dual.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace softik::core {
namespace {

TEST(Dual, ArithmeticCarriesTheDerivative) {
  // f(x) = (3 - x)(x + 2) x - x / 4 + 5 at x = 1.7 with dx/dt = 0.6: f' = (-3x^2 + 2x + 6) - 1/4.
  const double x0 = 1.7, rate = 0.6;
  const Dual x{x0, rate};
  const Dual f = (3.0 - x) * (x + 2.0) * x - x * 0.25 + 5.0 - (-x) * 0.0;
  const double value = (3 - x0) * (x0 + 2) * x0 - x0 / 4 + 5;
  const double slope = -3 * x0 * x0 + 2 * x0 + 6 - 0.25;
  EXPECT_DOUBLE_EQ(f.v, value);
  EXPECT_NEAR(f.d, slope * rate, 1e-14);
  EXPECT_EQ(val(f), f.v);
  EXPECT_EQ(der(f), f.d);
  EXPECT_EQ(val(2.5), 2.5);
  EXPECT_EQ(der(2.5), 0.0);
  // Against a central difference of the same expression in doubles.
  auto g = [](double y) { return (3.0 - y) * (y + 2.0) * y - y * 0.25 + 5.0; };
  const double h = 1e-6;
  EXPECT_NEAR(f.d, rate * (g(x0 + h) - g(x0 - h)) / (2 * h), 1e-8);
  const Dual d = Dual{2.0, 1.0} - Dual{0.5, 3.0};
  EXPECT_EQ(d.v, 1.5);
  EXPECT_EQ(d.d, -2.0);
  EXPECT_EQ((1.0 - Dual{2.0, 1.0}).d, -1.0);
  EXPECT_EQ((Dual{2.0, 1.0} - 1.0).v, 1.0);
}

}  // namespace
}  // namespace softik::core
