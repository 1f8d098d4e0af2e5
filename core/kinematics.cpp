// Forward kinematics (placeholder).
#include "core/kinematics.hpp"
namespace softik::core {
double drift_factor(double, int) { return 1.0; }
double arc_length_mm(const RobotModel&, const Configuration&, int) { return 0; }
double chord_length_mm(const RobotModel&, const Configuration&, int) { return 0; }
Eigen::Vector3d tip_position(const RobotModel&, const Configuration&) { return Eigen::Vector3d::Zero(); }
Eigen::Matrix3d tip_rotation(const RobotModel&, const Configuration&) { return Eigen::Matrix3d::Identity(); }
std::vector<Eigen::Vector3d> link_nodes(const RobotModel&, const Configuration&) { return {}; }
std::vector<Eigen::Vector3d> backbone_points(const RobotModel&, const Configuration&, int) { return {}; }
}  // namespace softik::core
