// Figures as SVG text.
#include "render/figure_svg.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace softik::render {

namespace {

// Shortest of %.2f without trailing zeros.
std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", std::abs(v) < 0.005 ? 0.0 : v);
  std::string s = buf;
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  return s;
}

std::string opacity(const Color& c, const char* attr) {
  if (c.a >= 0.999f) return "";
  char buf[48];
  std::snprintf(buf, sizeof buf, " %s=\"%.3g\"", attr, c.a);
  return buf;
}

}  // namespace

std::string xml_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string figure_svg(const Figure& fig, std::string_view id, const TextMetrics& metrics) {
  std::ostringstream o;
  const std::string sid = xml_escape(id);
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"plot\" viewBox=\"0 0 " << num(fig.width)
    << ' ' << num(fig.height) << "\" width=\"" << num(fig.width) << "\" height=\""
    << num(fig.height) << "\" role=\"img\" aria-label=\"" << xml_escape(fig.title) << "\">\n";
  o << "<title>" << xml_escape(fig.title) << "</title>\n";
  if (!fig.axes.empty()) {
    o << "<defs>";
    for (std::size_t i = 0; i < fig.axes.size(); ++i) {
      const Rect& a = fig.axes[i].area;
      o << "<clipPath id=\"" << sid << "-clip" << i << "\"><rect x=\"" << num(a.x0) << "\" y=\""
        << num(a.y0) << "\" width=\"" << num(a.width()) << "\" height=\"" << num(a.height())
        << "\"/></clipPath>";
    }
    o << "</defs>\n";
  }
  for (const FigRect& r : fig.fills)
    if (r.fill.a > 0)
      o << "<rect x=\"" << num(r.rect.x0) << "\" y=\"" << num(r.rect.y0) << "\" width=\""
        << num(r.rect.width()) << "\" height=\"" << num(r.rect.height()) << "\" fill=\""
        << hex(r.fill) << "\"" << opacity(r.fill, "fill-opacity") << "/>\n";
  o << "<g fill=\"none\" stroke-linejoin=\"round\">\n";
  for (const FigLine& l : fig.lines) {
    if (l.points.size() < 2) continue;
    o << "<path d=\"";
    for (std::size_t i = 0; i < l.points.size(); ++i)
      o << (i ? " L" : "M") << num(l.points[i].x()) << ' ' << num(l.points[i].y());
    o << "\" stroke=\"" << hex(l.color) << "\"" << opacity(l.color, "stroke-opacity")
      << " stroke-width=\"" << num(l.width) << "\"";
    if (l.dash > 0) o << " stroke-dasharray=\"" << num(l.dash) << ' ' << num(l.dash) << "\"";
    if (l.clip >= 0 && l.clip < static_cast<int>(fig.axes.size()))
      o << " clip-path=\"url(#" << sid << "-clip" << l.clip << ")\"";
    o << "/>\n";
  }
  o << "</g>\n<g font-family=\"DejaVu Sans, Verdana, sans-serif\">\n";
  for (const TextItem& t : fig.texts) {
    const std::string fill = hex(t.color) + "\"" + opacity(t.color, "fill-opacity");
    if (!t.vertical) {
      o << "<text x=\"" << num(t.box.x0) << "\" y=\"" << num(t.box.y0 + metrics.ascent(t.px))
        << "\" font-size=\"" << num(metrics.em(t.px)) << "\" fill=\"" << fill << ">"
        << xml_escape(t.text) << "</text>\n";
    } else {
      // Level text centred on the origin, turned a quarter counter-clockwise onto the box's centre.
      const double cx = 0.5 * (t.box.x0 + t.box.x1), cy = 0.5 * (t.box.y0 + t.box.y1);
      o << "<text transform=\"translate(" << num(cx) << ' ' << num(cy) << ") rotate(-90)\" x=\""
        << num(-0.5 * t.box.height()) << "\" y=\"" << num(metrics.ascent(t.px) - 0.5 * t.px)
        << "\" font-size=\"" << num(metrics.em(t.px)) << "\" fill=\"" << fill << ">"
        << xml_escape(t.text) << "</text>\n";
    }
  }
  o << "</g>\n</svg>";
  return o.str();
}

}  // namespace softik::render
