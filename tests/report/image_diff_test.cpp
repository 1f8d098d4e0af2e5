// Planted changes with known pixel counts (images drawn here), the YIQ distance against closed
// forms, and agreement with ImageMagick's `compare -metric AE -fuzz` where both definitions meet.
#include "report/image_diff.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <set>
#include <stdexcept>
#include <string>

#include "render/media/png.hpp"
#include "report/diff_report.hpp"

namespace softik::report {
namespace {
namespace fs = std::filesystem;
using media::Image;

struct Rgba {
  std::uint8_t r, g, b, a = 255;
};

Image filled(int w, int h, Rgba c) {
  Image im;
  im.width = w, im.height = h;
  im.rgba.resize(static_cast<std::size_t>(w) * h * 4);
  for (std::size_t k = 0; k < im.rgba.size(); k += 4) {
    im.rgba[k] = c.r, im.rgba[k + 1] = c.g, im.rgba[k + 2] = c.b, im.rgba[k + 3] = c.a;
  }
  return im;
}

void set(Image& im, int x, int y, Rgba c) {
  std::uint8_t* p = &im.rgba[(static_cast<std::size_t>(y) * im.width + x) * 4];
  p[0] = c.r, p[1] = c.g, p[2] = c.b, p[3] = c.a;
}

// Axis-aligned bar [x0, x1) x [y0, y1), hard-edged.
void bar(Image& im, int x0, int y0, int x1, int y1, Rgba c) {
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) set(im, x, y, c);
}

// A rectangle covering [left, left + width) horizontally (sub-pixel) and rows [y0, y1), drawn
// with exact per-pixel coverage: the anti-aliased rasterisation of a vertical-edged box.
void coverage_box(Image& im, double left, double width, int y0, int y1, double grey) {
  for (int x = 0; x < im.width; ++x) {
    const double cover =
        std::clamp(std::min(x + 1.0, left + width) - std::max<double>(x, left), 0.0, 1.0);
    const auto v = static_cast<std::uint8_t>(std::lround(255.0 + (grey - 255.0) * cover));
    for (int y = y0; y < y1; ++y) set(im, x, y, {v, v, v});
  }
}

DiffOptions aa_counted() {
  DiffOptions o;
  o.include_aa = true;
  return o;
}
DiffOptions with_threshold(double t) {
  DiffOptions o;
  o.threshold = t;
  return o;
}

const Rgba kWhite{255, 255, 255}, kDark{40, 40, 60}, kRed{200, 30, 30}, kBlue{30, 30, 200};

TEST(ImageDiff, BlackWhiteDistanceIsLumaWeightSquared) {
  const std::uint8_t black[4] = {0, 0, 0, 255}, white[4] = {255, 255, 255, 255};
  // Y of white = 255 * (sum of the Y row) = 255; I and Q rows sum to 0.
  EXPECT_NEAR(color_delta(black, white, false), 0.5053 * 255.0 * 255.0, 0.01);
  // Sign: negative when the second pixel is darker.
  EXPECT_NEAR(color_delta(white, black, false), -0.5053 * 255.0 * 255.0, 0.01);
  EXPECT_NEAR(color_delta(white, black, true), 255.0, 1e-5);
  EXPECT_EQ(color_delta(white, white, false), 0.0);
}

TEST(ImageDiff, TransparentPixelEqualsWhiteAfterBlending) {
  const std::uint8_t clear_red[4] = {255, 0, 0, 0}, white[4] = {255, 255, 255, 255};
  EXPECT_NEAR(color_delta(clear_red, white, false), 0.0, 1e-9);
  // Half-transparent black over white is mid grey: 127.5.
  const std::uint8_t half_black[4] = {0, 0, 0, 255 / 2 + 1}, grey[4] = {127, 127, 127, 255};
  EXPECT_NEAR(color_delta(half_black, grey, true), 0.0, 1.0);
}

TEST(ImageDiff, IdenticalImagesPassOnTheFastPath) {
  Image a = filled(64, 48, kWhite);
  bar(a, 10, 10, 30, 20, kDark);
  const Image b = a;
  Image diff;
  const ImageDiffStats s = diff_images(a, b, {}, &diff);
  EXPECT_TRUE(s.identical);
  EXPECT_EQ(s.diff_pixels, 0);
  EXPECT_EQ(s.aa_pixels, 0);
  EXPECT_EQ(s.max_channel_delta, 0);
  EXPECT_EQ(s.rmse, 0.0);
  EXPECT_TRUE(std::isinf(s.psnr_db));
  EXPECT_TRUE(within_limits(s, {}));
  // The diff picture is the faded expected image: white stays white (255 + (Y - 255) * 0.1).
  EXPECT_EQ(diff.rgba[0], 255);
}

TEST(ImageDiff, OnePixelChangeCountsOne) {
  Image a = filled(40, 30, kWhite);
  Image b = a;
  set(b, 17, 11, {0, 0, 0});
  const ImageDiffStats s = diff_images(a, b, {});
  EXPECT_FALSE(s.identical);
  EXPECT_EQ(s.diff_pixels, 1);
  EXPECT_EQ(s.aa_pixels, 0);
  EXPECT_EQ(s.max_channel_delta, 255);
  // RMSE over the 4 * 1200 bytes: three bytes differ by 255.
  EXPECT_NEAR(s.rmse, std::sqrt(3.0 * 255 * 255 / (4.0 * 1200)), 1e-12);
  EXPECT_NEAR(s.psnr_db, 20.0 * std::log10(255.0 / s.rmse), 1e-12);
  EXPECT_EQ(s.bbox_x0, 17);
  EXPECT_EQ(s.bbox_y1, 11);
  EXPECT_FALSE(within_limits(s, {}));
  EXPECT_TRUE(within_limits(s, {.max_diff_pixels = 1, .max_diff_ratio = std::nullopt}));
  EXPECT_FALSE(within_limits(s, {.max_diff_pixels = std::nullopt, .max_diff_ratio = 0.5 / 1200}));
}

TEST(ImageDiff, ShiftedLinkCountsTheSymmetricDifference) {
  // A 12 x 40 link moved right by 3 pixels: 3 columns uncovered + 3 columns newly covered.
  Image a = filled(80, 60, kWhite), b = a;
  bar(a, 20, 10, 32, 50, kDark);
  bar(b, 23, 10, 35, 50, kDark);
  const ImageDiffStats s = diff_images(a, b, {});
  EXPECT_EQ(s.diff_pixels, 2 * 3 * 40);
  EXPECT_EQ(s.aa_pixels, 0);
  EXPECT_EQ(s.bbox_x0, 20);
  EXPECT_EQ(s.bbox_x1, 34);
  EXPECT_EQ(s.bbox_y0, 10);
  EXPECT_EQ(s.bbox_y1, 49);
}

TEST(ImageDiff, RecolouredSegmentCountsItsPixels) {
  Image a = filled(80, 60, kWhite);
  bar(a, 5, 5, 75, 15, kDark);  // neighbouring segment, unchanged
  Image b = a;
  bar(a, 30, 20, 45, 52, kRed);
  bar(b, 30, 20, 45, 52, kBlue);
  const ImageDiffStats s = diff_images(a, b, {});
  EXPECT_EQ(s.diff_pixels, 15 * 32);
  EXPECT_EQ(s.aa_pixels, 0);
  EXPECT_EQ(s.max_channel_delta, 170);
}

TEST(ImageDiff, RemovedPathCountsItsPixels) {
  // A one-pixel polyline (horizontal run, then a 45-degree run) present in a, gone in b.
  Image a = filled(100, 60, kWhite);
  const Image b = a;
  std::set<std::pair<int, int>> drawn;
  for (int x = 10; x < 50; ++x) drawn.insert({x, 30});
  for (int t = 0; t < 20; ++t) drawn.insert({50 + t, 30 - t});
  for (auto [x, y] : drawn) set(a, x, y, kDark);
  const ImageDiffStats s = diff_images(a, b, {});
  EXPECT_EQ(s.diff_pixels, static_cast<std::int64_t>(drawn.size()));
  EXPECT_EQ(s.diff_pixels, 60);
}

TEST(ImageDiff, SubPixelShiftedEdgeIsAntiAliasingAndPasses) {
  // The same box rasterised with exact coverage, 0.4 pixel apart: the edge columns change shade.
  Image a = filled(80, 60, kWhite), b = a;
  coverage_box(a, 20.3, 40.0, 10, 50, 40.0);
  coverage_box(b, 20.7, 40.0, 10, 50, 40.0);
  const ImageDiffStats s = diff_images(a, b, {});
  EXPECT_EQ(s.diff_pixels, 0);
  // Columns 20 and 60, rows 10..49, differ by far more than the threshold and are all
  // anti-aliasing.
  EXPECT_EQ(s.aa_pixels, 2 * 40);
  EXPECT_TRUE(within_limits(s, {}));
  // Without anti-aliasing detection the same pixels count.
  const ImageDiffStats counted = diff_images(a, b, aa_counted());
  EXPECT_EQ(counted.diff_pixels, 2 * 40);
}

TEST(ImageDiff, SmallShadeChangesStayBelowTheThreshold) {
  // A grey step of 10 levels: squared YIQ distance 0.5053 * 10^2 ~ 50.5 < 35215 * 0.1^2 = 352.
  Image a = filled(20, 20, {100, 100, 100}), b = filled(20, 20, {110, 110, 110});
  const ImageDiffStats s = diff_images(a, b, {});
  EXPECT_EQ(s.diff_pixels, 0);
  EXPECT_EQ(s.max_channel_delta, 10);
  EXPECT_NEAR(s.rmse, std::sqrt(3.0 * 100 / 4.0), 1e-12);
  // At threshold 0.03 (max delta 31.7) the same step counts everywhere.
  EXPECT_EQ(diff_images(a, b, with_threshold(0.03)).diff_pixels, 400);
}

TEST(ImageDiff, DiffImageMarksDifferencesRedAndAntiAliasingYellow) {
  Image a = filled(80, 60, kWhite), b = a;
  coverage_box(a, 20.3, 40.0, 10, 50, 40.0);
  coverage_box(b, 20.7, 40.0, 10, 50, 40.0);
  set(b, 40, 30, kWhite);  // a hole inside the box: a real difference
  Image diff;
  const ImageDiffStats s = diff_images(a, b, {}, &diff);
  EXPECT_EQ(s.diff_pixels, 1);
  auto at = [&](int x, int y) { return &diff.rgba[(static_cast<std::size_t>(y) * 80 + x) * 4]; };
  EXPECT_EQ(at(40, 30)[0], 255);
  EXPECT_EQ(at(40, 30)[1], 0);
  EXPECT_EQ(at(20, 30)[0], 255);
  EXPECT_EQ(at(20, 30)[1], 255);
  EXPECT_EQ(at(20, 30)[2], 0);
  // Unchanged box interior: grey 255 + (Y(40,40,40) - 255) * 0.1, truncated.
  const double y = 40 * (0.29889531 + 0.58662247 + 0.11448223);
  EXPECT_EQ(at(30, 30)[0], static_cast<int>(255 + (y - 255) * 0.1));
}

TEST(ImageDiff, DifferentSizesAreRejected) {
  EXPECT_THROW(diff_images(filled(10, 10, kWhite), filled(10, 11, kWhite), {}), std::logic_error);
}

// The vectorised screen decides like color_delta() on every pixel: random colours and
// opacities, at thresholds where many pixels sit close to the limit.
TEST(ImageDiff, ScreenedRowsCountExactlyWhatColorDeltaCounts) {
  std::mt19937 rng(99);
  std::uniform_int_distribution<int> byte(0, 255), small(-12, 12), pick(0, 3);
  for (double threshold : {0.0, 0.02, 0.05, 0.1, 0.3}) {
    Image a = filled(97, 23, kWhite), b = a;
    for (std::size_t k = 0; k < a.rgba.size(); k += 4) {
      for (int c = 0; c < 4; ++c) a.rgba[k + c] = static_cast<std::uint8_t>(byte(rng));
      if (pick(rng) != 0) a.rgba[k + 3] = 255;  // mostly opaque, some translucent
      for (int c = 0; c < 4; ++c) {
        const int v = a.rgba[k + c] + (pick(rng) == 0 ? byte(rng) : small(rng));
        b.rgba[k + c] = static_cast<std::uint8_t>(std::clamp(v, 0, 255));
      }
      if (pick(rng) != 0) b.rgba[k + 3] = a.rgba[k + 3];
    }
    const double max_delta = 35215.0 * threshold * threshold;
    std::int64_t expected = 0;
    for (std::size_t k = 0; k < a.rgba.size(); k += 4)
      expected += std::abs(color_delta(&a.rgba[k], &b.rgba[k], false)) > max_delta;
    ASSERT_GT(expected, 0);
    DiffOptions o;
    o.threshold = threshold;
    o.include_aa = true;
    EXPECT_EQ(diff_images(a, b, o).diff_pixels, expected) << "threshold " << threshold;
    Image diff;
    EXPECT_EQ(diff_images(a, b, o, &diff).diff_pixels, expected)
        << "threshold " << threshold << " (with the diff picture)";
  }
}

TEST(ImageDiff, MaskedChangeInsidePassesAndOutsideFails) {
  Image a = filled(80, 60, kWhite);
  Image inside = a, outside = a;
  bar(inside, 10, 10, 20, 14, kDark);  // the "time text"
  bar(outside, 10, 30, 20, 34, kDark);
  DiffOptions o;
  o.masks = {{8, 8, 30, 10}};  // x 8..37, y 8..17
  const ImageDiffStats in = diff_images(a, inside, o);
  EXPECT_EQ(in.diff_pixels, 0);
  EXPECT_EQ(in.masked_pixels, 30 * 10);
  EXPECT_TRUE(within_limits(in, {}));
  EXPECT_EQ(diff_images(a, outside, o).diff_pixels, 10 * 4);
  EXPECT_EQ(diff_images(a, inside, {}).diff_pixels, 10 * 4);  // without the mask it counts
  // The diff picture shows the mask light blue; masks outside the image are clipped
  Image diff;
  o.masks.push_back({70, 50, 100, 100});
  const ImageDiffStats clipped = diff_images(a, inside, o, &diff);
  EXPECT_EQ(clipped.masked_pixels, 30 * 10 + 10 * 10);
  EXPECT_EQ(diff.rgba[(12 * 80 + 12) * 4 + 2], 255);
  EXPECT_EQ(diff.rgba[(12 * 80 + 12) * 4 + 0], 190);
}

TEST(ImageDiff, AntiAliasingDetectionStopsAfterTheLimitAndSaysSo) {
  // 300 real differences, then many anti-aliased edge pixels further down
  Image a = filled(200, 100, kWhite), b = a;
  bar(b, 0, 0, 100, 3, kDark);
  coverage_box(a, 20.3, 40.0, 20, 90, 40.0);
  coverage_box(b, 20.7, 40.0, 20, 90, 40.0);
  const ImageDiffStats full = diff_images(a, b, {});
  EXPECT_EQ(full.diff_pixels, 300);
  EXPECT_EQ(full.aa_pixels, 2 * 70);
  EXPECT_FALSE(full.aa_stopped);
  DiffOptions o;
  o.aa_stop_after = 100;
  const ImageDiffStats stopped = diff_images(a, b, o);
  EXPECT_TRUE(stopped.aa_stopped);
  EXPECT_EQ(stopped.aa_pixels, 0);  // every edge pixel came after the stop
  EXPECT_EQ(stopped.untested_pixels, 300 - 101 + 2 * 70);
  EXPECT_EQ(stopped.diff_pixels + stopped.aa_pixels, full.diff_pixels + full.aa_pixels);
  EXPECT_FALSE(within_limits(stopped, {.max_diff_pixels = 100, .max_diff_ratio = std::nullopt}));
  EXPECT_EQ(aa_stop_for_limit(0, 1920 * 1080), 20736);
  EXPECT_EQ(aa_stop_for_limit(50000, 1920 * 1080), 50000);
}

TEST(ImageDiff, RegionsGroupTheRedPixelsIntoBoxes) {
  Image a = filled(120, 80, kWhite), b = a;
  bar(b, 10, 10, 16, 14, kDark);   // 24 px
  bar(b, 18, 12, 20, 13, kDark);   // 2 px, 2 px away: the same region
  bar(b, 90, 60, 100, 70, kDark);  // 100 px
  Image diff;
  diff_images(a, b, {}, &diff);
  const auto r = diff_regions(diff, 8);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].pixels, 100);
  EXPECT_EQ(r[0].x0, 90);
  EXPECT_EQ(r[0].y1, 69);
  EXPECT_EQ(r[1].pixels, 26);
  EXPECT_EQ(r[1].x0, 10);
  EXPECT_EQ(r[1].x1, 19);
  EXPECT_EQ(r[1].y0, 10);
  EXPECT_EQ(r[1].y1, 13);
  EXPECT_EQ(diff_regions(diff, 8, 1).size(), 1u);
}

// ImageMagick ------------------------------------------------------------------------------------

// Runs a shell command, returns its combined output; exit status in *rc.
std::string run(const std::string& cmd, int* rc) {
  std::string out;
  FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return out;
  char buf[256];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  const int status = ::pclose(p);
  *rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

TEST(ImageDiff, CountMatchesImageMagickAbsoluteErrorWithFuzz) {
  int rc = 0;
  run("command -v compare", &rc);
  if (rc != 0)
    GTEST_SKIP() << "ImageMagick's `compare` is not installed (.ci/packages.txt lists imagemagick)";
  const fs::path dir = fs::path(SOFTIK_TEST_TMP) / "h-diff" / "imagemagick";
  fs::create_directories(dir);

  // Random dark colours (channels 0..100); big changes set a pixel to white (every channel moves
  // by >= 155: YIQ distance >= 0.5053 * 155^2 >> 352, fuzz distance >= 61 % >> 10 %); small changes
  // move each channel by 1 or 2 (YIQ distance < 10 << 352, fuzz distance < 1 % << 10 %).
  std::mt19937 rng(1234);
  for (int trial = 0; trial < 3; ++trial) {
    const int w = 96 + 16 * trial, h = 64;
    Image a = filled(w, h, kWhite);
    std::uniform_int_distribution<int> chan(0, 100);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        set(a, x, y,
            {static_cast<std::uint8_t>(chan(rng)), static_cast<std::uint8_t>(chan(rng)),
             static_cast<std::uint8_t>(chan(rng))});
    Image b = a;
    std::uniform_int_distribution<int> px(0, w * h - 1), kind(0, 2), step(1, 2);
    std::set<int> big;
    for (int n = 0; n < 400; ++n) {
      const int i = px(rng);
      std::uint8_t* p = &b.rgba[static_cast<std::size_t>(i) * 4];
      if (kind(rng) == 0) {
        p[0] = p[1] = p[2] = 255;
        big.insert(i);
      } else if (!big.count(i)) {
        for (int c = 0; c < 3; ++c) p[c] = static_cast<std::uint8_t>(a.rgba[i * 4 + c] + step(rng));
      }
    }
    const ImageDiffStats s = diff_images(a, b, aa_counted());
    EXPECT_EQ(s.diff_pixels, static_cast<std::int64_t>(big.size()));

    const fs::path fa = dir / ("a" + std::to_string(trial) + ".png");
    const fs::path fb = dir / ("b" + std::to_string(trial) + ".png");
    ASSERT_TRUE(media::write_png(fa, a).ok());
    ASSERT_TRUE(media::write_png(fb, b).ok());
    const std::string out =
        run("compare -metric AE -fuzz 10% '" + fa.string() + "' '" + fb.string() + "' null:", &rc);
    ASSERT_NE(rc, 2) << out;
    EXPECT_EQ(std::llround(std::stod(out)), s.diff_pixels) << "ImageMagick said: " << out;
  }
}

}  // namespace
}  // namespace softik::report
