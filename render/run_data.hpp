#pragma once
// What the pictures of a run are made from: the trajectory, the IK track and the optional
// simulation, as time series in mm, rad and Pa (copied out of core's records once, the dynamics
// state already turned into kinematic configurations). The frames (render/animation.hpp) and every
// plot (render/run_plots.hpp, for the panel, plots/ and the report) read this and nothing else.
#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "core/ik_solver.hpp"
#include "core/model.hpp"
#include "core/sim_summary.hpp"
#include "core/simulation.hpp"
#include "core/trajectory.hpp"
#include "core/workspace.hpp"

namespace softik::render {

// The trajectory seen against the robot's sampled workspace (app/pipeline.cpp's workspace stage,
// core/workspace.hpp); every part may be empty (not computed, or not asked for).
struct WorkspaceOverlay {
  // The workspace's boundary as polylines (mm, base frame), drawn translucent behind the robot in
  // every view ([render] workspace = true): 3D: the x-z and y-z meridians and horizontal circles of
  // the revolved (r, z) profile; planar: the X-Y region's contours (z = 0).
  std::vector<std::vector<Eigen::Vector3d>> outline;
  // Per path sample (path_mm): the target lies farther than `tolerance_mm` from every sampled tip.
  std::vector<bool> target_outside;
  double tolerance_mm = 0.0;
  // Per IK point: manipulability sqrt(det(J J^T)) of the raw position Jacobian (as workspace.csv)
  // and the inverse condition of the strain-scaled one (core::DexterityScale::Strain), in [0, 1].
  std::vector<double> manipulability;
  std::vector<double> inverse_condition;
  double min_condition = 0.0;  // [checks] min_condition: points below it are marked (0: none)
  bool in_panel = false;       // the manipulability in the frames' plot panel
  bool has_dexterity() const { return !manipulability.empty(); }
};

struct AnimationInput {
  std::string scene_name;
  std::string title;
  core::RobotModel robot;
  // Desired tip path (mm) and its times (s).
  std::vector<double> path_t_s;
  std::vector<Eigen::Vector3d> path_mm;
  // IK track: time, posture, tip (mm), tip error (mm), secondary task error (rad) per point.
  std::vector<double> ik_t_s;
  std::vector<core::Configuration> ik_q;
  std::vector<Eigen::Vector3d> ik_tip_mm;
  std::vector<double> ik_error_mm;
  std::vector<double> ik_secondary_error_rad;
  // The IK's secondary task: none, tip_angle (planar, rad from +X) or tip_direction (3D, unit
  // vector in the base frame).
  core::SecondaryTask secondary = core::SecondaryTask::None;
  double secondary_angle_rad = 0.0;
  Eigen::Vector3d secondary_direction = Eigen::Vector3d::UnitZ();
  // Optional simulation (empty when none): posture (converted from the dynamics state; empty when
  // the log has none), simulated tip, the tracking error |tip - target| (mm: core::SimSummary's
  // error_mm, computed once by the pipeline), bellow pressures (Pa, may be empty vectors), all per
  // sim_t_s.
  std::vector<double> sim_t_s;
  std::vector<core::Configuration> sim_q;
  std::vector<Eigen::Vector3d> sim_tip_mm;
  std::vector<double> sim_error_mm;
  std::vector<Eigen::VectorXd> sim_pressure_pa;
  // [[obstacles]] (the IK's), the required gap (mm) and the IK's smallest gap per point (mm,
  // NaN without obstacles); the robot's body radius is robot.radius_mm.
  std::vector<core::Obstacle> obstacles;
  double clearance_mm = 0.0;
  std::vector<double> ik_clearance_mm;
  bool has_obstacles() const { return !obstacles.empty(); }
  // Static bellow pressures (Pa) per IK point (min_pressure: IkPoint::static_pressure_pa; else
  // empty).
  std::vector<Eigen::VectorXd> ik_static_pressure_pa;
  bool has_sim() const { return !sim_t_s.empty(); }
  bool has_secondary() const { return secondary != core::SecondaryTask::None; }
  // Geometry of a posture (mm); empty: core::link_nodes and core::backbone_points (24 samples
  // per segment). Tests and other robot models may supply their own.
  std::function<std::vector<Eigen::Vector3d>(const core::Configuration&)> link_nodes;
  std::function<std::vector<Eigen::Vector3d>(const core::Configuration&)> backbone;
  // Tip tangent of a posture (unit, base frame); empty: from core::tip_rotation.
  std::function<Eigen::Vector3d(const core::Configuration&)> tip_tangent;
  // The workspace's outline, targets outside it, dexterity along the IK track (empty: none).
  WorkspaceOverlay workspace;
};

// The run's records as an AnimationInput (sim and its summary may be null). The simulation's
// dynamics state goes through core::from_dynamics_state, so nothing here depends on its layout;
// the tracking error is the summary's (NaN per step without one).
AnimationInput animation_input(const std::string& scene_name, const std::string& title,
                               const core::RobotModel& robot, const core::IkConfig& ik_options,
                               const core::Trajectory& trajectory, const core::IkTrack& ik,
                               const core::SimLog* sim, const core::SimSummary* sim_summary);

// The outline WorkspaceOverlay::outline describes, from a sampled workspace's region.
std::vector<std::vector<Eigen::Vector3d>> workspace_outline(const core::Workspace& ws);

// The tip tangent of q (unit, base frame): in.tip_tangent, else core::tip_rotation's (3D: its z
// column; planar: its x column).
Eigen::Vector3d tip_tangent(const AnimationInput& in, const core::Configuration& q);

}  // namespace softik::render
