// [render]: frame size, rate, MSAA, cameras, what is drawn, video quality
// (render/render_settings.hpp).
#include "app/scene_schema.hpp"

namespace softik::app {
namespace {

const core::EnumName<std::string> kCameraNames[] = {{"auto", "auto"}, {"iso", "iso"},
                                                    {"top", "top"},   {"front", "front"},
                                                    {"side", "side"}, {"plane", "plane"}};
// The second view: "" (none) or a preset.
const core::EnumName<std::string> kSecondCameraNames[] = {{"", "none"},       {"iso", "iso"},
                                                          {"top", "top"},     {"front", "front"},
                                                          {"side", "side"},   {"plane", "plane"}};
const core::EnumName<std::string> kPresetNames[] = {
    {"ultrafast", "ultrafast"}, {"superfast", "superfast"}, {"veryfast", "veryfast"},
    {"faster", "faster"},       {"fast", "fast"},           {"medium", "medium"},
    {"slow", "slow"}};

// yuv420p H.264 needs even sizes.
template <int render::RenderSettings::*Field>
void require_even(TomlSection& t, const char* key, const Scene& s) {
  const int v = s.render.*Field;
  if (v % 2 != 0)
    t.fail(key, "is " + std::to_string(v) + ", odd", "an even number (yuv420p H.264 needs even sizes)");
}

}  // namespace

const TableSchema<Scene>& render_table() {
  static const TableSchema<Scene> table = [] {
    TableSchema<Scene> t("render");
    t.integer("width", [](auto& s) -> auto& { return s.render.width; }, 16, 7680,
              "frame width, even (overridden by `--size WxH`)", "px")
        .then([](TomlSection& t, Scene& s, const Scene&) {
          require_even<&render::RenderSettings::width>(t, "width", s);
        });
    t.integer("height", [](auto& s) -> auto& { return s.render.height; }, 16, 4320,
              "frame height, even (yuv420p H.264 needs even sizes)", "px")
        .then([](TomlSection& t, Scene& s, const Scene&) {
          require_even<&render::RenderSettings::height>(t, "height", s);
        });
    t.integer("fps", [](auto& s) -> auto& { return s.render.fps; }, 1, 240,
              "frame i shows time t0 + i/fps; the frames cover the whole run (`--fps`)", "frames/s");
    t.integer("msaa", [](auto& s) -> auto& { return s.render.msaa; }, 1, 8,
              "samples per pixel: 1, 2, 4 or 8 (llvmpipe supports up to 4 here; more is an error)",
              "samples")
        .then([](TomlSection& t, Scene& s, const Scene&) {
          const int m = s.render.msaa;
          if (m != 1 && m != 2 && m != 4 && m != 8)
            t.fail("msaa", "is " + std::to_string(m), "1, 2, 4 or 8 samples per pixel");
        });
    t.choice("camera", [](auto& s) -> auto& { return s.render.camera; }, kCameraNames,
             "`auto` (iso for 3D robots, plane for planar), `iso`, `top`, `front`, `side`, `plane` "
             "(orthographic X-Y) (`--camera`)");
    t.choice("second_camera", [](auto& s) -> auto& { return s.render.second_camera; },
             kSecondCameraNames, "a second view side by side: `none` or one of the presets (`--second-camera`)");
    t.boolean("png_frames", [](auto& s) -> auto& { return s.render.png_frames; },
              "also write every frame as `frames/frame_00000.png`, ... (`--png`)");
    t.boolean("backbone", [](auto& s) -> auto& { return s.render.backbone; },
              "draw the smooth PCC backbone (thin dark line) over the rigid links");
    t.boolean("ghost", [](auto& s) -> auto& { return s.render.ghost; },
              "with `[dynamics]`: the IK's desired posture as a translucent ghost over the simulated one");
    t.boolean("plots", [](auto& s) -> auto& { return s.render.plots; },
              "the plot panel (theta, phi, length per segment, tip error, pressures) on the right");
    t.boolean("trail", [](auto& s) -> auto& { return s.render.trail; },
              "tip paths drawn up to the current time (false: whole paths)");
    t.integer("key_frames", [](auto& s) -> auto& { return s.render.key_frames; }, 0, 32,
              "stills spread evenly (first and last included) into `keyframes/`");
    t.integer("plot_width", [](auto& s) -> auto& { return s.render.plot_width; }, 64, 4096,
              "width of each `plots/*.png`", "px");
    t.integer("plot_height", [](auto& s) -> auto& { return s.render.plot_height; }, 64, 4096,
              "height of each `plots/*.png`", "px");
    t.integer("crf", [](auto& s) -> auto& { return s.render.crf; }, 0, 51,
              "x264 quality (lower is better, larger files)");
    t.choice("preset", [](auto& s) -> auto& { return s.render.preset; }, kPresetNames, "x264 preset");
    t.integer_rows("golden_mask", [](auto& s) -> auto& { return s.render.golden_mask; },
                   "[[x, y, w, h], ...]", 64, Range::closed(0, 16384),
                   "regions (pixels of the frame, top-left origin) golden-frame comparisons "
                   "(`--golden`) ignore, e.g. the time text; `w`, `h` >= 1", "px")
        .then([](TomlSection& t, Scene& s, const Scene&) {
          for (const auto& m : s.render.golden_mask)
            if (m[2] < 1 || m[3] < 1)
              t.fail("golden_mask", "has a rectangle of width or height 0", "[x, y, w, h] with w, h >= 1");
        });
    return t;
  }();
  return table;
}

}  // namespace softik::app
