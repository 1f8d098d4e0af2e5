// Inline SVG plots: nice ticks, thinning of long series, escaped text.
#include "report/svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace softik::report {
namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

// Tick label: short and exact enough for axis ticks.
std::string tick_label(double v, double step) {
  char buf[32];
  if (v == 0.0) return "0";
  const double a = std::abs(v);
  if (a < 1e-3 || a >= 1e5) {
    std::snprintf(buf, sizeof buf, "%.2g", v);
  } else {
    const int decimals = std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
    std::snprintf(buf, sizeof buf, "%.*f", std::min(decimals, 6), v);
  }
  return buf;
}

// About `count` round ticks covering [lo, hi].
std::vector<double> nice_ticks(double lo, double hi, int count, double* step_out) {
  const double span = hi - lo;
  const double raw = span / std::max(1, count);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double r = raw / mag;
  const double step = (r < 1.5 ? 1.0 : r < 3.0 ? 2.0 : r < 7.0 ? 5.0 : 10.0) * mag;
  std::vector<double> t;
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + step * 1e-9; v += step)
    t.push_back(std::abs(v) < step * 1e-9 ? 0.0 : v);
  *step_out = step;
  return t;
}

struct Range1 {
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool valid() const { return lo <= hi; }
  // Widen empty or degenerate ranges so the scale is defined.
  void settle() {
    if (!valid()) { lo = 0.0; hi = 1.0; }
    if (hi - lo <= 1e-12 * std::max(1.0, std::abs(hi))) {
      const double pad = std::max(std::abs(hi) * 0.05, 1e-12);
      lo -= pad;
      hi += pad;
    }
  }
};

}  // namespace

std::string xml_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

const char* series_color(std::size_t index) {
  static const char* kColors[] = {"#0072b2", "#d55e00", "#009e73", "#cc79a7",
                                  "#e69f00", "#56b4e9", "#555555", "#f0e442"};
  return kColors[index % (sizeof kColors / sizeof kColors[0])];
}

std::string svg_plot(const PlotSpec& spec) {
  const double W = spec.width, H = spec.height;
  const double left = 64, right = 12, top = spec.title.empty() ? 12 : 28, bottom = 40;
  const double legend_h = spec.series.size() > 1 ? 18.0 : 0.0;
  const double pw = W - left - right, ph = H - top - bottom - legend_h;
  // Data ranges (log axis: log10 of the values, clamped to the smallest positive one)
  Range1 xr, yr;
  double min_pos = HUGE_VAL;
  for (const auto& s : spec.series)
    for (double v : s.y)
      if (v > 0 && std::isfinite(v)) min_pos = std::min(min_pos, v);
  if (!std::isfinite(min_pos)) min_pos = 1e-12;
  auto ty = [&](double v) {
    if (!spec.log_y) return v;
    return std::log10(std::max(v, min_pos));
  };
  for (const auto& s : spec.series) {
    for (double v : s.x) xr.add(v);
    for (double v : s.y) yr.add(ty(v));
  }
  xr.settle();
  yr.settle();
  if (!spec.log_y) {
    const double pad = 0.04 * (yr.hi - yr.lo);
    yr.lo -= pad;
    yr.hi += pad;
  }
  if (spec.equal_aspect) {
    // Grow the narrower range so one data unit has the same length on both axes
    const double sx = (xr.hi - xr.lo) / pw, sy = (yr.hi - yr.lo) / ph;
    const double s = std::max(sx, sy);
    const double cx = 0.5 * (xr.lo + xr.hi), cy = 0.5 * (yr.lo + yr.hi);
    xr.lo = cx - 0.5 * s * pw; xr.hi = cx + 0.5 * s * pw;
    yr.lo = cy - 0.5 * s * ph; yr.hi = cy + 0.5 * s * ph;
  }
  auto px = [&](double x) { return left + (x - xr.lo) / (xr.hi - xr.lo) * pw; };
  auto py = [&](double y) { return top + ph - (y - yr.lo) / (yr.hi - yr.lo) * ph; };

  std::ostringstream o;
  o << "<svg class=\"plot\" xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 " << spec.width << ' '
    << spec.height << "\" role=\"img\" aria-label=\"" << xml_escape(spec.title) << "\">\n";
  o << "<title>" << xml_escape(spec.title) << "</title>\n";
  if (!spec.title.empty())
    o << "<text class=\"plot-title\" x=\"" << num(left) << "\" y=\"18\">" << xml_escape(spec.title)
      << "</text>\n";
  // Grid and ticks
  double xstep = 1, ystep = 1;
  o << "<g class=\"grid\">\n";
  for (double t : nice_ticks(xr.lo, xr.hi, 6, &xstep))
    o << "<line x1=\"" << num(px(t)) << "\" y1=\"" << num(top) << "\" x2=\"" << num(px(t))
      << "\" y2=\"" << num(top + ph) << "\"/><text class=\"tick\" x=\"" << num(px(t)) << "\" y=\""
      << num(top + ph + 14) << "\" text-anchor=\"middle\">" << tick_label(t, xstep) << "</text>\n";
  if (spec.log_y) {
    for (int e = static_cast<int>(std::ceil(yr.lo - 1e-9)); e <= static_cast<int>(std::floor(yr.hi + 1e-9)); ++e)
      o << "<line x1=\"" << num(left) << "\" y1=\"" << num(py(e)) << "\" x2=\"" << num(left + pw)
        << "\" y2=\"" << num(py(e)) << "\"/><text class=\"tick\" x=\"" << num(left - 4) << "\" y=\""
        << num(py(e) + 4) << "\" text-anchor=\"end\">1e" << e << "</text>\n";
  } else {
    for (double t : nice_ticks(yr.lo, yr.hi, 5, &ystep))
      o << "<line x1=\"" << num(left) << "\" y1=\"" << num(py(t)) << "\" x2=\"" << num(left + pw)
        << "\" y2=\"" << num(py(t)) << "\"/><text class=\"tick\" x=\"" << num(left - 4) << "\" y=\""
        << num(py(t) + 4) << "\" text-anchor=\"end\">" << tick_label(t, ystep) << "</text>\n";
  }
  o << "</g>\n";
  o << "<rect class=\"frame\" x=\"" << num(left) << "\" y=\"" << num(top) << "\" width=\"" << num(pw)
    << "\" height=\"" << num(ph) << "\"/>\n";
  // Axis labels
  o << "<text class=\"axis-label\" x=\"" << num(left + pw / 2) << "\" y=\"" << num(top + ph + 32)
    << "\" text-anchor=\"middle\">" << xml_escape(spec.x_label) << "</text>\n";
  o << "<text class=\"axis-label\" transform=\"translate(14 " << num(top + ph / 2)
    << ") rotate(-90)\" text-anchor=\"middle\">" << xml_escape(spec.y_label) << "</text>\n";
  // Series, thinned evenly to max_points, split at non-finite values
  for (std::size_t k = 0; k < spec.series.size(); ++k) {
    const auto& s = spec.series[k];
    const std::size_t n = std::min(s.x.size(), s.y.size());
    if (n == 0) continue;
    const std::size_t stride = std::max<std::size_t>(1, (n + spec.max_points - 1) / std::max<std::size_t>(1, spec.max_points));
    o << "<path class=\"series\" fill=\"none\" stroke=\"" << xml_escape(s.color)
      << "\" stroke-width=\"1.6\"" << (s.dashed ? " stroke-dasharray=\"5 3\"" : "") << " d=\"";
    std::vector<std::size_t> picks;
    for (std::size_t i = 0; i < n; i += stride) picks.push_back(i);
    if (picks.back() != n - 1) picks.push_back(n - 1);
    bool pen_down = false;
    for (std::size_t i : picks) {
      const double x = s.x[i], y = s.y[i];
      if (!std::isfinite(x) || !std::isfinite(y)) {
        pen_down = false;
        continue;
      }
      o << (pen_down ? 'L' : 'M') << num(px(x)) << ' ' << num(py(ty(y))) << ' ';
      pen_down = true;
    }
    o << "\"><title>" << xml_escape(s.label) << "</title></path>\n";
  }
  // Legend
  if (spec.series.size() > 1) {
    double lx = left;
    const double ly = H - 8;
    for (const auto& s : spec.series) {
      o << "<line x1=\"" << num(lx) << "\" y1=\"" << num(ly - 4) << "\" x2=\"" << num(lx + 18)
        << "\" y2=\"" << num(ly - 4) << "\" stroke=\"" << xml_escape(s.color) << "\" stroke-width=\"2\""
        << (s.dashed ? " stroke-dasharray=\"5 3\"" : "") << "/><text class=\"legend\" x=\""
        << num(lx + 22) << "\" y=\"" << num(ly) << "\">" << xml_escape(s.label) << "</text>\n";
      lx += 30 + 7.0 * static_cast<double>(s.label.size());
    }
  }
  o << "</svg>";
  return o.str();
}

std::string svg_sparkline(const std::vector<double>& values, bool highlight_last, int width, int height) {
  Range1 r;
  for (double v : values) r.add(v);
  r.settle();
  const double pad = 3;
  const std::size_t n = values.size();
  auto px = [&](std::size_t i) { return n <= 1 ? width / 2.0 : pad + (width - 2 * pad) * i / double(n - 1); };
  auto py = [&](double v) { return height - pad - (v - r.lo) / (r.hi - r.lo) * (height - 2 * pad); };
  std::ostringstream o;
  o << "<svg class=\"spark\" xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 " << width << ' ' << height
    << "\" width=\"" << width << "\" height=\"" << height << "\" role=\"img\" aria-label=\"trend\">";
  o << "<path fill=\"none\" stroke=\"#0072b2\" stroke-width=\"1.5\" d=\"";
  bool pen = false;
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(values[i])) { pen = false; continue; }
    o << (pen ? 'L' : 'M') << num(px(i)) << ' ' << num(py(values[i])) << ' ';
    pen = true;
  }
  o << "\"/>";
  if (n > 0 && std::isfinite(values[n - 1]))
    o << "<circle cx=\"" << num(px(n - 1)) << "\" cy=\"" << num(py(values[n - 1])) << "\" r=\"2.5\" fill=\""
      << (highlight_last ? "#c0392b" : "#0072b2") << "\"/>";
  o << "</svg>";
  return o.str();
}

}  // namespace softik::report
