// The nightly sparkline.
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
    if (!valid()) {
      lo = 0.0;
      hi = 1.0;
    }
    if (hi - lo <= 1e-12 * std::max(1.0, std::abs(hi))) {
      const double pad = std::max(std::abs(hi) * 0.05, 1e-12);
      lo -= pad;
      hi += pad;
    }
  }
};

}  // namespace

std::string svg_sparkline(const std::vector<double>& values, bool highlight_last, int width,
                          int height) {
  Range1 r;
  for (double v : values) r.add(v);
  r.settle();
  const double pad = 3;
  const std::size_t n = values.size();
  auto px = [&](std::size_t i) {
    return n <= 1 ? width / 2.0 : pad + (width - 2 * pad) * i / double(n - 1);
  };
  auto py = [&](double v) {
    return height - pad - (v - r.lo) / (r.hi - r.lo) * (height - 2 * pad);
  };
  std::ostringstream o;
  o << "<svg class=\"spark\" xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 " << width << ' '
    << height << "\" width=\"" << width << "\" height=\"" << height
    << "\" role=\"img\" aria-label=\"trend\">";
  o << "<path fill=\"none\" stroke=\"#0072b2\" stroke-width=\"1.5\" d=\"";
  bool pen = false;
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(values[i])) {
      pen = false;
      continue;
    }
    o << (pen ? 'L' : 'M') << num(px(i)) << ' ' << num(py(values[i])) << ' ';
    pen = true;
  }
  o << "\"/>";
  if (n > 0 && std::isfinite(values[n - 1]))
    o << "<circle cx=\"" << num(px(n - 1)) << "\" cy=\"" << num(py(values[n - 1]))
      << "\" r=\"2.5\" fill=\"" << (highlight_last ? "#c0392b" : "#0072b2") << "\"/>";
  o << "</svg>";
  return o.str();
}

}  // namespace softik::report
