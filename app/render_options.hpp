#pragma once
// The render options `softik render` and `softik run` share: --size, --fps, --png, --camera,
// --second-camera (overriding the scene's [render] table), plus the golden-frame options.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <optional>
#include <string>

#include "app/golden_options.hpp"
#include "app/pipeline.hpp"
#include "core/status.hpp"
#include "render/render_settings.hpp"

namespace softik::app {

struct RenderOverrides {
  std::string size;                // "1280x720"; "" = the scene's
  std::optional<int> fps;          // nullopt = the scene's
  bool png = false;                // also every frame as frames/frame_NNNNN.png
  std::string camera;              // "" = the scene's
  std::string second_camera;       // "" = the scene's, "none" = off
  std::optional<double> dpi;       // plots/*.png at DPI dots per inch (96 = plot_scale 1); nullopt = the scene's
};

// Adds the options above to `cmd`.
void add_render_overrides(CLI::App& cmd, RenderOverrides& o);

// Applies the overrides to `s` and validates the result (InvalidInput naming the option).
Status apply_render_overrides(const RenderOverrides& o, render::RenderSettings& s);

// The frames a golden comparison uses: every frame (frames/) when they were written, else the
// key frames (keyframes/).
std::filesystem::path golden_frames_dir(const render::RenderSettings& s, const std::filesystem::path& work);

// Runs the comparison (or the update) after the render stage wrote into `work` (a staging folder
// that becomes `target`), prints its console lines to stderr and records the outcome in
// run.golden. Returns the exit code it implies (0, or 1 when a frame is over the limits).
Result<int> run_golden(const GoldenOptions& g, const render::RenderSettings& s, RunArtifacts& run,
                       const std::filesystem::path& work, const std::filesystem::path& target);

}  // namespace softik::app
