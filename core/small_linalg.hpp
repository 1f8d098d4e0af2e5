#pragma once
// Small dense linear algebra for the integrator's and the simulation's matrices (n = dof: a few to
// a few dozen): LU with partial pivoting (3x3 by cofactors), Cholesky, matrix-vector products.
// Plain loops on preallocated storage: Eigen's dynamic-size decompositions and products spend
// more on blocking and dispatch than on the arithmetic at these sizes. Deterministic (fixed
// summation order).
#include <Eigen/Core>
#include <vector>

namespace softik::core {

// Dense LU with partial pivoting (n = 3: the inverse by cofactors) and Cholesky for the
// integrator's small matrices (n = dof, a few to a few dozen): plain loops on preallocated
// storage, no blocking or dispatch (which dominate Eigen's dynamic-size decompositions at this
// size). A singular or non-definite matrix gives non-finite solutions, which the step treats as
// a failure.
class SmallLu {
 public:
  void compute(const Eigen::MatrixXd& a);
  void solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) const;

 private:
  Eigen::MatrixXd lu_;  // the LU factors, or for n = 3 the inverse
  std::vector<int> piv_;
  std::vector<double> inv_diag_;  // 1 / U(k, k)
};

class SmallLlt {
 public:
  void compute(const Eigen::MatrixXd& a);
  void solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) const;
  // The last compute found the matrix positive definite (every pivot finite and positive).
  bool ok() const {
    for (double d : inv_diag_)
      if (!(d > 0.0 && d < 1e300)) return false;
    return true;
  }

 private:
  Eigen::MatrixXd l_;
  std::vector<double> inv_diag_;  // 1 / L(j, j)
};

// y = A x for small dense A (n x m, any shape) by plain loops: Eigen's dynamic-size product
// dispatch costs more than the product at these sizes (mass matrices, input maps).
inline void mat_vec(const Eigen::MatrixXd& a, const Eigen::VectorXd& x, Eigen::VectorXd& y) {
  const Eigen::Index n = a.rows();
  if (n == 3 && a.cols() == 3) {  // one 3D segment, three bellows: unrolled, same sums
    const double* m = a.data();
    const double x0 = x[0], x1 = x[1], x2 = x[2];
    y.resize(3);
    y[0] = ((0.0 + m[0] * x0) + m[3] * x1) + m[6] * x2;
    y[1] = ((0.0 + m[1] * x0) + m[4] * x1) + m[7] * x2;
    y[2] = ((0.0 + m[2] * x0) + m[5] * x1) + m[8] * x2;
    return;
  }
  y.setZero(n);
  for (Eigen::Index k = 0; k < a.cols(); ++k) {
    const double xk = x[k];
    const double* col = a.data() + n * k;
    for (Eigen::Index i = 0; i < n; ++i) y[i] += col[i] * xk;
  }
}

}  // namespace softik::core
