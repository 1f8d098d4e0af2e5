#pragma once
// The Dear ImGui back end of render/figure.hpp (frames' plot panel, plots/*.png) and of placed
// texts: antialiased lines and the embedded font at whatever size the layout chose. ImGui types are
// only forward-declared. Needs a current ImGui frame (FrameRenderer owns it).
#include <string>
#include <utility>
#include <vector>

#include "render/figure.hpp"

struct ImDrawList;
struct ImFont;

namespace softik::render {

// One text as drawn: its glyphs' extent in frame pixels (origin top-left) and what it is
// (to_string(TextKind)). What tests check the layout against.
struct DrawnText {
  std::string text, kind;
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool cut = false;  // part of it fell outside its clip rectangle (the view, the frame)
};

// The fonts baked for a frame, by whole pixel size.
struct FontTable {
  std::vector<std::pair<int, ImFont*>> fonts;  // sorted by size
  // The font of that size (rounded), else the nearest one baked.
  ImFont* at(float px) const;
};

// What draw_figure draws: all of it, all but the cursor (what every frame of a movie shares), or
// only the cursor. The cursor touches nothing else's pixels outside its plot areas' insides.
enum class FigurePart { All, Static, Cursor };

struct FigureDrawOptions {
  float x = 0, y = 0;  // the figure's top-left corner in frame pixels
  float scale = 1;     // figure pixels to frame pixels (plots at a --dpi style scale)
  FigurePart part = FigurePart::All;
  double cursor_s = 0;  // with a finite value and part != Static: a cursor on every time axis
  Color cursor;
  std::vector<DrawnText>* record = nullptr;
};

void draw_figure(ImDrawList* dl, const Figure& fig, const FontTable& fonts,
                 const FigureDrawOptions& opt);

// A placed text (frame pixels: box offset by (x, y), then scaled).
void draw_text(ImDrawList* dl, const TextItem& item, const FontTable& fonts, float x, float y,
               float scale, std::vector<DrawnText>* record);

// Every whole pixel size the figure's texts need at `scale` (to bake before the frame).
void collect_text_sizes(const Figure& fig, float scale, std::vector<int>& sizes);

}  // namespace softik::render
