// Implicit midpoint with Newton iterations (see integrator.hpp).
#include "core/integrator.hpp"

#include <algorithm>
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
  vp_.setZero(n);
  W_.setZero(n, n);
  dK_.setZero(n, n);
  lu_ = Eigen::PartialPivLU<Eigen::MatrixXd>(n);
}

void ImplicitMidpoint::residual(double h, const Eigen::VectorXd& tau, const Eigen::VectorXd& q0,
                                const Eigen::VectorXd& v0, const Eigen::VectorXd& vm,
                                Eigen::VectorXd& r, bool with_mass) {
  (void)v0;
  qm_ = q0 + 0.5 * h * vm;
  // M(qm) vm and dT/dq = C^T vm are all the residual needs of M and C (M itself only for W).
  dyn_.evaluate_parts(qm_, vm,
                      PccDynamics::kMomentum | PccDynamics::kCoriolisForce |
                          PccDynamics::kForcesOnly | (with_mass ? PccDynamics::kMass : 0u),
                      terms_);
  r = terms_.Mqd;
  r -= p0_;
  r *= 2.0 / h;
  r -= terms_.Cqd;
  r += terms_.G + terms_.K + dyn_.damping_diagonal().cwiseProduct(vm) - tau;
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
    // terms_ holds the residual at vm_, with M.
    dyn_.elastic_jacobian(qm_, dK_);
    W_ = terms_.M * (2.0 / h);
    W_ += (0.5 * h) * dK_;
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
  // Momentum at the start: the last step's, when the state is the one it returned.
  const bool continued = have_last_ && q == q_last_ && qd == v_last_;
  if (continued) {
    p0_ = p_last_;
  } else {
    dyn_.evaluate(q, qd, false, end_terms_);
    p0_.noalias() = end_terms_.M * qd;
  }
  if (w_valid_ && w_h_ != h) w_valid_ = false;
  // Predictor: linear extrapolation of the velocity change vm - qd over the last two steps.
  if (continued && guess2_.size() == n) {
    vm_ = qd + 2.0 * guess_ - guess2_;
  } else {
    vm_ = qd + guess_;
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
    if (!r_.allFinite()) break;
    if (build != 0) {
      build_jacobian(h, tau, q, qd, build == 2);
      if (build == 2) res.full_jacobian = true;
      stage = build;
      build = 0;
      theta = last_dv = -1.0;
      since_build = 0;
    }
    dv_.noalias() = lu_.solve(r_);
    const double dv_norm = dv_.lpNorm<Eigen::Infinity>();
    if (last_dv > 0.0) theta = dv_norm / last_dv;
    last_dv = dv_norm;
    ++since_build;
    vm_ -= dv_;
    if (!vm_.allFinite()) break;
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
      q1_ = q + h * vm_;
      dyn_.evaluate(q1_, vm_, false, end_terms_);
      Eigen::VectorXd& p1 = p_last_;
      p1.noalias() = end_terms_.M * dv_;
      p1 = 2.0 * (terms_.Mqd - p1) - p0_;
      llt_.compute(end_terms_.M);
      v1_ = llt_.solve(p1);
      if (!v1_.allFinite()) break;
      end_terms_.kinetic = 0.5 * v1_.dot(p1);
      guess2_ = guess_;
      guess_ = vm_ - qd;
      theta_ = theta;
      res.work = h * tau.dot(vm_);
      res.dissipated = h * vm_.dot(dyn_.damping_diagonal().cwiseProduct(vm_));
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
