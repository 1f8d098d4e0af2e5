#pragma once
// What a scene's [render] table says (scenes/README.md "## [render]" is the schema) and the CLI
// overrides of `softik render`. Sizes in pixels, rates in frames per second.
#include <array>
#include <string>
#include <vector>

#include "core/status.hpp"

namespace softik::render {

struct RenderSettings {
  int width = 1280;          // even, 16..7680
  int height = 720;          // even, 16..4320
  int fps = 30;              // 1..240
  int msaa = 4;              // 1, 2, 4 (llvmpipe's maximum) or 8
  std::string camera = "auto";   // auto (iso for 3D, plane for planar) | iso | top | front | side | plane
  std::string second_camera;     // "" (one view) or a preset shown side by side
  bool png_frames = false;   // also write frames/frame_00000.png ... (the CLI's --png)
  bool backbone = true;      // draw the smooth PCC backbone over the rigid links
  bool ghost = true;         // with simulation: the IK's desired posture as a translucent ghost
  bool plots = true;         // the plot panel on the right of every frame
  bool trail = true;         // tip paths drawn only up to the current time (else whole paths)
  int key_frames = 4;        // still frames written to keyframes/ (0..32)
  int plot_width = 960;      // still plots (plots/*.png) for the report
  int plot_height = 360;
  int crf = 20;              // x264 constant rate factor (0..51, lower is better)
  std::string preset = "veryfast";  // x264 preset
  // Regions ignored by golden-frame comparisons (--golden), e.g. the time text: {x, y, w, h} in
  // pixels of the frame, top-left origin.
  std::vector<std::array<int, 4>> golden_mask;
};

// InvalidInput naming the field when a size, rate or count is out of range (odd or absurd sizes).
Status validate(const RenderSettings& settings);

}  // namespace softik::render
