// Validation of render settings (shared by the scene loader and the CLI).
#include "render/render_settings.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "render/camera.hpp"
#include "render/palette.hpp"

namespace softik::render {

namespace {

bool known(const std::string& name, const std::vector<std::string>& names) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : "|") + n;
  return s;
}

// " (did you mean \"x\"?)" or "".
std::string suggestion(const std::string& name, const std::vector<std::string>& names) {
  const std::string n = nearest_name(name, names);
  return n.empty() ? "" : " (did you mean \"" + n + "\"?)";
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0u : 1u)});
      diag = up;
    }
  }
  return row[b.size()];
}

}  // namespace

std::string nearest_name(const std::string& name, const std::vector<std::string>& names) {
  std::string best;
  std::size_t best_d = 2 + name.size() / 3 + 1;
  for (const auto& n : names) {
    const std::size_t d = edit_distance(name, n);
    if (d < best_d) {
      best_d = d;
      best = n;
    }
  }
  return best;
}

Status validate(const RenderConfig& s) {
  auto size_error = [&](const char* what) {
    return invalid_input("render size " + std::to_string(s.width) + "x" + std::to_string(s.height) +
                         ": " + what +
                         " (expected even width 16..7680 and even height 16..4320, e.g. 1280x720)");
  };
  if (s.width < 16 || s.width > 7680 || s.height < 16 || s.height > 4320)
    return size_error("out of range");
  if (s.width % 2 != 0 || s.height % 2 != 0)
    return size_error("odd sizes cannot be encoded as yuv420p H.264");
  if (s.fps < 1 || s.fps > 240)
    return invalid_input("render fps " + std::to_string(s.fps) + " out of range (expected 1..240)");
  if (!(s.msaa == 1 || s.msaa == 2 || s.msaa == 4 || s.msaa == 8))
    return invalid_input("render msaa " + std::to_string(s.msaa) + " (expected 1, 2, 4 or 8)");
  std::vector<std::string> cameras = camera_preset_names();
  const std::vector<std::string> presets = cameras;
  cameras.insert(cameras.begin(), "auto");
  if (!known(s.camera, cameras))
    return invalid_input("unknown camera \"" + s.camera + "\"" + suggestion(s.camera, cameras) +
                         " (expected " + joined(cameras) + ")");
  if (!s.second_camera.empty() && !known(s.second_camera, presets))
    return invalid_input("unknown second camera \"" + s.second_camera + "\"" +
                         suggestion(s.second_camera, presets) + " (expected none|" +
                         joined(presets) + ")");
  const CameraView& v = s.view;
  auto out_of = [](const char* key, double value, const char* range) {
    return invalid_input("render " + std::string(key) + " " + std::to_string(value) +
                         " out of range (expected " + range + ")");
  };
  if (v.azimuth_deg && !(std::abs(*v.azimuth_deg) <= 360))
    return out_of("camera.azimuth_deg", *v.azimuth_deg, "-360..360");
  if (v.elevation_deg && !(*v.elevation_deg >= -89 && *v.elevation_deg <= 90))
    return out_of("camera.elevation_deg", *v.elevation_deg, "-89..90");
  if (v.distance_mm && !(*v.distance_mm > 0 && *v.distance_mm < 1e6))
    return out_of("camera.distance_mm", *v.distance_mm, "> 0 mm");
  if (!(v.zoom >= 0.1 && v.zoom <= 20)) return out_of("camera.zoom", v.zoom, "0.1..20");
  if (v.fov_deg && !(*v.fov_deg >= 5 && *v.fov_deg <= 120))
    return out_of("camera.fov_deg", *v.fov_deg, "5..120");
  if (v.target_mm && !v.target_mm->allFinite())
    return invalid_input("render camera.target_mm is not finite");
  if (!(std::abs(v.orbit_deg_per_s) <= 360))
    return out_of("camera.orbit_deg_per_s", v.orbit_deg_per_s, "-360..360");
  if (s.key_frames < 0 || s.key_frames > 32)
    return invalid_input("render key_frames out of range (expected 0..32)");
  if (s.plot_width < 64 || s.plot_width > 4096 || s.plot_height < 64 || s.plot_height > 4096)
    return invalid_input("render plot size out of range (expected 64..4096)");
  if (!(s.plot_scale >= 1 && s.plot_scale <= 4)) return out_of("plot_scale", s.plot_scale, "1..4");
  if (s.plot_width * s.plot_scale > 8192 || s.plot_height * s.plot_scale > 8192)
    return invalid_input("render plot size times plot_scale exceeds 8192 px");
  if (!find_theme(s.theme))
    return invalid_input("unknown theme \"" + s.theme + "\"" + suggestion(s.theme, theme_names()) +
                         " (expected " + joined(theme_names()) + ")");
  Color c;
  if (s.background != "theme" && s.background != "transparent" && !parse_hex(s.background, c))
    return invalid_input("render background \"" + s.background + "\"" +
                         suggestion(s.background, {"theme", "transparent"}) +
                         " (expected theme, transparent or #rrggbb)");
  if (s.crf < 0 || s.crf > 51) return invalid_input("render crf out of range (expected 0..51)");
  return Status::success();
}

}  // namespace softik::render
