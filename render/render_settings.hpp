#pragma once
// What a scene's [render] table says (scenes/README.md "## [render]" is the schema) and the CLI
// overrides of `softik render`. Sizes in pixels, rates in frames per second, angles in degrees,
// lengths in mm in the robot's base frame. Every field's in-class default is the scene default.
#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "core/status.hpp"

namespace softik::render {

// [render.camera]: the preset's view changed key by key (unset keys keep the preset's values).
// `[render] camera = "iso"` is the shorthand for a table with only `preset`.
struct CameraView {
  std::optional<double> azimuth_deg;  // eye direction about +z, from +x towards +y (iso -51.3,
                                      // front -90, side 0), -360..360
  std::optional<double>
      elevation_deg;  // eye direction above the x-y plane (iso 28, front 0, top 90), -89..90
  std::optional<double> distance_mm;  // eye to target (> 0); unset: framed to fit the run
  double zoom = 1.0;  // 0.1..20: > 1 magnifies (closer, or a smaller orthographic extent)
  std::optional<Eigen::Vector3d>
      target_mm;  // the point looked at; unset: the framed workspace's centre
  std::optional<double>
      fov_deg;          // vertical field of view 5..120; set: a perspective view (iso: 35)
  bool follow = false;  // the target follows the tip (smoothed over 0.4 s): the tip stays in frame
  double orbit_deg_per_s = 0.0;  // the azimuth turns at this rate (-360..360): a turning shot
  bool moving() const { return follow || orbit_deg_per_s != 0.0; }
};

struct RenderConfig {
  int width = 1280;  // even, 16..7680
  int height = 720;  // even, 16..4320
  int fps = 30;      // 1..240
  int msaa = 4;      // 1, 2, 4 (llvmpipe's maximum) or 8
  std::string camera =
      "auto";  // the preset: auto (iso for 3D, plane for planar) | iso | top | front | side | plane
  CameraView view;            // [render.camera]'s other keys
  std::string second_camera;  // "" (one view) or a preset shown side by side
  bool png_frames = false;    // also write frames/frame_00000.png ... (the CLI's --png)
  bool backbone = true;       // draw the smooth PCC backbone over the rigid links
  bool ghost = true;          // with simulation: the IK's desired posture as a translucent ghost
  bool plots = true;          // the plot panel on the right of every frame
  bool trail = true;          // tip paths drawn only up to the current time (else whole paths)
  bool shadow = true;         // 3D views: the robot's and the paths' shadow on the floor grid
  bool workspace = false;     // the sampled workspace's outline behind the robot in every view,
                              // and the manipulability in the plot panel (app/pipeline.cpp)
  int key_frames = 4;         // still frames written to keyframes/ (0..32)
  int plot_width = 960;       // still plots (plots/*.svg, *.png) in plot pixels
  int plot_height = 360;
  double plot_scale = 1.0;      // plots/*.png pixels per plot pixel, 1..4 (2: print resolution)
  std::string theme = "light";  // light | dark | paper (white, black ink, print weights)
  std::string background =
      "theme";        // theme | transparent (PNG stills; the video keeps the theme's) | #rrggbb
  std::string title;  // the frames' title; "" = the scene's title
  int crf = 20;       // x264 constant rate factor (0..51, lower is better)
  std::string preset = "veryfast";  // x264 preset
  // Regions ignored by golden-frame comparisons (--golden), e.g. the time text: {x, y, w, h} in
  // pixels of the frame, top-left origin.
  std::vector<std::array<int, 4>> golden_mask;
};

// InvalidInput naming the field when a size, rate or count is out of range (odd or absurd sizes),
// or a name is unknown (with the nearest valid one: "did you mean").
Status validate(const RenderConfig& settings);

// The valid name nearest to `name` (edit distance at most 2 + a third of its length), or "".
std::string nearest_name(const std::string& name, const std::vector<std::string>& names);

}  // namespace softik::render
