#pragma once
// What the render stage produced besides its files (those it records in the run's Manifest):
// the one render result, made by render::render_movie and read by the app (console line, golden
// provenance) and the report (page header, video line).
#include <string>
#include <vector>

namespace softik::media {

struct RenderSummary {
  std::string
      renderer;    // GL_RENDERER and GL_VERSION, e.g. "llvmpipe (LLVM 15.0.6, 256 bits), 4.5 ..."
  int frames = 0;  // frames in the video
  int width = 0, height = 0;  // frame size, pixels
  int fps = 0;                // frames per second
  int msaa = 0;               // samples per pixel the renderer used
  std::vector<std::string>
      notes;  // what the frames leave out (render::Animation::notes), one line each
};

}  // namespace softik::media
