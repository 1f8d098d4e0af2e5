#pragma once
// Fixed-step trapezoidal rule on the velocity form of the authors' model with its creep states
// (the scheme of their code, Model.m simulateSoftRobot, solved to convergence):
//   q' = v,  M(q) v' = F(q, v, lam, tau) = tau + Klm lam - C(q, v) v - K(q) q - R v - G(q),
//   lam' = -G1 lam - G2 v,
//   q1 = q0 + h/2 (v0 + v1),  v1 = v0 + h/2 (a0 + a1),  lam1 = lam0 + h/2 (lam'0 + lam'1),
// a = M^-1 F, with tau0 at the step's start and tau1 at its end (equal for a held input: the
// zero-order hold of the controller; the two ends of a pressure schedule's segment).
// Why this method: the model is not Lagrangian in the code's mass convention (its C leaves out
// the density's rate) and its secant elastic force is not a gradient, so the canonical-momentum
// midpoint form no longer applies. The trapezoidal rule is second order, A-stable (its stability
// function is the (1,1) Pade approximant of exp, |R(z)| <= 1 on Re z <= 0) and symmetric, so on
// the conservative (Lagrangian, gradient) case it is conjugate to the implicit midpoint rule and
// shows no secular energy drift (Hairer, Lubich & Wanner, VI.8); and it is the authors' own
// scheme, so at their step sizes (25 Hz, 300 Hz) softik follows the discrete model they
// validated, not only its h -> 0 limit. It is not L-stable: a stiff mode left unresolved
// (h sqrt(k/m) >> 1, e.g. the elongation at 25 Hz) decays only at its physical rate and rings at
// the step frequency meanwhile, as in the authors' runs.
// The creep states are linear: lam1 = (I + h/2 G1)^-1 [(I - h/2 G1) lam0 - h/2 G2 (v0 + v1)] in
// closed form (diagonal), so Newton solves for v1 alone (n unknowns), with
//   r(v1) = 2/h M(q1) (v1 - v0 - h/2 a0) - F(q1, v1, lam1(v1), tau1).
// Its matrix is the approximate Jacobian W = 2/h M(q0) + R + h/2 Klm G2 (I + h/2 G1)^-1
// + h/2 dKq/dq(q1), built at the first iterate of every step; when the iteration contracts
// slowly it is replaced by the full finite-difference Jacobian of r (rebuilt at the current
// iterate for as long as the iteration stays slow), kept for the next steps while it contracts
// fast (and built at once for the next 8 steps when even the approximate W of the same step was
// slow). The iteration stops when the error left in v1, estimated from the
// observed contraction rate theta as max(theta, 0.01)/(1 - theta) |dv| (Hairer & Wanner IV.8), is
// within tolerance (1 + |v1_j|) for every j; until theta is known, when |dv_j| is (the observed
// rate trusted down to 1e-3). The predictor is the step of the model linearized at its start.
// a0 comes from the last step's end: M(q1) there (evaluated once, with G, K q and the energies)
// and the trapezoidal identity M1 a1 = 2/h M1 (v1 - v0 - h/2 a0), plus M1^-1 (tau0 - tau1). Later
// iterates of a step take K q from its linearization at the iterate that built W while they stay
// close to it (residual). Deterministic (plain loops, fixed order).
#include <Eigen/Core>

#include "core/dynamics.hpp"
#include "core/small_linalg.hpp"

namespace softik::core {

struct StepResult {
  bool ok = true;
  int iterations = 0;
  bool full_jacobian = false;  // the full Jacobian was built in this step (slow convergence)
  // h tau_m . v_m (J): energy put in by the input; m the mean of the step's two ends
  double work = 0.0;
  // h P(v_m, lam_m), P = v^T R v + lam^T Klm G2^-1 G1 lam (J): dissipated by the damping and the
  // creep (for a linear model the trapezoidal step balances its storage with these exactly)
  double dissipated = 0.0;
};

class Trapezoidal {
 public:
  Trapezoidal(const PccDynamics& dynamics, IntegratorConfig options = {});

  // Advances (q, qd, lam) by h (s) in place; lam (size dof, the creep states) is left as it is
  // when the model's creep is off. On failure (no convergence, non-finite values) the state is
  // left unchanged and ok = false.
  StepResult step(double h, const Eigen::VectorXd& tau0, const Eigen::VectorXd& tau1,
                  Eigen::VectorXd& q, Eigen::VectorXd& qd, Eigen::VectorXd& lam);
  StepResult step(double h, const Eigen::VectorXd& tau, Eigen::VectorXd& q, Eigen::VectorXd& qd,
                  Eigen::VectorXd& lam) {
    return step(h, tau, tau, q, qd, lam);
  }

  // M, G, K q and the energies at the state the last successful step returned, when (q, qd, lam)
  // is that state (saves the caller an evaluation); nullptr otherwise. C qd is not filled.
  const DynamicsData* data_at(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                              const Eigen::VectorXd& lam) const {
    return (have_last_ && same_as_last(q, qd, lam)) ? &end_ : nullptr;
  }

 private:
  // F without the input at the state end_ describes (evaluated with C qd): Klm lam - C v - K q
  // - R v - G.
  void internal_force(const Eigen::VectorXd& v, const Eigen::VectorXd& lam,
                      Eigen::VectorXd& f) const;
  // The creep states at the end of the step for the end velocity v1.
  void creep_end(const Eigen::VectorXd& v1, Eigen::VectorXd& lam1) const;
  // r(v1) into r; data_ holds the terms at (q1, v1). with_jacobian: dKq too.
  void residual(const Eigen::VectorXd& v1, Eigen::VectorXd& r, bool with_jacobian);
  // Builds W at v1_ (data_ holds the residual there): the approximate one, or the full
  // finite-difference Jacobian of the residual.
  void build_jacobian(bool full);
  bool same_as_last(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                    const Eigen::VectorXd& lam) const;
  double dissipation_power(const Eigen::VectorXd& v, const Eigen::VectorXd& lam) const;

  const PccDynamics& dyn_;
  IntegratorConfig opt_;
  DynamicsData end_;    // at the last step's end (or the fresh start)
  DynamicsData data_;   // at the current Newton iterate
  SmallLlt llt_;        // of end_.M
  Eigen::VectorXd f0_;  // internal_force at end_'s state
  Eigen::VectorXd q_last_, v_last_, lam_last_;
  bool have_last_ = false;
  // The step being solved.
  double h_ = 0.0;
  const Eigen::VectorXd *q0_ = nullptr, *v0_ = nullptr, *lam0_ = nullptr, *tau1_ = nullptr;
  Eigen::VectorXd a0_, creep_c_, creep_dv_, lam1_, q1_, v1_, w_, r_, dv_, rp_, vp_, tmp_;
  Eigen::VectorXd guess_;  // the velocity change v1 - v0 of the last step
  // Kq and its Jacobian (in data_.dKq) at qk_, an iterate of the step numbered k_at_
  // (residual's linearization of K).
  Eigen::VectorXd qk_, kq0_, dq_;
  long step_id_ = 0, k_at_ = -1;
  Eigen::MatrixXd W_;
  SmallLu lu_;
  bool w_valid_ = false;  // lu_ holds a factorised W (from this or an earlier step)
  bool w_full_ = false;   // ... and it is the full finite-difference Jacobian
  double w_h_ = 0.0;      // the step size W was built for
  int direct_full_ = 0;   // steps that build the full Jacobian at their first iterate
  double theta_ = -1.0;   // contraction rate the kept W showed last (-1 unknown)
};

}  // namespace softik::core
