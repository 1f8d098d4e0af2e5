// The layout pass: widths as the font's own advances, placement that never overlaps, shrinks
// before it drops, keeps off masked pixels and stays inside its region.
#include "render/text_layout.hpp"

#include <gtest/gtest.h>
#include <stb/stb_truetype.h>

#include <cmath>
#include <random>

#include "assets/assets.hpp"

namespace softik::render {
namespace {

// The sum of the glyphs' advance widths read from the TTF by stb_truetype, scaled so that
// ascent - descent is px (what ImGui calls the size): an independent measure of a width.
double stb_width(const std::string& text, double px) {
  const auto ttf = assets::find("assets/DejaVuSans.ttf");
  stbtt_fontinfo info;
  const auto* bytes = reinterpret_cast<const unsigned char*>(ttf->data());
  EXPECT_TRUE(stbtt_InitFont(&info, bytes, stbtt_GetFontOffsetForIndex(bytes, 0)));
  const double scale = stbtt_ScaleForPixelHeight(&info, static_cast<float>(px));
  double w = 0;
  for (unsigned char c : text) {  // ASCII only here
    int advance = 0, bearing = 0;
    stbtt_GetCodepointHMetrics(&info, c, &advance, &bearing);
    w += advance * scale;
  }
  return w;
}

TEST(TextMetrics, WidthsAreTheFontsAdvancesAtThatSize) {
  const TextMetrics& m = TextMetrics::embedded();
  for (const std::string& s :
       {std::string("x [mm]"), std::string("bending theta [deg]"), std::string("-0.25")})
    for (double px : {11.0, 14.0, 40.0})
      EXPECT_NEAR(m.width(s, static_cast<float>(px)), stb_width(s, px), 0.02) << s;
  // Linear in the size, 0 for nothing.
  EXPECT_NEAR(m.width("abc", 26), 2 * m.width("abc", 13), 1e-3);
  EXPECT_EQ(m.width("", 13), 0.0f);
  // DejaVu Sans: ascent 1901 and descent 483 of 2048 units per em.
  EXPECT_NEAR(m.ascent(100), 100.0 * 1901 / (1901 + 483), 0.01);
  EXPECT_NEAR(m.em(100), 100.0 * 2048 / (1901 + 483), 0.01);
}

TEST(TextLayout, RandomRequestsNeverOverlapAndStayInside) {
  const TextMetrics& m = TextMetrics::embedded();
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> x(0, 400), y(0, 300);
  for (int round = 0; round < 20; ++round) {
    TextLayout layout(m, {0, 0, 400, 300}, 2);
    for (int i = 0; i < 60; ++i) {
      LabelRequest r{"label " + std::to_string(i), 13, 9, {}, Color{}, TextKind::TickLabel};
      for (int k = 0; k < 3; ++k) r.anchors.push_back({x(rng), y(rng), 0.5f, 0.5f});
      layout.place(r);
    }
    const auto& items = layout.items();
    EXPECT_EQ(static_cast<int>(items.size()) + layout.dropped(), 60);
    for (std::size_t i = 0; i < items.size(); ++i) {
      EXPECT_TRUE((Rect{0, 0, 400, 300}.contains(items[i].box)));
      EXPECT_NEAR(items[i].box.width(), std::ceil(m.width(items[i].text, items[i].px)), 1e-4);
      EXPECT_GE(items[i].px, 9.0f);
      for (std::size_t j = i + 1; j < items.size(); ++j)
        EXPECT_FALSE(items[i].box.grown(2).intersects(items[j].box))
            << items[i].text << " / " << items[j].text;
    }
  }
}

TEST(TextLayout, MovesThenShrinksThenDrops) {
  const TextMetrics& m = TextMetrics::embedded();
  const float w13 = std::ceil(m.width("axis label", 13));
  TextLayout layout(m, {0, 0, 200, 100}, 2);
  layout.block(Rect{0, 0, 200, 50});  // the top half is taken
  // The first anchor is in the blocked half: the second one is used, at full size.
  const TextItem* a = layout.place(
      {"axis label", 13, 9, {{10, 10, 0, 0}, {10, 60, 0, 0}}, Color{}, TextKind::AxisLabel});
  ASSERT_TRUE(a);
  EXPECT_EQ(a->box.y0, 60);
  EXPECT_EQ(a->px, 13);
  // Room for only a smaller one: [100, 100 + w) fits below w13 wide when shrunk.
  TextLayout narrow(m, {0, 0, w13 - 4, 100}, 2);
  const TextItem* b =
      narrow.place({"axis label", 13, 9, {{2, 2, 0, 0}}, Color{}, TextKind::AxisLabel});
  ASSERT_TRUE(b);
  EXPECT_LT(b->px, 13);
  EXPECT_LE(b->box.x1, w13 - 4);
  // No room at all: dropped, counted.
  TextLayout none(m, {0, 0, 10, 10}, 2);
  EXPECT_EQ(none.place({"axis label", 13, 9, {{0, 0, 0, 0}}, Color{}, TextKind::AxisLabel}),
            nullptr);
  EXPECT_EQ(none.dropped(), 1);
}

TEST(TextLayout, KeepsOffMaskedPixelsAndShortensTitles) {
  const TextMetrics& m = TextMetrics::embedded();
  CoverageMask robot({0, 0, 300, 200}, 3);
  robot.add_capsule(100, 0, 100, 200, 10);  // a vertical link 20 px wide at x = 100
  EXPECT_TRUE(robot.hits({95, 50, 105, 60}));
  EXPECT_TRUE(robot.hits({85, 50, 92, 60}));   // within the radius
  EXPECT_FALSE(robot.hits({40, 50, 80, 60}));  // well clear
  TextLayout layout(m, {0, 0, 300, 200}, 2);
  layout.block(&robot);
  // Centred on the link: moved to the next anchor, clear of it.
  const TextItem* t = layout.place({"z [mm]",
                                    13,
                                    0,
                                    {{100, 100, 0.5f, 0.5f}, {200, 100, 0.5f, 0.5f}},
                                    Color{},
                                    TextKind::AxisLabel});
  ASSERT_TRUE(t);
  EXPECT_GT(t->box.x0, 115);
  // A title too long for its width is cut with "..." to fit.
  TextLayout strip(m, {0, 0, 300, 30}, 2);
  const TextItem* title = strip.place({"a very long title that cannot fit the strip",
                                       13,
                                       13,
                                       {{2, 2, 0, 0}},
                                       Color{},
                                       TextKind::Title,
                                       false,
                                       120});
  ASSERT_TRUE(title);
  EXPECT_LE(title->box.width(), 120);
  EXPECT_EQ(title->text.substr(title->text.size() - 3), "...");
}

}  // namespace
}  // namespace softik::render
