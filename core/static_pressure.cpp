// Static pressures through the dynamics' public interface (evaluate: K q and G only).
#include "core/static_pressure.hpp"

#include "core/kinematics.hpp"

namespace softik::core {

StaticPressureModel::StaticPressureModel(const RobotModel& model, const StaticPressureSpec& spec)
    : model_(model),
      dynamics_(model, spec.dynamics),
      pinv_(
          pressure_pseudo_inverse(input_map(spec.actuator, model.segment_count(), model.planar()))),
      terms_(dynamics_) {
  rate_ = Eigen::VectorXd::Zero(dynamics_.dof());
}

const Eigen::VectorXd& StaticPressureModel::evaluate(const Configuration& q) {
  state_ = to_dynamics_state(model_, q);
  dynamics_.evaluate(state_, rate_, PccDynamics::kForcesOnly, terms_);
  force_ = terms_.Kq + terms_.G;
  u_.noalias() = pinv_ * force_;
  return u_;
}

}  // namespace softik::core
