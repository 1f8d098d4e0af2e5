// Sections: [colour] [anti-aliasing] [row kernels] [comparison] [regions]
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

// [row kernels] ---------------------------------------------------------------------------
namespace {

// A float estimate of |color_delta()| of every pixel pair of a row, from the channel differences
// (Y, I and Q are linear in R, G, B), and whether both pixels are opaque (the estimate holds only
// then). Vectorised by the compiler: about 1 ns per pixel. Its relative error is ~1e-6; pixels
// whose estimate is within kScreenMargin of the threshold are computed exactly by color_delta().
__attribute__((always_inline)) inline void row_screen_impl(const std::uint8_t* a,
                                                           const std::uint8_t* b, int n,
                                                           float* delta, std::uint8_t* opaque) {
  for (int x = 0; x < n; ++x) {
    const float dr = static_cast<float>(static_cast<int>(a[4 * x]) - static_cast<int>(b[4 * x]));
    const float dg =
        static_cast<float>(static_cast<int>(a[4 * x + 1]) - static_cast<int>(b[4 * x + 1]));
    const float db =
        static_cast<float>(static_cast<int>(a[4 * x + 2]) - static_cast<int>(b[4 * x + 2]));
    const float y = dr * 0.29889531f + dg * 0.58662247f + db * 0.11448223f;
    const float i = dr * 0.59597799f - dg * 0.27417610f - db * 0.32180189f;
    const float q = dr * 0.21147017f - dg * 0.52261711f + db * 0.31114694f;
    delta[x] = 0.5053f * y * y + 0.299f * i * i + 0.1957f * q * q;
    opaque[x] = (a[4 * x + 3] & b[4 * x + 3]) == 255;
  }
}
constexpr double kScreenMargin = 1e-4;  // relative, plus 1e-2 absolute

// Largest |a - b| and the sum of squares over n bytes.
__attribute__((always_inline)) inline void row_bytes_impl(const std::uint8_t* a,
                                                          const std::uint8_t* b, int n,
                                                          int* max_delta, std::uint64_t* sum_sq) {
  std::uint32_t mx = 0;
  std::uint64_t ss = 0;
  for (int k = 0; k < n; ++k) {
    const int d0 = static_cast<int>(a[k]) - static_cast<int>(b[k]);
    const std::uint32_t d = static_cast<std::uint32_t>(d0 < 0 ? -d0 : d0);
    mx = d > mx ? d : mx;
    ss += d * d;
  }
  *max_delta = std::max(*max_delta, static_cast<int>(mx));
  *sum_sq += ss;
}

void row_screen_baseline(const std::uint8_t* a, const std::uint8_t* b, int n, float* d,
                         std::uint8_t* o) {
  row_screen_impl(a, b, n, d, o);
}
void row_bytes_baseline(const std::uint8_t* a, const std::uint8_t* b, int n, int* mx,
                        std::uint64_t* ss) {
  row_bytes_impl(a, b, n, mx, ss);
}

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__AVX2__)
#define SOFTIK_DIFF_AVX2 1
// AVX2: eight floats at a time.
__attribute__((target("avx2"))) void row_screen_avx2(const std::uint8_t* a, const std::uint8_t* b,
                                                     int n, float* d, std::uint8_t* o) {
  row_screen_impl(a, b, n, d, o);
}
__attribute__((target("avx2"))) void row_bytes_avx2(const std::uint8_t* a, const std::uint8_t* b,
                                                    int n, int* mx, std::uint64_t* ss) {
  row_bytes_impl(a, b, n, mx, ss);
}
#else
#define SOFTIK_DIFF_AVX2 0
#endif

struct RowKernels {
  void (*screen)(const std::uint8_t*, const std::uint8_t*, int, float*,
                 std::uint8_t*) = row_screen_baseline;
  void (*bytes)(const std::uint8_t*, const std::uint8_t*, int, int*,
                std::uint64_t*) = row_bytes_baseline;
};

const RowKernels& row_kernels() {
  static const RowKernels k = [] {
    RowKernels r;
#if SOFTIK_DIFF_AVX2
    if (__builtin_cpu_supports("avx2")) r = {row_screen_avx2, row_bytes_avx2};
#endif
    return r;
  }();
  return k;
}

// The ignore masks as one byte per pixel (1 = ignored); empty when there are none in the image.
std::vector<std::uint8_t> mask_plane(const std::vector<DiffOptions::Rect>& masks, int w, int h,
                                     std::int64_t* count) {
  std::vector<std::uint8_t> plane;
  *count = 0;
  for (const auto& m : masks) {
    const int x0 = std::max(0, m.x), y0 = std::max(0, m.y);
    const int x1 = std::min(w, m.x + std::max(0, m.w)), y1 = std::min(h, m.y + std::max(0, m.h));
    if (x0 >= x1 || y0 >= y1) continue;
    if (plane.empty()) plane.assign(static_cast<std::size_t>(w) * h, 0);
    for (int y = y0; y < y1; ++y)
      std::memset(&plane[static_cast<std::size_t>(y) * w + x0], 1, x1 - x0);
  }
  for (std::uint8_t v : plane) *count += v;
  return plane;
}

}  // namespace

// [comparison] ------------------------------------------------------------------------------

std::int64_t aa_stop_for_limit(std::int64_t limit_pixels, std::int64_t image_pixels) {
  return std::max<std::int64_t>(std::max<std::int64_t>(limit_pixels, 0), image_pixels / 100);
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
  const std::vector<std::uint8_t> mask = mask_plane(options.masks, w, h, &s.masked_pixels);

  // Fast path: identical bytes.
  if (bytes == 0 || std::memcmp(a, b, bytes) == 0) {
    s.identical = true;
    s.psnr_db = std::numeric_limits<double>::infinity();
    if (out)
      for (std::size_t k = 0; k < bytes; k += 4) {
        gray(a + k, out + k);
        if (!mask.empty() && mask[k / 4]) draw(out + k, 190, 215, 255);
      }
    return s;
  }

  const double max_delta = 35215.0 * options.threshold * options.threshold;
  std::uint64_t sum_sq = 0;
  int max_channel = 0;
  const RowKernels& kernels = row_kernels();
  std::vector<float> screen(static_cast<std::size_t>(w));
  std::vector<std::uint8_t> opaque(static_cast<std::size_t>(w));
  std::vector<int> unequal(static_cast<std::size_t>(w));
  const double screen_hi = max_delta * (1 + kScreenMargin) + 1e-2,
               screen_lo = max_delta * (1 - kScreenMargin) - 1e-2;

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
    if (luma_a.empty()) return is_antialiased(a, x, y, w, h, b) || is_antialiased(b, x, y, w, h, a);
    const double* la = luma_a.data();
    const double* lb = luma_b.data();
    return antialiased_impl(a, x, y, w, h, b,
                            [la](std::size_t k, std::size_t m) { return la[k] - la[m]; }) ||
           antialiased_impl(b, x, y, w, h, a,
                            [lb](std::size_t k, std::size_t m) { return lb[k] - lb[m]; });
  };
  const std::size_t row_bytes = static_cast<std::size_t>(w) * 4;
  for (int y = 0; y < h; ++y) {
    const std::size_t row = static_cast<std::size_t>(y) * row_bytes;
    const std::uint8_t* ra = a + row;
    const std::uint8_t* rb = b + row;
    const std::uint8_t* rm = mask.empty() ? nullptr : &mask[static_cast<std::size_t>(y) * w];
    // An unchanged row: only the faded background.
    if (std::memcmp(ra, rb, row_bytes) == 0) {
      if (out)
        for (int x = 0; x < w; ++x) {
          gray(ra + 4 * x, out + row + 4 * x);
          if (rm && rm[x]) draw(out + row + 4 * x, 190, 215, 255);
        }
      continue;
    }
    // The pixels that differ at all; a row where many do goes through the vectorised kernels.
    int n_unequal = 0;
    {
      const std::uint32_t* wa = reinterpret_cast<const std::uint32_t*>(ra);
      const std::uint32_t* wb = reinterpret_cast<const std::uint32_t*>(rb);
      for (int x = 0; x < w; ++x) n_unequal += wa[x] != wb[x];
    }
    const bool dense = 4 * n_unequal > w;
    if (dense) {
      kernels.bytes(ra, rb, static_cast<int>(row_bytes), &max_channel, &sum_sq);
      kernels.screen(ra, rb, w, screen.data(), opaque.data());
      // No anti-aliasing tests left to do and nothing to draw: count the row in one pass.
      const bool aa_done = options.include_aa ||
                           (options.aa_stop_after >= 0 && s.diff_pixels > options.aa_stop_after);
      if (aa_done && !out && !rm) {
        std::int64_t count = 0;
        int first = -1, last = -1;
        for (int x = 0; x < w; ++x) {
          bool over = opaque[x] && screen[x] > screen_hi;
          if (!over && !(opaque[x] && screen[x] < screen_lo))
            over = std::abs(color_delta(ra + 4 * x, rb + 4 * x, false)) > max_delta;
          if (!over) continue;
          ++count;
          if (first < 0) first = x;
          last = x;
        }
        if (count > 0) {
          s.diff_pixels += count;
          if (!options.include_aa) s.untested_pixels += count;
          if (s.bbox_x1 < s.bbox_x0) {
            s.bbox_x0 = first, s.bbox_x1 = last, s.bbox_y0 = s.bbox_y1 = y;
          } else {
            s.bbox_x0 = std::min(s.bbox_x0, first), s.bbox_x1 = std::max(s.bbox_x1, last);
            s.bbox_y1 = y;
          }
        }
        continue;
      }
    }
    n_unequal = 0;
    for (int x = 0; x < w; ++x)
      if (!same_pixel(ra + 4 * x, rb + 4 * x)) unequal[n_unequal++] = x;
    int next_gray = 0;  // the diff picture's equal pixels, painted up to each differing one
    for (int j = 0; j < n_unequal; ++j) {
      const int x = unequal[j];
      if (out)
        for (; next_gray < x; ++next_gray) {
          gray(ra + 4 * next_gray, out + row + 4 * next_gray);
          if (rm && rm[next_gray]) draw(out + row + 4 * next_gray, 190, 215, 255);
        }
      next_gray = x + 1;
      const std::size_t k = row + 4 * static_cast<std::size_t>(x);
      const std::uint8_t* pa = ra + 4 * x;
      const std::uint8_t* pb = rb + 4 * x;
      if (!dense)
        for (int c = 0; c < 4; ++c) {
          const int d = std::abs(static_cast<int>(pa[c]) - static_cast<int>(pb[c]));
          max_channel = std::max(max_channel, d);
          sum_sq += static_cast<std::uint64_t>(d * d);
        }
      if (rm && rm[x]) {
        if (out) draw(out + k, 190, 215, 255);
        continue;
      }
      // Perceptual distance over the threshold: anti-aliasing (yellow) or a difference (red).
      bool over;
      if (dense && opaque[x] && screen[x] > screen_hi)
        over = true;
      else if (dense && opaque[x] && screen[x] < screen_lo)
        over = false;
      else
        over = std::abs(color_delta(pa, pb, false)) > max_delta;
      if (over) {
        const bool stopped = options.aa_stop_after >= 0 && s.diff_pixels > options.aa_stop_after;
        if (!options.include_aa && !stopped && antialiased_either(x, y)) {
          ++s.aa_pixels;
          if (out) draw(out + k, 255, 255, 0);
        } else {
          if (stopped && !options.include_aa) ++s.untested_pixels;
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
    if (out)
      for (; next_gray < w; ++next_gray) {
        gray(ra + 4 * next_gray, out + row + 4 * next_gray);
        if (rm && rm[next_gray]) draw(out + row + 4 * next_gray, 190, 215, 255);
      }
  }
  s.aa_stopped = s.untested_pixels > 0;

  // Per-image figures.
  s.diff_ratio = static_cast<double>(s.diff_pixels) / static_cast<double>(s.pixels);
  s.max_channel_delta = max_channel;
  s.rmse = std::sqrt(static_cast<double>(sum_sq) / static_cast<double>(bytes));
  s.psnr_db =
      s.rmse > 0.0 ? 20.0 * std::log10(255.0 / s.rmse) : std::numeric_limits<double>::infinity();
  return s;
}

// [regions] ---------------------------------------------------------------------------------

std::vector<DiffRegion> diff_regions(const media::Image& d, int gap, int max_regions) {
  const int w = d.width, h = d.height;
  gap = std::max(1, gap);
  // Cells of gap x gap pixels holding a red pixel, joined with their 8 neighbours
  const int cw = (w + gap - 1) / gap, ch = (h + gap - 1) / gap;
  std::vector<int> label(static_cast<std::size_t>(cw) * ch, -1);
  std::vector<DiffRegion> cells_box(static_cast<std::size_t>(cw) * ch);
  std::vector<std::int64_t> cell_pixels(static_cast<std::size_t>(cw) * ch, 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::uint8_t* p = &d.rgba[(static_cast<std::size_t>(y) * w + x) * 4];
      if (!(p[0] == 255 && p[1] == 0 && p[2] == 0)) continue;
      const std::size_t c = static_cast<std::size_t>(y / gap) * cw + x / gap;
      DiffRegion& r = cells_box[c];
      if (cell_pixels[c]++ == 0) r = {x, y, x, y, 0};
      r.x0 = std::min(r.x0, x), r.x1 = std::max(r.x1, x), r.y0 = std::min(r.y0, y),
      r.y1 = std::max(r.y1, y);
    }
  std::vector<DiffRegion> regions;
  std::vector<std::size_t> stack;
  for (std::size_t start = 0; start < label.size(); ++start) {
    if (cell_pixels[start] == 0 || label[start] >= 0) continue;
    DiffRegion r = cells_box[start];
    r.pixels = 0;
    label[start] = static_cast<int>(regions.size());
    stack.push_back(start);
    while (!stack.empty()) {
      const std::size_t c = stack.back();
      stack.pop_back();
      const DiffRegion& b = cells_box[c];
      r.x0 = std::min(r.x0, b.x0), r.x1 = std::max(r.x1, b.x1), r.y0 = std::min(r.y0, b.y0),
      r.y1 = std::max(r.y1, b.y1);
      r.pixels += cell_pixels[c];
      const int cx = static_cast<int>(c % cw), cy = static_cast<int>(c / cw);
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = cx + dx, ny = cy + dy;
          if (nx < 0 || ny < 0 || nx >= cw || ny >= ch) continue;
          const std::size_t n = static_cast<std::size_t>(ny) * cw + nx;
          if (cell_pixels[n] == 0 || label[n] >= 0) continue;
          label[n] = label[start];
          stack.push_back(n);
        }
    }
    regions.push_back(r);
  }
  std::sort(regions.begin(), regions.end(),
            [](const DiffRegion& x, const DiffRegion& y) { return x.pixels > y.pixels; });
  if (max_regions > 0 && static_cast<int>(regions.size()) > max_regions) {
    DiffRegion& last = regions[max_regions - 1];
    for (std::size_t i = max_regions; i < regions.size(); ++i) {
      const DiffRegion& r = regions[i];
      last.x0 = std::min(last.x0, r.x0), last.x1 = std::max(last.x1, r.x1);
      last.y0 = std::min(last.y0, r.y0), last.y1 = std::max(last.y1, r.y1);
      last.pixels += r.pixels;
    }
    regions.resize(max_regions);
  }
  return regions;
}

}  // namespace softik::report
