#pragma once
// Tracking controllers for the PCC model (MATH.md section 9) and the time reference they follow.
#include <Eigen/Core>
#include <vector>

#include "core/dynamics.hpp"

namespace softik::core {

enum class ControllerMode {
  Model,   // tau = M(q)[qdd_d + kv (qd_d - qd) + kp (q_d - q)] + K(q_d) + G(q_d)  (paper, stable signs)
  Pd,      // tau = kv (qd_d - qd) + kp (q_d - q) + K(q_d) + G(q_d)  (the 3D experiment: no M)
  Replay,  // open loop: replays the inputs a closed-loop Model run on the nominal robot computed
};

// What the law feeds forward from the reference besides its PD terms.
enum class Feedforward {
  Static,  // K(q_d) + G(q_d): the paper's law (its experiments assume slow paths)
  // The reference motion's whole inverse dynamics: K(q_d) + G(q_d) + C(q_d, qd_d) qd_d + R qd_d,
  // and M(q) qdd_d (already part of the Model law; added in Pd mode). Removes the lag the
  // static form shows on fast paths (damping and Coriolis forces of the motion are not fed
  // forward there, so the PD terms must build up an error to supply them). Needs
  // reference_rates.
  Full,
};

struct ControllerParams {
  ControllerMode mode = ControllerMode::Model;
  double kp = 1000.0;  // 1/s^2 (Model) or generalized stiffness (Pd); paper 4-segment: 1000
  double kv = 5.0;     // 1/s (Model) or generalized damping (Pd); paper 4-segment: 5
  // Feed the reference's rates (central differences of the IK track) forward; the paper sets
  // qd_d = qdd_d = 0 ("slow paths").
  bool reference_rates = false;
  Feedforward feedforward = Feedforward::Static;
  // Settling: the first time after which the tip error stays below this share of the robot's
  // maximum length (%).
  double settle_percent = 2.5;
};

// A reference q_d(t) interpolated linearly between the IK track's samples (dynamics state, SI).
class Reference {
 public:
  Reference(std::vector<double> t_s, std::vector<Eigen::VectorXd> q);
  // q_d, qd_d and qdd_d at time t (clamped to the track's span). Rates are central differences of
  // the samples (piecewise linear in t), zero outside the span.
  void at(double t, Eigen::VectorXd& q, Eigen::VectorXd& qd, Eigen::VectorXd& qdd) const;
  double start() const { return t_.front(); }
  double end() const { return t_.back(); }

 private:
  std::vector<double> t_;
  Eigen::MatrixXd q_, qd_;  // one column per sample
  mutable std::size_t hint_ = 0;
};

// The feedforward taken from the reference alone (see Feedforward): K(q_d) + G(q_d), plus
// C(q_d, qd_d) qd_d + R qd_d when c.feedforward is Full. `scratch` is reused between calls.
void reference_feedforward(const ControllerParams& c, const PccDynamics& dyn,
                           const Eigen::VectorXd& qr, const Eigen::VectorXd& qdr,
                           DynamicsTerms& scratch, Eigen::VectorXd& ff);

// The control law at state (q, qd) with reference (qr, qdr, qddr); M_q is M(q) and ff_r the
// reference's feedforward (reference_feedforward). Writes tau (size dof); no allocation when tau
// already has that size.
void control_law(const ControllerParams& c, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                 const Eigen::VectorXd& qr, const Eigen::VectorXd& qdr, const Eigen::VectorXd& qddr,
                 const Eigen::MatrixXd& M_q, const Eigen::VectorXd& ff_r, Eigen::VectorXd& tau);

}  // namespace softik::core
