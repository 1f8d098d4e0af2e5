#pragma once
// The one plot generator: a PlotSpec (data, labels, units, scale) laid out into a Figure of plain
// primitives (filled rectangles, polylines, placed texts, the axes' data-to-pixel maps) that two
// back ends draw alike: Dear ImGui for the frames' plot panel and plots/*.png
// (render/figure_draw.hpp), SVG for plots/*.svg and the report's figures (render/figure_svg.hpp).
// No GL. Pixels: x right, y down, origin at the figure's top-left corner.
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "render/palette.hpp"
#include "render/text_layout.hpp"

namespace softik::render {

// [spec] ---------------------------------------------------------------------------------------
enum class YScale {
  Linear,
  Log,   // log10; values <= 0, and those over 3 decades under their series' 10th percentile
         // (round-off residues), are drawn on the bottom edge
  Auto,  // Log when the positive values span more than two decades, else Linear
};

struct Series {
  std::string label;
  Color color;
  std::vector<double> x, y;  // same size; a non-finite x or y breaks the line (a gap)
  float width = 1.6f;        // px (times the theme's line_scale)
  float dash = 0;            // dash and gap length in px; 0: solid
  bool in_segment_legend =
      false;  // one of the per-segment series (the panel shows one legend for them)
};

struct PlotSpec {
  std::string stem;         // plots/<stem>.svg and .png, and the report's figure id
  std::string title;        // "Bending angle θ per segment"
  std::string short_title;  // the panel's header, e.g. "bending θ"
  std::string x_label = "time t", x_unit = "s";
  std::string y_label, y_unit;  // "θ", "deg"
  std::vector<Series> series;
  YScale y_scale = YScale::Linear;
  bool time_axis = true;      // x is time: the panel stacks such plots and draws the cursor
  bool in_panel = true;       // shown in the frames' plot panel
  bool equal_aspect = false;  // same mm per pixel on both axes (paths), unless one extent is
                              // under 1/6 of the other (then free, and the title says so)
  // A second panel zoomed on the steady state (t >= the run's middle) when the first half holds a
  // transient that flattens the rest: its range over 4x the second half's (linear axes only).
  bool steady_zoom = true;
};

// [figure] -------------------------------------------------------------------------------------
struct FigLine {
  std::vector<Eigen::Vector2f> points;
  Color color;
  float width = 1;
  float dash = 0;  // px, 0 solid
  int clip = -1;   // index into Figure::axes: clipped to that plot area; -1 none
};

struct FigRect {
  Rect rect;
  Color fill;
};

// One plot area and its data-to-pixel map (for the cursor and for tests).
struct Axes {
  Rect area;
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;  // data range (log_y: log10 of the values)
  bool log_y = false;
  bool time_axis = true;
  float px(double x) const {
    return static_cast<float>(area.x0 + (x - x0) / (x1 - x0) * area.width());
  }
  float py(double y) const {
    return static_cast<float>(area.y1 - (y - y0) / (y1 - y0) * area.height());
  }
};

struct Figure {
  float width = 0, height = 0;
  Color background = Color{0, 0, 0, 0};  // alpha 0: none (transparent)
  std::string title;                     // for the SVG's <title>
  std::vector<FigRect> fills;            // drawn first
  std::vector<FigLine> lines;            // then in order (grid, series, frames, legend swatches)
  std::vector<TextItem> texts;           // last
  std::vector<Axes> axes;
  std::vector<std::string> notes;  // what did not fit
};

// Text size and stroke weights of a figure; `text_px` the tick and legend size (titles 1.15x).
struct FigureStyle {
  float text_px = 13;
  const Theme* theme = nullptr;  // nullptr: light
  bool transparent = false;      // no background rectangle
};

// A standalone plot (plots/, the report): title, y label and unit (vertical), ticks on both axes,
// the x label and unit, the legend outside the data (a row above, or a column on the right), a
// steady-state zoom panel when asked for and warranted.
Figure layout_plot(const PlotSpec& spec, float width, float height, const FigureStyle& style,
                   const TextMetrics& metrics = TextMetrics::embedded());

// The frames' plot panel: the plots stacked over one time axis [t0, t1] (tick labels under the last
// only), each with a header "short title [unit]" and its own legend, one legend for the segments on
// top. Plots that do not fit are left out from the end, each with a note; none fitting gives an
// empty figure with a note.
Figure layout_panel(const std::vector<const PlotSpec*>& plots, double t0_s, double t1_s,
                    float width, float height, const FigureStyle& style,
                    const TextMetrics& metrics = TextMetrics::embedded());

// Nice tick values covering [lo, hi] with about `target` ticks (1-2-5 steps).
std::vector<double> nice_ticks(double lo, double hi, int target);

// Tick text of v on a grid of `step` (enough decimals, "0" for tiny values, 1e-9 style when
// very small or large).
std::string tick_text(double v, double step);

}  // namespace softik::render
