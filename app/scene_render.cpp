// [render] and [render.camera]: frame size, rate, MSAA, cameras, what is drawn, look, video
// quality (render/render_settings.hpp).
#include "app/scene_schema.hpp"
#include "render/palette.hpp"

namespace softik::app {
namespace {

const core::EnumName<std::string> kCameraNames[] = {{"auto", "auto"}, {"iso", "iso"},
                                                    {"top", "top"},   {"front", "front"},
                                                    {"side", "side"}, {"plane", "plane"}};
// The second view: "" (none) or a preset.
const core::EnumName<std::string> kSecondCameraNames[] = {{"", "none"},     {"iso", "iso"},
                                                          {"top", "top"},   {"front", "front"},
                                                          {"side", "side"}, {"plane", "plane"}};
const core::EnumName<std::string> kPresetNames[] = {{"ultrafast", "ultrafast"},
                                                    {"superfast", "superfast"},
                                                    {"veryfast", "veryfast"},
                                                    {"faster", "faster"},
                                                    {"fast", "fast"},
                                                    {"medium", "medium"},
                                                    {"slow", "slow"}};

// [render] theme: the palette's themes.
std::vector<core::EnumName<std::string>> theme_choices() {
  std::vector<core::EnumName<std::string>> names;
  for (const std::string& n : render::theme_names()) names.push_back({n, n.c_str()});
  return names;
}

// Whether [render.camera] changes the preset's view (else `camera = "<preset>"` says it all).
bool camera_view_set(const Scene& scene) {
  const render::CameraView& v = scene.render.view;
  return v.azimuth_deg || v.elevation_deg || v.distance_mm || v.zoom != 1.0 || v.target_mm ||
         v.fov_deg || v.follow || v.orbit_deg_per_s != 0.0;
}

// yuv420p H.264 needs even sizes.
template <int render::RenderConfig::*Field>
void require_even(TomlSection& t, const char* key, const Scene& s) {
  const int v = s.render.*Field;
  if (v % 2 != 0)
    t.fail(key, "is " + std::to_string(v) + ", odd",
           "an even number (yuv420p H.264 needs even sizes)");
}

}  // namespace

const TableSchema<Scene>& render_table() {
  static const TableSchema<Scene> table = [] {
    TableSchema<Scene> t("render");
    t.integer(
         "width", [](auto& s) -> auto& { return s.render.width; }, 16, 7680,
         "frame width, even (overridden by `--size WxH`)", "px")
        .then([](TomlSection& t, Scene& s, const Scene&) {
          require_even<&render::RenderConfig::width>(t, "width", s);
        });
    t.integer(
         "height", [](auto& s) -> auto& { return s.render.height; }, 16, 4320,
         "frame height, even (yuv420p H.264 needs even sizes)", "px")
        .then([](TomlSection& t, Scene& s, const Scene&) {
          require_even<&render::RenderConfig::height>(t, "height", s);
        });
    t.integer(
        "fps", [](auto& s) -> auto& { return s.render.fps; }, 1, 240,
        "frame i shows time t0 + i/fps; the frames cover the whole run (`--fps`)", "frames/s");
    t.integer(
         "msaa", [](auto& s) -> auto& { return s.render.msaa; }, 1, 8,
         "samples per pixel: 1, 2, 4 or 8 (llvmpipe supports up to 4 here; more is an error)",
         "samples")
        .then([](TomlSection& t, Scene& s, const Scene&) {
          const int m = s.render.msaa;
          if (m != 1 && m != 2 && m != 4 && m != 8)
            t.fail("msaa", "is " + std::to_string(m), "1, 2, 4 or 8 samples per pixel");
        });
    t.choice(
         "camera", [](auto& s) -> auto& { return s.render.camera; }, kCameraNames,
         "`auto` (iso for 3D robots, plane for planar), `iso`, `top`, `front`, `side`, `plane` "
         "(orthographic X-Y) (`--camera`); or a `[render.camera]` table (below)")
        .or_table("string or table");
    t.choice(
        "second_camera", [](auto& s) -> auto& { return s.render.second_camera; },
        kSecondCameraNames,
        "a second view side by side: `none` or one of the presets (`--second-camera`)");
    t.boolean(
        "png_frames", [](auto& s) -> auto& { return s.render.png_frames; },
        "also write every frame as `frames/frame_00000.png`, ... (`--png`)");
    t.boolean(
        "backbone", [](auto& s) -> auto& { return s.render.backbone; },
        "draw the smooth PCC backbone (thin dark line) over the rigid links");
    t.boolean(
        "ghost", [](auto& s) -> auto& { return s.render.ghost; },
        "with `[dynamics]`: the IK's desired posture as a translucent ghost over the simulated one");
    t.boolean(
        "plots", [](auto& s) -> auto& { return s.render.plots; },
        "the plot panel (theta, phi, tip error, secondary error, length, pressures) on the right");
    t.boolean(
        "trail", [](auto& s) -> auto& { return s.render.trail; },
        "tip paths drawn up to the current time (false: whole paths)");
    t.boolean(
        "shadow", [](auto& s) -> auto& { return s.render.shadow; },
        "3D views: the robot's and the paths' shadow on the floor grid (a depth cue)");
    t.boolean(
        "workspace", [](auto& s) -> auto& { return s.render.workspace; },
        "draw the robot's sampled workspace (`softik workspace`, 200 000 samples; 3D: two "
        "meridians and horizontal circles, planar: the region's contour) translucent behind the "
        "robot in every view, and the manipulability along the path in the plot panel");
    t.integer(
        "key_frames", [](auto& s) -> auto& { return s.render.key_frames; }, 0, 32,
        "stills spread evenly (first and last included) into `keyframes/`");
    t.integer(
        "plot_width", [](auto& s) -> auto& { return s.render.plot_width; }, 64, 4096,
        "width of each plot in `plots/` (SVG units; the PNG times `plot_scale`)", "px");
    t.integer(
        "plot_height", [](auto& s) -> auto& { return s.render.plot_height; }, 64, 4096,
        "height of each plot in `plots/` (SVG units; the PNG times `plot_scale`)", "px");
    t.number(
        "plot_scale", [](auto& s) -> auto& { return s.render.plot_scale; }, "", Range::closed(1, 4),
        "`plots/*.png` pixels per plot pixel (2 for print); the SVG is the same whatever it is");
    t.choice(
        "theme", [](auto& s) -> auto& { return s.render.theme; }, theme_choices(),
        "`light` (off-white), `dark`, `paper` (white, black ink, print line weights): frames, "
        "panel and plots");
    t.string(
         "background", [](auto& s) -> auto& { return s.render.background; },
         "`theme`, `transparent` (PNG stills and plots with alpha; the video keeps the theme's "
         "colour) or `\"#rrggbb\"`")
        .range_doc("`theme`, `transparent`, `#rrggbb`")
        .then([](TomlSection& t, Scene& s, const Scene&) {
          const std::string& b = s.render.background;
          if (render::Color c; b != "theme" && b != "transparent" && !render::parse_hex(b, c))
            t.fail("background", "is \"" + b + "\"",
                   "\"theme\", \"transparent\" (PNG stills) or a colour \"#rrggbb\"");
        });
    t.string(
        "title", [](auto& s) -> auto& { return s.render.title; },
        "the frames' title; `\"\"` is the scene's `title`");
    t.integer(
        "crf", [](auto& s) -> auto& { return s.render.crf; }, 0, 51,
        "x264 quality (lower is better, larger files)");
    t.choice(
        "preset", [](auto& s) -> auto& { return s.render.preset; }, kPresetNames, "x264 preset");
    t.integer_rows(
         "golden_mask", [](auto& s) -> auto& { return s.render.golden_mask; },
         "[[x, y, w, h], ...]", 64, Range::closed(0, 16384),
         "regions (pixels of the frame, top-left origin) golden-frame comparisons "
         "(`--golden`) ignore, e.g. the time text; `w`, `h` >= 1",
         "px")
        .then([](TomlSection& t, Scene& s, const Scene&) {
          for (const auto& m : s.render.golden_mask)
            if (m[2] < 1 || m[3] < 1)
              t.fail("golden_mask", "has a rectangle of width or height 0",
                     "[x, y, w, h] with w, h >= 1");
        });
    return t;
  }();
  return table;
}

const TableSchema<Scene>& render_camera_table() {
  static const TableSchema<Scene> table = [] {
    TableSchema<Scene> t("render.camera");
    t.choice(
        "preset", [](auto& s) -> auto& { return s.render.camera; }, kCameraNames,
        "as `camera` above");
    t.optional_number(
        "azimuth_deg", [](auto& s) -> auto& { return s.render.view.azimuth_deg; }, "deg",
        Range::closed(-360, 360),
        "the eye's direction about +z, from +x towards +y (iso -51.3, front -90, side 0); "
        "unset: the preset's");
    t.optional_number(
        "elevation_deg", [](auto& s) -> auto& { return s.render.view.elevation_deg; }, "deg",
        Range::closed(-89, 90),
        "the eye above the x-y plane (iso 28, front and side 0, top 90); unset: the preset's");
    t.optional_number(
        "distance_mm", [](auto& s) -> auto& { return s.render.view.distance_mm; }, "mm",
        Range::positive(), "eye to target; unset: as close as keeps the whole run in view");
    t.number(
        "zoom", [](auto& s) -> auto& { return s.render.view.zoom; }, "", Range::closed(0.1, 20),
        "> 1 magnifies (closer, or a smaller orthographic extent)");
    t.optional_vector3(
        "target_mm", [](auto& s) -> auto& { return s.render.view.target_mm; }, "mm",
        "the point looked at; unset: the centre of the framed workspace");
    t.optional_number(
        "fov_deg", [](auto& s) -> auto& { return s.render.view.fov_deg; }, "deg",
        Range::closed(5, 120),
        "vertical field of view; setting it makes the view perspective (unset: the "
        "preset's; iso 35)");
    t.boolean(
        "follow", [](auto& s) -> auto& { return s.render.view.follow; },
        "the target follows the tip (smoothed over 0.4 s): the tip stays in frame at any zoom");
    t.number(
        "orbit_deg_per_s", [](auto& s) -> auto& { return s.render.view.orbit_deg_per_s; }, "deg/s",
        Range::closed(-360, 360), "the azimuth turns at this rate (a turning shot)");
    return t;
  }();
  return table;
}

bool render_camera_written(const Scene& scene) { return camera_view_set(scene); }

}  // namespace softik::app
