// Conversions between (dL, theta, phi) and the dynamics state (placeholder).
#include "core/kinematics.hpp"
namespace softik::core {
Eigen::VectorXd to_dynamics_state(const RobotModel&, const Configuration& q) { return q; }
Configuration from_dynamics_state(const RobotModel&, const Eigen::VectorXd& s) { return s; }
}  // namespace softik::core
