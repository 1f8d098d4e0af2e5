// Implicit midpoint with Newton iterations (see integrator.hpp).
#include "core/integrator.hpp"

#include <cmath>

namespace softik::core {

ImplicitMidpoint::ImplicitMidpoint(const PccDynamics& dynamics, IntegratorOptions options)
    : dyn_(dynamics), opt_(options) {
  const int n = dyn_.dof();
  vm_.setZero(n);
  qm_.setZero(n);
  r_.setZero(n);
  dv_.setZero(n);
  rp_.setZero(n);
  guess_.setZero(n);
  W_.setZero(n, n);
  dK_.setZero(n, n);
  lu_ = Eigen::PartialPivLU<Eigen::MatrixXd>(n);
}

void ImplicitMidpoint::residual(double h, const Eigen::VectorXd& tau, const Eigen::VectorXd& q0,
                                const Eigen::VectorXd& v0, const Eigen::VectorXd& vm,
                                Eigen::VectorXd& r) {
  (void)v0;
  qm_ = q0 + 0.5 * h * vm;
  dyn_.evaluate(qm_, vm, true, terms_);
  r.noalias() = terms_.M * vm;
  r -= p0_;
  r *= 2.0 / h;
  r.noalias() -= terms_.C.transpose() * vm;
  r += terms_.G + terms_.K + dyn_.damping_diagonal().cwiseProduct(vm) - tau;
}

StepResult ImplicitMidpoint::step(double h, const Eigen::VectorXd& tau, Eigen::VectorXd& q,
                                  Eigen::VectorXd& qd) {
  StepResult res;
  const int n = dyn_.dof();
  // Momentum at the start: the last step's, when the state is the one it returned.
  if (have_last_ && q == q_last_ && qd == v_last_) {
    p0_ = p_last_;
  } else {
    dyn_.evaluate(q, qd, false, end_terms_);
    p0_.noalias() = end_terms_.M * qd;
  }
  // Predictor: the previous step's change of velocity.
  vm_ = qd + guess_;
  bool have_w = false;
  bool full = false;
  for (int it = 0; it < opt_.max_iterations; ++it) {
    residual(h, tau, q, qd, vm_, r_);
    res.iterations = it + 1;
    if (!r_.allFinite()) {
      res.ok = false;
      return res;
    }
    if (!have_w || (it == 8 && !full)) {
      if (it == 8) {
        // Slow convergence: full finite-difference Jacobian of the residual.
        full = true;
        res.full_jacobian = true;
        Eigen::VectorXd vp = vm_;
        for (int j = 0; j < n; ++j) {
          const double e = 1e-7 * (1.0 + std::abs(vm_[j]));
          vp[j] = vm_[j] + e;
          residual(h, tau, q, qd, vp, rp_);
          W_.col(j) = (rp_ - r_) / e;
          vp[j] = vm_[j];
        }
        residual(h, tau, q, qd, vm_, r_);
      } else {
        dyn_.elastic_jacobian(qm_, dK_);
        W_ = terms_.M * (2.0 / h);
        W_ += (0.5 * h) * dK_;
        W_.diagonal() += dyn_.damping_diagonal();
      }
      lu_.compute(W_);
      have_w = true;
    }
    dv_.noalias() = lu_.solve(r_);
    vm_ -= dv_;
    bool converged = true;
    for (int j = 0; j < n; ++j) {
      if (!(std::abs(dv_[j]) <= opt_.tolerance * (1.0 + std::abs(vm_[j])))) {
        converged = false;
        break;
      }
    }
    if (!vm_.allFinite()) break;
    if (converged) {
      // p1 = 2 M(qm) vm - p0 (terms_ holds the last residual's M(qm)), qd1 = M(q1)^-1 p1.
      Eigen::VectorXd& p1 = p_last_;
      p1.noalias() = terms_.M * vm_;
      p1 = 2.0 * p1 - p0_;
      const Eigen::VectorXd q1 = q + h * vm_;
      dyn_.evaluate(q1, vm_, false, end_terms_);
      llt_.compute(end_terms_.M);
      const Eigen::VectorXd v1 = llt_.solve(p1);
      if (!v1.allFinite()) break;
      end_terms_.kinetic = 0.5 * v1.dot(p1);
      guess_ = vm_ - qd;
      res.work = h * tau.dot(vm_);
      res.dissipated = h * vm_.dot(dyn_.damping_diagonal().cwiseProduct(vm_));
      q = q1;
      qd = v1;
      q_last_ = q;
      v_last_ = qd;
      have_last_ = true;
      return res;
    }
  }
  guess_.setZero();
  have_last_ = false;
  res.ok = false;
  return res;
}

}  // namespace softik::core
