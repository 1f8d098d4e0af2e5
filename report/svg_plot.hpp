#pragma once
// Small inline SVGs for HTML pages: the sparkline of the nightly trends, and the escaper. The run's
// plots come from the one plot generator (render/figure.hpp, render/figure_svg.hpp).
#include <string>
#include <string_view>
#include <vector>

#include "render/figure_svg.hpp"

namespace softik::report {

// A small trend line (sparkline) of values; `highlight_last` marks the last point in red.
std::string svg_sparkline(const std::vector<double>& values, bool highlight_last, int width = 120,
                          int height = 28);

// Escapes & < > " ' for XML/HTML text and attributes.
using render::xml_escape;

}  // namespace softik::report
