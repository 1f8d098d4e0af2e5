#pragma once
// Fixed-step implicit midpoint rule for M(q) qdd + C(q, qd) qd + G + K + R qd = tau with tau held
// constant over the step (zero-order hold of the controller), applied to the canonical
// (Hamiltonian) form with momentum p = M(q) qd, so that it is symplectic:
//   qm = q0 + h/2 vm,  pm = M(qm) vm,
//   2 (pm - p0) / h = dT/dq(qm, vm) - G(qm) - K(qm) - R vm + tau,   dT/dq = C(qm, vm)^T vm,
//   q1 = q0 + h vm,  p1 = 2 pm - p0,  qd1 = M(q1)^-1 p1.
// (dT/dq = C^T qd holds because Mdot = C + C^T for the skew-consistent C.) Second order,
// A-stable, symmetric, symplectic: no secular energy drift on the conservative system.
// Solved by a simplified Newton iteration from a predictor (the velocity change of the last two
// steps, extrapolated). Its matrix is the approximate Jacobian W = 2/h M(q0) + R + h/2 dK/dq(qm)
// (M at the step's start, which the last step computed anyway), built at
// the first iterate of every step (cheap); when the iteration contracts slowly it is replaced by
// the full finite-difference Jacobian of the residual, which is then kept for the next steps while
// it contracts fast (and built at once for the next 8 steps when even the approximate W of the
// same step was slow). The iteration stops when the error left in vm, estimated from the
// observed contraction rate theta as max(theta, 0.01)/(1 - theta) |dv| (Hairer & Wanner IV.8),
// is within tolerance (1 + |vm_j|) for every j; until theta is known, when |dv_j| is.
// The first iterate evaluates K and dK/dq at its midpoint; later iterates of the same step, whose
// midpoints move by ~1e-10 in strain and ~1e-7 1/m in curvature, take K from that linearization
// while the move is small enough for its remainder to be negligible (ImplicitMidpoint::residual).
// Deterministic.
#include <Eigen/Core>
#include <vector>

#include "core/dynamics.hpp"

namespace softik::core {

struct StepResult {
  bool ok = true;
  int iterations = 0;
  bool full_jacobian = false;  // the full Jacobian was built in this step (slow convergence)
  double work = 0.0;           // h tau . vm (J): energy put in by the input
  double dissipated = 0.0;     // h vm^T R vm (J)
};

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

class ImplicitMidpoint {
 public:
  ImplicitMidpoint(const PccDynamics& dynamics, IntegratorOptions options = {});
  // Advances (q, qd) by h (s) in place. On failure (no convergence, non-finite values) the
  // state is left unchanged and ok = false.
  StepResult step(double h, const Eigen::VectorXd& tau, Eigen::VectorXd& q, Eigen::VectorXd& qd);

  // M, G, K and the energies at the state the last successful step returned, when (q, qd) is
  // that state (saves the caller an evaluation); nullptr otherwise. C is not filled.
  const DynamicsTerms* terms_at(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) const {
    return (have_last_ && same_as_last(q, qd)) ? &end_terms_ : nullptr;
  }

 private:
  void residual(double h, const Eigen::VectorXd& tau, const Eigen::VectorXd& q0,
                const Eigen::VectorXd& v0, const Eigen::VectorXd& vm, Eigen::VectorXd& r,
                bool with_hessian);
  // (q, qd) is the state the last step returned (entry by entry, no Eigen expression).
  bool same_as_last(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) const {
    if (q.size() != q_last_.size() || qd.size() != v_last_.size()) return false;
    for (Eigen::Index j = 0; j < q.size(); ++j)
      if (q[j] != q_last_[j]) return false;
    for (Eigen::Index j = 0; j < qd.size(); ++j)
      if (qd[j] != v_last_[j]) return false;
    return true;
  }
  const PccDynamics& dyn_;
  IntegratorOptions opt_;
  // Momentum at the end of the last step (reused when the caller passes that state back).
  Eigen::VectorXd q_last_, v_last_, p_last_, p0_;
  bool have_last_ = false;
  DynamicsTerms end_terms_;
  SmallLlt llt_;
  DynamicsTerms terms_;
  // Builds W at vm_ (terms_ holds the residual there): the approximate one, or the full
  // finite-difference Jacobian of the residual (r_ and terms_.Mqd stay those at vm_).
  void build_jacobian(double h, const Eigen::VectorXd& tau, const Eigen::VectorXd& q0,
                      const Eigen::VectorXd& v0, bool full);
  Eigen::VectorXd vm_, qm_, r_, dv_, rp_, guess_, guess2_, vp_, q1_, v1_, mv_, none_;
  Eigen::MatrixXd W_;
  SmallLu lu_;
  bool w_valid_ = false;  // lu_ holds a factorised W (from this or an earlier step)
  bool w_full_ = false;   // ... and it is the full finite-difference Jacobian
  double w_h_ = 0.0;      // the step size W was built for
  int direct_full_ = 0;   // steps that build the full Jacobian at their first iterate
  double theta_ = -1.0;   // contraction rate the kept W showed last (-1 unknown)
  // K and dK at qk_, the midpoint of the step numbered k_at_ (residual's linearization of K).
  Eigen::VectorXd qk_, k0_, dq_;
  long q0_id_ = 0, k_at_ = -1;
};

}  // namespace softik::core
