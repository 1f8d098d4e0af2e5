#pragma once
// Per-pixel image comparison, following mapbox/pixelmatch (index.js, v6/v7): a perceptual colour
// distance in YIQ space (Kotsarenko & Ramos) over pixels blended on white, a threshold on its
// square, and anti-aliasing detection (Vysniauskas 2009) from each pixel's 3x3 neighbourhood so that
// edges re-rasterised with a sub-pixel offset are not counted. Identical buffers take a memcmp fast
// path. Images are 8-bit RGBA, rows top to bottom (media::Image).
#include <cstdint>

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
};

// Every figure of one comparison of two images of equal size.
struct ImageDiffStats {
  int width = 0, height = 0;
  bool identical = false;          // byte-identical (fast path taken)
  std::int64_t pixels = 0;         // width * height
  std::int64_t diff_pixels = 0;    // over the threshold and not anti-aliasing (red)
  std::int64_t aa_pixels = 0;      // over the threshold but classed as anti-aliasing (yellow)
  double diff_ratio = 0.0;         // diff_pixels / pixels
  int max_channel_delta = 0;       // largest |expected - actual| of any R, G, B or A byte, 0..255
  double rmse = 0.0;               // root mean square of the R, G, B, A byte differences, 0..255
  double psnr_db = 0.0;            // 20 log10(255 / rmse) in dB; +infinity when rmse == 0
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
// picture: differing pixels red, anti-aliasing yellow, the rest the expected image as grey faded
// towards white (pixelmatch's output with alpha = options.alpha).
ImageDiffStats diff_images(const media::Image& expected, const media::Image& actual,
                           const DiffOptions& options, media::Image* diff_image = nullptr);

}  // namespace softik::report
