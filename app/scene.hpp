#pragma once
// A scene: one trajectory run, as loaded from TOML (scenes/README.md is the schema).
#include <filesystem>
#include <string>
#include <vector>

#include "core/ik_solver.hpp"
#include "core/measured.hpp"
#include "core/model.hpp"
#include "core/simulation.hpp"
#include "core/trajectory.hpp"
#include "core/workspace.hpp"
#include "render/render_settings.hpp"
#include "report/checks.hpp"

namespace softik::app {

// One [[obstacles]] table as written: the core shape, and a box's rotation as the file gives it
// (degrees about x, then y, then z, extrinsic: shape.rotation = Rz Ry Rx).
struct SceneObstacle {
  core::Obstacle shape;
  Eigen::Vector3d rotation_deg = Eigen::Vector3d::Zero();  // box only
};

struct Scene {
  std::string source;  // the file it came from, or "<default>" for the embedded scene
  std::string name;    // [a-z0-9-]+, names output folders
  std::string title;
  std::string description;
  core::RobotModel robot;
  core::TrajectoryConfig trajectory;
  // false only in [controller] mode = "pressures" without a [trajectory] table: no IK runs.
  bool has_trajectory = true;
  // [[obstacles]] as written; ik.obstacles holds their shapes (set by the [ik] table's reader).
  std::vector<SceneObstacle> obstacles;
  core::IkConfig ik;
  bool has_dynamics = false;  // a [dynamics] table was present: simulate after IK
  core::SimulationConfig simulation;
  std::string pressures_file;  // [controller] file (mode = "pressures"), as written
  // [compare]: the simulation against a measured record (core/measured.hpp).
  struct MeasuredCompare {
    bool present = false;
    std::string file;  // as written
    int segment = 1;   // 1-based, as written (spec.segment is 0-based)
    std::string time_column = "t_s";
    std::string kx_column = "kx_per_m", ky_column = "ky_per_m";  // curvature
    std::string angle_column = "bending_deg";                    // bending angle
    std::vector<double> sensor_offsets;  // 2 (curvature) or 1 (bending angle); spec.offsets
    core::MeasuredSpec spec;
    core::MeasuredRecord record;
  } compare;
  render::RenderConfig render;
  report::ChecksConfig checks;
  core::WorkspaceOptions workspace;  // [workspace]: softik workspace
};

}  // namespace softik::app
