#pragma once
// Loading scenes from TOML (strict: unknown keys, wrong types, out-of-range values are errors
// that name file:line:col and the key) and writing the resolved scene back as TOML.
#include <filesystem>
#include <string>

#include "app/scene.hpp"
#include "core/status.hpp"

namespace softik::app {

// Loads and validates a scene file. Errors are InvalidInput with `file:line:col: key: what
// (expected)`.
Result<Scene> load_scene_file(const std::filesystem::path& file);

// Loads a scene from TOML text; `file` is the name used in messages and for resolving relative
// paths (waypoint files) against its folder.
Result<Scene> load_scene_text(std::string_view text, const std::string& file);

// The built-in default scene (scenes/default.toml, embedded in the binary).
Result<Scene> load_default_scene();

// "SCENE" argument convention of every subcommand: a path, or "default" / empty for the
// built-in scene.
Result<Scene> load_scene_argument(const std::string& argument);

// The resolved scene (every default filled in) as TOML text.
std::string resolved_scene_toml(const Scene& scene);

}  // namespace softik::app
