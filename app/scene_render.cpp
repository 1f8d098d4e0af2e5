// [render] table: frame size, rate, MSAA, cameras, what is drawn, video quality
// (scenes/README.md "## [render]" is the schema).
#include "app/scene_sections.hpp"
#include "render/palette.hpp"

namespace softik::app {

void load_render_section(TomlSection& root, Scene& scene) {
  TomlSection r = root.section("render");
  render::RenderSettings& s = scene.render;
  s.width = static_cast<int>(r.integer("width", s.width, 16, 7680));
  if (s.width % 2 != 0)
    r.fail("width", "is " + std::to_string(s.width) + ", odd", "an even number (yuv420p H.264 needs even sizes)");
  s.height = static_cast<int>(r.integer("height", s.height, 16, 4320));
  if (s.height % 2 != 0)
    r.fail("height", "is " + std::to_string(s.height) + ", odd", "an even number (yuv420p H.264 needs even sizes)");
  s.fps = static_cast<int>(r.integer("fps", s.fps, 1, 240));
  s.msaa = static_cast<int>(r.integer("msaa", s.msaa, 1, 8));
  if (s.msaa != 1 && s.msaa != 2 && s.msaa != 4 && s.msaa != 8)
    r.fail("msaa", "is " + std::to_string(s.msaa), "1, 2, 4 or 8 samples per pixel");
  const std::vector<std::string> presets = {"auto", "iso", "top", "front", "side", "plane"};
  if (r.is_table("camera")) {
    // [render.camera]: a preset changed key by key; unset keys keep the preset's values.
    TomlSection c = r.section("camera");
    render::CameraView& v = s.view;
    s.camera = c.choice("preset", s.camera, presets);
    if (c.has("azimuth_deg")) v.azimuth_deg = c.number("azimuth_deg", 0.0, Range::closed(-360, 360));
    if (c.has("elevation_deg")) v.elevation_deg = c.number("elevation_deg", 0.0, Range::closed(-89, 90));
    if (c.has("distance_mm")) v.distance_mm = c.number("distance_mm", 1.0, Range::positive());
    v.zoom = c.number("zoom", v.zoom, Range::closed(0.1, 20));
    if (c.has("target_mm")) v.target_mm = Eigen::Vector3d(c.vector("target_mm", Eigen::Vector3d::Zero(), 3, 2));
    if (c.has("fov_deg")) v.fov_deg = c.number("fov_deg", 35.0, Range::closed(5, 120));
    v.follow = c.boolean("follow", v.follow);
    v.orbit_deg_per_s = c.number("orbit_deg_per_s", v.orbit_deg_per_s, Range::closed(-360, 360));
  } else {
    s.camera = r.choice("camera", s.camera, presets);
  }
  s.second_camera = r.choice("second_camera", s.second_camera.empty() ? "none" : s.second_camera,
                             {"none", "iso", "top", "front", "side", "plane"});
  if (s.second_camera == "none") s.second_camera.clear();
  s.png_frames = r.boolean("png_frames", s.png_frames);
  s.backbone = r.boolean("backbone", s.backbone);
  s.ghost = r.boolean("ghost", s.ghost);
  s.plots = r.boolean("plots", s.plots);
  s.trail = r.boolean("trail", s.trail);
  s.shadow = r.boolean("shadow", s.shadow);
  s.key_frames = static_cast<int>(r.integer("key_frames", s.key_frames, 0, 32));
  s.plot_width = static_cast<int>(r.integer("plot_width", s.plot_width, 64, 4096));
  s.plot_height = static_cast<int>(r.integer("plot_height", s.plot_height, 64, 4096));
  s.plot_scale = r.number("plot_scale", s.plot_scale, Range::closed(1, 4));
  s.theme = r.choice("theme", s.theme, render::theme_names());
  s.background = r.string("background", s.background);
  if (render::Color c; s.background != "theme" && s.background != "transparent" && !render::parse_hex(s.background, c))
    r.fail("background", "is \"" + s.background + "\"", "\"theme\", \"transparent\" (PNG stills) or a colour \"#rrggbb\"");
  s.title = r.string("title", s.title);
  s.crf = static_cast<int>(r.integer("crf", s.crf, 0, 51));
  s.preset = r.choice("preset", s.preset,
                      {"ultrafast", "superfast", "veryfast", "faster", "fast", "medium", "slow"});
  s.golden_mask.clear();
  for (const auto& m : r.number_rows("golden_mask", 4, 64, Range::closed(0, 16384))) {
    if (m[2] < 1 || m[3] < 1) r.fail("golden_mask", "has a rectangle of width or height 0", "[x, y, w, h] with w, h >= 1");
    s.golden_mask.push_back({static_cast<int>(m[0]), static_cast<int>(m[1]), static_cast<int>(m[2]), static_cast<int>(m[3])});
  }
}

void write_render_section(const Scene& scene, toml::table& root) {
  const render::RenderSettings& s = scene.render;
  toml::table t;
  t.insert("width", s.width);
  t.insert("height", s.height);
  t.insert("fps", s.fps);
  t.insert("msaa", s.msaa);
  const render::CameraView& v = s.view;
  const bool table = v.azimuth_deg || v.elevation_deg || v.distance_mm || v.zoom != 1.0 || v.target_mm || v.fov_deg ||
                     v.follow || v.orbit_deg_per_s != 0.0;
  if (table) {
    toml::table c;
    c.insert("preset", s.camera);
    if (v.azimuth_deg) c.insert("azimuth_deg", *v.azimuth_deg);
    if (v.elevation_deg) c.insert("elevation_deg", *v.elevation_deg);
    if (v.distance_mm) c.insert("distance_mm", *v.distance_mm);
    c.insert("zoom", v.zoom);
    if (v.target_mm) c.insert("target_mm", toml::array{v.target_mm->x(), v.target_mm->y(), v.target_mm->z()});
    if (v.fov_deg) c.insert("fov_deg", *v.fov_deg);
    c.insert("follow", v.follow);
    c.insert("orbit_deg_per_s", v.orbit_deg_per_s);
    t.insert("camera", std::move(c));
  } else {
    t.insert("camera", s.camera);
  }
  t.insert("second_camera", s.second_camera.empty() ? std::string("none") : s.second_camera);
  t.insert("png_frames", s.png_frames);
  t.insert("backbone", s.backbone);
  t.insert("ghost", s.ghost);
  t.insert("plots", s.plots);
  t.insert("trail", s.trail);
  t.insert("shadow", s.shadow);
  t.insert("key_frames", s.key_frames);
  t.insert("plot_width", s.plot_width);
  t.insert("plot_height", s.plot_height);
  t.insert("plot_scale", s.plot_scale);
  t.insert("theme", s.theme);
  t.insert("background", s.background);
  t.insert("title", s.title);
  t.insert("crf", s.crf);
  t.insert("preset", s.preset);
  toml::array mask;
  for (const auto& m : s.golden_mask) mask.push_back(toml::array{m[0], m[1], m[2], m[3]});
  t.insert("golden_mask", std::move(mask));
  root.insert("render", std::move(t));
}

}  // namespace softik::app
