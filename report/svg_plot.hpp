#pragma once
// Inline SVG line plots for HTML reports: vector graphics, so crisp at any zoom and in print.
// Every text is XML-escaped; the result is an <svg> element to paste into HTML5 as is.
#include <string>
#include <string_view>
#include <vector>

namespace softik::report {

struct PlotSeries {
  std::string label;
  std::vector<double> x, y;   // same size; non-finite points break the line
  std::string color = "#1f77b4";
  bool dashed = false;
};

struct PlotSpec {
  std::string title;
  std::string x_label, y_label;
  std::vector<PlotSeries> series;
  int width = 640, height = 300;  // viewBox size in CSS px (the SVG scales to its container)
  bool log_y = false;             // log10 y axis (values <= 0 are clamped to the smallest > 0)
  bool equal_aspect = false;      // same scale on x and y (paths)
  std::size_t max_points = 1000;  // longer series are thinned evenly (ends kept)
};

// The plot as one <svg> element with axes, ticks, grid, legend and a <title> for accessibility.
std::string svg_plot(const PlotSpec& spec);

// A small trend line (sparkline) of values; `highlight_last` marks the last point in red.
std::string svg_sparkline(const std::vector<double>& values, bool highlight_last, int width = 120,
                          int height = 28);

// Escapes & < > " ' for XML/HTML text and attributes.
std::string xml_escape(std::string_view text);

// Colors used for series 0, 1, 2, ... (colour-blind safe palette).
const char* series_color(std::size_t index);

}  // namespace softik::report
