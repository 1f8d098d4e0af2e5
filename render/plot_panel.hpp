#pragma once
// Plots with Dear ImGui draw lists: a stack of time-series plots with titles, units, legends,
// nice ticks and a cursor (render/draw_list.hpp PlotPanel). ImGui types are only forward-declared.
#include "render/draw_list.hpp"

struct ImDrawList;
struct ImFont;

namespace softik::render {

struct PanelFonts {
  ImFont* text = nullptr;   // ticks, legends
  float text_px = 13;
  ImFont* title = nullptr;  // plot titles
  float title_px = 15;
};

// Draws the panel into `dl` (frame pixel coordinates, origin top-left).
void draw_plot_panel(ImDrawList* dl, const PlotPanel& panel, const PanelFonts& fonts);

// Nice tick values covering [lo, hi] with about `target` ticks (1-2-5 steps).
std::vector<double> nice_ticks(double lo, double hi, int target);

}  // namespace softik::render
