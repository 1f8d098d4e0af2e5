#pragma once
// A scene: one trajectory run, as loaded from TOML (scenes/README.md is the schema).
#include <filesystem>
#include <string>

#include "core/ik_solver.hpp"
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
  core::IkOptions ik;
  bool has_dynamics = false;  // a [dynamics] table was present: simulate after IK
  core::SimulationConfig simulation;
  render::RenderSettings render;
  report::Checks checks;
  core::WorkspaceOptions workspace;  // [workspace]: softik workspace
};

}  // namespace softik::app
