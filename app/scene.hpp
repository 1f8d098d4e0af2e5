#pragma once
// A scene: one trajectory run, as loaded from TOML (scenes/README.md is the schema).
#include <filesystem>
#include <string>

#include "core/ik_solver.hpp"
#include "core/measured.hpp"
#include "core/model.hpp"
#include "core/simulation.hpp"
#include "core/trajectory.hpp"
#include "core/workspace.hpp"
#include "render/render_settings.hpp"
#include "report/checks.hpp"

namespace softik::app {

struct Scene {
  std::string source;       // the file it came from, or "<default>" for the embedded scene
  std::string name;         // [a-z0-9-]+, names output folders
  std::string title;
  std::string description;
  core::RobotModel robot;
  core::TrajectorySpec trajectory;
  // false only in [controller] mode = "pressures" without a [trajectory] table: no IK runs.
  bool has_trajectory = true;
  core::IkOptions ik;
  bool has_dynamics = false;  // a [dynamics] table was present: simulate after IK
  core::SimulationConfig simulation;
  std::string pressures_file;  // [controller] file (mode = "pressures"), as written
  // [compare]: the simulation against a measured record (core/measured.hpp).
  struct MeasuredCompare {
    bool present = false;
    std::string file, time_column;
    std::vector<std::string> columns;  // 2 (curvature) or 1 (bending angle)
    core::MeasuredSpec spec;
    core::MeasuredRecord record;
  } compare;
  render::RenderSettings render;
  report::Checks checks;
  core::WorkspaceOptions workspace;  // [workspace]: softik workspace
};

}  // namespace softik::app
