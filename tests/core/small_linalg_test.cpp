// The integrator's small LU and Cholesky, and mat_vec, against Eigen.
#include "core/small_linalg.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <random>

namespace softik::core {
namespace {

TEST(SmallLinalg, DecompositionsSolveLikeEigens) {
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

TEST(SmallLinalg, MatVecIsTheProductForAnyShape) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  for (auto [r, c] : {std::pair{3, 3}, std::pair{2, 5}, std::pair{8, 8}, std::pair{4, 1}}) {
    Eigen::MatrixXd A(r, c);
    Eigen::VectorXd x(c), y;
    for (int i = 0; i < r; ++i)
      for (int j = 0; j < c; ++j) A(i, j) = d(rng);
    for (int j = 0; j < c; ++j) x[j] = d(rng);
    mat_vec(A, x, y);
    ASSERT_EQ(y.size(), r);
    EXPECT_LT((y - A * x).norm(), 1e-15 * (1 + (A * x).norm())) << r << "x" << c;
  }
}

TEST(SmallLinalg, CholeskyReportsWhetherTheMatrixWasPositiveDefinite) {
  SmallLlt llt;
  llt.compute(Eigen::MatrixXd::Identity(3, 3) * 2.0);
  EXPECT_TRUE(llt.ok());
  Eigen::MatrixXd a = Eigen::MatrixXd::Identity(3, 3);
  a(2, 2) = -1.0;
  llt.compute(a);
  EXPECT_FALSE(llt.ok());
}

}  // namespace
}  // namespace softik::core
