// Implicit midpoint with Newton iterations (see integrator.hpp).
#include "core/integrator.hpp"

#include <algorithm>
#include <cmath>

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

bool all_finite(const Eigen::VectorXd& v) {
  bool ok = true;
  for (Eigen::Index j = 0; j < v.size(); ++j) ok = ok && std::isfinite(v[j]);
  return ok;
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

ImplicitMidpoint::ImplicitMidpoint(const PccDynamics& dynamics, IntegratorOptions options)
    : dyn_(dynamics), opt_(options) {
  const int n = dyn_.dof();
  vm_.setZero(n);
  qm_.setZero(n);
  dq_.setZero(n);
  q1_.setZero(n);
  r_.setZero(n);
  dv_.setZero(n);
  rp_.setZero(n);
  guess_.setZero(n);
  vp_.setZero(n);
  W_.setZero(n, n);
}

void ImplicitMidpoint::residual(double h, const Eigen::VectorXd& tau, const Eigen::VectorXd& q0,
                                const Eigen::VectorXd& v0, const Eigen::VectorXd& vm,
                                Eigen::VectorXd& r, bool with_hessian) {
  (void)v0;
  // Plain loops over the n entries here and in step(): Eigen's dynamic-size expressions cost
  // more than the arithmetic at n = 3.
  const int n = static_cast<int>(vm.size());
  const double hh = 0.5 * h;
  for (int j = 0; j < n; ++j) qm_[j] = q0[j] + hh * vm[j];
  // Within a step, the later iterates move qm by (h/2) |dv|, typically 1e-10 in strain and 1e-7
  // in curvature (1/m): there K(qm) is K(qk) + dK(qk) (qm - qk), qk the first iterate's
  // midpoint, to O(|qm - qk|^2). Taken while every strain moved by <= 1e-7 and every curvature
  // by <= 1e-5 1/m, where the remainder 1/2 |K''| |qm - qk|^2 stays below 1e-13 N of the
  // elongation force (|K''| ~ 13 N with the published stiffness, 2/h M ~ 0.05 N s: 1e-12 in
  // vm, against the 1e-10 tolerance) and far below that in bending; else K is evaluated.
  bool linear_k = !with_hessian && k_at_ == q0_id_;
  if (linear_k) {
    const int vps = dyn_.vars_per_segment();
    for (int j = 0; j < qm_.size() && linear_k; ++j)
      linear_k = std::abs(qm_[j] - qk_[j]) <= (j % vps == 0 ? 1e-7 : 1e-5);
  }
  // M(qm) vm and dT/dq = C^T vm are all the residual needs of M and C.
  dyn_.evaluate_parts(qm_, vm,
                      PccDynamics::kMomentum | PccDynamics::kCoriolisForce |
                          PccDynamics::kForcesOnly |
                          (with_hessian ? PccDynamics::kElasticHessian : 0u) |
                          (linear_k ? PccDynamics::kNoElastic : 0u),
                      terms_);
  if (with_hessian) {
    qk_ = qm_;
    k0_ = terms_.K;
    k_at_ = q0_id_;
  } else if (linear_k) {
    for (int j = 0; j < n; ++j) dq_[j] = qm_[j] - qk_[j];
    mat_vec(terms_.dK, dq_, terms_.K);
    for (int j = 0; j < n; ++j) terms_.K[j] += k0_[j];
  }
  const double s = 2.0 / h;
  const Eigen::VectorXd& d = dyn_.damping_diagonal();
  for (int j = 0; j < n; ++j)
    r[j] = ((terms_.Mqd[j] - p0_[j]) * s - terms_.Cqd[j]) +
           (((terms_.G[j] + terms_.K[j]) + d[j] * vm[j]) - tau[j]);
}

void ImplicitMidpoint::build_jacobian(double h, const Eigen::VectorXd& tau,
                                      const Eigen::VectorXd& q0, const Eigen::VectorXd& v0,
                                      bool full) {
  const int n = dyn_.dof();
  if (full) {
    // Full finite-difference Jacobian of the residual; terms_'s momentum at vm_ is kept.
    mv_ = terms_.Mqd;
    vp_ = vm_;
    for (int j = 0; j < n; ++j) {
      const double e = 1e-7 * (1.0 + std::abs(vm_[j]));
      vp_[j] = vm_[j] + e;
      residual(h, tau, q0, v0, vp_, rp_, false);
      W_.col(j) = (rp_ - r_) / e;
      vp_[j] = vm_[j];
    }
    terms_.Mqd = mv_;
  } else {
    // W = 2/h M(q0) + R + h/2 dK/dq(qm): M at the step's start (end_terms_, from the last step
    // or the start-up evaluation) instead of the midpoint, an O(h |vm| dM/dq) change of an
    // approximate matrix that spares the first residual the O(n^2)-per-point M sum; measured:
    // fewer iterations on the 4-segment planar case, +2 % on one segment.
    // dK/dq(qm) came with the residual at vm_ (kElasticHessian).
    W_ = end_terms_.M * (2.0 / h);
    W_ += (0.5 * h) * terms_.dK;
    W_.diagonal() += dyn_.damping_diagonal();
  }
  lu_.compute(W_);
  w_valid_ = true;
  w_full_ = full;
  w_h_ = h;
}

StepResult ImplicitMidpoint::step(double h, const Eigen::VectorXd& tau, Eigen::VectorXd& q,
                                  Eigen::VectorXd& qd) {
  StepResult res;
  const int n = dyn_.dof();
  ++q0_id_;  // K's linearization (residual) is only used within this step
  // Momentum at the start: the last step's, when the state is the one it returned.
  const bool continued = have_last_ && same_as_last(q, qd);
  if (continued) {
    p0_ = p_last_;
  } else {
    dyn_.evaluate(q, qd, false, end_terms_);
    mat_vec(end_terms_.M, qd, p0_);
  }
  if (w_valid_ && w_h_ != h) w_valid_ = false;
  // Predictor: linear extrapolation of the velocity change vm - qd over the last two steps.
  if (continued && guess2_.size() == n) {
    for (int j = 0; j < n; ++j) vm_[j] = (qd[j] + 2.0 * guess_[j]) - guess2_[j];
  } else {
    for (int j = 0; j < n; ++j) vm_[j] = qd[j] + guess_[j];
  }
  // Jacobian stages: 0 = W kept from an earlier step, 1 = approximate W built in this step,
  // 2 = full Jacobian built in this step. An approximate W is cheap and is rebuilt every step;
  // a full one is kept while it contracts fast.
  int stage = 0;
  int build = 0;  // 0: none, 1: approximate, 2: full, at the next residual
  if (!w_valid_ || !w_full_) build = 1;
  if (direct_full_ > 0) {
    build = 2;
    --direct_full_;
  }
  double theta = (build == 0) ? theta_ : -1.0;  // contraction rate, -1 unknown
  double last_dv = -1.0;
  int since_build = 0;
  for (int it = 0; it < opt_.max_iterations; ++it) {
    residual(h, tau, q, qd, vm_, r_, build == 1);
    res.iterations = it + 1;
    if (!all_finite(r_)) break;
    if (build != 0) {
      build_jacobian(h, tau, q, qd, build == 2);
      if (build == 2) res.full_jacobian = true;
      stage = build;
      build = 0;
      theta = last_dv = -1.0;
      since_build = 0;
    }
    lu_.solve(r_, dv_);
    double dv_norm = 0.0;
    bool finite = true;
    for (int j = 0; j < n; ++j) {
      dv_norm = std::max(dv_norm, std::abs(dv_[j]));
      vm_[j] -= dv_[j];
      finite = finite && std::isfinite(vm_[j]);
    }
    if (last_dv > 0.0) theta = dv_norm / last_dv;
    last_dv = dv_norm;
    ++since_build;
    if (!finite) break;
    // Stop when the error left in vm, estimated as theta/(1 - theta) |dv| for the linearly
    // converging iteration (Hairer & Wanner IV.8), is within the tolerance; while the rate is
    // unknown (first update with a new W) when |dv| itself is.
    double eta = 1.0;
    if (theta >= 0.0) eta = std::max(theta, 0.01) / (1.0 - std::min(theta, 0.5));
    bool converged = theta < 0.5;
    for (int j = 0; j < n && converged; ++j) {
      if (!(eta * std::abs(dv_[j]) <= opt_.tolerance * (1.0 + std::abs(vm_[j])))) converged = false;
    }
    if (converged) {
      // p1 = 2 M(qm) vm - p0 with terms_'s M(qm) vm taken before the last update dv (as
      // M(qm) (vm + dv), M(qm) dv ~ M(q1) dv), qd1 = M(q1)^-1 p1.
      for (int j = 0; j < n; ++j) q1_[j] = q[j] + h * vm_[j];
      // M, G, K and the energies at q1 (the kinetic one follows from p1 below).
      dyn_.evaluate_parts(q1_, none_, PccDynamics::kMass, end_terms_);
      Eigen::VectorXd& p1 = p_last_;
      mat_vec(end_terms_.M, dv_, p1);
      for (int j = 0; j < n; ++j) p1[j] = 2.0 * (terms_.Mqd[j] - p1[j]) - p0_[j];
      llt_.compute(end_terms_.M);
      llt_.solve(p1, v1_);
      if (!all_finite(v1_)) break;
      const Eigen::VectorXd& d = dyn_.damping_diagonal();
      double kinetic = 0.0, work = 0.0, dissipated = 0.0;
      std::swap(guess2_, guess_);
      guess_.resize(n);
      for (int j = 0; j < n; ++j) {
        kinetic += v1_[j] * p1[j];
        work += tau[j] * vm_[j];
        dissipated += vm_[j] * (d[j] * vm_[j]);
        guess_[j] = vm_[j] - qd[j];
      }
      end_terms_.kinetic = 0.5 * kinetic;
      theta_ = theta;
      res.work = h * work;
      res.dissipated = h * dissipated;
      q = q1_;
      qd = v1_;
      q_last_ = q;
      v_last_ = qd;
      have_last_ = true;
      return res;
    }
    // Slow contraction (or many iterations on one W): rebuild it at the next iterate, first the
    // approximate one, then the full finite-difference Jacobian.
    const bool slow = (since_build >= 2 && theta > 0.25) || since_build >= 6;
    if (slow && stage < 2) {
      build = stage + 1;
      // Neither the kept nor the approximate W did: the next steps build the full one at once.
      if (stage == 1) direct_full_ = 8;
    }
  }
  guess2_.resize(0);
  guess_.setZero();
  have_last_ = false;
  w_valid_ = false;
  res.ok = false;
  return res;
}

}  // namespace softik::core
