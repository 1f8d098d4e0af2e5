#pragma once
// Static pressures of a posture: the bellow pressures that hold it at rest in the dynamic model,
// u = H^+ (K(s) s + G(s)) (Pa), with s = to_dynamics_state(model, q) (core/kinematics.hpp), K s
// the elastic and G the gravity generalized forces of core/dynamics.hpp (PccDynamics) and H the
// input map of core/actuator.hpp. The IK's min_pressure secondary task minimises |u|.
#include <Eigen/Core>

#include "core/actuator.hpp"
#include "core/dynamics.hpp"
#include "core/model.hpp"

namespace softik::core {

// The dynamic model and the actuator the static pressures come from (the scene's [dynamics] and
// [actuator] tables; the actuator must be bellows).
struct StaticPressureSpec {
  DynamicsConfig dynamics;
  ActuatorConfig actuator;
};

// Model (PccDynamics, H^+) built once; evaluate() reuses its buffers.
class StaticPressureModel {
 public:
  StaticPressureModel(const RobotModel& model, const StaticPressureSpec& spec);

  int pressures() const { return static_cast<int>(pinv_.rows()); }
  // u (Pa, size bellows x segments) at the kinematic configuration q.
  const Eigen::VectorXd& evaluate(const Configuration& q);

 private:
  const RobotModel& model_;
  PccDynamics dynamics_;
  Eigen::MatrixXd pinv_;
  DynamicsData terms_;
  Eigen::VectorXd state_, rate_, force_, u_;
};

}  // namespace softik::core
