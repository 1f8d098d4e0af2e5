// The plot generator: axis labels with units on both axes, legends outside the data, no text on
// another, log axes for errors spanning decades, the steady-state zoom, gaps, free aspect for flat
// paths; the panel stacks what fits and says what it leaves out; the SVG is what the figure holds.
#include "render/figure.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <regex>

#include "render/figure_svg.hpp"

namespace softik::render {
namespace {

Series sine(const std::string& label, Color c, double amplitude = 1.0, int n = 500) {
  Series s;
  s.label = label;
  s.color = c;
  for (int i = 0; i < n; ++i) {
    s.x.push_back(10.0 * i / (n - 1));
    s.y.push_back(amplitude * std::sin(s.x.back()));
  }
  return s;
}

PlotSpec theta_spec() {
  PlotSpec p;
  p.stem = "theta";
  p.title = "Bending angle θ per segment";
  p.short_title = "bending θ";
  p.y_label = "θ";
  p.y_unit = "deg";
  for (int k = 0; k < 4; ++k)
    p.series.push_back(sine("seg " + std::to_string(k + 1), segment_color(k), 30 + 10 * k));
  return p;
}

void expect_no_overlap(const Figure& f) {
  for (std::size_t i = 0; i < f.texts.size(); ++i) {
    EXPECT_TRUE((Rect{0, 0, f.width, f.height}.contains(f.texts[i].box))) << f.texts[i].text;
    for (std::size_t j = i + 1; j < f.texts.size(); ++j)
      EXPECT_FALSE(f.texts[i].box.intersects(f.texts[j].box))
          << f.texts[i].text << " / " << f.texts[j].text;
  }
}

const TextItem* find(const Figure& f, const std::string& text) {
  for (const TextItem& t : f.texts)
    if (t.text == text) return &t;
  return nullptr;
}

TEST(Figure, AxisLabelsWithUnitsOnBothAxesAndTheLegendOutsideTheData) {
  for (auto [w, h] : {std::pair{960.0f, 360.0f}, {640.0f, 300.0f}, {480.0f, 270.0f}}) {
    const Figure f = layout_plot(theta_spec(), w, h, {});
    ASSERT_EQ(f.axes.size(), 1u);
    const TextItem* x = find(f, "time t [s]");
    const TextItem* y = find(f, "θ [deg]");
    ASSERT_TRUE(x && y) << w;
    EXPECT_TRUE(y->vertical);
    EXPECT_GT(x->box.y0, f.axes[0].area.y1);  // under the data
    EXPECT_LT(y->box.x1, f.axes[0].area.x0);  // left of it
    int legend = 0;
    for (const TextItem& t : f.texts)
      if (t.kind == TextKind::Legend) {
        ++legend;
        EXPECT_FALSE(t.box.intersects(f.axes[0].area)) << t.text;
      }
    EXPECT_EQ(legend, 4) << w;
    expect_no_overlap(f);
  }
}

TEST(Figure, ErrorsSpanningDecadesGetALogAxisAndEveryPointInside) {
  PlotSpec p;
  p.stem = "tip_error";
  p.y_label = "error";
  p.y_unit = "mm";
  p.y_scale = YScale::Auto;
  Series ik{"IK", Color::rgb(213, 94, 0), {}, {}};
  for (int i = 0; i < 100; ++i) {
    ik.x.push_back(i * 0.1);
    ik.y.push_back(1e-12 * (1 + i % 3));
  }
  Series tr = ik;
  tr.label = "tracking";
  for (double& v : tr.y) v = 0.5;
  p.series = {ik, tr};
  const Figure f = layout_plot(p, 960, 360, {});
  ASSERT_EQ(f.axes.size(), 1u);
  const Axes& a = f.axes[0];
  EXPECT_TRUE(a.log_y);
  EXPECT_LE(a.y0, -12);  // decades: 1e-12 is inside
  EXPECT_GE(a.y1, std::log10(0.5));
  EXPECT_GT(a.py(std::log10(1e-12)),
            a.py(std::log10(0.5)) + 0.5 * a.area.height());  // far apart on screen
  EXPECT_TRUE(find(f, "1e-12") || find(f, "1e-11") || find(f, "1e-10"));
  // A linear axis for data within two decades.
  p.series = {sine("a", Color{}, 1.0)};
  for (double& v : p.series[0].y) v += 2;
  EXPECT_FALSE(layout_plot(p, 960, 360, {}).axes[0].log_y);
}

// An IK error at round-off (~1e-14 mm) with exact zeros and a few residues near 1e-30 (what the
// flower's ik.csv holds): the axis spans the bulk and a few decades under it, not 17 decades.
TEST(Figure, RoundOffResiduesDoNotStretchALogAxis) {
  PlotSpec p;
  p.stem = "tip_error";
  p.y_label = "error";
  p.y_unit = "mm";
  p.y_scale = YScale::Log;
  Series ik{"IK", Color::rgb(213, 94, 0), {}, {}};
  for (int i = 0; i < 1000; ++i) {
    ik.x.push_back(i * 0.01);
    ik.y.push_back(i % 15 == 0 ? 0.0 : i % 97 == 0 ? 3e-31 : 1e-14 * (1 + i % 7));
  }
  Series tr = ik;  // a tracking error at 0.1 .. 1 mm, ten times the samples
  tr.label = "tracking";
  tr.x.clear();
  tr.y.clear();
  for (int i = 0; i < 10000; ++i) {
    tr.x.push_back(i * 0.001);
    tr.y.push_back(0.1 + 0.9 * (i % 10) / 9.0);
  }
  p.series = {ik};
  const Axes a = layout_plot(p, 960, 360, {}).axes.at(0);
  EXPECT_TRUE(a.log_y);
  EXPECT_LE(a.y0, -14);  // the bulk is inside
  EXPECT_GE(a.y0, -18);  // 10th percentile 1e-14 less three decades, on a whole decade
  EXPECT_GE(a.y1, std::log10(7e-14));
  // The floor is per series: the tracking error's many samples do not push the IK out.
  p.series = {ik, tr};
  const Axes b = layout_plot(p, 960, 360, {}).axes.at(0);
  EXPECT_LE(b.y0, -14);
  EXPECT_GE(b.y0, -18);
  EXPECT_GE(b.y1, 0);
}

TEST(Figure, AStartTransientGetsASteadyStateZoomPanel) {
  PlotSpec p;
  p.stem = "pressure";
  p.y_label = "p";
  p.y_unit = "kPa";
  Series s = sine("p1", Color{}, 1.0);
  for (std::size_t i = 0; i < s.x.size(); ++i)
    s.y[i] += 100 * std::exp(-s.x[i] / 0.3);  // a kick at the start
  p.series = {s};
  const Figure f = layout_plot(p, 960, 360, {});
  ASSERT_EQ(f.axes.size(), 2u);
  const Axes& zoom = f.axes[1];
  EXPECT_NEAR(zoom.x0, 5.0, 1e-9);  // the second half
  EXPECT_NEAR(zoom.x1, 10.0, 1e-9);
  // Its range is the second half's (+- 1, padded 5 %), not the kick's.
  EXPECT_LT(zoom.y1 - zoom.y0, 2.5);
  EXPECT_GT(f.axes[0].y1, 90);
  EXPECT_TRUE(find(f, "steady state, t >= 5 s"));
  expect_no_overlap(f);
  p.steady_zoom = false;
  EXPECT_EQ(layout_plot(p, 960, 360, {}).axes.size(), 1u);
}

TEST(Figure, NonFiniteValuesBreakTheLine) {
  PlotSpec p;
  p.stem = "phi";
  Series s = sine("a", Color::rgb(1, 2, 3));
  s.y[100] = NAN;
  s.y[300] = NAN;
  p.series = {s};
  const Figure f = layout_plot(p, 640, 300, {});
  int pieces = 0;
  for (const FigLine& l : f.lines) pieces += l.color == Color::rgb(1, 2, 3);
  EXPECT_EQ(pieces, 3);
}

TEST(Figure, AFlatPathIsNotFlattenedByEqualAspect) {
  PlotSpec p;
  p.stem = "path_xz";
  p.title = "Tip path, x-z plane";
  p.time_axis = false;
  p.equal_aspect = true;
  Series s{"tracked", Color{}, {}, {}};
  for (int i = 0; i < 200; ++i) {
    s.x.push_back(25 * std::cos(i * 0.0314));
    s.y.push_back(60 + 0.01 * std::sin(i * 0.1));  // 0.02 mm of z over 50 mm of x
  }
  p.series = {s};
  const Figure f = layout_plot(p, 960, 360, {});
  EXPECT_NE(f.title.find("Tip path"), std::string::npos);
  EXPECT_TRUE(find(f, "Tip path, x-z plane (axes not to scale)"));
  EXPECT_LT(f.axes[0].y1 - f.axes[0].y0, 0.05);  // the z range is the data's, not 50 mm
  // Comparable extents keep equal scales: mm per pixel the same on both axes.
  for (double& y : s.y) y = 60 + 20 * (y - 60) / 0.01;
  p.series = {s};
  const Axes a = layout_plot(p, 960, 360, {}).axes[0];
  EXPECT_NEAR((a.x1 - a.x0) / a.area.width(), (a.y1 - a.y0) / a.area.height(), 1e-9);
}

TEST(Figure, ThePanelStacksWhatFitsAndSaysWhatItLeavesOut) {
  std::vector<PlotSpec> specs(5, theta_spec());
  std::vector<const PlotSpec*> ptrs;
  for (auto& s : specs) ptrs.push_back(&s);
  const Figure big = layout_panel(ptrs, 0, 10, 512, 672, {14});
  EXPECT_EQ(big.axes.size(), 5u);
  EXPECT_TRUE(big.notes.empty());
  expect_no_overlap(big);
  // Stacked top to bottom, one time range.
  for (std::size_t i = 1; i < big.axes.size(); ++i) {
    EXPECT_GT(big.axes[i].area.y0, big.axes[i - 1].area.y1);
    EXPECT_EQ(big.axes[i].x0, 0);
    EXPECT_EQ(big.axes[i].x1, 10);
  }
  const Figure small = layout_panel(ptrs, 0, 10, 128, 150, {11});
  EXPECT_LT(small.axes.size(), 5u);
  ASSERT_FALSE(small.notes.empty());
  expect_no_overlap(small);
}

// A panel too narrow for "seg 1 ... seg 4" numbers the segments rather than leaving the last out
// (the 320x180 golden frames showed "seg 1" over four colours).
TEST(Figure, ANarrowPanelKeepsEverySegmentInItsLegend) {
  PlotSpec p = theta_spec();
  for (Series& s : p.series) s.in_segment_legend = true;
  const std::vector<const PlotSpec*> ptrs{&p};
  const Figure wide = layout_panel(ptrs, 0, 10, 512, 300, {14});
  for (int k = 1; k <= 4; ++k) EXPECT_TRUE(find(wide, "seg " + std::to_string(k))) << k;
  const Figure narrow = layout_panel(ptrs, 0, 10, 150, 120, {9});
  ASSERT_EQ(narrow.axes.size(), 1u);
  std::vector<std::string> legend;
  for (const TextItem& i : narrow.texts)
    if (i.kind == TextKind::Legend) legend.push_back(i.text);
  EXPECT_EQ(legend, (std::vector<std::string>{"seg 1", "2", "3", "4"}));
  EXPECT_TRUE(narrow.notes.empty());
  expect_no_overlap(narrow);
}

TEST(FigureSvg, OnePathPerLineEscapedTextsAndTurnedYLabel) {
  PlotSpec p = theta_spec();
  p.title = "a < b & c";
  const Figure f = layout_plot(p, 640, 300, {});
  const std::string svg = figure_svg(f, "theta");
  EXPECT_EQ(svg.rfind("<svg xmlns=\"http://www.w3.org/2000/svg\"", 0), 0u);
  std::size_t paths = 0;
  for (std::size_t at = svg.find("<path "); at != std::string::npos;
       at = svg.find("<path ", at + 1))
    ++paths;
  EXPECT_EQ(paths, f.lines.size());
  EXPECT_NE(svg.find("a &lt; b &amp; c"), std::string::npos);
  EXPECT_EQ(svg.find("a < b"), std::string::npos);
  EXPECT_NE(svg.find("rotate(-90)"), std::string::npos);
  EXPECT_NE(svg.find("id=\"theta-clip0\""), std::string::npos);
  // Every text of the figure is in it.
  std::size_t texts = 0;
  for (std::size_t at = svg.find("<text "); at != std::string::npos;
       at = svg.find("<text ", at + 1))
    ++texts;
  EXPECT_EQ(texts, f.texts.size());
}

TEST(Figure, NiceTicksAndTickTexts) {
  EXPECT_EQ(nice_ticks(0, 10, 5), (std::vector<double>{0, 2, 4, 6, 8, 10}));
  EXPECT_EQ(nice_ticks(-0.3, 0.3, 3), (std::vector<double>{-0.2, 0, 0.2}));
  EXPECT_EQ(tick_text(0.2, 0.2), "0.2");
  EXPECT_EQ(tick_text(1e-17, 0.2), "0");
  EXPECT_EQ(tick_text(20, 10), "20");
}

}  // namespace
}  // namespace softik::render
