#pragma once
// One loader and one writer per scene table, each in the file of the stage that owns the table.
// Loaders read with TomlSection (which records known keys and throws SceneError);
// writers add the resolved values (every default filled in) to a toml::table.
#include <toml++/toml.h>

#include "app/scene.hpp"
#include "app/toml_reader.hpp"

namespace softik::app {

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
