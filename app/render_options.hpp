#pragma once
// The render options `softik render` and `softik run` share: --size, --fps, --png, --camera,
// --second-camera, overriding the scene's [render] table before the pipeline runs.
#include <CLI/CLI.hpp>
#include <optional>
#include <string>

#include "app/scene.hpp"
#include "core/status.hpp"
#include "render/render_settings.hpp"

namespace softik::app {

struct RenderOverrides {
  std::string size;           // "1280x720"; "" = the scene's
  std::optional<int> fps;     // nullopt = the scene's
  bool png = false;           // also every frame as frames/frame_NNNNN.png
  std::string camera;         // "" = the scene's
  std::string second_camera;  // "" = the scene's, "none" = off
  std::optional<double>
      dpi;  // plots/*.png at DPI dots per inch (96 = plot_scale 1); nullopt = the scene's
};

// Adds the options above to `cmd`.
void add_render_overrides(CLI::App& cmd, RenderOverrides& o);

// Applies the overrides to `s` and validates the result (InvalidInput naming the option).
Status apply_render_overrides(const RenderOverrides& o, render::RenderConfig& s);

// The SCENE argument's scene with the overrides applied (`softik render`, `softik run`).
Result<Scene> load_scene_with_overrides(const std::string& argument, const RenderOverrides& o);

}  // namespace softik::app
