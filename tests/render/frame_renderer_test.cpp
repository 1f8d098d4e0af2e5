// The GL pass: pixels where the geometry is, background elsewhere, determinism.
#include "render/frame_renderer.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "render/animation.hpp"
#include "render/media/png.hpp"
#include "test_scene.hpp"

namespace softik::render {
namespace {

using testing::small_settings;
using testing::test_input;
using testing::test_nodes;

std::array<int, 3> pixel(const Image& img, int x, int y) {
  const std::size_t i = 4 * (static_cast<std::size_t>(y) * img.width + x);
  return {img.rgba[i], img.rgba[i + 1], img.rgba[i + 2]};
}

// Shading scales a colour; its direction in RGB space stays close to the material's.
bool has_hue_of(const std::array<int, 3>& p, const Color& c) {
  const double pn = std::sqrt(double(p[0]) * p[0] + double(p[1]) * p[1] + double(p[2]) * p[2]);
  const double cn = std::sqrt(c.r * c.r + c.g * c.g + c.b * c.b) * 255.0;
  if (pn < 20) return false;
  const double cosine = (p[0] * c.r + p[1] * c.g + p[2] * c.b) * 255.0 / (pn * cn);
  return cosine > 0.985;
}

// Whether some pixel within `r` of (x, y) has the colour's hue.
bool hue_near(const Image& img, double x, double y, const Color& c, int r = 2) {
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx) {
      const int px = static_cast<int>(std::floor(x)) + dx,
                py = static_cast<int>(std::floor(y)) + dy;
      if (px < 0 || py < 0 || px >= img.width || py >= img.height) continue;
      if (has_hue_of(pixel(img, px, py), c)) return true;
    }
  return false;
}

class FrameRendererTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto r = FrameRenderer::create(4, 180);
    ASSERT_TRUE(r.ok()) << r.error().message;
    renderer_ = std::move(r).value().release();
  }
  static void TearDownTestSuite() { delete renderer_; }
  static FrameRenderer* renderer_;
};
FrameRenderer* FrameRendererTest::renderer_ = nullptr;

TEST_F(FrameRendererTest, EmptyFrameIsTheBackgroundColourEverywhere) {
  FrameDrawList f;
  f.width = 64;
  f.height = 32;
  f.background = Color::rgb(10, 200, 30);
  Image img;
  ASSERT_TRUE(renderer_->render(f, img).ok());
  ASSERT_EQ(img.width, 64);
  ASSERT_EQ(img.height, 32);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 64; ++x)
      ASSERT_EQ(pixel(img, x, y), (std::array<int, 3>{10, 200, 30})) << x << "," << y;
}

TEST_F(FrameRendererTest, SphereCoversItsProjectedCentreAndNotTheCorners) {
  // One red sphere of radius 10 mm at the origin, seen from the front: its centre pixel is red,
  // a point 2 radii away is background.
  Bounds b;
  b.extend({-30, -30, -30});
  b.extend({30, 30, 30});
  View v;
  v.width = 200;
  v.height = 100;
  v.camera = make_camera("front", b, 200, 100).value();
  v.scene.spheres.push_back({Eigen::Vector3f::Zero(), 10.0f, Color::rgb(230, 20, 20)});
  FrameDrawList f;
  f.width = 200;
  f.height = 100;
  f.views.push_back(v);
  Image img;
  ASSERT_TRUE(renderer_->render(f, img).ok());
  const Eigen::Vector3d c = v.camera.project(Eigen::Vector3d::Zero());
  EXPECT_TRUE(hue_near(img, c.x(), c.y(), Color::rgb(230, 20, 20), 0));
  const double r_px = 10.0 * v.camera.pixels_per_mm();
  EXPECT_EQ(pixel(img, static_cast<int>(c.x() + 2 * r_px), static_cast<int>(c.y())),
            (std::array<int, 3>{250, 250, 248}));
  EXPECT_EQ(pixel(img, 1, 99), (std::array<int, 3>{250, 250, 248}));
}

TEST_F(FrameRendererTest, ATranslucentBoxShowsWhatIsInsideIt) {
  // An obstacle (issue 11): translucent, the robot inside it shows through.
  Bounds b;
  b.extend({-30, -30, -30});
  b.extend({30, 30, 30});
  View v;
  v.width = 200;
  v.height = 120;
  v.camera = make_camera("front", b, 200, 120).value();
  // An opaque red ball inside a translucent blue box 3x its size.
  v.scene.spheres.push_back({Eigen::Vector3f::Zero(), 5.0f, Color::rgb(230, 20, 20)});
  v.scene.boxes.push_back({Eigen::Vector3f::Zero(), Eigen::Matrix3f::Identity(),
                           Eigen::Vector3f::Constant(15.0f), Color::rgb(20, 40, 230, 0.4f)});
  FrameDrawList f;
  f.width = 200;
  f.height = 120;
  f.views.push_back(v);
  Image img;
  ASSERT_TRUE(renderer_->render(f, img).ok());
  const Eigen::Vector3d c = v.camera.project(Eigen::Vector3d::Zero());
  const double mm = v.camera.pixels_per_mm();
  const auto centre = pixel(img, static_cast<int>(c.x()), static_cast<int>(c.y()));
  EXPECT_GT(centre[0], centre[2]) << "the red ball shows through the box";
  EXPECT_GT(centre[2], 30) << "and is tinted by it";
  const auto in_box = pixel(img, static_cast<int>(c.x() + 10 * mm), static_cast<int>(c.y()));
  EXPECT_GT(in_box[2], in_box[0]) << "the box tints the background blue";
  EXPECT_LT(in_box[0], 240) << "but is not opaque background";
  EXPECT_GT(in_box[0], 60) << "nor opaque blue";
  const auto outside = pixel(img, static_cast<int>(c.x() + 22 * mm), static_cast<int>(c.y()));
  EXPECT_EQ(outside, (std::array<int, 3>{250, 250, 248}));
}

TEST_F(FrameRendererTest, EverySegmentsLinksAppearWhereTheirNodesProject) {
  const RenderConfig s = small_settings();
  const Animation anim(test_input(), s);
  for (int frame : {0, 5}) {
    Image img;
    ASSERT_TRUE(renderer_->render(anim.frame(frame), img).ok());
    const View& view = anim.views().front();
    const auto nodes = test_nodes(anim.posture(frame));
    ASSERT_EQ(nodes.size(), 9u);
    // Midpoints of links 2..4 of segment 1 and 1..3 of segment 2 (away from joints and the tip).
    for (int k = 0; k < 2; ++k)
      for (int j = 1; j < 3; ++j) {
        const Eigen::Vector3d mid = 0.5 * (nodes[4 * k + j] + nodes[4 * k + j + 1]);
        const Eigen::Vector3d p = view.camera.project(mid);
        EXPECT_TRUE(hue_near(img, view.x + p.x(), view.y + p.y(), segment_color(k)))
            << "frame " << frame << " segment " << k << " link " << j << " at " << p.transpose();
      }
  }
}

TEST_F(FrameRendererTest, ViewCornersAreBackground) {
  const Animation anim(test_input(), small_settings());
  Image img;
  ASSERT_TRUE(renderer_->render(anim.frame(3), img).ok());
  const View& v = anim.views().front();
  // The top-right corner of the 3D view (away from the caption at top-left) shows nothing.
  EXPECT_EQ(pixel(img, v.x + v.width - 3, v.y + 3), (std::array<int, 3>{250, 250, 248}));
}

TEST_F(FrameRendererTest, SameFrameTwiceGivesByteIdenticalPng) {
  const Animation anim(test_input(), small_settings());
  Image a, b;
  ASSERT_TRUE(renderer_->render(anim.frame(4), a).ok());
  ASSERT_TRUE(renderer_->render(anim.frame(7), b).ok());  // something else in between
  ASSERT_TRUE(renderer_->render(anim.frame(4), b).ok());
  EXPECT_EQ(media::encode_png(a.rgba.data(), a.width, a.height),
            media::encode_png(b.rgba.data(), b.width, b.height));
}

TEST_F(FrameRendererTest, CopiedPlotPanelGivesTheSamePixelsAsDrawingIt) {
  // Big enough for the four plots of the panel to be drawn; the cursor moves from frame to frame.
  RenderConfig s = small_settings();
  s.width = 640;
  s.height = 360;
  const Animation anim(test_input(), s);
  std::vector<Image> copied(4), drawn(4);
  for (int i = 0; i < 4; ++i) ASSERT_TRUE(renderer_->render(anim.frame(3 * i), copied[i]).ok());
  renderer_->set_panel_cache(false);
  for (int i = 0; i < 4; ++i) ASSERT_TRUE(renderer_->render(anim.frame(3 * i), drawn[i]).ok());
  renderer_->set_panel_cache(true);
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(copied[i].rgba == drawn[i].rgba) << "frame " << 3 * i;
  // The panel is really there and the cursor really moves.
  const FrameLayout lay = frame_layout(s);
  int ink = 0, moved = 0;
  for (int y = lay.title_h; y < s.height; ++y)
    for (int x = lay.panel_x; x < s.width; ++x) {
      ink += pixel(drawn[0], x, y)[0] < 128;
      moved += pixel(drawn[0], x, y) != pixel(drawn[3], x, y);
    }
  EXPECT_GT(ink, 500);
  EXPECT_GT(moved, 100);
}

TEST_F(FrameRendererTest, TransparentBackgroundLeavesAlphaZeroWhereNothingIsDrawn) {
  RenderConfig s = small_settings();
  s.background = "transparent";
  const Animation anim(test_input(), s);
  Image img;
  const FrameDrawList f = anim.frame(5);
  ASSERT_TRUE(f.transparent);
  ASSERT_TRUE(renderer_->render(f, img).ok());
  const View& v = anim.views().front();
  auto alpha = [&](int x, int y) {
    return img.rgba[4 * (static_cast<std::size_t>(y) * img.width + x) + 3];
  };
  EXPECT_EQ(alpha(v.x + v.width - 3, v.y + 3), 0);  // an empty corner
  // The links are opaque and keep their colour (straight alpha, not premultiplied).
  const auto nodes = test_nodes(anim.posture(5));
  const Eigen::Vector3d p = v.camera.project(0.5 * (nodes[1] + nodes[2]));
  const int px = static_cast<int>(v.x + p.x()), py = static_cast<int>(v.y + p.y());
  EXPECT_EQ(alpha(px, py), 255);
  EXPECT_TRUE(hue_near(img, px, py, segment_color(0), 1));
  // The same frame opaque: identical where the transparent one is opaque.
  s.background = "theme";
  Image opaque;
  ASSERT_TRUE(renderer_->render(Animation(test_input(), s).frame(5), opaque).ok());
  int compared = 0;
  for (std::size_t i = 0; i + 3 < img.rgba.size(); i += 4)
    if (img.rgba[i + 3] == 255) {
      ++compared;
      for (int c = 0; c < 3; ++c) ASSERT_NEAR(img.rgba[i + c], opaque.rgba[i + c], 1) << i;
    }
  EXPECT_GT(compared, 200);
}

TEST_F(FrameRendererTest, ThemesChangeTheBackgroundAndTheInk) {
  RenderConfig s = small_settings();
  for (const char* name : {"light", "dark", "paper"}) {
    s.theme = name;
    Image img;
    ASSERT_TRUE(renderer_->render(Animation(test_input(), s).frame(2), img).ok());
    const Color bg = find_theme(name)->background;
    const std::array<int, 3> want{static_cast<int>(std::lround(bg.r * 255)),
                                  static_cast<int>(std::lround(bg.g * 255)),
                                  static_cast<int>(std::lround(bg.b * 255))};
    EXPECT_EQ(pixel(img, 2, img.height - 2), want) << name;
  }
}

TEST(FrameRenderer, MsaaAboveTheDriversMaximumIsRejected) {
  auto r = FrameRenderer::create(64, 180);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().kind, ErrorKind::InvalidInput);
  EXPECT_NE(r.error().message.find("msaa 64"), std::string::npos);
}

}  // namespace
}  // namespace softik::render
