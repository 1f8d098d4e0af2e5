#include "app/render_options.hpp"

#include <regex>

#include "app/scene_loader.hpp"
#include "report/metrics.hpp"

namespace softik::app {

void add_render_overrides(CLI::App& cmd, RenderOverrides& o) {
  cmd.add_option("--size", o.size,
                 "Frame size WIDTHxHEIGHT, even (default: the scene's [render], 1280x720)");
  cmd.add_option("--fps", o.fps, "Frames per second, 1..240 (default: the scene's, 30)");
  cmd.add_flag("--png", o.png, "Also write every frame as DIR/frames/frame_00000.png");
  cmd.add_option("--camera", o.camera, "Camera preset: auto|iso|top|front|side|plane");
  cmd.add_option("--second-camera", o.second_camera,
                 "A second view side by side: none|iso|top|front|side|plane");
  cmd.add_option(
      "--dpi", o.dpi,
      "plots/*.png resolution, 96..384 dots per inch for the plots' size in points at 96 dpi "
      "(sets [render] plot_scale = DPI / 96; default: the scene's, 96)");
}

Status apply_render_overrides(const RenderOverrides& o, render::RenderConfig& s) {
  if (!o.size.empty()) {
    static const std::regex re(R"(^\s*(\d{1,6})\s*[xX]\s*(\d{1,6})\s*$)");
    std::smatch m;
    if (!std::regex_match(o.size, m, re))
      return invalid_input("--size \"" + o.size + "\": expected WIDTHxHEIGHT, e.g. 1280x720");
    s.width = std::stoi(m[1]);
    s.height = std::stoi(m[2]);
  }
  if (o.fps) {
    if (*o.fps < 1 || *o.fps > 240)
      return invalid_input("--fps " + std::to_string(*o.fps) +
                           ": expected 1..240 frames per second");
    s.fps = *o.fps;
  }
  if (o.dpi) {
    if (!(*o.dpi >= 96 && *o.dpi <= 384))
      return invalid_input("--dpi " + report::format_number(*o.dpi) +
                           ": expected 96..384 dots per inch");
    s.plot_scale = *o.dpi / 96.0;
  }
  if (o.png) s.png_frames = true;
  if (!o.camera.empty()) s.camera = o.camera;
  if (!o.second_camera.empty()) s.second_camera = o.second_camera == "none" ? "" : o.second_camera;
  return render::validate(s);
}

Result<Scene> load_scene_with_overrides(const std::string& argument, const RenderOverrides& o) {
  Result<Scene> scene = load_scene_argument(argument);
  if (!scene.ok()) return scene;
  if (Status s = apply_render_overrides(o, scene.value().render); !s.ok()) return s.error();
  return scene;
}

}  // namespace softik::app
