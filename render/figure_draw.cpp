// Figures and texts with ImGui draw lists.
#include "render/figure_draw.hpp"

#include <imgui.h>

#include <algorithm>
#include <cmath>

namespace softik::render {

namespace {

ImU32 to_u32(const Color& c) {
  auto b = [](float v) {
    return static_cast<int>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
  };
  return IM_COL32(b(c.r), b(c.g), b(c.b), b(c.a));
}

// Dashes of `dash` px and gaps of the same length along the polyline (the pattern runs on across
// vertices). The phase is kept within one period, so long lines cannot stall on rounding.
void dashed_polyline(ImDrawList* dl, const std::vector<ImVec2>& pts, ImU32 col, float thick,
                     float dash) {
  if (!(dash > 0.05f)) {
    dl->AddPolyline(pts.data(), static_cast<int>(pts.size()), col, ImDrawFlags_None, thick);
    return;
  }
  double phase = 0;  // in [0, 2 dash): on while below dash
  for (std::size_t i = 1; i < pts.size(); ++i) {
    const double ax = pts[i - 1].x, ay = pts[i - 1].y, bx = pts[i].x, by = pts[i].y;
    const double len = std::hypot(bx - ax, by - ay);
    if (!(len > 0)) continue;
    double s = 0;
    while (s < len) {
      const bool on = phase < dash;
      const double step = std::min((on ? dash : 2.0 * dash) - phase, len - s);
      if (on) {
        const double s1 = s + step;
        dl->AddLine(ImVec2(static_cast<float>(ax + (bx - ax) * s / len),
                           static_cast<float>(ay + (by - ay) * s / len)),
                    ImVec2(static_cast<float>(ax + (bx - ax) * s1 / len),
                           static_cast<float>(ay + (by - ay) * s1 / len)),
                    col, thick);
      }
      s += step;
      phase += step;
      if (phase >= 2.0 * dash - 1e-9)
        phase = 0;
      else if (on && phase >= dash - 1e-9)
        phase = dash;
    }
  }
}

// The vertices added since v0 as a DrawnText (clipped to the current clip rectangle).
void record_since(ImDrawList* dl, int v0, const TextItem& item, std::vector<DrawnText>* record) {
  if (!record || dl->VtxBuffer.Size == v0) return;
  DrawnText d{item.text, to_string(item.kind), 1e30f, 1e30f, -1e30f, -1e30f};
  for (int i = v0; i < dl->VtxBuffer.Size; ++i) {
    const ImVec2 p = dl->VtxBuffer[i].pos;
    d.x0 = std::min(d.x0, p.x);
    d.y0 = std::min(d.y0, p.y);
    d.x1 = std::max(d.x1, p.x);
    d.y1 = std::max(d.y1, p.y);
  }
  const ImVec2 c0 = dl->GetClipRectMin(), c1 = dl->GetClipRectMax();
  d.cut = d.x0 < c0.x - 0.5f || d.y0 < c0.y - 0.5f || d.x1 > c1.x + 0.5f || d.y1 > c1.y + 0.5f;
  d.x0 = std::max(d.x0, c0.x);
  d.y0 = std::max(d.y0, c0.y);
  d.x1 = std::min(d.x1, c1.x);
  d.y1 = std::min(d.y1, c1.y);
  if (d.x1 > d.x0 && d.y1 > d.y0) record->push_back(std::move(d));
}

}  // namespace

ImFont* FontTable::at(float px) const {
  if (fonts.empty()) return nullptr;
  const int want = static_cast<int>(std::lround(px));
  ImFont* best = fonts.front().second;
  int best_d = 1 << 30;
  for (const auto& [size, font] : fonts) {
    const int d = std::abs(size - want);
    if (d < best_d) {
      best_d = d;
      best = font;
    }
  }
  return best;
}

void collect_text_sizes(const Figure& fig, float scale, std::vector<int>& sizes) {
  for (const TextItem& t : fig.texts) sizes.push_back(static_cast<int>(std::lround(t.px * scale)));
}

void draw_text(ImDrawList* dl, const TextItem& item, const FontTable& fonts, float x, float y,
               float scale, std::vector<DrawnText>* record) {
  ImFont* font = fonts.at(item.px * scale);
  if (!font || item.text.empty()) return;
  const float px = std::round(item.px * scale);
  const int v0 = dl->VtxBuffer.Size;
  const float bx = x + item.box.x0 * scale, by = y + item.box.y0 * scale;
  if (!item.vertical) {
    dl->AddText(font, px, ImVec2(std::round(bx), std::round(by)), to_u32(item.color),
                item.text.c_str());
  } else {
    // Drawn level with its centre on the box's centre, then turned a quarter counter-clockwise
    // (reading bottom to top): (dx, dy) from the centre goes to (dy, -dx).
    const float w = font->CalcTextSizeA(px, 1e30f, 0.0f, item.text.c_str()).x;
    const float cx = std::round(bx + 0.5f * item.box.width() * scale),
                cy = std::round(by + 0.5f * item.box.height() * scale);
    // Level, the text may reach past the clip rectangle (whose glyphs ImGui would skip): no clip
    // while drawing it; the turned text lies inside its box.
    dl->PushClipRect(ImVec2(-1e5f, -1e5f), ImVec2(1e5f, 1e5f), false);
    dl->AddText(font, px, ImVec2(std::round(cx - 0.5f * w), std::round(cy - 0.5f * px)),
                to_u32(item.color), item.text.c_str());
    dl->PopClipRect();
    for (int i = v0; i < dl->VtxBuffer.Size; ++i) {
      ImVec2& p = dl->VtxBuffer[i].pos;
      const float dx = p.x - cx, dy = p.y - cy;
      p = ImVec2(cx + dy, cy - dx);
    }
  }
  record_since(dl, v0, item, record);
}

void draw_figure(ImDrawList* dl, const Figure& fig, const FontTable& fonts,
                 const FigureDrawOptions& o) {
  const float s = o.scale;
  auto P = [&](const Eigen::Vector2f& p) { return ImVec2(o.x + p.x() * s, o.y + p.y() * s); };
  if (o.part != FigurePart::Cursor) {
    for (const FigRect& r : fig.fills)
      if (r.fill.a > 0)
        dl->AddRectFilled(P({r.rect.x0, r.rect.y0}), P({r.rect.x1, r.rect.y1}), to_u32(r.fill));
    std::vector<ImVec2> pts;
    for (const FigLine& l : fig.lines) {
      if (l.points.size() < 2) continue;
      pts.clear();
      for (const auto& p : l.points) pts.push_back(P(p));
      const bool clip = l.clip >= 0 && l.clip < static_cast<int>(fig.axes.size());
      if (clip) {
        const Rect& a = fig.axes[l.clip].area;
        dl->PushClipRect(P({a.x0, a.y0}), P({a.x1, a.y1}), true);
      }
      if (l.dash > 0)
        dashed_polyline(dl, pts, to_u32(l.color), l.width * s, l.dash * s);
      else
        dl->AddPolyline(pts.data(), static_cast<int>(pts.size()), to_u32(l.color), ImDrawFlags_None,
                        l.width * s);
      if (clip) dl->PopClipRect();
    }
    for (const TextItem& t : fig.texts) draw_text(dl, t, fonts, o.x, o.y, s, o.record);
  }
  // Cursors last, each inside its plot area, where nothing is drawn after the series.
  if (o.part == FigurePart::Static || !std::isfinite(o.cursor_s)) return;
  for (const Axes& ax : fig.axes) {
    if (!ax.time_axis || o.cursor_s < ax.x0 || o.cursor_s > ax.x1) continue;
    const float x = o.x + ax.px(o.cursor_s) * s;
    const Rect& a = ax.area;
    dl->PushClipRect(P({a.x0 + 1, a.y0 + 1}), P({a.x1 - 1, a.y1 - 1}), true);
    dl->AddLine(ImVec2(x, o.y + a.y0 * s), ImVec2(x, o.y + a.y1 * s), to_u32(o.cursor), 1.5f * s);
    dl->PopClipRect();
  }
}

}  // namespace softik::render
