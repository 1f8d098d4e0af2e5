#pragma once
// Plots with Dear ImGui draw lists: a stack of time-series plots with titles, units, legends,
// nice ticks and a cursor (render/draw_list.hpp PlotPanel). ImGui types are only forward-declared.
#include "render/draw_list.hpp"

#include <string>
#include <vector>

struct ImDrawList;
struct ImFont;

namespace softik::render {

// One text as drawn: its glyphs' extent in frame pixels (origin top-left) and what it is
// ("title", "time", "caption", "view label", "panel").
struct DrawnText {
  std::string text, kind;
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool cut = false;  // part of it fell outside its clip rectangle (the view, the frame)
};

struct PanelFonts {
  ImFont* text = nullptr;   // ticks, legends
  float text_px = 13;
  ImFont* title = nullptr;  // plot titles
  float title_px = 15;
  std::vector<DrawnText>* record = nullptr;  // when set, every text drawn is appended
};

// dl->AddText, appending the drawn glyphs' extent to `record` when it is set.
void add_text(ImDrawList* dl, ImFont* font, float px, float x, float y, unsigned color, const std::string& text,
              const char* kind, std::vector<DrawnText>* record);

// What draw_plot_panel draws: all of it, all but the cursors (what every frame of a movie has in
// common), or only the cursors. The cursors are drawn last and touch nothing else's pixels inside
// their plot area, so Static then Cursor draws exactly what All does.
enum class PanelPart { All, Static, Cursor };

// Draws the panel into `dl` (frame pixel coordinates, origin top-left).
void draw_plot_panel(ImDrawList* dl, const PlotPanel& panel, const PanelFonts& fonts, PanelPart part = PanelPart::All);

// Whether two panels draw the same PanelPart::Static (everything equal but cursor_s).
bool same_static_part(const PlotPanel& a, const PlotPanel& b);

// Nice tick values covering [lo, hi] with about `target` ticks (1-2-5 steps).
std::vector<double> nice_ticks(double lo, double hi, int target);

}  // namespace softik::render
