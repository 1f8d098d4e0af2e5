#pragma once
// The GL pass (MuJoCo's mjr_): rasterises a FrameDrawList into RGBA pixels with MSAA, off-screen.
// Owns the GL context, meshes, shaders and the ImGui context used for text and plots. One
// FrameRenderer per thread; it must be used on the thread that created it.
#include <memory>
#include <string>
#include <vector>

#include "core/status.hpp"
#include "render/draw_list.hpp"
#include "render/figure_draw.hpp"
#include "render/png_io.hpp"

namespace softik::render {

class FrameRenderer {
 public:
  // Creates the GL context and resources. `text_height` (frame height in pixels) picks the font
  // sizes baked up front (others are baked when a frame first needs them). Runtime error when no
  // GL context can be created, InvalidInput when msaa exceeds the driver's.
  static Result<std::unique_ptr<FrameRenderer>> create(int msaa, int text_height);
  ~FrameRenderer();

  // Draws `frame` (any size up to the driver's maximum) and reads it back into `out` (RGBA8,
  // rows top to bottom, 4 * width * height bytes; opaque, or straight alpha for a transparent
  // frame). Checks glGetError once.
  Status render(const FrameDrawList& frame, Image& out);

  const std::string& description() const;  // GL_RENDERER, GL_VERSION
  int msaa() const;

  // Whether the first figure's unchanging part is drawn once and copied into the following frames
  // (the default; the pixels are the same either way, tests compare the two).
  void set_panel_cache(bool enabled);

  // With recording on, render() keeps the bounding box of every text it drew (the glyph quads'
  // extent, in frame pixels, origin top-left): what tests check the layout against.
  void set_record_text(bool enabled);
  const std::vector<DrawnText>& drawn_text() const;

 private:
  FrameRenderer();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace softik::render
