// Small LU, Cholesky (see small_linalg.hpp).
#include "core/small_linalg.hpp"

#include <cmath>
#include <utility>

namespace softik::core {

namespace {

// The loops of SmallLu / SmallLlt on column-major storage (x[i + n j] = (i, j)). Cholesky's
// take the size as a template constant N when N > 0 (one 3D segment: N = 3), so that they
// unroll; N = 0: size n (LU is only used for n != 3, SmallLu inverts 3x3 by cofactors).
// After the factors, inv_diag[k] = 1 / (the k-th diagonal entry), so that solves multiply
// instead of divide (the divisions are a chain of ~15-cycle latencies in the few-microsecond
// step).
void lu_factor(double* m, int* piv, double* inv_diag, int n) {
  for (int k = 0; k < n; ++k) {
    double* ck = m + n * k;
    int p = k;
    for (int i = k + 1; i < n; ++i)
      if (std::abs(ck[i]) > std::abs(ck[p])) p = i;
    piv[k] = p;
    if (p != k)
      for (int j = 0; j < n; ++j) std::swap(m[k + n * j], m[p + n * j]);
    const double inv = 1.0 / ck[k];
    inv_diag[k] = inv;
    for (int i = k + 1; i < n; ++i) ck[i] *= inv;
    for (int j = k + 1; j < n; ++j) {
      double* cj = m + n * j;
      const double akj = cj[k];
      for (int i = k + 1; i < n; ++i) cj[i] -= ck[i] * akj;
    }
  }
}

void lu_solve(const double* m, const int* piv, const double* inv_diag, double* y, int n) {
  for (int k = 0; k < n; ++k) std::swap(y[k], y[piv[k]]);
  for (int j = 0; j < n; ++j) {  // L y = P b (unit lower), column by column
    const double* cj = m + n * j;
    for (int i = j + 1; i < n; ++i) y[i] -= cj[i] * y[j];
  }
  for (int j = n - 1; j >= 0; --j) {  // U x = y
    const double* cj = m + n * j;
    y[j] *= inv_diag[j];
    for (int i = 0; i < j; ++i) y[i] -= cj[i] * y[j];
  }
}

// Column j of L from the lower triangle of a.
template <int N>
void llt_factor(const double* s, double* l, double* inv_diag, int n_dynamic) {
  const int n = N > 0 ? N : n_dynamic;
  for (int j = 0; j < n; ++j) {
    double* lj = l + n * j;
    for (int i = j; i < n; ++i) lj[i] = s[i + n * j];
    for (int k = 0; k < j; ++k) {
      const double* lk = l + n * k;
      const double ljk = lk[j];
      for (int i = j; i < n; ++i) lj[i] -= lk[i] * ljk;
    }
    const double ljj = std::sqrt(lj[j]);  // NaN when a is not positive definite
    lj[j] = ljj;
    const double inv = 1.0 / ljj;
    inv_diag[j] = inv;
    for (int i = j + 1; i < n; ++i) lj[i] *= inv;
  }
}

template <int N>
void llt_solve(const double* l, const double* inv_diag, double* y, int n_dynamic) {
  const int n = N > 0 ? N : n_dynamic;
  for (int j = 0; j < n; ++j) {  // L y = b
    const double* lj = l + n * j;
    y[j] *= inv_diag[j];
    for (int i = j + 1; i < n; ++i) y[i] -= lj[i] * y[j];
  }
  for (int i = n - 1; i >= 0; --i) {  // L^T x = y
    const double* li = l + n * i;
    double t = y[i];
    for (int k = i + 1; k < n; ++k) t -= li[k] * y[k];
    y[i] = t * inv_diag[i];
  }
}

}  // namespace

void SmallLu::compute(const Eigen::MatrixXd& a) {
  const int n = static_cast<int>(a.rows());
  lu_ = a;
  if (n == 3) {
    // The inverse by cofactors, inv = adj(a) / det(a): one division instead of the factor's and
    // the solves' chains of them (the one-segment Newton matrix is built every step). A singular
    // matrix gives non-finite entries.
    const double* m = a.data();  // column-major: a(i, j) = m[i + 3 j]
    auto at = [m](int i, int j) { return m[i + 3 * j]; };
    double* v = lu_.data();
    for (int i = 0; i < 3; ++i) {
      const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
      for (int j = 0; j < 3; ++j) {
        const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
        v[j + 3 * i] = at(i1, j1) * at(i2, j2) - at(i1, j2) * at(i2, j1);  // inv(j, i) ~ cof(i, j)
      }
    }
    const double det = at(0, 0) * v[0] + at(0, 1) * v[1] + at(0, 2) * v[2];
    const double inv_det = 1.0 / det;
    for (int k = 0; k < 9; ++k) v[k] *= inv_det;
    return;
  }
  piv_.resize(n);
  inv_diag_.resize(n);
  lu_factor(lu_.data(), piv_.data(), inv_diag_.data(), n);
}

void SmallLu::solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) const {
  const int n = static_cast<int>(lu_.rows());
  if (n == 3) {
    const double* v = lu_.data();
    const double b0 = b[0], b1 = b[1], b2 = b[2];
    x.resize(3);
    x[0] = v[0] * b0 + v[3] * b1 + v[6] * b2;
    x[1] = v[1] * b0 + v[4] * b1 + v[7] * b2;
    x[2] = v[2] * b0 + v[5] * b1 + v[8] * b2;
    return;
  }
  x = b;
  lu_solve(lu_.data(), piv_.data(), inv_diag_.data(), x.data(), n);
}

void SmallLlt::compute(const Eigen::MatrixXd& a) {
  const int n = static_cast<int>(a.rows());
  l_.resize(n, n);
  inv_diag_.resize(n);
  if (n == 3) {
    llt_factor<3>(a.data(), l_.data(), inv_diag_.data(), n);
  } else {
    llt_factor<0>(a.data(), l_.data(), inv_diag_.data(), n);
  }
}

void SmallLlt::solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) const {
  const int n = static_cast<int>(l_.rows());
  x = b;
  if (n == 3) {
    llt_solve<3>(l_.data(), inv_diag_.data(), x.data(), n);
  } else {
    llt_solve<0>(l_.data(), inv_diag_.data(), x.data(), n);
  }
}

}  // namespace softik::core
