// Time-series plots drawn with ImGui draw lists (antialiased lines, embedded font).
#include "render/plot_panel.hpp"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace softik::render {

namespace {

ImU32 to_u32(const Color& c) {
  auto b = [](float v) { return static_cast<int>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); };
  return IM_COL32(b(c.r), b(c.g), b(c.b), b(c.a));
}

std::string tick_text(double v, double step) {
  char buf[32];
  const int decimals = step >= 1 ? 0 : std::min(6, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
  std::snprintf(buf, sizeof buf, "%.*f", decimals, std::abs(v) < step * 1e-6 ? 0.0 : v);
  return buf;
}

// A dashed polyline: dashes of `dash` px and gaps of the same length.
void dashed_polyline(ImDrawList* dl, const std::vector<ImVec2>& pts, ImU32 col, float thick, float dash) {
  float phase = 0;
  for (std::size_t i = 1; i < pts.size(); ++i) {
    ImVec2 a = pts[i - 1];
    const ImVec2 b = pts[i];
    float len = std::hypot(b.x - a.x, b.y - a.y);
    const float ux = len > 0 ? (b.x - a.x) / len : 0, uy = len > 0 ? (b.y - a.y) / len : 0;
    while (len > 0) {
      const bool on = std::fmod(phase, 2 * dash) < dash;
      const float left = dash - std::fmod(phase, dash);
      const float step = std::min(left, len);
      const ImVec2 e{a.x + ux * step, a.y + uy * step};
      if (on) dl->AddLine(a, e, col, thick);
      a = e;
      len -= step;
      phase += step;
    }
  }
}

// Thins a polyline whose x grows monotonically to at most two points per pixel column: the
// lowest and highest point of each column, in their original order. At plot resolution the drawn
// line covers (within a fraction of a pixel) the same pixels; thousands of samples become ~2 per
// column. Columns where x runs backwards are kept whole.
void decimate_columns(std::vector<ImVec2>& pts) {
  if (pts.size() < 8) return;
  std::vector<ImVec2> out;
  out.reserve(pts.size());
  std::size_t i = 0;
  while (i < pts.size()) {
    const float col = std::floor(pts[i].x);
    std::size_t j = i, lo = i, hi = i;
    bool monotone = true;
    for (; j < pts.size() && std::floor(pts[j].x) == col; ++j) {
      if (pts[j].y < pts[lo].y) lo = j;
      if (pts[j].y > pts[hi].y) hi = j;
      if (j > i && pts[j].x < pts[j - 1].x) monotone = false;
    }
    if (j == i) ++j;  // non-finite x: keep the point as it is
    if (!monotone || j - i <= 2) {
      out.insert(out.end(), pts.begin() + static_cast<std::ptrdiff_t>(i), pts.begin() + static_cast<std::ptrdiff_t>(j));
    } else {
      out.push_back(pts[std::min(lo, hi)]);
      if (lo != hi) out.push_back(pts[std::max(lo, hi)]);
    }
    i = j;
  }
  pts.swap(out);
}

// Drops points that lie within `tol` pixels of the chord of their neighbours (Ramer-Douglas-
// Peucker): a smooth curve of ~2 points per column needs only a few dozen; the drawn line moves
// by at most `tol` px (below what antialiasing at plot resolution shows).
void simplify(std::vector<ImVec2>& pts, float tol) {
  const std::size_t n = pts.size();
  if (n < 3) return;
  std::vector<char> keep(n, 0);
  keep[0] = keep[n - 1] = 1;
  std::vector<std::pair<std::size_t, std::size_t>> stack{{0, n - 1}};
  const float tol2 = tol * tol;
  while (!stack.empty()) {
    const auto [a, b] = stack.back();
    stack.pop_back();
    if (b <= a + 1) continue;
    const float dx = pts[b].x - pts[a].x, dy = pts[b].y - pts[a].y;
    const float len2 = dx * dx + dy * dy;
    float worst = -1;
    std::size_t at = a;
    for (std::size_t k = a + 1; k < b; ++k) {
      const float px = pts[k].x - pts[a].x, py = pts[k].y - pts[a].y;
      float d2;
      if (len2 <= 0) {
        d2 = px * px + py * py;
      } else {
        // Distance to the segment (not the infinite line), so spikes and turns are kept.
        const float u = std::clamp((px * dx + py * dy) / len2, 0.0f, 1.0f);
        const float ex = px - u * dx, ey = py - u * dy;
        d2 = ex * ex + ey * ey;
      }
      if (d2 > worst) { worst = d2; at = k; }
    }
    if (worst > tol2) {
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

}  // namespace

void add_text(ImDrawList* dl, ImFont* font, float px, float x, float y, unsigned color, const std::string& text,
              const char* kind, std::vector<DrawnText>* record) {
  const int v0 = dl->VtxBuffer.Size;
  dl->AddText(font, px, ImVec2(x, y), color, text.c_str());
  if (!record || dl->VtxBuffer.Size == v0) return;
  DrawnText d{text, kind, 1e30f, 1e30f, -1e30f, -1e30f};
  for (int i = v0; i < dl->VtxBuffer.Size; ++i) {
    const ImVec2 p = dl->VtxBuffer[i].pos;
    d.x0 = std::min(d.x0, p.x);
    d.y0 = std::min(d.y0, p.y);
    d.x1 = std::max(d.x1, p.x);
    d.y1 = std::max(d.y1, p.y);
  }
  // What the clip rectangle lets through.
  const ImVec2 c0 = dl->GetClipRectMin(), c1 = dl->GetClipRectMax();
  d.cut = d.x0 < c0.x - 0.5f || d.y0 < c0.y - 0.5f || d.x1 > c1.x + 0.5f || d.y1 > c1.y + 0.5f;
  d.x0 = std::max(d.x0, c0.x);
  d.y0 = std::max(d.y0, c0.y);
  d.x1 = std::min(d.x1, c1.x);
  d.y1 = std::min(d.y1, c1.y);
  if (d.x1 > d.x0 && d.y1 > d.y0) record->push_back(std::move(d));
}

std::vector<double> nice_ticks(double lo, double hi, int target) {
  std::vector<double> out;
  if (!(hi > lo) || target < 1) return out;
  const double raw = (hi - lo) / target;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10 * p;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw) { step = m * p; break; }
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + step * 1e-9; v += step) out.push_back(v);
  return out;
}

bool same_static_part(const PlotPanel& a, const PlotPanel& b) {
  auto same_color = [](const Color& x, const Color& y) { return x.r == y.r && x.g == y.g && x.b == y.b && x.a == y.a; };
  auto same_series = [&](const PlotSeries& x, const PlotSeries& y) {
    return x.label == y.label && same_color(x.color, y.color) && x.dashed == y.dashed && x.t_s == y.t_s &&
           x.value == y.value;
  };
  auto same_plot = [&](const Plot& x, const Plot& y) {
    return x.title == y.title && x.unit == y.unit &&
           std::equal(x.series.begin(), x.series.end(), y.series.begin(), y.series.end(), same_series);
  };
  return a.x == b.x && a.y == b.y && a.width == b.width && a.height == b.height && a.t0_s == b.t0_s &&
         a.t1_s == b.t1_s && std::equal(a.plots.begin(), a.plots.end(), b.plots.begin(), b.plots.end(), same_plot);
}

void draw_plot_panel(ImDrawList* dl, const PlotPanel& panel, const PanelFonts& fonts, PanelPart part) {
  const int n = static_cast<int>(panel.plots.size());
  if (n == 0) return;
  const float tp = fonts.text_px, hp = fonts.title_px;
  const ImU32 ink = IM_COL32(40, 40, 40, 255), faint = IM_COL32(225, 225, 222, 255),
              frame_col = IM_COL32(150, 150, 150, 255), cursor = IM_COL32(220, 30, 30, 200);
  const float cell_h = static_cast<float>(panel.height) / n;
  const double t0 = panel.t0_s, t1 = panel.t1_s;
  const std::vector<double> tticks = nice_ticks(t0, t1, 6);
  // Plot area inside cell i: room for the title above, y ticks left, t ticks below.
  auto area = [&](int i, ImVec2& lo, ImVec2& hi) {
    const float cx = static_cast<float>(panel.x), cy = panel.y + i * cell_h;
    const float cw = static_cast<float>(panel.width);
    lo = {cx + tp * 4.2f, cy + hp * 1.6f};
    hi = {cx + cw - tp * 1.0f, cy + cell_h - tp * 1.7f};
    return hi.x - lo.x >= 10 && hi.y - lo.y >= 10;
  };

  for (int i = 0; i < n && part != PanelPart::Cursor; ++i) {
    const Plot& plot = panel.plots[i];
    const float cy = panel.y + i * cell_h;
    ImVec2 lo, hi;
    if (!area(i, lo, hi)) continue;

    // Value range over all series (padded; flat series get +-1).
    double vmin = 1e300, vmax = -1e300;
    for (const auto& s : plot.series)
      for (float v : s.value)
        if (std::isfinite(v)) { vmin = std::min<double>(vmin, v); vmax = std::max<double>(vmax, v); }
    if (vmin > vmax) { vmin = 0; vmax = 1; }
    if (vmax - vmin < 1e-9 * std::max(1.0, std::abs(vmax))) { vmin -= 1; vmax += 1; }
    const double pad = 0.06 * (vmax - vmin);
    vmin -= pad;
    vmax += pad;
    auto X = [&](double t) { return static_cast<float>(lo.x + (t - t0) / (t1 - t0) * (hi.x - lo.x)); };
    auto Y = [&](double v) { return static_cast<float>(hi.y - (v - vmin) / (vmax - vmin) * (hi.y - lo.y)); };

    // Title with unit, grid, ticks.
    const std::string title = plot.title + " [" + plot.unit + "]";
    add_text(dl, fonts.title, hp, lo.x, cy + hp * 0.25f, ink, title, "panel", fonts.record);
    const std::vector<double> vticks = nice_ticks(vmin, vmax, 4);
    const double vstep = vticks.size() > 1 ? vticks[1] - vticks[0] : 1;
    for (double v : vticks) {
      dl->AddLine(ImVec2(lo.x, Y(v)), ImVec2(hi.x, Y(v)), faint, 1.0f);
      const std::string s = tick_text(v, vstep);
      const ImVec2 sz = fonts.text->CalcTextSizeA(tp, 1e9f, 0, s.c_str());
      add_text(dl, fonts.text, tp, lo.x - sz.x - tp * 0.4f, Y(v) - sz.y * 0.5f, ink, s, "panel", fonts.record);
    }
    const double tstep = tticks.size() > 1 ? tticks[1] - tticks[0] : 1;
    for (double t : tticks) {
      dl->AddLine(ImVec2(X(t), lo.y), ImVec2(X(t), hi.y), faint, 1.0f);
      const std::string s = tick_text(t, tstep) + (t == tticks.back() ? " s" : "");
      const ImVec2 sz = fonts.text->CalcTextSizeA(tp, 1e9f, 0, s.c_str());
      add_text(dl, fonts.text, tp, X(t) - sz.x * 0.5f, hi.y + tp * 0.25f, ink, s, "panel", fonts.record);
    }
    dl->AddRect(lo, hi, frame_col, 0, 0, 1.0f);

    // Series, clipped to the plot area.
    dl->PushClipRect(lo, hi, true);
    for (const auto& s : plot.series) {
      std::vector<ImVec2> pts;
      pts.reserve(s.t_s.size());
      for (std::size_t k = 0; k < s.t_s.size() && k < s.value.size(); ++k)
        if (std::isfinite(s.value[k])) pts.emplace_back(X(s.t_s[k]), Y(s.value[k]));
      if (pts.size() < 2) continue;
      decimate_columns(pts);
      simplify(pts, 0.1f);
      if (s.dashed) dashed_polyline(dl, pts, to_u32(s.color), 1.6f, 5.0f);
      else dl->AddPolyline(pts.data(), static_cast<int>(pts.size()), to_u32(s.color), ImDrawFlags_None, 1.6f);
    }
    dl->PopClipRect();

    // Legend, right-aligned on the title line.
    float lx = hi.x;
    for (auto it = plot.series.rbegin(); it != plot.series.rend(); ++it) {
      const ImVec2 sz = fonts.text->CalcTextSizeA(tp, 1e9f, 0, it->label.c_str());
      lx -= sz.x;
      const float ly = cy + hp * 0.3f;
      add_text(dl, fonts.text, tp, lx, ly, ink, it->label, "panel", fonts.record);
      lx -= tp * 1.8f;
      const float my = ly + sz.y * 0.55f;
      if (it->dashed) dashed_polyline(dl, {ImVec2(lx, my), ImVec2(lx + tp * 1.4f, my)}, to_u32(it->color), 2.0f, 3.0f);
      else dl->AddLine(ImVec2(lx, my), ImVec2(lx + tp * 1.4f, my), to_u32(it->color), 2.5f);
      lx -= tp * 0.8f;
    }
  }

  // Cursors, last: each is clipped to its plot area, where nothing is drawn after the series.
  if (part == PanelPart::Static || !std::isfinite(panel.cursor_s)) return;
  for (int i = 0; i < n; ++i) {
    ImVec2 lo, hi;
    if (!area(i, lo, hi)) continue;
    const float x = static_cast<float>(lo.x + (panel.cursor_s - t0) / (t1 - t0) * (hi.x - lo.x));
    dl->PushClipRect(lo, hi, true);
    dl->AddLine(ImVec2(x, lo.y), ImVec2(x, hi.y), cursor, 1.5f);
    dl->PopClipRect();
  }
}

}  // namespace softik::render
