// PD + feedforward control law and the interpolated IK reference.
#include "core/controller.hpp"

#include <algorithm>

#include "core/status.hpp"

namespace softik::core {

Reference::Reference(std::vector<double> t_s, std::vector<Eigen::VectorXd> q) : t_(std::move(t_s)) {
  SOFTIK_CHECK(!t_.empty() && t_.size() == q.size(), "a non-empty reference, got " << t_.size());
  const std::size_t n = t_.size();
  const Eigen::Index dof = q[0].size();
  q_.resize(dof, static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) {
    SOFTIK_CHECK_SIZE(q[i].size(), dof);
    q_.col(static_cast<Eigen::Index>(i)) = q[i];
  }
  qd_.setZero(dof, static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t a = (i == 0) ? 0 : i - 1;
    const std::size_t b = (i + 1 == n) ? i : i + 1;
    if (b > a && t_[b] > t_[a]) {
      qd_.col(static_cast<Eigen::Index>(i)) =
          (q_.col(static_cast<Eigen::Index>(b)) - q_.col(static_cast<Eigen::Index>(a))) /
          (t_[b] - t_[a]);
    }
  }
}

// Plain loops over columns of the sample matrices: the same arithmetic as the Eigen expressions
// ((1 - w) a + w b, (b - a) / dt), without their dynamic-size dispatch at every control step.
void Reference::at(double t, Eigen::VectorXd& q, Eigen::VectorXd& qd, Eigen::VectorXd& qdd) const {
  const std::size_t n = t_.size();
  const Eigen::Index dof = q_.rows();
  q.resize(dof);
  qd.resize(dof);
  qdd.resize(dof);
  auto copy = [dof](const double* src, Eigen::VectorXd& dst) {
    for (Eigen::Index j = 0; j < dof; ++j) dst[j] = src[j];
  };
  if (n == 1 || t <= t_.front()) {
    copy(q_.data(), q);
    if (n > 1 && t == t_.front()) {
      copy(qd_.data(), qd);
    } else {
      qd.setZero();
    }
    qdd.setZero();
    return;
  }
  if (t >= t_.back()) {
    copy(q_.data() + dof * static_cast<Eigen::Index>(n - 1), q);
    qd.setZero();
    qdd.setZero();
    return;
  }
  // Monotone time: search forward from the last hit.
  std::size_t i = std::min(hint_, n - 2);
  if (t_[i] > t) i = 0;
  while (i + 2 < n && t_[i + 1] <= t) ++i;
  hint_ = i;
  const double dt = t_[i + 1] - t_[i];
  const double w = dt > 0.0 ? (t - t_[i]) / dt : 0.0;
  const double* q0 = q_.data() + dof * static_cast<Eigen::Index>(i);
  const double* q1 = q0 + dof;
  const double* v0 = qd_.data() + dof * static_cast<Eigen::Index>(i);
  const double* v1 = v0 + dof;
  for (Eigen::Index j = 0; j < dof; ++j) {
    q[j] = (1.0 - w) * q0[j] + w * q1[j];
    qd[j] = (1.0 - w) * v0[j] + w * v1[j];
    qdd[j] = dt > 0.0 ? (v1[j] - v0[j]) / dt : 0.0;
  }
}

void reference_feedforward(const ControllerConfig& c, const PccDynamics& dyn,
                           const Eigen::VectorXd& qr, const Eigen::VectorXd& qdr,
                           const Eigen::VectorXd& lam_d, DynamicsData& data, Eigen::VectorXd& ff) {
  const Eigen::Index n = qr.size();
  ff.resize(n);
  if (c.feedforward == Feedforward::Full) {
    dyn.evaluate(qr, qdr, PccDynamics::kCoriolis | PccDynamics::kForcesOnly, data);
    const Eigen::VectorXd& R = dyn.damping_diagonal();
    const Eigen::VectorXd& gain = dyn.creep_gain();
    for (Eigen::Index j = 0; j < n; ++j)
      ff[j] = ((data.Kq[j] + data.G[j]) + (data.Cqd[j] + R[j] * qdr[j])) - gain[j] * lam_d[j];
  } else {
    dyn.evaluate(qr, qdr, PccDynamics::kForcesOnly, data);  // K(q_d) q_d, G(q_d) only
    for (Eigen::Index j = 0; j < n; ++j) ff[j] = data.Kq[j] + data.G[j];
  }
}

const Eigen::VectorXd& ReferenceCreep::at(double t, const Eigen::VectorXd& qdr) {
  const int n = dyn_.dof();
  if (!started_) {
    lam_.setZero(n);
    qdr_last_ = qdr;
    t_last_ = t;
    started_ = true;
    return lam_;
  }
  const double hh = 0.5 * (t - t_last_);
  const Eigen::VectorXd& g1 = dyn_.creep_decay();
  const Eigen::VectorXd& g2 = dyn_.creep_coupling();
  for (int j = 0; j < n; ++j)
    lam_[j] =
        ((1.0 - hh * g1[j]) * lam_[j] - hh * g2[j] * (qdr_last_[j] + qdr[j])) / (1.0 + hh * g1[j]);
  qdr_last_ = qdr;
  t_last_ = t;
  return lam_;
}

// Plain loops instead of Eigen expressions and a dynamic-size product: no temporaries and no
// thread-local scratch vector; the sums run in the order Eigen's column-major matrix-vector
// product uses (each row: 0 + M(r,0) a_0 + M(r,1) a_1 + ...), so tau is the same to the bit.
void control_law(const ControllerConfig& c, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                 const Eigen::VectorXd& qr, const Eigen::VectorXd& qdr, const Eigen::VectorXd& qddr,
                 const Eigen::MatrixXd& M_q, const Eigen::VectorXd& ff_r, Eigen::VectorXd& tau) {
  const Eigen::Index n = q.size();
  SOFTIK_CHECK(qd.size() == n && qr.size() == n && qdr.size() == n && qddr.size() == n &&
                   ff_r.size() == n && M_q.rows() == n && M_q.cols() == n,
               "controller inputs of size " << n);
  const bool rates = c.reference_rates;
  tau.resize(n);
  if (c.mode == ControllerMode::Model) {
    // tau = M_q a, a = kp (qr - q) - kv qd [+ kv qdr + qddr], one column of M_q at a time
    tau.setZero();
    for (Eigen::Index j = 0; j < n; ++j) {
      double a = c.kp * (qr[j] - q[j]) - c.kv * qd[j];
      if (rates) a += c.kv * qdr[j] + qddr[j];
      const double* col = M_q.data() + n * j;
      for (Eigen::Index r = 0; r < n; ++r) tau[r] += col[r] * a;
    }
  } else {
    for (Eigen::Index r = 0; r < n; ++r) {
      tau[r] = c.kp * (qr[r] - q[r]) - c.kv * qd[r];
      if (rates) tau[r] += c.kv * qdr[r];
    }
    if (c.feedforward == Feedforward::Full) {
      for (Eigen::Index r = 0; r < n; ++r) {
        double s = 0.0;  // (M_q qddr)_r, summed like Eigen's product, then added
        for (Eigen::Index j = 0; j < n; ++j) s += M_q(r, j) * qddr[j];
        tau[r] += s;
      }
    }
  }
  for (Eigen::Index r = 0; r < n; ++r) tau[r] += ff_r[r];
}

}  // namespace softik::core
