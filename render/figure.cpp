// The plot generator: ranges, ticks, series as pixel polylines, and the two layouts.
//
// [SECTION] ranges and ticks
// [SECTION] series to polylines (gaps, column decimation, simplification)
// [SECTION] axes (grid, frame, tick labels, series)
// [SECTION] legends
// [SECTION] layout_plot (standalone)
// [SECTION] layout_panel (the frames' stack)
#include "render/figure.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace softik::render {

namespace {

constexpr float kTitleScale = 1.15f;

// [SECTION] ranges and ticks --------------------------------------------------------------------
struct Range {
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool valid() const { return lo <= hi; }
  double span() const { return hi - lo; }
};

double axis_value(double v, bool log) { return log ? (v > 0 ? std::log10(v) : NAN) : v; }

bool uses_log(const PlotSpec& spec) {
  if (spec.y_scale == YScale::Linear) return false;
  if (spec.y_scale == YScale::Log) return true;
  Range r;
  bool negative = false;
  for (const Series& s : spec.series)
    for (double v : s.y) {
      if (v > 0) r.add(std::log10(v));
      negative = negative || v < 0;
    }
  return !negative && r.valid() && r.span() > 2.0;
}

// How far (decades) a log axis reaches below a series' 10th percentile: round-off residues (an
// IK error of 1e-30 mm among 1e-15 ones) would otherwise stretch the axis over 15 decades of
// nothing. Values below the axis leave it at the bottom edge, as exact zeros do.
constexpr double kLogFloorDecades = 3.0;

// Range of the axis values of the series' points with x in [xa, xb]. On a log axis the low end is,
// per series, max(its smallest value, its 10th percentile - kLogFloorDecades).
Range data_range_y(const PlotSpec& spec, bool log, double xa = -HUGE_VAL, double xb = HUGE_VAL) {
  Range r;
  std::vector<double> v;
  for (const Series& s : spec.series) {
    v.clear();
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i)
      if (s.x[i] >= xa && s.x[i] <= xb) {
        const double a = axis_value(s.y[i], log);
        if (std::isfinite(a)) v.push_back(a);
      }
    if (v.empty()) continue;
    if (!log) {
      for (double a : v) r.add(a);
      continue;
    }
    auto p10 = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 10);
    std::nth_element(v.begin(), p10, v.end());
    const double floor = *p10 - kLogFloorDecades;
    r.add(std::max(*std::min_element(v.begin(), v.end()), floor));
    r.add(*std::max_element(v.begin(), v.end()));
  }
  return r;
}

Range data_range_x(const PlotSpec& spec) {
  Range r;
  for (const Series& s : spec.series)
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i)
      if (std::isfinite(s.y[i])) r.add(s.x[i]);
  return r;
}

// A usable axis range: log axes on whole decades, linear ones padded by 5 %; degenerate ranges
// widened so the scale is defined.
void settle(Range& r, bool log, bool pad = true) {
  if (!r.valid()) {
    r.lo = log ? -1 : 0;
    r.hi = log ? 0 : 1;
  }
  if (log) {
    r.lo = std::floor(r.lo + 1e-9);
    r.hi = std::ceil(r.hi - 1e-9);
    if (r.hi <= r.lo) r.hi = r.lo + 1;
    return;
  }
  if (r.span() <= 1e-12 * std::max(1.0, std::abs(r.hi))) {
    const double d = std::max(std::abs(r.hi) * 0.05, 1e-9);
    r.lo -= d;
    r.hi += d;
  } else if (pad) {
    const double d = 0.05 * r.span();
    r.lo -= d;
    r.hi += d;
  }
}

// Room at both ends of a y range of an area `h` px tall for a tick label centred on its tick
// (0.6 text heights), so the extreme ticks' labels do not reach past the area.
void pad_for_labels(Range& r, float h, float t) {
  const double k = std::min(0.3, 0.6 * t / std::max(1.0, static_cast<double>(h) - 1.2 * t));
  const double span = r.span();
  r.lo -= k * span;
  r.hi += k * span;
}

std::string log_tick_text(int e) {
  static const char* plain[] = {"0.01", "0.1", "1", "10", "100", "1000"};
  if (e >= -2 && e <= 3) return plain[e + 2];
  return "1e" + std::to_string(e);
}

// Decade ticks of a log axis (exponents): multiples of a step of 1, 2, 3, 5 or 10 decades, the
// smallest that leaves at most `target` + 1.
std::vector<double> log_ticks(double lo, double hi, int target) {
  std::vector<double> out;
  const int e0 = static_cast<int>(std::ceil(lo - 1e-9)),
            e1 = static_cast<int>(std::floor(hi + 1e-9));
  for (int step : {1, 2, 3, 5, 10, 20, 50}) {
    out.clear();
    for (int e = e0; e <= e1; ++e)
      if (((e % step) + step) % step == 0) out.push_back(e);
    if (static_cast<int>(out.size()) <= std::max(target, 1) + 1) break;
  }
  return out;
}

std::vector<double> axis_ticks(const Range& r, bool log, int target) {
  return log ? log_ticks(r.lo, r.hi, target) : nice_ticks(r.lo, r.hi, target);
}

std::string axis_tick_text(double v, bool log, const std::vector<double>& ticks) {
  if (log) return log_tick_text(static_cast<int>(std::lround(v)));
  return tick_text(v, ticks.size() > 1 ? ticks[1] - ticks[0] : 1.0);
}

// [SECTION] series to polylines -----------------------------------------------------------------
// At most the lowest and highest point of each pixel column, in their order (x must grow).
void decimate_columns(std::vector<Eigen::Vector2f>& pts) {
  if (pts.size() < 8) return;
  std::vector<Eigen::Vector2f> out;
  out.reserve(pts.size());
  std::size_t i = 0;
  while (i < pts.size()) {
    const float col = std::floor(pts[i].x());
    std::size_t j = i, lo = i, hi = i;
    bool monotone = true;
    for (; j < pts.size() && std::floor(pts[j].x()) == col; ++j) {
      if (pts[j].y() < pts[lo].y()) lo = j;
      if (pts[j].y() > pts[hi].y()) hi = j;
      if (j > i && pts[j].x() < pts[j - 1].x()) monotone = false;
    }
    if (j == i) ++j;
    if (!monotone || j - i <= 2) {
      out.insert(out.end(), pts.begin() + static_cast<std::ptrdiff_t>(i),
                 pts.begin() + static_cast<std::ptrdiff_t>(j));
    } else {
      out.push_back(pts[std::min(lo, hi)]);
      if (lo != hi) out.push_back(pts[std::max(lo, hi)]);
    }
    i = j;
  }
  pts.swap(out);
}

// Ramer-Douglas-Peucker against the segments (not the lines), so spikes and turns are kept.
void simplify(std::vector<Eigen::Vector2f>& pts, float tol) {
  const std::size_t n = pts.size();
  if (n < 3) return;
  std::vector<char> keep(n, 0);
  keep[0] = keep[n - 1] = 1;
  std::vector<std::pair<std::size_t, std::size_t>> stack{{0, n - 1}};
  while (!stack.empty()) {
    const auto [a, b] = stack.back();
    stack.pop_back();
    if (b <= a + 1) continue;
    const Eigen::Vector2f d = pts[b] - pts[a];
    const float len2 = d.squaredNorm();
    float worst = -1;
    std::size_t at = a;
    for (std::size_t k = a + 1; k < b; ++k) {
      const Eigen::Vector2f e = pts[k] - pts[a];
      const float u = len2 > 0 ? std::clamp(e.dot(d) / len2, 0.0f, 1.0f) : 0.0f;
      const float d2 = (e - u * d).squaredNorm();
      if (d2 > worst) {
        worst = d2;
        at = k;
      }
    }
    if (worst > tol * tol) {
      keep[at] = 1;
      stack.push_back({a, at});
      stack.push_back({at, b});
    }
  }
  std::size_t w = 0;
  for (std::size_t k = 0; k < n; ++k)
    if (keep[k]) pts[w++] = pts[k];
  pts.resize(w);
}

// The series as pixel polylines of `axes` (one per run of finite points), thinned to what the
// pixels show. Points far outside the area are clamped (the clip hides them).
void add_series(Figure& fig, int axes_index, const Series& s, float line_scale, bool monotone_x) {
  const Axes& ax = fig.axes[axes_index];
  std::vector<Eigen::Vector2f> run;
  auto flush = [&] {
    if (run.size() >= 2) {
      if (monotone_x) decimate_columns(run);
      simplify(run, 0.1f);
      fig.lines.push_back({run, s.color, s.width * line_scale, s.dash * line_scale, axes_index});
    } else if (run.size() == 1) {  // an isolated point: a short tick so it shows
      fig.lines.push_back({{run[0] - Eigen::Vector2f(0.8f, 0), run[0] + Eigen::Vector2f(0.8f, 0)},
                           s.color,
                           s.width * line_scale,
                           0,
                           axes_index});
    }
    run.clear();
  };
  const float big = 4 * std::max(fig.width, fig.height) + 1000;
  for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
    // On a log axis, values <= 0 (an exact zero error) sit on the bottom edge.
    const double y = ax.log_y && s.y[i] <= 0 ? ax.y0 : axis_value(s.y[i], ax.log_y);
    if (!std::isfinite(s.x[i]) || !std::isfinite(y)) {
      flush();
      continue;
    }
    run.emplace_back(std::clamp(ax.px(s.x[i]), -big, big), std::clamp(ax.py(y), -big, big));
  }
  flush();
}

// [SECTION] axes --------------------------------------------------------------------------------
struct AxesText {
  bool x_ticks = true;  // tick labels under the area
  bool y_ticks = true;
  std::string x_unit_suffix;  // appended to the last x tick ("s") when there is no x label
};

// Grid, frame and series of axes `index` (already in fig.axes), tick labels through `layout`.
void draw_axes(Figure& fig, int index, const PlotSpec& spec, const std::vector<double>& xticks,
               const std::vector<double>& yticks, const Theme& th, float t, TextLayout& layout,
               const AxesText& opt) {
  const Axes ax = fig.axes[index];
  const Rect& a = ax.area;
  for (double v : yticks) {
    const float y = std::round(ax.py(v)) + 0.5f;
    if (y < a.y0 || y > a.y1) continue;
    fig.lines.push_back({{{a.x0, y}, {a.x1, y}}, th.plot_grid, 1.0f, 0, -1});
  }
  for (double v : xticks) {
    const float x = std::round(ax.px(v)) + 0.5f;
    if (x < a.x0 || x > a.x1) continue;
    fig.lines.push_back({{{x, a.y0}, {x, a.y1}}, th.plot_grid, 1.0f, 0, -1});
  }
  for (const Series& s : spec.series) add_series(fig, index, s, th.line_scale, spec.time_axis);
  fig.lines.push_back({{{a.x0, a.y0}, {a.x1, a.y0}, {a.x1, a.y1}, {a.x0, a.y1}, {a.x0, a.y0}},
                       th.plot_frame,
                       1.0f,
                       0,
                       -1});
  layout.block(a);
  // Tick labels: y right-aligned left of the area, x centred under it; a label that does not fit
  // is dropped (its grid line stays).
  if (opt.y_ticks)
    for (double v : yticks) {
      layout.place({axis_tick_text(v, ax.log_y, yticks),
                    t,
                    0,
                    {{a.x0 - 0.35f * t, ax.py(v), 1.0f, 0.5f}},
                    th.muted,
                    TextKind::TickLabel});
    }
  if (opt.x_ticks)
    for (std::size_t i = 0; i < xticks.size(); ++i) {
      std::string s = tick_text(xticks[i], xticks.size() > 1 ? xticks[1] - xticks[0] : 1.0);
      if (i + 1 == xticks.size() && !opt.x_unit_suffix.empty()) s += " " + opt.x_unit_suffix;
      layout.place({s,
                    t,
                    0,
                    {{ax.px(xticks[i]), a.y1 + 0.25f * t, 0.5f, 0.0f}},
                    th.muted,
                    TextKind::TickLabel});
    }
}

std::string with_unit(const std::string& label, const std::string& unit) {
  return unit.empty() ? label : label + " [" + unit + "]";
}

// [SECTION] legends -----------------------------------------------------------------------------
struct LegendEntry {
  std::string label;
  Color color;
  float dash = 0, width = 1.6f;
};

std::vector<LegendEntry> legend_entries(const PlotSpec& spec, bool skip_segment_series) {
  std::vector<LegendEntry> out;
  for (const Series& s : spec.series)
    if (!s.label.empty() && !(skip_segment_series && s.in_segment_legend))
      out.push_back({s.label, s.color, s.dash, s.width});
  return out;
}

float swatch_len(float t) { return std::round(1.5f * t); }
float entry_width(const TextMetrics& m, const LegendEntry& e, float t) {
  return swatch_len(t) + 0.35f * t + std::ceil(m.width(e.label, t));
}
float row_width(const TextMetrics& m, const std::vector<LegendEntry>& es, float t) {
  float w = 0;
  for (std::size_t i = 0; i < es.size(); ++i) w += entry_width(m, es[i], t) + (i ? 0.9f * t : 0.0f);
  return w;
}

// One legend entry with its swatch at (x, y_top): the text through the layout (false when it does
// not fit: nothing is added).
bool place_entry(Figure& fig, TextLayout& layout, const LegendEntry& e, float x, float y, float t,
                 const Theme& th) {
  const float sw = swatch_len(t);
  const Rect swatch{x, y + 0.2f * t, x + sw, y + 0.8f * t};
  if (!layout.fits(swatch)) return false;
  const TextItem* item =
      layout.place({e.label, t, 0, {{x + sw + 0.35f * t, y, 0, 0}}, th.ink, TextKind::Legend});
  if (!item) return false;
  const float my = std::round(y + 0.55f * t) + 0.5f;
  fig.lines.push_back({{{x, my}, {x + sw, my}},
                       e.color,
                       std::max(2.0f, e.width * 1.25f) * th.line_scale,
                       e.dash * th.line_scale,
                       -1});
  layout.block(swatch);
  return true;
}

// A row of entries from x0 (left-aligned) or ending at x1 (right-aligned when x0 < 0).
int place_row(Figure& fig, TextLayout& layout, const std::vector<LegendEntry>& es, float x, float y,
              float t, const Theme& th) {
  int placed = 0;
  for (const LegendEntry& e : es) {
    if (place_entry(fig, layout, e, x, y, t, th)) ++placed;
    x += entry_width(layout.metrics(), e, t) + 0.9f * t;
  }
  return placed;
}

// The figure's own background and the theme.
Figure start_figure(float width, float height, const FigureStyle& style, const Theme& th) {
  Figure fig;
  fig.width = width;
  fig.height = height;
  fig.background = style.transparent ? Color{0, 0, 0, 0} : th.background;
  if (!style.transparent) fig.fills.push_back({{0, 0, width, height}, th.background});
  return fig;
}

// Whether the first half's extent flattens the second half (steady zoom warranted).
bool transient_flattens(const PlotSpec& spec, double t_mid) {
  const Range all = data_range_y(spec, false), late = data_range_y(spec, false, t_mid);
  return all.valid() && late.valid() && late.span() > 0 && all.span() > 4.0 * late.span();
}

}  // namespace

std::vector<double> nice_ticks(double lo, double hi, int target) {
  std::vector<double> out;
  if (!(hi > lo) || target < 1) return out;
  const double raw = (hi - lo) / target;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  // The 1-2-5 steps from the first at least `raw`, smaller ones while fewer than two ticks fit.
  const double steps[] = {10 * p, 5 * p, 2 * p, p, 0.5 * p, 0.2 * p, 0.1 * p};
  int first = 0;
  for (int k = 3; k >= 0; --k)
    if (steps[k] >= raw) {
      first = k;
      break;
    }
  for (int k = first; k < 7; ++k) {
    const double step = steps[k];
    out.clear();
    for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + step * 1e-9; v += step)
      out.push_back(std::abs(v) < step * 1e-9 ? 0.0 : v);
    if (out.size() >= 2) break;
  }
  return out;
}

std::string tick_text(double v, double step) {
  char buf[32];
  if (std::abs(v) < std::abs(step) * 1e-6) return "0";
  const double a = std::abs(v);
  if (a < 1e-3 || a >= 1e6) {
    std::snprintf(buf, sizeof buf, "%.2g", v);
    return buf;
  }
  const int decimals =
      step >= 1 ? 0 : std::min(6, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

// [SECTION] layout_plot -------------------------------------------------------------------------
Figure layout_plot(const PlotSpec& spec, float W, float H, const FigureStyle& style,
                   const TextMetrics& metrics) {
  const Theme& th = style.theme ? *style.theme : theme_or_light("light");
  const float t = std::round(style.text_px), tt = std::round(style.text_px * kTitleScale);
  Figure fig = start_figure(W, H, style, th);
  fig.title = spec.title;
  const float m = std::round(0.7f * t);
  TextLayout layout(metrics, {0, 0, W, H}, std::max(2.0f, 0.25f * t));

  const bool log = uses_log(spec);
  Range xr = spec.time_axis ? data_range_x(spec) : Range{};
  if (!spec.time_axis)
    for (const Series& s : spec.series)
      for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i)
        if (std::isfinite(s.y[i])) xr.add(s.x[i]);
  Range yr = data_range_y(spec, log);
  bool equal = spec.equal_aspect;
  if (equal && xr.valid() && yr.valid() &&
      std::min(xr.span(), yr.span()) < std::max(xr.span(), yr.span()) / 6.0)
    equal = false;
  const std::string title =
      spec.title + (spec.equal_aspect && !equal ? " (axes not to scale)" : "");

  // Title, then the legend as a row under it when the row fits the width, else as a column.
  float top = m;
  if (!title.empty() &&
      layout.place({title, tt, t, {{m, top, 0, 0}}, th.ink, TextKind::PlotTitle, false, W - 2 * m}))
    top += tt + 0.45f * t;
  const std::vector<LegendEntry> legend =
      spec.series.size() > 1 ? legend_entries(spec, false) : std::vector<LegendEntry>{};
  float legend_col_w = 0;
  for (const LegendEntry& e : legend)
    legend_col_w = std::max(legend_col_w, entry_width(metrics, e, t));
  const bool legend_row = !legend.empty() && row_width(metrics, legend, t) <= W - 2 * m - 3 * t;
  const float legend_top = top;
  if (legend_row) top += 1.4f * t;

  const double t_mid = xr.valid() ? 0.5 * (xr.lo + xr.hi) : 0;
  const bool zoom =
      spec.steady_zoom && spec.time_axis && !log && xr.valid() && transient_flattens(spec, t_mid);
  if (zoom) top += 1.3f * t;  // the panels' captions

  // Margins from the tick labels' widths (estimated with the final ticks of a first guess).
  settle(yr, log);
  settle(xr, false, !spec.time_axis);
  const float bottom = m + t + 0.5f * t + t + 0.3f * t;
  const float guess_h = H - top - bottom;
  pad_for_labels(yr, guess_h, t);
  const int ytarget = std::clamp(static_cast<int>(guess_h / (2.6f * t)), 2, 7);
  std::vector<double> yticks = axis_ticks(yr, log, ytarget);
  auto tick_col_width = [&](const std::vector<double>& ticks, bool lg) {
    float w = 0;
    for (double v : ticks)
      w = std::max(w, std::ceil(metrics.width(axis_tick_text(v, lg, ticks), t)));
    return w;
  };
  const float left = m + t + 0.6f * t + tick_col_width(yticks, log) + 0.35f * t;
  const float right = legend_row || legend.empty() ? m + 1.2f * t : m + legend_col_w + 1.0f * t;
  Rect area{std::round(left), std::round(top), std::round(W - right), std::round(H - bottom)};
  if (area.width() < 4 * t || area.height() < 3 * t) {
    fig.notes.push_back("plot \"" + spec.stem + "\" does not fit " +
                        std::to_string(static_cast<int>(W)) + "x" +
                        std::to_string(static_cast<int>(H)));
    fig.texts = layout.take();
    return fig;
  }

  // Axes: one, or the whole run and its steady half side by side.
  struct Panel {
    Rect area;
    Range xr, yr;
    std::string caption;
  };
  std::vector<Panel> panels;
  if (zoom) {
    Range late = data_range_y(spec, false, t_mid);
    settle(late, false);
    pad_for_labels(late, guess_h, t);
    const std::vector<double> lt = nice_ticks(late.lo, late.hi, ytarget);
    const float gap = 1.2f * t + tick_col_width(lt, false);
    const float main_w = std::round((area.width() - gap) * 0.6f);
    panels.push_back({{area.x0, area.y0, area.x0 + main_w, area.y1}, xr, yr, "whole run"});
    Range zx{t_mid, xr.hi};
    char cap[64];
    std::snprintf(cap, sizeof cap, "steady state, t >= %.3g s", t_mid);
    panels.push_back(
        {{area.x0 + main_w + std::round(gap), area.y0, area.x1, area.y1}, zx, late, cap});
  } else {
    panels.push_back({area, xr, yr, ""});
  }
  for (auto& p : panels) {
    if (equal) {
      // One data unit the same length on both axes: grow the narrower range about its centre.
      const double s = std::max(p.xr.span() / p.area.width(), p.yr.span() / p.area.height());
      const double cx = 0.5 * (p.xr.lo + p.xr.hi), cy = 0.5 * (p.yr.lo + p.yr.hi);
      p.xr = {cx - 0.5 * s * p.area.width(), cx + 0.5 * s * p.area.width()};
      p.yr = {cy - 0.5 * s * p.area.height(), cy + 0.5 * s * p.area.height()};
    }
  }
  // Texts outside the plot areas first (they have priority over tick labels).
  const std::string y_text = with_unit(spec.y_label, spec.y_unit),
                    x_text = with_unit(spec.x_label, spec.x_unit);
  layout.place({y_text,
                t,
                std::round(0.8f * t),
                {{m, 0.5f * (area.y0 + area.y1), 0, 0.5f}},
                th.ink,
                TextKind::AxisLabel,
                true,
                area.height()});
  layout.place({x_text,
                t,
                std::round(0.8f * t),
                {{0.5f * (area.x0 + area.x1), H - m, 0.5f, 1.0f}},
                th.ink,
                TextKind::AxisLabel,
                false,
                area.width()});
  for (const Panel& p : panels)
    if (!p.caption.empty())
      layout.place({p.caption,
                    t,
                    0,
                    {{p.area.x0, p.area.y0 - 0.25f * t, 0, 1.0f}},
                    th.muted,
                    TextKind::Legend});
  // Legend: the row under the title (left-aligned with the plot area), or a column on the right.
  int legend_placed = 0;
  if (legend_row) {
    legend_placed = place_row(fig, layout, legend, area.x0, legend_top, t, th);
  } else {
    float y = area.y0;
    for (const LegendEntry& e : legend) {
      legend_placed += place_entry(fig, layout, e, area.x1 + 1.0f * t, y, t, th);
      y += 1.35f * t;
    }
  }
  if (legend_placed < static_cast<int>(legend.size()))
    fig.notes.push_back("plot \"" + spec.stem +
                        "\": " + std::to_string(legend.size() - legend_placed) +
                        " legend entries left out (no room)");
  for (const Panel& p : panels) {
    Axes ax;
    ax.area = p.area;
    ax.x0 = p.xr.lo;
    ax.x1 = p.xr.hi;
    ax.y0 = p.yr.lo;
    ax.y1 = p.yr.hi;
    ax.log_y = log;
    ax.time_axis = spec.time_axis;
    fig.axes.push_back(ax);
    const int xtarget = std::clamp(static_cast<int>(p.area.width() / (5.5f * t)), 2, 10);
    const std::vector<double> xt = nice_ticks(p.xr.lo, p.xr.hi, xtarget);
    const std::vector<double> yt = &p == &panels.front() ? yticks : axis_ticks(p.yr, log, ytarget);
    draw_axes(fig, static_cast<int>(fig.axes.size()) - 1, spec, xt, yt, th, t, layout, {});
  }
  fig.texts = layout.take();
  return fig;
}

// [SECTION] layout_panel ------------------------------------------------------------------------
Figure layout_panel(const std::vector<const PlotSpec*>& plots, double t0, double t1, float W,
                    float H, const FigureStyle& style, const TextMetrics& metrics) {
  const Theme& th = style.theme ? *style.theme : theme_or_light("light");
  Figure fig = start_figure(W, H, style, th);
  fig.title = "plot panel";
  if (plots.empty()) return fig;
  if (!(t1 > t0)) t1 = t0 + 1;
  // The size: the given one, or ~12 % smaller (not below 10 px), before plots are left out.
  const float m_pad = 0.5f;
  for (float t : {std::round(style.text_px), std::max(10.0f, std::round(style.text_px * 0.88f))}) {
    const float m = std::round(m_pad * t);
    const float header = std::round(1.3f * t), xrow = std::round(1.35f * t),
                gap = std::round(0.45f * t);
    const float min_area = std::max(18.0f, 1.6f * t);
    for (std::size_t n = plots.size(); n >= 1; --n) {
      bool segments = false;
      for (std::size_t i = 0; i < n; ++i)
        for (const Series& s : plots[i]->series) segments = segments || s.in_segment_legend;
      const float legend_h = segments ? std::round(1.4f * t) : 0.0f;
      const float cell = (H - 2 * m - legend_h - xrow) / static_cast<float>(n);
      if (cell - header - gap < min_area) continue;
      if (W < 12 * t) break;

      // It fits with n plots at size t.
      TextLayout layout(metrics, {0, 0, W, H}, std::max(2.0f, 0.2f * t));
      std::vector<bool> logs(n);
      std::vector<Range> yrs(n);
      std::vector<std::vector<double>> yticks(n);
      const int ytarget = std::clamp(static_cast<int>((cell - header - gap) / (1.9f * t)), 2, 5);
      float tick_w = 0;
      for (std::size_t i = 0; i < n; ++i) {
        logs[i] = uses_log(*plots[i]);
        yrs[i] = data_range_y(*plots[i], logs[i]);
        settle(yrs[i], logs[i]);
        pad_for_labels(yrs[i], cell - header - gap, t);
        yticks[i] = axis_ticks(yrs[i], logs[i], ytarget);
        for (double v : yticks[i])
          tick_w =
              std::max(tick_w, std::ceil(metrics.width(axis_tick_text(v, logs[i], yticks[i]), t)));
      }
      const std::vector<double> tt =
          nice_ticks(t0, t1, std::clamp(static_cast<int>(W / (5.0f * t)), 2, 8));
      const float last_w =
          tt.empty() ? 0
                     : metrics.width(tick_text(tt.back(), tt.size() > 1 ? tt[1] - tt[0] : 1.0), t);
      const float x0 = std::round(m + tick_w + 0.4f * t),
                  x1 = std::round(W - m - std::max(0.6f * t, 0.5f * last_w));
      if (x1 - x0 < 6 * t) break;

      // One legend for the per-segment series, on top.
      float y = m;
      if (segments) {
        std::vector<LegendEntry> seg;
        for (const Series& s : plots[0]->series)
          if (s.in_segment_legend) seg.push_back({s.label, s.color, s.dash, s.width});
        if (seg.empty())
          for (std::size_t i = 0; i < n && seg.empty(); ++i)
            for (const Series& s : plots[i]->series)
              if (s.in_segment_legend) seg.push_back({s.label, s.color, s.dash, s.width});
        // Too narrow for "seg 1 ... seg N": "seg 1", "2", ... "N" (a legend missing its last
        // segments would leave colours unexplained; still too wide: from the panel's left edge,
        // then down to 3/4 of the text size).
        if (seg.size() > 1 && row_width(metrics, seg, t) > W - m - x0)
          for (std::size_t k = 1; k < seg.size(); ++k) seg[k].label = std::to_string(k + 1);
        const float seg_x = row_width(metrics, seg, t) > W - m - x0 ? m : x0;
        const float seg_t =
            std::max(0.75f * t, std::min(t, t * (W - m - seg_x) / row_width(metrics, seg, t)));
        if (place_row(fig, layout, seg, seg_x, y + 0.5f * (t - seg_t), seg_t, th) <
            static_cast<int>(seg.size()))
          fig.notes.push_back("plot panel: the segment legend does not fit");
        y += legend_h;
      }
      for (std::size_t i = 0; i < n; ++i) {
        const PlotSpec& p = *plots[i];
        const float cy = y + cell * static_cast<float>(i);
        Axes ax;
        ax.area = {x0, std::round(cy + header), x1, std::round(cy + cell - gap)};
        ax.x0 = t0;
        ax.x1 = t1;
        ax.y0 = yrs[i].lo;
        ax.y1 = yrs[i].hi;
        ax.log_y = logs[i];
        fig.axes.push_back(ax);
        // Header: the short title with its unit, the plot's own legend right-aligned after it.
        const std::string head =
            with_unit(p.short_title.empty() ? p.title : p.short_title, p.y_unit);
        const TextItem* h = layout.place(
            {head, t, 0, {{x0, cy, 0, 0}}, th.ink, TextKind::PlotTitle, false, x1 - x0});
        const std::vector<LegendEntry> own = legend_entries(p, true);
        if (!own.empty()) {
          const float lw = row_width(metrics, own, t);
          const float lx = x1 - lw;
          if (!h || lx > h->box.x1 + t) {
            place_row(fig, layout, own, lx, cy, t, th);  // entries without room are left out
          }
        }
        const bool last = i + 1 == n;
        AxesText opt;
        opt.x_ticks = last;
        if (last) {
          // The time axis' label under the y tick column, else at the right end of the tick row
          // (where it takes the last tick label's place).
          const float ly = ax.area.y1 + 0.25f * t;
          layout.place({"t [s]",
                        t,
                        0,
                        {{x0 - 0.4f * t, ly, 1.0f, 0.0f}, {x1 + 0.5f * last_w, ly, 1.0f, 0.0f}},
                        th.ink,
                        TextKind::AxisLabel});
        }
        draw_axes(fig, static_cast<int>(fig.axes.size()) - 1, p, tt, yticks[i], th, t, layout, opt);
      }
      if (n < plots.size()) {
        std::string left_out;
        for (std::size_t i = n; i < plots.size(); ++i)
          left_out += (left_out.empty() ? "" : ", ") + plots[i]->stem;
        fig.notes.push_back("plot panel: " + std::to_string(static_cast<int>(W)) + "x" +
                            std::to_string(static_cast<int>(H)) + " px holds " + std::to_string(n) +
                            " of " + std::to_string(plots.size()) +
                            " plots (left out: " + left_out + "; plots/ has them all)");
      }
      fig.texts = layout.take();
      return fig;
    }
  }
  fig.notes.push_back("plot panel: " + std::to_string(static_cast<int>(W)) + "x" +
                      std::to_string(static_cast<int>(H)) +
                      " px is too small for any plot (plots/ has them all)");
  return fig;
}

}  // namespace softik::render
