#pragma once
// Text that cannot collide: the widths of the embedded font (DejaVu Sans) measured on the CPU
// exactly as Dear ImGui draws them, and a small greedy layout pass that places every text box of a
// region (a 3D view, a plot, the title strip) at the first of its candidate places where it stays
// inside the region and clear of every box placed before it and of blocked pixels (the robot's
// screen region), trying smaller sizes before dropping it. Pixels: x right, y down, origin
// top-left.
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "render/palette.hpp"

namespace softik::render {

struct Rect {
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  float width() const { return x1 - x0; }
  float height() const { return y1 - y0; }
  bool empty() const { return !(x1 > x0 && y1 > y0); }
  Rect grown(float d) const { return {x0 - d, y0 - d, x1 + d, y1 + d}; }
  bool intersects(const Rect& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
  bool contains(const Rect& o) const {
    return o.x0 >= x0 && o.y0 >= y0 && o.x1 <= x1 && o.y1 <= y1;
  }
  Rect united(const Rect& o) const;
};

// The embedded font's metrics, sizes in pixels as Dear ImGui takes them (the line height: ascent
// plus descent). Immutable after construction; safe to share between threads.
class TextMetrics {
 public:
  // The embedded assets/DejaVuSans.ttf (built once, on first use).
  static const TextMetrics& embedded();
  // Width of one line of UTF-8 text at `px` (the sum of the glyph advances, as
  // ImGui::CalcTextSize).
  float width(std::string_view text, float px) const;
  // Distance from the line box's top to the baseline at `px`.
  float ascent(float px) const { return ascent_ * px; }
  // The CSS font-size (em) whose line height is `px` (SVG text).
  float em(float px) const { return px / line_per_em_; }
  ~TextMetrics();

 private:
  TextMetrics();
  struct Atlas;
  std::unique_ptr<Atlas> atlas_;
  float ascent_ = 0.8f, line_per_em_ = 1.164f;
};

// The glyph ranges baked for text (Basic Latin, Latin-1, Greek, the ellipsis, arrows, maths),
// shared by the renderer's font atlas and TextMetrics so widths agree. Zero-terminated pairs.
const unsigned short* text_glyph_ranges();

// What a text is (tests tell axis labels from the rest; the renderer does not care).
enum class TextKind { Title, Time, Caption, AxisLabel, TickLabel, PlotTitle, Legend };
const char* to_string(TextKind kind);

// A placed text: its line box in pixels (integer top-left corner), size and colour. A vertical
// text reads bottom to top; its box is then `px` wide and as tall as the text is long.
struct TextItem {
  std::string text;
  Rect box;
  float px = 13;
  Color color;
  TextKind kind = TextKind::TickLabel;
  bool vertical = false;
};

// Pixels marked as taken, in cells of `cell` px over `bounds` (the robot's swept screen region).
class CoverageMask {
 public:
  CoverageMask() = default;
  CoverageMask(const Rect& bounds, float cell);
  void add(const Rect& r);
  // The cells a capsule (segment a-b swept by a disc of radius r px) touches.
  void add_capsule(float ax, float ay, float bx, float by, float r);
  bool hits(const Rect& r) const;
  bool empty() const { return marked_ == 0; }

 private:
  Rect bounds_;
  float cell_ = 4;
  int nx_ = 0, ny_ = 0, marked_ = 0;
  std::vector<unsigned char> cells_;
};

// A place for a text: the point (x, y) and where on the box it sits, (ax, ay) in 0..1 of the box
// (0, 0: its top-left corner at the point; 0.5, 0.5: centred; 1, 0.5: right-aligned, centred).
struct Anchor {
  float x = 0, y = 0, ax = 0, ay = 0;
};

struct LabelRequest {
  std::string text;
  float px = 13;                // preferred size
  float min_px = 0;             // smallest size before dropping it (0: px, no shrinking)
  std::vector<Anchor> anchors;  // candidates, best first
  Color color;
  TextKind kind = TextKind::TickLabel;
  bool vertical = false;
  // Longer texts are shortened with "..." to fit (titles); infinity: never shortened.
  float max_width = std::numeric_limits<float>::infinity();
};

class TextLayout {
 public:
  // Texts stay inside `bounds` (1.5 px in) and at least `gap` px from each other.
  TextLayout(const TextMetrics& metrics, const Rect& bounds, float gap = 2.0f);
  // Nothing is placed over r (a plot area, another region's text).
  void block(const Rect& r) { blocked_.push_back(r); }
  // Nor over the mask's cells (kept by pointer: it must outlive the layout's use).
  void block(const CoverageMask* mask) { masks_.push_back(mask); }
  // Places the request at the first anchor where it fits at its size, then at smaller sizes (each
  // ~12 % smaller, whole pixels, down to min_px) before giving up; the placed item, or nullptr.
  const TextItem* place(const LabelRequest& request);
  // Whether a box of that size fits at the anchor now (for callers choosing among layouts).
  bool fits(const Rect& box) const;
  const std::vector<TextItem>& items() const { return items_; }
  std::vector<TextItem> take() { return std::move(items_); }
  int dropped() const { return dropped_; }
  const TextMetrics& metrics() const { return metrics_; }

  // The box of a w x h text at an anchor, snapped to whole pixels (what the renderer draws at).
  static Rect box_at(const Anchor& a, float w, float h);

 private:
  const TextMetrics& metrics_;
  Rect bounds_;
  float gap_;
  std::vector<Rect> blocked_;
  std::vector<const CoverageMask*> masks_;
  std::vector<TextItem> items_;
  int dropped_ = 0;
};

// `text` shortened with "..." to at most max_width at px ("" when not even "..." fits).
std::string fit_text(const TextMetrics& metrics, const std::string& text, float px,
                     float max_width);

}  // namespace softik::render
