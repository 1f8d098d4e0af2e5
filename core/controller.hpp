#pragma once
// Tracking controllers for the PCC model (MATH.md section 9) and the time reference they follow.
#include <Eigen/Core>
#include <vector>

#include "core/dynamics.hpp"

namespace softik::core {

enum class ControllerMode {
  Model,  // tau = M(q)[qdd_d + kv (qd_d - qd) + kp (q_d - q)] + K(q_d) q_d + G(q_d)  (paper, stable
          // signs)
  Pd,     // tau = kv (qd_d - qd) + kp (q_d - q) + K(q_d) q_d + G(q_d)  (the 3D experiment: no M)
  Replay,     // open loop: replays the inputs a closed-loop Model run on the nominal robot computed
  Pressures,  // open loop: a recorded pressure schedule (SimulationConfig::pressures), no IK needed
};

// What the law feeds forward from the reference besides its PD terms.
enum class Feedforward {
  Static,  // K(q_d) q_d + G(q_d): the paper's law (its experiments assume slow paths)
  // The reference motion's whole inverse dynamics: K(q_d) q_d + G(q_d) + C(q_d, qd_d) qd_d
  // + R qd_d - Klm lam_d, lam_d the creep states the reference motion drives (lam_d' =
  // -G1 lam_d - G2 qd_d from lam_d = 0 at the start), and M(q) qdd_d (already part of the Model
  // law; added in Pd mode). Removes the lag the static form shows on fast paths (damping, creep
  // and Coriolis forces of the motion are not fed forward there, so the PD terms must build up
  // an error to supply them). Needs reference_rates.
  Full,
};

// Defaults serve users: the full feedforward with the reference's rates (a 1 Hz, 20 mm circle of
// the one-segment robot is tracked within 1 % of its length, ClosedLoop.DefaultsTrackA1HzCircle);
// the paper's law (static feedforward, no rates, its gains) is the paper scenes' explicit choice.
struct ControllerConfig {
  ControllerMode mode = ControllerMode::Model;
  double kp = 400.0;  // 1/s^2 (Model) or generalized stiffness (Pd); paper 4-segment: 1000
  double kv = 40.0;   // 1/s (Model) or generalized damping (Pd); paper 4-segment: 5
  // Feed the reference's rates (central differences of the IK track) forward; the paper sets
  // qd_d = qdd_d = 0 ("slow paths").
  bool reference_rates = true;
  Feedforward feedforward = Feedforward::Full;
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

// The feedforward taken from the reference alone (see Feedforward): K(q_d) q_d + G(q_d), plus
// C(q_d, qd_d) qd_d + R qd_d - Klm lam_d when c.feedforward is Full (lam_d: the reference's creep
// states, ReferenceCreep). `data` is reused between calls.
void reference_feedforward(const ControllerConfig& c, const PccDynamics& dyn,
                           const Eigen::VectorXd& qr, const Eigen::VectorXd& qdr,
                           const Eigen::VectorXd& lam_d, DynamicsData& data, Eigen::VectorXd& ff);

// The creep states the reference motion drives, lam_d' = -G1 lam_d - G2 qd_d, from 0 at the
// first call; advanced with the integrator's trapezoidal rule between the reference's rates at
// consecutive calls (the control steps). Zero when the model's creep is off.
class ReferenceCreep {
 public:
  explicit ReferenceCreep(const PccDynamics& dyn) : dyn_(dyn) {}
  // lam_d at time t for the reference rate qd_d there (t increasing between calls).
  const Eigen::VectorXd& at(double t, const Eigen::VectorXd& qdr);

 private:
  const PccDynamics& dyn_;
  Eigen::VectorXd lam_, qdr_last_;
  double t_last_ = 0.0;
  bool started_ = false;
};

// The control law at state (q, qd) with reference (qr, qdr, qddr); M_q is M(q) and ff_r the
// reference's feedforward (reference_feedforward). Writes tau (size dof); no allocation when tau
// already has that size.
void control_law(const ControllerConfig& c, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                 const Eigen::VectorXd& qr, const Eigen::VectorXd& qdr, const Eigen::VectorXd& qddr,
                 const Eigen::MatrixXd& M_q, const Eigen::VectorXd& ff_r, Eigen::VectorXd& tau);

}  // namespace softik::core
