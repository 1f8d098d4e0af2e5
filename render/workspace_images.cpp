// Software pictures of a workspace: a small RGB canvas with depth, anti-aliased lines and discs,
// stb_truetype text, a colour bar; the point cloud and the slices on top of it.
// Sections: [canvas] [text] [colour] [cloud] [slice]
#include "render/workspace_images.hpp"

#define STB_TRUETYPE_IMPLEMENTATION
#define STBTT_STATIC
#include <stb/stb_truetype.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <numeric>

#include "assets/assets.hpp"
#include "render/camera.hpp"
#include "render/draw_list.hpp"

namespace softik::render {
namespace {

// [canvas] ------------------------------------------------------------------------------------

using Rgb = Eigen::Vector3f;

struct Canvas {
  int w = 0, h = 0;
  std::vector<Rgb> px;
  std::vector<float> depth;  // view depth (mm) of opaque geometry, +inf where none
  Canvas(int width, int height, Rgb background)
      : w(width),
        h(height),
        px(static_cast<std::size_t>(width) * height, background),
        depth(px.size(), std::numeric_limits<float>::infinity()) {}
  std::size_t at(int x, int y) const { return static_cast<std::size_t>(y) * w + x; }
  void blend(int x, int y, const Rgb& c, float alpha) {
    if (x < 0 || y < 0 || x >= w || y >= h || alpha <= 0.0f) return;
    Rgb& p = px[at(x, y)];
    p = p * (1.0f - alpha) + c * alpha;
  }
  media::Image image() const {
    media::Image out;
    out.width = w;
    out.height = h;
    out.rgba.resize(px.size() * 4);
    for (std::size_t k = 0; k < px.size(); ++k) {
      for (int c = 0; c < 3; ++c)
        out.rgba[4 * k + c] =
            static_cast<std::uint8_t>(std::lround(std::clamp(px[k][c], 0.0f, 1.0f) * 255.0f));
      out.rgba[4 * k + 3] = 255;
    }
    return out;
  }
};

Rgb rgb(int r, int g, int b) { return {r / 255.0f, g / 255.0f, b / 255.0f}; }
Rgb rgb(const Color& c) { return {c.r, c.g, c.b}; }

// Anti-aliased line of `width` px from a to b (pixel coordinates, centres at +0.5).
void line(Canvas& cv, Eigen::Vector2f a, Eigen::Vector2f b, float width, const Rgb& c,
          float alpha = 1.0f) {
  const float r = 0.5f * width + 1.0f;
  const int x0 = std::max(0, static_cast<int>(std::floor(std::min(a.x(), b.x()) - r)));
  const int x1 = std::min(cv.w - 1, static_cast<int>(std::ceil(std::max(a.x(), b.x()) + r)));
  const int y0 = std::max(0, static_cast<int>(std::floor(std::min(a.y(), b.y()) - r)));
  const int y1 = std::min(cv.h - 1, static_cast<int>(std::ceil(std::max(a.y(), b.y()) + r)));
  const Eigen::Vector2f d = b - a;
  const float len2 = std::max(d.squaredNorm(), 1e-12f);
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const Eigen::Vector2f p(x + 0.5f, y + 0.5f);
      const float t = std::clamp((p - a).dot(d) / len2, 0.0f, 1.0f);
      const float dist = (a + t * d - p).norm();
      cv.blend(x, y, c, alpha * std::clamp(0.5f * width + 0.5f - dist, 0.0f, 1.0f));
    }
}

void disc(Canvas& cv, Eigen::Vector2f c, float radius, const Rgb& color, float alpha) {
  const int x0 = std::max(0, static_cast<int>(std::floor(c.x() - radius - 1)));
  const int x1 = std::min(cv.w - 1, static_cast<int>(std::ceil(c.x() + radius + 1)));
  const int y0 = std::max(0, static_cast<int>(std::floor(c.y() - radius - 1)));
  const int y1 = std::min(cv.h - 1, static_cast<int>(std::ceil(c.y() + radius + 1)));
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const float d = std::hypot(x + 0.5f - c.x(), y + 0.5f - c.y());
      cv.blend(x, y, color, alpha * std::clamp(radius + 0.5f - d, 0.0f, 1.0f));
    }
}

void fill_rect(Canvas& cv, int x0, int y0, int x1, int y1, const Rgb& c) {
  for (int y = std::max(0, y0); y < std::min(cv.h, y1); ++y)
    for (int x = std::max(0, x0); x < std::min(cv.w, x1); ++x) cv.px[cv.at(x, y)] = c;
}

// [text] --------------------------------------------------------------------------------------

// ASCII 32..126 baked at one pixel height (once per size, shared by every thread).
struct BakedFont {
  int size = 0, atlas_w = 512, atlas_h = 512;
  std::vector<unsigned char> atlas;
  stbtt_bakedchar chars[95];
};

const BakedFont& font(int size) {
  static std::mutex mutex;
  static std::map<int, std::unique_ptr<BakedFont>> cache;
  const std::lock_guard<std::mutex> lock(mutex);
  std::unique_ptr<BakedFont>& f = cache[size];
  if (!f) {
    f = std::make_unique<BakedFont>();
    f->size = size;
    f->atlas.assign(static_cast<std::size_t>(f->atlas_w) * f->atlas_h, 0);
    const auto ttf = assets::find("assets/DejaVuSans.ttf");
    if (ttf)
      stbtt_BakeFontBitmap(reinterpret_cast<const unsigned char*>(ttf->data()), 0,
                           static_cast<float>(size), f->atlas.data(), f->atlas_w, f->atlas_h, 32,
                           95, f->chars);
  }
  return *f;
}

float text_width(const std::string& s, int size) {
  const BakedFont& f = font(size);
  float w = 0.0f;
  for (unsigned char ch : s)
    if (ch >= 32 && ch < 127) w += f.chars[ch - 32].xadvance;
  return w;
}

// Text with its baseline at y; align 0 left, 0.5 centred, 1 right of x.
void text(Canvas& cv, float x, float y, const std::string& s, int size, const Rgb& c,
          float align = 0.0f) {
  const BakedFont& f = font(size);
  float pen = x - align * text_width(s, size);
  for (unsigned char ch : s) {
    if (ch < 32 || ch >= 127) continue;
    const stbtt_bakedchar& b = f.chars[ch - 32];
    const int gx = static_cast<int>(std::lround(pen + b.xoff)),
              gy = static_cast<int>(std::lround(y + b.yoff));
    for (int v = b.y0; v < b.y1; ++v)
      for (int u = b.x0; u < b.x1; ++u)
        cv.blend(gx + u - b.x0, gy + v - b.y0, c,
                 f.atlas[static_cast<std::size_t>(v) * f.atlas_w + u] / 255.0f);
    pen += b.xadvance;
  }
}

std::string number_text(double v) {
  char buf[32];
  if (v != 0.0 && (std::abs(v) >= 1e5 || std::abs(v) < 1e-2))
    std::snprintf(buf, sizeof buf, "%.2g", v);
  else
    std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

// A round tick step (1, 2 or 5 x 10^k) giving about `target` ticks over span.
double tick_step(double span, int target) {
  const double raw = span / std::max(target, 1);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw) return m * p;
  return 10.0 * p;
}

// [colour] ------------------------------------------------------------------------------------

const Rgb kInk = rgb(40, 40, 44), kGrid = rgb(214, 214, 210), kBackground = rgb(250, 250, 248);

// A vertical colour bar at (x, y) of w x h px over [0, vmax], with its caption above.
void colour_bar(Canvas& cv, int x, int y, int w, int h, double vmax, const std::string& caption) {
  for (int k = 0; k < h; ++k) {
    const Eigen::Vector3f c = viridis(1.0f - static_cast<float>(k) / std::max(h - 1, 1));
    fill_rect(cv, x, y + k, x + w, y + k + 1, c);
  }
  line(cv, {x + 0.0f, y + 0.0f}, {x + w + 0.0f, y + 0.0f}, 1, kInk);
  line(cv, {x + 0.0f, y + h + 0.0f}, {x + w + 0.0f, y + h + 0.0f}, 1, kInk);
  const double step = tick_step(vmax, 5);
  for (double v = 0.0; v <= vmax * (1 + 1e-9); v += step) {
    const float ty = y + h - static_cast<float>(v / vmax) * h;
    line(cv, {x + w + 0.0f, ty}, {x + w + 5.0f, ty}, 1, kInk);
    text(cv, x + w + 8.0f, ty + 5.0f, number_text(v), 13, kInk);
  }
  text(cv, x + w * 0.5f, y - 10.0f, caption, 14, kInk, 0.5f);
}

}  // namespace

Eigen::Vector3f viridis(float t) {
  // 9 samples of matplotlib's viridis, linearly interpolated
  static const float stops[9][3] = {
      {0.267f, 0.005f, 0.329f}, {0.279f, 0.175f, 0.483f}, {0.230f, 0.322f, 0.546f},
      {0.173f, 0.449f, 0.558f}, {0.128f, 0.567f, 0.551f}, {0.157f, 0.684f, 0.502f},
      {0.369f, 0.789f, 0.383f}, {0.678f, 0.864f, 0.190f}, {0.993f, 0.906f, 0.144f}};
  const float s = std::clamp(std::isfinite(t) ? t : 0.0f, 0.0f, 1.0f) * 8.0f;
  const int k = std::min(static_cast<int>(s), 7);
  const float f = s - k;
  return {stops[k][0] + f * (stops[k + 1][0] - stops[k][0]),
          stops[k][1] + f * (stops[k + 1][1] - stops[k][1]),
          stops[k][2] + f * (stops[k + 1][2] - stops[k][2])};
}

// [cloud] -------------------------------------------------------------------------------------

media::Image render_cloud_image(const CloudImageInput& in, int width, int height) {
  Canvas cv(width, height, kBackground);
  const int bar_w = 120, title_h = 64;
  // An orthographic camera framing the points and the robot
  Bounds box;
  for (const auto& p : in.points) box.extend(p);
  for (const auto& seg : in.robot)
    for (const auto& p : seg) box.extend(p);
  box.extend(Eigen::Vector3d::Zero());
  Camera cam;
  cam.width = width - bar_w;
  cam.height = height - title_h;
  cam.orthographic = true;
  cam.target = box.center();
  const Eigen::Vector3d dir =
      in.planar ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d(1.0, -1.25, 0.85).normalized();
  cam.up = in.planar ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ();
  const double radius = std::max(box.radius(), 10.0);
  cam.eye = cam.target + dir * (4 * radius);
  cam.near_mm = radius;
  cam.far_mm = 8 * radius;
  {
    // Fit the box's projection
    const Eigen::Vector3d right = (-dir).cross(cam.up).normalized(), up = right.cross(-dir);
    const Eigen::Vector3d e = 0.5 * (box.hi - box.lo);
    const auto extent = [&](const Eigen::Vector3d& a) {
      return std::abs(a.x()) * e.x() + std::abs(a.y()) * e.y() + std::abs(a.z()) * e.z();
    };
    const double aspect = static_cast<double>(cam.width) / cam.height;
    cam.ortho_half_h = std::max(extent(up), extent(right) / aspect) * 1.08;
  }
  const Eigen::Matrix4d view = cam.view();
  const auto to_px = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d s = cam.project(p);
    return Eigen::Vector3f(static_cast<float>(s.x()), static_cast<float>(s.y()) + title_h,
                           static_cast<float>(-(view * p.homogeneous()).z()));  // depth in mm
  };
  const float px_per_mm = static_cast<float>(cam.pixels_per_mm());

  // Ground grid (3D: the plane z = 0 under the points; planar: the X-Y plane) and base axes
  {
    const double step = tick_step(std::max(box.hi.x() - box.lo.x(), box.hi.y() - box.lo.y()), 8);
    const double gx0 = std::floor(box.lo.x() / step) * step,
                 gx1 = std::ceil(box.hi.x() / step) * step;
    const double gy0 = std::floor(box.lo.y() / step) * step,
                 gy1 = std::ceil(box.hi.y() / step) * step;
    for (double x = gx0; x <= gx1 + 1e-9; x += step) {
      const Eigen::Vector3f a = to_px(Eigen::Vector3d(x, gy0, 0)),
                            b = to_px(Eigen::Vector3d(x, gy1, 0));
      line(cv, a.head<2>(), b.head<2>(), 1.0f, kGrid);
    }
    for (double y = gy0; y <= gy1 + 1e-9; y += step) {
      const Eigen::Vector3f a = to_px(Eigen::Vector3d(gx0, y, 0)),
                            b = to_px(Eigen::Vector3d(gx1, y, 0));
      line(cv, a.head<2>(), b.head<2>(), 1.0f, kGrid);
    }
    const double axis = step;
    const Eigen::Vector3f o = to_px(Eigen::Vector3d::Zero());
    const char* names[3] = {"x", "y", "z"};
    const Rgb colours[3] = {rgb(200, 60, 50), rgb(60, 150, 60), rgb(50, 90, 200)};
    for (int k = 0; k < (in.planar ? 2 : 3); ++k) {
      const Eigen::Vector3f e = to_px(Eigen::Vector3d::Unit(k) * axis);
      line(cv, o.head<2>(), e.head<2>(), 2.0f, colours[k]);
      text(cv, e.x() + 4, e.y() + 4, names[k], 14, colours[k]);
    }
    text(cv, 16, static_cast<float>(height - 14), "grid " + number_text(step) + " mm", 13, kInk);
  }

  // The robot at rest: shaded tubes as dense depth-tested spheres (opaque, written to depth)
  float total = 0.0f;
  for (const auto& seg : in.robot)
    for (std::size_t k = 1; k < seg.size(); ++k)
      total += static_cast<float>((seg[k] - seg[k - 1]).norm());
  const float tube_px = std::max(2.5f, 0.035f * total * px_per_mm);
  const Eigen::Vector3f light = Eigen::Vector3f(-0.4f, -0.6f, 0.7f).normalized();
  for (std::size_t s = 0; s < in.robot.size(); ++s) {
    const Rgb base = rgb(segment_color(static_cast<int>(s)));
    const auto& seg = in.robot[s];
    for (std::size_t k = 1; k < seg.size(); ++k) {
      const Eigen::Vector3f a = to_px(seg[k - 1]), b = to_px(seg[k]);
      const int steps =
          std::max(1, static_cast<int>(std::ceil((b.head<2>() - a.head<2>()).norm() * 2)));
      for (int t = 0; t <= steps; ++t) {
        const Eigen::Vector3f c = a + (b - a) * (static_cast<float>(t) / steps);
        const float r = tube_px;
        for (int y = static_cast<int>(c.y() - r); y <= static_cast<int>(c.y() + r) + 1; ++y)
          for (int x = static_cast<int>(c.x() - r); x <= static_cast<int>(c.x() + r) + 1; ++x) {
            if (x < 0 || y < 0 || x >= cv.w || y >= cv.h) continue;
            const float dx = (x + 0.5f - c.x()) / r, dy = (y + 0.5f - c.y()) / r,
                        d2 = dx * dx + dy * dy;
            if (d2 > 1.0f) continue;
            const float dz = std::sqrt(1.0f - d2);
            const float depth = c.z() - dz * r / px_per_mm;
            float& zb = cv.depth[cv.at(x, y)];
            if (depth >= zb) continue;
            zb = depth;
            const Eigen::Vector3f n(dx, -dy, dz);
            const float diffuse = std::max(0.0f, n.dot(light));
            const float spec = std::pow(
                std::max(0.0f, n.dot((light + Eigen::Vector3f::UnitZ()).normalized())), 24.0f);
            cv.px[cv.at(x, y)] = base * (0.35f + 0.65f * diffuse) + Rgb::Constant(0.35f * spec);
          }
      }
    }
  }

  // Points, far to near, translucent; hidden where the robot is in front
  std::vector<Eigen::Vector3f> proj(in.points.size());
  for (std::size_t k = 0; k < in.points.size(); ++k) proj[k] = to_px(in.points[k]);
  std::vector<std::size_t> order(in.points.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return proj[a].z() > proj[b].z(); });
  const float point_r = in.points.size() > 50000 ? 1.1f : 1.6f;
  const float alpha = in.points.size() > 50000 ? 0.30f : 0.45f;
  for (std::size_t k : order) {
    const Eigen::Vector3f& p = proj[k];
    const Rgb c = viridis(static_cast<float>(in.values[k] / in.value_max));
    const int x0 = static_cast<int>(std::floor(p.x() - point_r - 1)),
              x1 = static_cast<int>(std::ceil(p.x() + point_r + 1));
    const int y0 = static_cast<int>(std::floor(p.y() - point_r - 1)),
              y1 = static_cast<int>(std::ceil(p.y() + point_r + 1));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        if (x < 0 || y < 0 || x >= cv.w || y >= cv.h || p.z() > cv.depth[cv.at(x, y)]) continue;
        const float d = std::hypot(x + 0.5f - p.x(), y + 0.5f - p.y());
        cv.blend(x, y, c, alpha * std::clamp(point_r + 0.5f - d, 0.0f, 1.0f));
      }
  }

  // Title strip and colour bar
  fill_rect(cv, 0, 0, width, title_h, kBackground);
  text(cv, 16, 30, in.title, 20, kInk);
  text(cv, 16, 54, in.subtitle, 14, rgb(90, 90, 96));
  fill_rect(cv, width - bar_w, title_h, width, height, kBackground);
  colour_bar(cv, width - bar_w + 24, title_h + 40, 22, std::max(40, height - title_h - 120),
             in.value_max, in.value_label);
  return cv.image();
}

// [slice] -------------------------------------------------------------------------------------

media::Image render_slice_image(const SliceImageInput& in, int width, int height) {
  Canvas cv(width, height, kBackground);
  const core::OccupancyGrid& g = *in.grid;
  const int left = 70, right = 130, top = 56, bottom = 56;
  // Extent: the occupied cells and the robot, with a margin
  double xl = 1e300, xh = -1e300, yl = 1e300, yh = -1e300;
  const auto extend = [&](double x, double y) {
    xl = std::min(xl, x), xh = std::max(xh, x), yl = std::min(yl, y), yh = std::max(yh, y);
  };
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i)
      if (g.count[g.index(i, j)] > 0) {
        extend(g.x0 + i * g.cell_mm, g.y0 + j * g.cell_mm);
        extend(g.x0 + (i + 1) * g.cell_mm, g.y0 + (j + 1) * g.cell_mm);
      }
  for (const auto& seg : in.robot)
    for (const auto& p : seg) extend(p.x(), p.y());
  for (const auto& p : in.markers) extend(p.x(), p.y());
  if (xl > xh) xl = -10, xh = 10, yl = -10, yh = 10;
  const double margin = 0.06 * std::max(xh - xl, yh - yl) + g.cell_mm;
  xl -= margin, xh += margin, yl -= margin, yh += margin;
  const double plot_w = width - left - right, plot_h = height - top - bottom;
  const double scale = std::min(plot_w / (xh - xl), plot_h / (yh - yl));  // px per mm, equal axes
  const double ox = left + 0.5 * (plot_w - scale * (xh - xl)),
               oy = top + 0.5 * (plot_h + scale * (yh - yl));
  const auto to_px = [&](double x, double y) {
    return Eigen::Vector2f(static_cast<float>(ox + (x - xl) * scale),
                           static_cast<float>(oy - (y - yl) * scale));
  };
  // Frame and ticks
  const Eigen::Vector2f lo = to_px(xl, yl), hi = to_px(xh, yh);
  const double step = tick_step(std::max(xh - xl, yh - yl), 8);
  for (double x = std::ceil(xl / step) * step; x <= xh; x += step) {
    const Eigen::Vector2f a = to_px(x, yl), b = to_px(x, yh);
    line(cv, a, b, 1.0f, kGrid);
    text(cv, a.x(), a.y() + 18, number_text(std::abs(x) < 1e-9 ? 0.0 : x), 13, kInk, 0.5f);
  }
  for (double y = std::ceil(yl / step) * step; y <= yh; y += step) {
    const Eigen::Vector2f a = to_px(xl, y), b = to_px(xh, y);
    line(cv, a, b, 1.0f, kGrid);
    text(cv, a.x() - 6, a.y() + 5, number_text(std::abs(y) < 1e-9 ? 0.0 : y), 13, kInk, 1.0f);
  }
  // Cells, boundary cells faded by their reachable fraction
  const std::vector<double> fraction = core::reachable_fraction(g);
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const std::size_t k = g.index(i, j);
      if (g.count[k] == 0) continue;
      const float f = static_cast<float>(std::clamp(fraction[k], 0.0, 1.0));
      const Eigen::Vector2f a = to_px(g.x0 + i * g.cell_mm, g.y0 + (j + 1) * g.cell_mm);
      const Eigen::Vector2f b = to_px(g.x0 + (i + 1) * g.cell_mm, g.y0 + j * g.cell_mm);
      fill_rect(
          cv, static_cast<int>(std::lround(a.x())), static_cast<int>(std::lround(a.y())),
          std::max(static_cast<int>(std::lround(b.x())), static_cast<int>(std::lround(a.x())) + 1),
          std::max(static_cast<int>(std::lround(b.y())), static_cast<int>(std::lround(a.y())) + 1),
          kBackground * (1.0f - f) +
              viridis(static_cast<float>(g.best_manipulability[k] / in.value_max)) * f);
    }
  for (const auto& c : in.contours)
    for (std::size_t k = 1; k < c.size(); ++k)
      line(cv, to_px(c[k - 1].x(), c[k - 1].y()), to_px(c[k].x(), c[k].y()), 1.6f, kInk);
  for (std::size_t s = 0; s < in.robot.size(); ++s)
    for (std::size_t k = 1; k < in.robot[s].size(); ++k)
      line(cv, to_px(in.robot[s][k - 1].x(), in.robot[s][k - 1].y()),
           to_px(in.robot[s][k].x(), in.robot[s][k].y()), 4.0f,
           rgb(segment_color(static_cast<int>(s))));
  for (const auto& m : in.markers) disc(cv, to_px(m.x(), m.y()), 2.5f, rgb(220, 30, 30), 1.0f);
  line(cv, {lo.x(), lo.y()}, {hi.x(), lo.y()}, 1.0f, kInk);
  line(cv, {lo.x(), hi.y()}, {hi.x(), hi.y()}, 1.0f, kInk);
  line(cv, {lo.x(), lo.y()}, {lo.x(), hi.y()}, 1.0f, kInk);
  line(cv, {hi.x(), lo.y()}, {hi.x(), hi.y()}, 1.0f, kInk);
  text(cv, 0.5f * (lo.x() + hi.x()), lo.y() + 40, in.x_label, 14, kInk, 0.5f);
  text(cv, 12, hi.y() - 12, in.y_label, 14, kInk);
  text(cv, 16, 28, in.title, 18, kInk);
  colour_bar(cv, width - right + 30, top + 40, 22, std::max(40, height - top - bottom - 80),
             in.value_max, in.value_label);
  return cv.image();
}

}  // namespace softik::render
