#pragma once
// Per-pixel image comparison, following mapbox/pixelmatch (index.js, v6/v7): a perceptual colour
// distance in YIQ space (Kotsarenko & Ramos) over pixels blended on white, a threshold on its
// square, and anti-aliasing detection (Vysniauskas 2009) from each pixel's 3x3 neighbourhood so
// that edges re-rasterised with a sub-pixel offset are not counted. Identical buffers take a memcmp
// fast path. Images are 8-bit RGBA, rows top to bottom (media::Image).
//
// Speed: the colour delta of a whole row is computed first by a loop the compiler vectorises
// (compiled for SSE2 and, picked at run time, AVX2: the same IEEE operations in the same order,
// so the same bits as color_delta()); anti-aliasing detection, the expensive part, stops once the
// differing pixels exceed DiffOptions::aa_stop_after (the verdict cannot change any more) and
// the stats say so.
#include <cstdint>
#include <vector>

#include "render/media/image.hpp"

namespace softik::report {

struct DiffOptions {
  // Matching threshold in [0, 1] (pixelmatch's `threshold`): a pixel differs when its squared
  // YIQ distance exceeds 35215 * threshold^2 (35215 = the largest possible distance).
  double threshold = 0.1;
  // Count anti-aliased pixels as differences (pixelmatch's `includeAA`; CLI --include-aa).
  bool include_aa = false;
  // Opacity of the expected image under the diff marks in the diff image (pixelmatch's `alpha`).
  double alpha = 0.1;
  // Ignore masks: pixels inside any of these rectangles never count (CLI --mask x,y,w,h, a
  // scene's [render] golden_mask). Parts outside the image are clipped.
  struct Rect {
    int x = 0, y = 0, w = 0, h = 0;  // pixels, top-left origin
  };
  std::vector<Rect> masks;
  // Stop anti-aliasing detection once more than this many differing pixels were found (the
  // image fails whatever the rest is); later over-threshold pixels then count as differing
  // untested. Negative: never stop (every pixel tested).
  std::int64_t aa_stop_after = -1;
};

// The aa_stop_after that keeps a verdict exact for a pass limit of `limit_pixels` differing
// pixels: the limit, but at least 1 % of the image (so the counts of usual failures, a few
// hundred pixels, stay exact too).
std::int64_t aa_stop_for_limit(std::int64_t limit_pixels, std::int64_t image_pixels);

// Every figure of one comparison of two images of equal size.
struct ImageDiffStats {
  int width = 0, height = 0;
  bool identical = false;          // byte-identical (fast path taken)
  std::int64_t pixels = 0;         // width * height
  std::int64_t diff_pixels = 0;    // over the threshold and not anti-aliasing (red)
  std::int64_t aa_pixels = 0;      // over the threshold but classed as anti-aliasing (yellow)
  std::int64_t masked_pixels = 0;  // inside an ignore mask (never counted; light blue)
  // Anti-aliasing detection stopped after aa_stop_after differing pixels: `untested_pixels` of
  // diff_pixels (those found later) were counted without the test, so diff_pixels is an upper
  // bound and aa_pixels a lower one.
  bool aa_stopped = false;
  std::int64_t untested_pixels = 0;
  double diff_ratio = 0.0;    // diff_pixels / pixels
  int max_channel_delta = 0;  // largest |expected - actual| of any R, G, B or A byte, 0..255
  double rmse = 0.0;          // root mean square of the R, G, B, A byte differences, 0..255
  double psnr_db = 0.0;       // 20 log10(255 / rmse) in dB; +infinity when rmse == 0
  // Bounding box of the differing (red) pixels, in pixels, inclusive; empty when diff_pixels == 0.
  int bbox_x0 = 0, bbox_y0 = 0, bbox_x1 = -1, bbox_y1 = -1;
};

// Squared YIQ distance between pixel a and pixel b (4 bytes each, RGBA; colours with alpha < 255
// blended over white first), signed as pixelmatch's colorDelta: negative when b is darker than a
// (a's luma Y larger). Range [-35215, 35215] (0..255 bytes). With y_only, returns the luma
// difference Y(a) - Y(b) instead (0..255 scale). 0 for identical pixels.
double color_delta(const std::uint8_t* a, const std::uint8_t* b, bool y_only);

// True when pixel (x, y) of `img` looks like anti-aliasing (pixelmatch's antialiased()): among its
// 8 neighbours at most 2 have the same colour (fewer at the border), it has both a darker and a
// brighter neighbour, and the darkest or the brightest neighbour has 3+ identical neighbours in
// both `img` and `other` (a solid region on each side). Both images are width x height RGBA.
bool is_antialiased(const std::uint8_t* img, int x, int y, int width, int height,
                    const std::uint8_t* other);

// Compares `expected` with `actual` (same width and height, else std::logic_error: callers check
// sizes first and report them as a failure). When `diff_image` is not null it receives the diff
// picture: differing pixels red (255, 0, 0), anti-aliasing yellow (255, 255, 0), masked pixels
// light blue (190, 215, 255), the rest the expected image as grey faded towards white
// (pixelmatch's output with alpha = options.alpha).
ImageDiffStats diff_images(const media::Image& expected, const media::Image& actual,
                           const DiffOptions& options, media::Image* diff_image = nullptr);

// The differing regions of a diff picture: its red pixels grouped into boxes (pixels closer than
// `gap` in x and y join one box), largest first, at most `max_regions` (the rest merged into the
// last). Boxes are inclusive pixel bounds.
struct DiffRegion {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  std::int64_t pixels = 0;  // red pixels inside
};
std::vector<DiffRegion> diff_regions(const media::Image& diff_image, int gap = 8,
                                     int max_regions = 6);

}  // namespace softik::report
