// Font metrics (a CPU-only ImGui font atlas of the embedded font) and the greedy layout pass.
#include "render/text_layout.hpp"

#include <imgui.h>
#include <stb/stb_truetype.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "assets/assets.hpp"

namespace softik::render {

Rect Rect::united(const Rect& o) const {
  if (empty()) return o;
  if (o.empty()) return *this;
  return {std::min(x0, o.x0), std::min(y0, o.y0), std::max(x1, o.x1), std::max(y1, o.y1)};
}

const unsigned short* text_glyph_ranges() {
  static const unsigned short ranges[] = {0x0020, 0x00FF, 0x0370, 0x03FF, 0x2026, 0x2026,
                                          0x2190, 0x21FF, 0x2200, 0x22FF, 0};
  return ranges;
}

const char* to_string(TextKind kind) {
  switch (kind) {
    case TextKind::Title:
      return "title";
    case TextKind::Time:
      return "time";
    case TextKind::Caption:
      return "caption";
    case TextKind::AxisLabel:
      return "axis label";
    case TextKind::TickLabel:
      return "tick label";
    case TextKind::PlotTitle:
      return "plot title";
    case TextKind::Legend:
      return "legend";
  }
  return "text";
}

// [metrics] ------------------------------------------------------------------------------------
struct TextMetrics::Atlas {
  ImFontAtlas atlas;
  ImFont* font = nullptr;
};

TextMetrics::TextMetrics() : atlas_(std::make_unique<Atlas>()) {
  const auto ttf = assets::find("assets/DejaVuSans.ttf");
  if (!ttf) throw std::runtime_error("embedded font assets/DejaVuSans.ttf is missing");
  ImFontConfig cfg;
  cfg.FontDataOwnedByAtlas = false;
  cfg.OversampleH = 1;
  cfg.OversampleV = 1;
  // ImGui reads but does not modify the data when it does not own it.
  atlas_->font = atlas_->atlas.AddFontFromMemoryTTF(const_cast<char*>(ttf->data()),
                                                    static_cast<int>(ttf->size()), 32.0f, &cfg,
                                                    text_glyph_ranges());
  if (!atlas_->font || !atlas_->atlas.Build())
    throw std::runtime_error("cannot build the font atlas");
  stbtt_fontinfo info;
  const auto* bytes = reinterpret_cast<const unsigned char*>(ttf->data());
  if (stbtt_InitFont(&info, bytes, stbtt_GetFontOffsetForIndex(bytes, 0))) {
    int asc = 0, desc = 0, gap = 0;
    stbtt_GetFontVMetrics(&info, &asc, &desc, &gap);
    const float per_unit_em = stbtt_ScaleForMappingEmToPixels(&info, 1.0f);  // 1 / unitsPerEm
    if (asc - desc > 0 && per_unit_em > 0) {
      ascent_ = static_cast<float>(asc) / static_cast<float>(asc - desc);
      line_per_em_ = static_cast<float>(asc - desc) * per_unit_em;
    }
  }
}

TextMetrics::~TextMetrics() = default;

const TextMetrics& TextMetrics::embedded() {
  static const TextMetrics metrics;
  return metrics;
}

float TextMetrics::width(std::string_view text, float px) const {
  if (text.empty()) return 0.0f;
  return atlas_->font->CalcTextSizeA(px, 1e30f, 0.0f, text.data(), text.data() + text.size()).x;
}

std::string fit_text(const TextMetrics& m, const std::string& text, float px, float max_width) {
  if (m.width(text, px) <= max_width) return text;
  // Drop whole UTF-8 characters from the end until "text..." fits.
  std::string s = text;
  while (!s.empty()) {
    std::size_t cut = s.size() - 1;
    while (cut > 0 && (static_cast<unsigned char>(s[cut]) & 0xC0) == 0x80) --cut;
    s.erase(cut);
    while (!s.empty() && s.back() == ' ') s.pop_back();
    if (m.width(s + "...", px) <= max_width) return s + "...";
  }
  return m.width("...", px) <= max_width ? "..." : "";
}

// [coverage] -----------------------------------------------------------------------------------
CoverageMask::CoverageMask(const Rect& bounds, float cell)
    : bounds_(bounds), cell_(std::max(cell, 1.0f)) {
  nx_ = std::max(1, static_cast<int>(std::ceil(bounds.width() / cell_)));
  ny_ = std::max(1, static_cast<int>(std::ceil(bounds.height() / cell_)));
  cells_.assign(static_cast<std::size_t>(nx_) * ny_, 0);
}

void CoverageMask::add(const Rect& r) {
  if (cells_.empty() || r.empty()) return;
  const int i0 = std::max(0, static_cast<int>(std::floor((r.x0 - bounds_.x0) / cell_)));
  const int j0 = std::max(0, static_cast<int>(std::floor((r.y0 - bounds_.y0) / cell_)));
  const int i1 = std::min(nx_ - 1, static_cast<int>(std::floor((r.x1 - bounds_.x0) / cell_)));
  const int j1 = std::min(ny_ - 1, static_cast<int>(std::floor((r.y1 - bounds_.y0) / cell_)));
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i) {
      unsigned char& c = cells_[static_cast<std::size_t>(j) * nx_ + i];
      marked_ += c == 0;
      c = 1;
    }
}

void CoverageMask::add_capsule(float ax, float ay, float bx, float by, float r) {
  if (cells_.empty()) return;
  const Rect box{std::min(ax, bx) - r, std::min(ay, by) - r, std::max(ax, bx) + r,
                 std::max(ay, by) + r};
  const int i0 = std::max(0, static_cast<int>(std::floor((box.x0 - bounds_.x0) / cell_)));
  const int j0 = std::max(0, static_cast<int>(std::floor((box.y0 - bounds_.y0) / cell_)));
  const int i1 = std::min(nx_ - 1, static_cast<int>(std::floor((box.x1 - bounds_.x0) / cell_)));
  const int j1 = std::min(ny_ - 1, static_cast<int>(std::floor((box.y1 - bounds_.y0) / cell_)));
  const float dx = bx - ax, dy = by - ay, len2 = dx * dx + dy * dy;
  // A cell is touched when its centre is within r + half its diagonal of the segment.
  const float reach = r + 0.7072f * cell_;
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i) {
      const float cx = bounds_.x0 + (i + 0.5f) * cell_, cy = bounds_.y0 + (j + 0.5f) * cell_;
      const float u =
          len2 > 0 ? std::clamp(((cx - ax) * dx + (cy - ay) * dy) / len2, 0.0f, 1.0f) : 0.0f;
      const float ex = cx - ax - u * dx, ey = cy - ay - u * dy;
      if (ex * ex + ey * ey > reach * reach) continue;
      unsigned char& c = cells_[static_cast<std::size_t>(j) * nx_ + i];
      marked_ += c == 0;
      c = 1;
    }
}

bool CoverageMask::hits(const Rect& r) const {
  if (marked_ == 0 || r.empty()) return false;
  const int i0 = std::max(0, static_cast<int>(std::floor((r.x0 - bounds_.x0) / cell_)));
  const int j0 = std::max(0, static_cast<int>(std::floor((r.y0 - bounds_.y0) / cell_)));
  const int i1 = std::min(nx_ - 1, static_cast<int>(std::floor((r.x1 - bounds_.x0) / cell_)));
  const int j1 = std::min(ny_ - 1, static_cast<int>(std::floor((r.y1 - bounds_.y0) / cell_)));
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i)
      if (cells_[static_cast<std::size_t>(j) * nx_ + i]) return true;
  return false;
}

// [layout] -------------------------------------------------------------------------------------
TextLayout::TextLayout(const TextMetrics& metrics, const Rect& bounds, float gap)
    : metrics_(metrics), bounds_(bounds), gap_(gap) {}

Rect TextLayout::box_at(const Anchor& a, float w, float h) {
  const float x = std::round(a.x - a.ax * w), y = std::round(a.y - a.ay * h);
  return {x, y, x + w, y + h};
}

bool TextLayout::fits(const Rect& box) const {
  // 1.5 px inside the region: glyph quads may reach a pixel past the line box (descenders,
  // padding).
  if (!bounds_.grown(-1.5f).contains(box)) return false;
  const Rect padded = box.grown(gap_);
  for (const Rect& b : blocked_)
    if (padded.intersects(b)) return false;
  for (const TextItem& t : items_)
    if (padded.intersects(t.box)) return false;
  for (const CoverageMask* m : masks_)
    if (m->hits(box)) return false;
  return true;
}

const TextItem* TextLayout::place(const LabelRequest& r) {
  if (r.text.empty()) return nullptr;
  const float smallest = r.min_px > 0 ? std::min(r.min_px, r.px) : r.px;
  for (float px = std::round(r.px);; px = std::round(px * 0.88f)) {
    if (px < std::round(smallest)) px = std::round(smallest);
    const std::string text =
        std::isfinite(r.max_width) ? fit_text(metrics_, r.text, px, r.max_width) : r.text;
    if (!text.empty()) {
      const float w = metrics_.width(text, px);
      for (const Anchor& a : r.anchors) {
        const Rect box = r.vertical ? box_at(a, px, std::ceil(w)) : box_at(a, std::ceil(w), px);
        if (!fits(box)) continue;
        items_.push_back({text, box, px, r.color, r.kind, r.vertical});
        return &items_.back();
      }
    }
    if (px <= std::round(smallest)) break;
  }
  ++dropped_;
  return nullptr;
}

}  // namespace softik::render
