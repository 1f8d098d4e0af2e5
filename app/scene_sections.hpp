#pragma once
// One loader and one writer per scene table, each in the file of the stage that owns the table.
// Loaders read with TomlSection (which records known keys and throws SceneError);
// writers add the resolved values (every default filled in) to a toml::table.
#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <toml++/toml.h>

#include "app/scene.hpp"
#include "app/toml_reader.hpp"

namespace softik::app {

// A direction normalised on load, left as written when it is a unit vector to rounding (4 ulp),
// so that the resolved scene loads back to the same numbers (found by tests/fuzz: renormalising
// (0, 0.70710678118654746, 0.70710678118654746) moved both components by 1 ulp every round).
inline Eigen::Vector3d unit_direction(const Eigen::Vector3d& v) {
  const double n = v.norm();
  return std::abs(n - 1.0) <= 4 * std::numeric_limits<double>::epsilon() ? v : Eigen::Vector3d(v / n);
}

// [trajectory]                        app/scene_trajectory.cpp
void load_trajectory_section(TomlSection& root, Scene& scene);
void write_trajectory_section(const Scene& scene, toml::table& root);

// [dynamics], [controller], [actuator]  app/scene_dynamics.cpp
void load_dynamics_sections(TomlSection& root, Scene& scene);
void write_dynamics_sections(const Scene& scene, toml::table& root);

// [render]                            app/scene_render.cpp
void load_render_section(TomlSection& root, Scene& scene);
void write_render_section(const Scene& scene, toml::table& root);

// [checks]                            app/scene_checks.cpp
void load_checks_section(TomlSection& root, Scene& scene);
void write_checks_section(const Scene& scene, toml::table& root);

// [workspace]                         app/scene_workspace.cpp
void load_workspace_section(TomlSection& root, Scene& scene);
void write_workspace_section(const Scene& scene, toml::table& root);

}  // namespace softik::app
