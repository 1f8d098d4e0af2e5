#pragma once
// The SVG back end of render/figure.hpp: a standalone <svg> (plots/*.svg) that the report also
// inlines as is. Self-contained: presentation attributes only (no stylesheet), the embedded font's
// family first, text positioned on its baseline from the same metrics the layout measured with.
#include <string>
#include <string_view>

#include "render/figure.hpp"

namespace softik::render {

// The figure as one <svg> element with a <title>; `id` prefixes its clip-path ids (unique per
// page).
std::string figure_svg(const Figure& fig, std::string_view id,
                       const TextMetrics& metrics = TextMetrics::embedded());

// Escapes & < > " ' for XML/HTML text and attributes.
std::string xml_escape(std::string_view text);

}  // namespace softik::render
