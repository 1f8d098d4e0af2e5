// Core records -> AnimationInput.
#include "render/run_data.hpp"

#include <cmath>

#include "core/kinematics.hpp"

namespace softik::render {

AnimationInput animation_input(const std::string& scene_name, const std::string& title,
                               const core::RobotModel& robot, const core::IkConfig& ik_options,
                               const core::Trajectory& trajectory, const core::IkTrack& ik,
                               const core::SimLog* sim, const core::SimSummary* sim_summary) {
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
      in.sim_error_mm.push_back(
          sim_summary && i < sim_summary->error_mm.size() ? sim_summary->error_mm[i] : NAN);
      in.sim_pressure_pa.push_back(i < sim->u_pa.size() ? Eigen::VectorXd(sim->u_pa[i])
                                                        : Eigen::VectorXd());
    }
  }
  return in;
}

namespace {

// Ramer-Douglas-Peucker: keeps[i] for the points of c[a..b] that stay farther than tol from the
// chords (a and b kept).
void simplify(const std::vector<Eigen::Vector2d>& c, std::size_t a, std::size_t b, double tol,
              std::vector<char>& keep) {
  if (b <= a + 1) return;
  const Eigen::Vector2d d = c[b] - c[a];
  const double len = d.norm();
  std::size_t far = a;
  double worst = -1;
  for (std::size_t i = a + 1; i < b; ++i) {
    const Eigen::Vector2d v = c[i] - c[a];
    const double dist = len > 0 ? std::abs(d.x() * v.y() - d.y() * v.x()) / len : v.norm();
    if (dist > worst) worst = dist, far = i;
  }
  if (worst <= tol) return;
  keep[far] = 1;
  simplify(c, a, far, tol, keep);
  simplify(c, far, b, tol, keep);
}

}  // namespace

std::vector<std::vector<Eigen::Vector3d>> workspace_outline(const core::Workspace& ws) {
  std::vector<std::vector<Eigen::Vector3d>> out;
  // Marching squares gives a vertex per cell edge crossed: simplified to a quarter cell, the
  // frames stroke a few times fewer points.
  const double tol = 0.25 * ws.options.voxel_mm;
  auto add = [&](const std::vector<std::vector<Eigen::Vector2d>>& contours, auto&& to3) {
    for (const auto& c : contours) {
      if (c.size() < 2) continue;
      std::vector<char> keep(c.size(), 0);
      keep.front() = keep.back() = 1;  // closed already: first == last
      simplify(c, 0, c.size() - 1, tol, keep);
      std::vector<Eigen::Vector3d>& line = out.emplace_back();
      for (std::size_t i = 0; i < c.size(); ++i)
        if (keep[i]) line.push_back(to3(c[i]));
    }
  };
  if (ws.planar()) {
    add(core::boundary_contours(ws.region),
        [](const Eigen::Vector2d& p) { return Eigen::Vector3d(p.x(), p.y(), 0); });
    return out;
  }
  // Two meridians (the mirrored profile in the x-z and the y-z plane) and the horizontal slices.
  const auto meridian = core::boundary_contours(core::mirrored_profile(ws.region));
  add(meridian, [](const Eigen::Vector2d& p) { return Eigen::Vector3d(p.x(), 0, p.y()); });
  add(meridian, [](const Eigen::Vector2d& p) { return Eigen::Vector3d(0, p.x(), p.y()); });
  for (double z : ws.slice_heights_mm)
    add(core::boundary_contours(core::horizontal_slice(ws.region, z)),
        [z](const Eigen::Vector2d& p) { return Eigen::Vector3d(p.x(), p.y(), z); });
  return out;
}

Eigen::Vector3d tip_tangent(const AnimationInput& in, const core::Configuration& q) {
  if (in.tip_tangent) return in.tip_tangent(q);
  const Eigen::Matrix3d r = core::tip_rotation(in.robot, q);
  return in.robot.planar() ? r.col(0) : r.col(2);
}

}  // namespace softik::render
