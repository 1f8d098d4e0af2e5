// Core records -> AnimationInput.
#include "render/run_data.hpp"

#include "core/kinematics.hpp"

namespace softik::render {

AnimationInput animation_input(const std::string& scene_name, const std::string& title, const core::RobotModel& robot,
                               const core::IkOptions& ik_options, const core::Trajectory& trajectory,
                               const core::IkTrack& ik, const core::SimLog* sim) {
  AnimationInput in;
  in.scene_name = scene_name;
  in.title = title;
  in.robot = robot;
  in.path_t_s = trajectory.t_s;
  in.path_mm = trajectory.p_mm;
  for (const core::IkPoint& p : ik.points) {
    in.ik_t_s.push_back(p.t_s);
    in.ik_q.push_back(p.q);
    in.ik_tip_mm.push_back(p.tip_mm);
    in.ik_error_mm.push_back(p.error_mm);
    in.ik_secondary_error_rad.push_back(p.secondary_error);
    in.ik_clearance_mm.push_back(p.clearance_mm);
    if (p.static_pressure_pa.size() > 0) in.ik_static_pressure_pa.push_back(p.static_pressure_pa);
  }
  if (in.ik_static_pressure_pa.size() != in.ik_t_s.size()) in.ik_static_pressure_pa.clear();
  in.obstacles = ik_options.obstacles;
  in.clearance_mm = ik_options.clearance_mm;
  in.secondary = ik_options.secondary;
  in.secondary_angle_rad = ik_options.secondary_angle_rad;
  in.secondary_direction = ik_options.secondary_direction;
  if (sim && sim->size() > 0) {
    const std::size_t n = sim->t_s.size();
    const bool postures = sim->q.size() == n;
    for (std::size_t i = 0; i < n; ++i) {
      in.sim_t_s.push_back(sim->t_s[i]);
      if (postures) in.sim_q.push_back(core::from_dynamics_state(robot, sim->q[i]));
      in.sim_tip_mm.push_back(i < sim->tip_mm.size() ? sim->tip_mm[i] : Eigen::Vector3d::Zero());
      in.sim_target_mm.push_back(i < sim->target_mm.size() ? sim->target_mm[i] : Eigen::Vector3d::Zero());
      in.sim_pressure_pa.push_back(i < sim->u_pa.size() ? Eigen::VectorXd(sim->u_pa[i]) : Eigen::VectorXd());
    }
  }
  return in;
}

Eigen::Vector3d tip_tangent(const AnimationInput& in, const core::Configuration& q) {
  if (in.tip_tangent) return in.tip_tangent(q);
  const Eigen::Matrix3d r = core::tip_rotation(in.robot, q);
  return in.robot.planar() ? r.col(0) : r.col(2);
}

}  // namespace softik::render
