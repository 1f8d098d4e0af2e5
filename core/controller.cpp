// PD + feedforward control law and the interpolated IK reference.
#include "core/controller.hpp"

#include <algorithm>

#include "core/status.hpp"

namespace softik::core {

Reference::Reference(std::vector<double> t_s, std::vector<Eigen::VectorXd> q)
    : t_(std::move(t_s)), q_(std::move(q)) {
  SOFTIK_CHECK(!t_.empty() && t_.size() == q_.size(), "a non-empty reference, got " << t_.size());
  const std::size_t n = t_.size();
  qd_.assign(n, Eigen::VectorXd::Zero(q_[0].size()));
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t a = (i == 0) ? 0 : i - 1;
    const std::size_t b = (i + 1 == n) ? i : i + 1;
    if (b > a && t_[b] > t_[a]) qd_[i] = (q_[b] - q_[a]) / (t_[b] - t_[a]);
  }
}

void Reference::at(double t, Eigen::VectorXd& q, Eigen::VectorXd& qd, Eigen::VectorXd& qdd) const {
  const std::size_t n = t_.size();
  qdd.setZero(q_[0].size());
  if (n == 1 || t <= t_.front()) {
    q = q_.front();
    qd.setZero(q_[0].size());
    if (n > 1 && t == t_.front()) qd = qd_.front();
    return;
  }
  if (t >= t_.back()) {
    q = q_.back();
    qd.setZero(q_[0].size());
    return;
  }
  // Monotone time: search forward from the last hit.
  std::size_t i = std::min(hint_, n - 2);
  if (t_[i] > t) i = 0;
  while (i + 2 < n && t_[i + 1] <= t) ++i;
  hint_ = i;
  const double dt = t_[i + 1] - t_[i];
  const double w = dt > 0.0 ? (t - t_[i]) / dt : 0.0;
  q = (1.0 - w) * q_[i] + w * q_[i + 1];
  qd = (1.0 - w) * qd_[i] + w * qd_[i + 1];
  if (dt > 0.0) qdd = (qd_[i + 1] - qd_[i]) / dt;
}

void reference_feedforward(const ControllerParams& c, const PccDynamics& dyn,
                           const Eigen::VectorXd& qr, const Eigen::VectorXd& qdr,
                           DynamicsTerms& scratch, Eigen::VectorXd& ff) {
  if (c.feedforward == Feedforward::Full) {
    // C(q_d, qd_d) as a matrix (the EOM's C qd, not the C^T qd the integrator uses).
    dyn.evaluate_parts(qr, qdr, PccDynamics::kCoriolisMatrix | PccDynamics::kForcesOnly, scratch);
    ff.noalias() = scratch.C * qdr;
    ff += dyn.damping_diagonal().cwiseProduct(qdr);
    ff += scratch.K + scratch.G;
  } else {
    dyn.evaluate_parts(qr, qdr, PccDynamics::kForcesOnly, scratch);  // K(q_d), G(q_d) only
    ff = scratch.K + scratch.G;
  }
}

void control_law(const ControllerParams& c, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                 const Eigen::VectorXd& qr, const Eigen::VectorXd& qdr, const Eigen::VectorXd& qddr,
                 const Eigen::MatrixXd& M_q, const Eigen::VectorXd& ff_r, Eigen::VectorXd& tau) {
  const bool rates = c.reference_rates;
  if (c.mode == ControllerMode::Model) {
    thread_local Eigen::VectorXd a;  // reused: the law runs every control step
    a = c.kp * (qr - q) - c.kv * qd;
    if (rates) a += c.kv * qdr + qddr;
    tau.noalias() = M_q * a;
  } else {
    tau = c.kp * (qr - q) - c.kv * qd;
    if (rates) tau += c.kv * qdr;
    if (c.feedforward == Feedforward::Full) tau.noalias() += M_q * qddr;
  }
  tau += ff_r;
}

}  // namespace softik::core
