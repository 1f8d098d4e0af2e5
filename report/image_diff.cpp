#include "report/image_diff.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <vector>

#include "core/status.hpp"

namespace softik::report {
namespace {

// YIQ coefficients of pixelmatch (NTSC, Kotsarenko & Ramos).
inline double rgb2y(double r, double g, double b) {
  return r * 0.29889531 + g * 0.58662247 + b * 0.11448223;
}
inline double rgb2i(double r, double g, double b) {
  return r * 0.59597799 - g * 0.27417610 - b * 0.32180189;
}
inline double rgb2q(double r, double g, double b) {
  return r * 0.21147017 - g * 0.52261711 + b * 0.31114694;
}
// A channel of opacity a (0..1) over white.
inline double blend(double c, double a) { return 255.0 + (c - 255.0) * a; }

inline bool same_pixel(const std::uint8_t* p, const std::uint8_t* q) {
  return std::memcmp(p, q, 4) == 0;
}

// True when pixel (x1, y1) has 3+ neighbours of exactly its colour (pixelmatch's hasManySiblings;
// a pixel on the border counts one implicit equal neighbour).
bool has_many_siblings(const std::uint8_t* img, int x1, int y1, int width, int height) {
  const int x0 = std::max(x1 - 1, 0), y0 = std::max(y1 - 1, 0);
  const int x2 = std::min(x1 + 1, width - 1), y2 = std::min(y1 + 1, height - 1);
  const std::uint8_t* p = img + (static_cast<std::size_t>(y1) * width + x1) * 4;
  int zeroes = (x1 == x0 || x1 == x2 || y1 == y0 || y1 == y2) ? 1 : 0;
  for (int x = x0; x <= x2; ++x) {
    for (int y = y0; y <= y2; ++y) {
      if (x == x1 && y == y1) continue;
      if (same_pixel(p, img + (static_cast<std::size_t>(y) * width + x) * 4)) ++zeroes;
      if (zeroes > 2) return true;
    }
  }
  return false;
}

// pixelmatch's drawGrayPixel: the luma of `src`, faded towards white by alpha * opacity.
inline void draw_gray(const std::uint8_t* src, double alpha, std::uint8_t* out) {
  const double v = blend(rgb2y(src[0], src[1], src[2]), alpha * src[3] / 255.0);
  const auto g = static_cast<std::uint8_t>(v);  // truncation, as a Uint8Array store
  out[0] = out[1] = out[2] = g;
  out[3] = 255;
}

// draw_gray with the last source colour remembered (rendered frames have long runs of one colour).
struct GrayPainter {
  double alpha;
  std::uint32_t last_src = 0;
  std::uint8_t last_gray = 0;
  bool valid = false;
  void operator()(const std::uint8_t* src, std::uint8_t* out) {
    std::uint32_t key;
    std::memcpy(&key, src, 4);
    if (!valid || key != last_src) {
      std::uint8_t tmp[4];
      draw_gray(src, alpha, tmp);
      last_src = key, last_gray = tmp[0], valid = true;
    }
    out[0] = out[1] = out[2] = last_gray;
    out[3] = 255;
  }
};

inline void draw(std::uint8_t* out, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  out[0] = r, out[1] = g, out[2] = b, out[3] = 255;
}

}  // namespace

double color_delta(const std::uint8_t* a, const std::uint8_t* b, bool y_only) {
  double r1 = a[0], g1 = a[1], b1 = a[2], a1 = a[3];
  double r2 = b[0], g2 = b[1], b2 = b[2], a2 = b[3];
  if (same_pixel(a, b)) return 0.0;

  // Translucent colours are seen over white.
  if (a1 < 255) {
    a1 /= 255.0;
    r1 = blend(r1, a1), g1 = blend(g1, a1), b1 = blend(b1, a1);
  }
  if (a2 < 255) {
    a2 /= 255.0;
    r2 = blend(r2, a2), g2 = blend(g2, a2), b2 = blend(b2, a2);
  }

  const double y1 = rgb2y(r1, g1, b1), y2 = rgb2y(r2, g2, b2);
  const double y = y1 - y2;
  if (y_only) return y;
  const double i = rgb2i(r1, g1, b1) - rgb2i(r2, g2, b2);
  const double q = rgb2q(r1, g1, b1) - rgb2q(r2, g2, b2);
  const double delta = 0.5053 * y * y + 0.299 * i * i + 0.1957 * q * q;
  // The sign says whether the pixel darkens (negative) or lightens.
  return y1 > y2 ? -delta : delta;
}

namespace {

// Luma of one pixel as color_delta sees it (blended over white when translucent).
inline double pixel_luma(const std::uint8_t* p) {
  double r = p[0], g = p[1], b = p[2];
  if (p[3] < 255) {
    const double a = p[3] / 255.0;
    r = blend(r, a), g = blend(g, a), b = blend(b, a);
  }
  return rgb2y(r, g, b);
}

// pixelmatch's antialiased(); luma_delta(k, m) gives Y(pixel k) - Y(pixel m) of `img` (pixel
// indices), either computed on the fly or looked up in a luma plane: the same doubles either way.
template <class LumaDelta>
bool antialiased_impl(const std::uint8_t* img, int x1, int y1, int width, int height,
                      const std::uint8_t* other, LumaDelta luma_delta) {
  const int x0 = std::max(x1 - 1, 0), y0 = std::max(y1 - 1, 0);
  const int x2 = std::min(x1 + 1, width - 1), y2 = std::min(y1 + 1, height - 1);
  const std::size_t center = static_cast<std::size_t>(y1) * width + x1;
  int zeroes = (x1 == x0 || x1 == x2 || y1 == y0 || y1 == y2) ? 1 : 0;
  double min = 0.0, max = 0.0;
  int min_x = 0, min_y = 0, max_x = 0, max_y = 0;

  // The 8 neighbours: count equal ones, remember the darkest and the brightest.
  for (int x = x0; x <= x2; ++x) {
    for (int y = y0; y <= y2; ++y) {
      if (x == x1 && y == y1) continue;
      const double delta = luma_delta(center, static_cast<std::size_t>(y) * width + x);
      if (delta == 0.0) {
        // More than 2 equal neighbours: inside a flat region, not an edge.
        if (++zeroes > 2) return false;
      } else if (delta < min) {
        min = delta, min_x = x, min_y = y;
      } else if (delta > max) {
        max = delta, max_x = x, max_y = y;
      }
    }
  }

  // An anti-aliased pixel lies between a darker and a brighter neighbour ...
  if (min == 0.0 || max == 0.0) return false;
  // ... one of which sits in a solid region in both images.
  return (has_many_siblings(img, min_x, min_y, width, height) &&
          has_many_siblings(other, min_x, min_y, width, height)) ||
         (has_many_siblings(img, max_x, max_y, width, height) &&
          has_many_siblings(other, max_x, max_y, width, height));
}

}  // namespace

bool is_antialiased(const std::uint8_t* img, int x1, int y1, int width, int height,
                    const std::uint8_t* other) {
  return antialiased_impl(img, x1, y1, width, height, other, [img](std::size_t k, std::size_t m) {
    return color_delta(img + 4 * k, img + 4 * m, true);
  });
}

ImageDiffStats diff_images(const media::Image& expected, const media::Image& actual,
                           const DiffOptions& options, media::Image* diff_image) {
  SOFTIK_CHECK(expected.width == actual.width && expected.height == actual.height,
               "expected images of equal size, got " << expected.width << "x" << expected.height
                                                     << " and " << actual.width << "x"
                                                     << actual.height);
  const int w = expected.width, h = expected.height;
  const std::size_t bytes = static_cast<std::size_t>(w) * h * 4;
  SOFTIK_CHECK_SIZE(expected.rgba.size(), bytes);
  SOFTIK_CHECK_SIZE(actual.rgba.size(), bytes);
  const std::uint8_t* a = expected.rgba.data();
  const std::uint8_t* b = actual.rgba.data();

  ImageDiffStats s;
  s.width = w, s.height = h;
  s.pixels = static_cast<std::int64_t>(w) * h;
  std::uint8_t* out = nullptr;
  if (diff_image) {
    diff_image->width = w, diff_image->height = h;
    diff_image->rgba.assign(bytes, 0);
    out = diff_image->rgba.data();
  }

  GrayPainter gray{options.alpha};

  // Fast path: identical bytes.
  if (bytes == 0 || std::memcmp(a, b, bytes) == 0) {
    s.identical = true;
    s.psnr_db = std::numeric_limits<double>::infinity();
    if (out)
      for (std::size_t k = 0; k < bytes; k += 4) gray(a + k, out + k);
    return s;
  }

  const double max_delta = 35215.0 * options.threshold * options.threshold;
  std::uint64_t sum_sq = 0;
  int max_channel = 0;

  // Anti-aliasing tests look at 8 neighbours' luma each; once they are frequent (more than 1 in
  // 64 pixels so far), precompute both luma planes once instead of recomputing the neighbours.
  std::vector<double> luma_a, luma_b;
  std::int64_t aa_tests = 0;
  auto antialiased_either = [&](int x, int y) {
    if (luma_a.empty() && ++aa_tests > std::max<std::int64_t>(4096, s.pixels / 64)) {
      luma_a.resize(static_cast<std::size_t>(s.pixels));
      luma_b.resize(static_cast<std::size_t>(s.pixels));
      for (std::size_t i = 0; i < luma_a.size(); ++i) {
        luma_a[i] = pixel_luma(a + 4 * i);
        luma_b[i] = pixel_luma(b + 4 * i);
      }
    }
    if (luma_a.empty())
      return is_antialiased(a, x, y, w, h, b) || is_antialiased(b, x, y, w, h, a);
    const double* la = luma_a.data();
    const double* lb = luma_b.data();
    return antialiased_impl(a, x, y, w, h, b, [la](std::size_t k, std::size_t m) { return la[k] - la[m]; }) ||
           antialiased_impl(b, x, y, w, h, a, [lb](std::size_t k, std::size_t m) { return lb[k] - lb[m]; });
  };
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t k = (static_cast<std::size_t>(y) * w + x) * 4;
      const std::uint8_t* pa = a + k;
      const std::uint8_t* pb = b + k;
      // Equal pixels: only the faded background.
      if (same_pixel(pa, pb)) {
        if (out) gray(pa, out + k);
        continue;
      }
      // Byte statistics (max delta, RMSE) over the four channels.
      for (int c = 0; c < 4; ++c) {
        const int d = std::abs(static_cast<int>(pa[c]) - static_cast<int>(pb[c]));
        max_channel = std::max(max_channel, d);
        sum_sq += static_cast<std::uint64_t>(d * d);
      }
      // Perceptual distance over the threshold: anti-aliasing (yellow) or a difference (red).
      const double delta = color_delta(pa, pb, false);
      if (std::abs(delta) > max_delta) {
        if (!options.include_aa && antialiased_either(x, y)) {
          ++s.aa_pixels;
          if (out) draw(out + k, 255, 255, 0);
        } else {
          ++s.diff_pixels;
          if (out) draw(out + k, 255, 0, 0);
          if (s.bbox_x1 < s.bbox_x0) {
            s.bbox_x0 = s.bbox_x1 = x, s.bbox_y0 = s.bbox_y1 = y;
          } else {
            s.bbox_x0 = std::min(s.bbox_x0, x), s.bbox_x1 = std::max(s.bbox_x1, x);
            s.bbox_y1 = y;  // rows are visited in order
          }
        }
      } else if (out) {
        gray(pa, out + k);
      }
    }
  }

  // Per-image figures.
  s.diff_ratio = static_cast<double>(s.diff_pixels) / static_cast<double>(s.pixels);
  s.max_channel_delta = max_channel;
  s.rmse = std::sqrt(static_cast<double>(sum_sq) / static_cast<double>(bytes));
  s.psnr_db = s.rmse > 0.0 ? 20.0 * std::log10(255.0 / s.rmse)
                           : std::numeric_limits<double>::infinity();
  return s;
}

}  // namespace softik::report
