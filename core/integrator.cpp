// Trapezoidal rule with the creep states eliminated and Newton iterations (see integrator.hpp).
#include "core/integrator.hpp"

#include <algorithm>
#include <cmath>

#include "core/status.hpp"

namespace softik::core {

namespace {

// The smallest contraction rate the error estimate trusts (Hairer & Wanner's estimate takes the
// observed rate; a floor guards against a lucky small ratio of two updates). The approximate W
// contracts at ~1e-4 on the one-segment robot (the spectral radius of I - W^-1 dr/dv at typical
// states), so 1e-3 still overestimates the remaining error tenfold.
constexpr double kThetaFloor = 1e-3;

bool all_finite(const Eigen::VectorXd& v) {
  bool ok = true;
  const double* x = v.data();
  for (Eigen::Index j = 0; j < v.size(); ++j) ok = ok && std::isfinite(x[j]);
  return ok;
}

}  // namespace

Trapezoidal::Trapezoidal(const PccDynamics& dynamics, IntegratorConfig options)
    : dyn_(dynamics), opt_(options), end_(dynamics), data_(dynamics) {
  const int n = dyn_.dof();
  for (Eigen::VectorXd* v : {&f0_, &a0_, &creep_c_, &creep_dv_, &lam1_, &q1_, &v1_, &w_, &r_, &dv_,
                             &rp_, &vp_, &tmp_, &guess_, &qk_, &kq0_, &dq_})
    v->setZero(n);
  W_.setZero(n, n);
}

bool Trapezoidal::same_as_last(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                               const Eigen::VectorXd& lam) const {
  const Eigen::Index n = q.size();
  if (n != q_last_.size() || qd.size() != n || lam.size() != n) return false;
  const double *a = q.data(), *b = qd.data(), *c = lam.data();
  const double *x = q_last_.data(), *y = v_last_.data(), *z = lam_last_.data();
  bool same = true;
  for (Eigen::Index j = 0; j < n; ++j) same = same && a[j] == x[j] && b[j] == y[j] && c[j] == z[j];
  return same;
}

void Trapezoidal::internal_force(const Eigen::VectorXd& v, const Eigen::VectorXd& lam,
                                 Eigen::VectorXd& f) const {
  const int n = dyn_.dof();
  const Eigen::VectorXd& R = dyn_.damping_diagonal();
  const Eigen::VectorXd& gain = dyn_.creep_gain();
  f.resize(n);
  for (int j = 0; j < n; ++j)
    f[j] = gain[j] * lam[j] - (((end_.Cqd[j] + end_.Kq[j]) + R[j] * v[j]) + end_.G[j]);
}

void Trapezoidal::creep_end(const Eigen::VectorXd& v1, Eigen::VectorXd& lam1) const {
  // lam1 = (c lam0 - h/2 g2 (v0 + v1)) / d = creep_c_ - creep_dv_ v1 (the step's constants).
  const int n = dyn_.dof();
  const double *base = creep_c_.data(), *slope = creep_dv_.data(), *v = v1.data();
  double* l = lam1.data();
  for (int j = 0; j < n; ++j) l[j] = base[j] - slope[j] * v[j];
}

double Trapezoidal::dissipation_power(const Eigen::VectorXd& v, const Eigen::VectorXd& lam) const {
  const double* R = dyn_.damping_diagonal().data();
  const double* wd = dyn_.creep_dissipation_weight().data();
  double p = 0.0;
  for (int j = 0; j < dyn_.dof(); ++j) p += v[j] * (R[j] * v[j]) + wd[j] * (lam[j] * lam[j]);
  return p;
}

void Trapezoidal::residual(const Eigen::VectorXd& v1, Eigen::VectorXd& r, bool with_jacobian) {
  // Plain loops over the n entries here and in step(): Eigen's dynamic-size expressions cost
  // more than the arithmetic at n = 3.
  const int n = dyn_.dof();
  const double hh = 0.5 * h_;
  const Eigen::VectorXd& q0 = *q0_;
  const Eigen::VectorXd& v0 = *v0_;
  for (int j = 0; j < n; ++j) {
    q1_[j] = q0[j] + hh * (v0[j] + v1[j]);
    w_[j] = (v1[j] - v0[j]) - hh * a0_[j];
  }
  creep_end(v1, lam1_);
  // Within a step, the later iterates move q1 by (h/2) |dv|, typically 1e-10 in strain and 1e-7
  // in curvature (1/m): there K(q1) q1 is Kq(qk) + dKq(qk) (q1 - qk), qk the iterate where the
  // approximate W took dKq, to O(|q1 - qk|^2). Taken while every strain moved by <= 1e-7 and
  // every curvature by <= 1e-5 1/m, where the remainder 1/2 |F''| |q1 - qk|^2 stays below
  // 1e-13 (|F''| ~ 6 in strain at 1e-3 strain, 2/h M ~ 0.05: 2e-12 in v1 against the 1e-10
  // tolerance) and far below that in bending; else K q is evaluated.
  bool linear_k = !with_jacobian && k_at_ == step_id_;
  if (linear_k) {
    const int vps = dyn_.vars_per_segment();
    for (int j = 0; j < n && linear_k; ++j)
      linear_k = std::abs(q1_[j] - qk_[j]) <= (j % vps == 0 ? 1e-7 : 1e-5);
  }
  dyn_.evaluate(q1_, v1,
                PccDynamics::kMassTimes | PccDynamics::kCoriolis | PccDynamics::kForcesOnly |
                    (with_jacobian ? PccDynamics::kElasticJacobian : 0u) |
                    (linear_k ? PccDynamics::kNoElastic : 0u),
                data_, &w_);
  if (with_jacobian) {
    for (int j = 0; j < n; ++j) {
      qk_[j] = q1_[j];
      kq0_[j] = data_.Kq[j];
    }
    k_at_ = step_id_;
  } else if (linear_k) {
    for (int j = 0; j < n; ++j) dq_[j] = q1_[j] - qk_[j];
    mat_vec(data_.dKq, dq_, data_.Kq);
    for (int j = 0; j < n; ++j) data_.Kq[j] += kq0_[j];
  }
  const double s = 2.0 / h_;
  const Eigen::VectorXd& R = dyn_.damping_diagonal();
  const Eigen::VectorXd& gain = dyn_.creep_gain();
  const Eigen::VectorXd& tau1 = *tau1_;
  for (int j = 0; j < n; ++j)
    r[j] = (data_.Mw[j] * s + (((data_.Cqd[j] + data_.Kq[j]) + R[j] * v1[j]) + data_.G[j])) -
           (tau1[j] + gain[j] * lam1_[j]);
}

void Trapezoidal::build_jacobian(bool full) {
  const int n = dyn_.dof();
  if (full) {
    // Full finite-difference Jacobian of the residual at v1_ (r_ is the residual there).
    vp_ = v1_;
    for (int j = 0; j < n; ++j) {
      const double e = 1e-7 * (1.0 + std::abs(v1_[j]));
      vp_[j] = v1_[j] + e;
      residual(vp_, rp_, false);
      for (int i = 0; i < n; ++i) W_(i, j) = (rp_[i] - r_[i]) / e;
      vp_[j] = v1_[j];
    }
  } else {
    // W = 2/h M(q0) + R + h/2 Klm G2 (I + h/2 G1)^-1 + h/2 dKq/dq(q1): M at the step's start
    // (end_, from the last step or the start-up evaluation) instead of the end, an
    // O(h |v| dM/dq) change of an approximate matrix that spares the residual the O(n^2)-per-point
    // M sum. dKq/dq(q1) came with the residual at v1_ (kElasticJacobian).
    const double s = 2.0 / h_, hh = 0.5 * h_;
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j) W_(j, k) = end_.M(j, k) * s + hh * data_.dKq(j, k);
    const Eigen::VectorXd& R = dyn_.damping_diagonal();
    const Eigen::VectorXd& gain = dyn_.creep_gain();
    for (int j = 0; j < n; ++j) W_(j, j) += R[j] + gain[j] * creep_dv_[j];
  }
  lu_.compute(W_);
  w_valid_ = true;
  w_full_ = full;
  w_h_ = h_;
}

StepResult Trapezoidal::step(double h, const Eigen::VectorXd& tau0, const Eigen::VectorXd& tau1,
                             Eigen::VectorXd& q, Eigen::VectorXd& qd, Eigen::VectorXd& lam) {
  StepResult res;
  const int n = dyn_.dof();
  SOFTIK_CHECK(
      q.size() == n && qd.size() == n && lam.size() == n && tau0.size() == n && tau1.size() == n,
      "state, creep and inputs of size " << n);
  h_ = h;
  ++step_id_;  // K's linearization (residual) is only used within this step
  q0_ = &q;
  v0_ = &qd;
  lam0_ = &lam;
  tau1_ = &tau1;
  auto fail = [&]() {
    guess_.setZero(n);
    have_last_ = false;
    w_valid_ = false;
    res.ok = false;
    return res;
  };
  // The start: the last step's end when the state is the one it returned.
  const bool continued = have_last_ && same_as_last(q, qd, lam);
  if (!continued) {
    dyn_.evaluate(q, qd, PccDynamics::kMass | PccDynamics::kCoriolis, end_);
    internal_force(qd, lam, f0_);
    llt_.compute(end_.M);
  }
  if (!llt_.ok()) return fail();
  for (int j = 0; j < n; ++j) tmp_[j] = f0_[j] + tau0[j];
  llt_.solve(tmp_, a0_);
  if (!all_finite(a0_)) return fail();
  // Creep: lam1 = (c lam0 - h/2 g2 (v0 + v1)) / d, c = 1 - h/2 g1, d = 1 + h/2 g1, kept as
  // creep_c_ - creep_dv_ v1 with creep_c_ = (c lam0 - h/2 g2 v0) / d and the sensitivity
  // creep_dv_ = -dlam1/dv1 = h/2 g2 / d.
  {
    const Eigen::VectorXd& g1 = dyn_.creep_decay();
    const Eigen::VectorXd& g2 = dyn_.creep_coupling();
    const double hh = 0.5 * h;
    for (int j = 0; j < n; ++j) {
      const double inv_d = 1.0 / (1.0 + hh * g1[j]);
      creep_dv_[j] = hh * g2[j] * inv_d;
      creep_c_[j] = ((1.0 - hh * g1[j]) * lam[j] - hh * g2[j] * qd[j]) * inv_d;
    }
  }
  if (w_valid_ && w_h_ != h) w_valid_ = false;
  // Predictor: the trapezoidal step of the model linearized at the start, with the last step's
  // W ~ 2/h M - dF/dv - h/2 dF/dq and dKq (exact for a linear model, so a stiff mode such as the
  // elongation at h w ~ 1.5, which the input's steps excite, is predicted well):
  //   W (v1 - v0) = 2 M(q0) a0 - h dKq v0;
  // without a W yet, the velocity change of the last step.
  if (continued && w_valid_ && !w_full_) {
    mat_vec(end_.M, a0_, tmp_);
    mat_vec(data_.dKq, qd, dq_);
    for (int j = 0; j < n; ++j) tmp_[j] = 2.0 * tmp_[j] - h * dq_[j];
    lu_.solve(tmp_, v1_);
    for (int j = 0; j < n; ++j) v1_[j] += qd[j];
  } else if (continued) {
    for (int j = 0; j < n; ++j) v1_[j] = qd[j] + guess_[j];
  } else {
    for (int j = 0; j < n; ++j) v1_[j] = qd[j];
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
    residual(v1_, r_, build == 1);
    res.iterations = it + 1;
    if (!all_finite(r_)) break;
    if (build != 0) {
      build_jacobian(build == 2);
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
      v1_[j] -= dv_[j];
      finite = finite && std::isfinite(v1_[j]);
    }
    if (last_dv > 0.0) theta = dv_norm / last_dv;

    last_dv = dv_norm;
    ++since_build;
    if (!finite) break;
    // Stop when the error left in v1, estimated as theta/(1 - theta) |dv| for the linearly
    // converging iteration (Hairer & Wanner IV.8), is within the tolerance; while the rate is
    // unknown (first update with a new W) when |dv| itself is.
    double eta = 1.0;
    if (theta >= 0.0) eta = std::max(theta, kThetaFloor) / (1.0 - std::min(theta, 0.5));
    bool converged = theta < 0.5;
    for (int j = 0; j < n && converged; ++j) {
      if (!(eta * std::abs(dv_[j]) <= opt_.tolerance * (1.0 + std::abs(v1_[j])))) converged = false;
    }
    if (converged) {
      const double hh = 0.5 * h;
      for (int j = 0; j < n; ++j) q1_[j] = q[j] + hh * (qd[j] + v1_[j]);
      creep_end(v1_, lam1_);
      // M, G, K q and the energies at the end (the next step's start, the caller's terms).
      dyn_.evaluate(q1_, v1_, PccDynamics::kMass, end_);
      // The step's work and dissipation with the step's mean velocity and creep states: for a
      // linear model the trapezoidal map then balances its quadratic storage exactly,
      // E1 - E0 = h tau_m . v_m - h P(v_m, lam_m) (m: the mean of the two ends).
      double work = 0.0;
      for (int j = 0; j < n; ++j) {
        vp_[j] = 0.5 * (qd[j] + v1_[j]);
        rp_[j] = 0.5 * (lam[j] + lam1_[j]);
        work += 0.5 * (tau0[j] + tau1[j]) * vp_[j];
      }
      res.work = h * work;
      res.dissipated = h * dissipation_power(vp_, rp_);
      // The end's force without the input from the trapezoidal identity M1 a1 = F1 =
      // 2/h M1 (v1 - v0 - h/2 a0), exact at the converged solution up to its residual (which
      // the tolerance bounds): f0 = 2/h M1 w1 - tau1, no Coriolis sweep at the end.
      for (int j = 0; j < n; ++j) w_[j] = (v1_[j] - qd[j]) - hh * a0_[j];
      mat_vec(end_.M, w_, f0_);
      for (int j = 0; j < n; ++j) f0_[j] = f0_[j] * (2.0 / h) - tau1[j];
      llt_.compute(end_.M);
      theta_ = theta;
      for (int j = 0; j < n; ++j) guess_[j] = v1_[j] - qd[j];
      if (q_last_.size() != n) {
        q_last_.resize(n);
        v_last_.resize(n);
        lam_last_.resize(n);
      }
      for (int j = 0; j < n; ++j) {
        q[j] = q_last_[j] = q1_[j];
        qd[j] = v_last_[j] = v1_[j];
        lam[j] = lam_last_[j] = lam1_[j];
      }
      have_last_ = true;
      return res;
    }
    // Slow contraction (or many iterations on one W): rebuild it at the next iterate, first the
    // approximate one, then the full finite-difference Jacobian, and that again (at the current
    // iterate) for as long as the iteration stays slow: a W from a predictor far off (a stiff
    // mode at h w ~ 1) can be a poor chord far into the iteration.
    const bool slow = (since_build >= 2 && theta > 0.25) || since_build >= 6;
    if (slow) {
      build = std::min(stage + 1, 2);
      // Neither the kept nor the approximate W did: the next steps build the full one at once.
      if (stage >= 1) direct_full_ = 8;
    }
  }
  return fail();
}

}  // namespace softik::core
