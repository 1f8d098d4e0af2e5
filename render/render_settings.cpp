// Validation of render settings (shared by the scene loader and the CLI).
#include "render/render_settings.hpp"

#include <string>

#include "render/camera.hpp"

namespace softik::render {

namespace {
bool known_camera(const std::string& name) {
  if (name == "auto") return true;
  for (const auto& n : camera_preset_names())
    if (n == name) return true;
  return false;
}
}  // namespace

Status validate(const RenderSettings& s) {
  auto size_error = [&](const char* what) {
    return invalid_input("render size " + std::to_string(s.width) + "x" + std::to_string(s.height) +
                         ": " + what + " (expected even width 16..7680 and even height 16..4320, e.g. 1280x720)");
  };
  if (s.width < 16 || s.width > 7680 || s.height < 16 || s.height > 4320) return size_error("out of range");
  if (s.width % 2 != 0 || s.height % 2 != 0) return size_error("odd sizes cannot be encoded as yuv420p H.264");
  if (s.fps < 1 || s.fps > 240) return invalid_input("render fps " + std::to_string(s.fps) + " out of range (expected 1..240)");
  if (!(s.msaa == 1 || s.msaa == 2 || s.msaa == 4 || s.msaa == 8))
    return invalid_input("render msaa " + std::to_string(s.msaa) + " (expected 1, 2, 4 or 8)");
  if (!known_camera(s.camera))
    return invalid_input("unknown camera \"" + s.camera + "\" (expected auto|iso|top|front|side|plane)");
  if (!s.second_camera.empty() && (s.second_camera == "auto" || !known_camera(s.second_camera)))
    return invalid_input("unknown second camera \"" + s.second_camera + "\" (expected iso|top|front|side|plane)");
  if (s.key_frames < 0 || s.key_frames > 32) return invalid_input("render key_frames out of range (expected 0..32)");
  if (s.plot_width < 64 || s.plot_width > 4096 || s.plot_height < 64 || s.plot_height > 4096)
    return invalid_input("render plot size out of range (expected 64..4096)");
  if (s.crf < 0 || s.crf > 51) return invalid_input("render crf out of range (expected 0..51)");
  return Status::success();
}

}  // namespace softik::render
