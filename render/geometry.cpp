// CPU geometry of the GL pass: meshes, instance frames, pixel boxes, strokes.
#include "render/geometry.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace softik::render {

namespace {

ScreenPoint lerp(const ScreenPoint& a, const ScreenPoint& b, float t) {
  return {a.s + (b.s - a.s) * t, a.z + (b.z - a.z) * t};
}

}  // namespace

// [meshes] -------------------------------------------------------------------------------------

float straddle_scale(int sides) {
  return 2.0f / (1.0f + std::cos(std::numbers::pi_v<float> / sides));
}

// The level whose outline deviates by at most `tol_px` from a circle of radius r_px pixels.
int mesh_level(float r_px, float tol_px) {
  const int n = static_cast<int>(std::size(kMeshLevels));
  for (int i = 0; i < n; ++i) {
    const float c = std::cos(std::numbers::pi_v<float> / kMeshLevels[i]);
    if (r_px * (1 - c) / (1 + c) <= tol_px) return i;
  }
  return n - 1;
}

// Unit cylinder along +z from z=0 to z=1, radius 1 (straddled), with caps.
std::vector<MeshVertex> cylinder_mesh(int sides) {
  std::vector<MeshVertex> v;
  const float k = straddle_scale(sides);
  for (int i = 0; i < sides; ++i) {
    const float a0 = 2 * std::numbers::pi_v<float> * i / sides,
                a1 = 2 * std::numbers::pi_v<float> * (i + 1) / sides;
    const float n0x = std::cos(a0), n0y = std::sin(a0), n1x = std::cos(a1), n1y = std::sin(a1);
    const float c0 = k * n0x, s0 = k * n0y, c1 = k * n1x, s1 = k * n1y;
    const MeshVertex q[4] = {{{c0, s0, 0}, {n0x, n0y, 0}},
                             {{c1, s1, 0}, {n1x, n1y, 0}},
                             {{c1, s1, 1}, {n1x, n1y, 0}},
                             {{c0, s0, 1}, {n0x, n0y, 0}}};
    for (int k : {0, 1, 2, 0, 2, 3}) v.push_back(q[k]);
    v.push_back({{0, 0, 1}, {0, 0, 1}});
    v.push_back({{c0, s0, 1}, {0, 0, 1}});
    v.push_back({{c1, s1, 1}, {0, 0, 1}});
    v.push_back({{0, 0, 0}, {0, 0, -1}});
    v.push_back({{c1, s1, 0}, {0, 0, -1}});
    v.push_back({{c0, s0, 0}, {0, 0, -1}});
  }
  return v;
}

// Unit sphere (latitude-longitude, straddled), as many stacks as half the slices (equal steps).
std::vector<MeshVertex> sphere_mesh(int slices) {
  std::vector<MeshVertex> v;
  const int stacks = slices / 2;
  const float k = straddle_scale(slices);
  auto at = [&](int i, int j) {
    const float th = std::numbers::pi_v<float> * j / stacks,
                ph = 2 * std::numbers::pi_v<float> * i / slices;
    const float x = std::sin(th) * std::cos(ph), y = std::sin(th) * std::sin(ph), z = std::cos(th);
    return MeshVertex{{k * x, k * y, k * z}, {x, y, z}};
  };
  for (int j = 0; j < stacks; ++j)
    for (int i = 0; i < slices; ++i) {
      const MeshVertex a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
      if (j > 0) {
        v.push_back(a);
        v.push_back(d);
        v.push_back(b);
      }
      if (j < stacks - 1) {
        v.push_back(b);
        v.push_back(d);
        v.push_back(c);
      }
    }
  return v;
}

// Unit cube [-1, 1]^3, two triangles per face, counter-clockwise seen from outside.
std::vector<MeshVertex> box_mesh() {
  std::vector<MeshVertex> v;
  for (int axis = 0; axis < 3; ++axis)
    for (float side : {-1.0f, 1.0f}) {
      const int u = (axis + 1) % 3, w = (axis + 2) % 3;
      auto corner = [&](float a, float b) {
        MeshVertex m{};
        m.p[axis] = side;
        m.p[u] = a * side;  // mirrored on the far side: the winding stays outward
        m.p[w] = b;
        m.n[axis] = side;
        return m;
      };
      const MeshVertex q[4] = {corner(-1, -1), corner(1, -1), corner(1, 1), corner(-1, 1)};
      for (int k : {0, 1, 2, 0, 2, 3}) v.push_back(q[k]);
    }
  return v;
}

Instance make_instance(const Eigen::Matrix3f& r, const Eigen::Vector3f& s, const Eigen::Vector3f& o,
                       const Color& c) {
  Instance in{};
  for (int i = 0; i < 3; ++i) {
    in.ax[i] = r(i, 0);
    in.ay[i] = r(i, 1);
    in.az[i] = r(i, 2);
    in.scale[i] = s[i];
    in.offset[i] = o[i];
  }
  in.color[0] = c.r;
  in.color[1] = c.g;
  in.color[2] = c.b;
  in.color[3] = c.a;
  return in;
}

// A rotation whose z column is `axis` (unit).
Eigen::Matrix3f frame_from_axis(const Eigen::Vector3f& axis) {
  const Eigen::Vector3f helper =
      std::abs(axis.z()) < 0.9f ? Eigen::Vector3f::UnitZ() : Eigen::Vector3f::UnitX();
  const Eigen::Vector3f x = helper.cross(axis).normalized();
  const Eigen::Vector3f y = axis.cross(x);
  Eigen::Matrix3f r;
  r.col(0) = x;
  r.col(1) = y;
  r.col(2) = axis;
  return r;
}

// [pixel boxes] --------------------------------------------------------------------------------
bool intersect(const PixelRect& a, const PixelRect& b) {
  return !a.empty() && !b.empty() && a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1;
}

// Pixels a view's geometry can touch, conservatively, as [x0, x1) x [y0, y1) in the view's own
// GL window coordinates (origin bottom-left); the whole view when anything is behind the eye.
PixelRect geometry_rect(const View& v) {
  const Eigen::Matrix4f vp = v.camera.view_projection().cast<float>();
  const PixelRect whole{0, 0, v.width, v.height};
  float lo_x = 1e30f, lo_y = 1e30f, hi_x = -1e30f, hi_y = -1e30f;
  bool behind = false;
  auto add = [&](const Eigen::Vector3f& p, float margin_px) {
    const Eigen::Vector4f c = vp * p.homogeneous();
    if (c.w() <= 1e-6f) {
      behind = true;
      return;
    }
    const float x = (c.x() / c.w() + 1) * 0.5f * v.width, y = (c.y() / c.w() + 1) * 0.5f * v.height;
    lo_x = std::min(lo_x, x - margin_px);
    hi_x = std::max(hi_x, x + margin_px);
    lo_y = std::min(lo_y, y - margin_px);
    hi_y = std::max(hi_y, y + margin_px);
  };
  // Corners of the axis-aligned box of radius r around p (contains the sphere / cylinder end).
  auto add_ball = [&](const Eigen::Vector3f& p, float r) {
    for (int k = 0; k < 8; ++k)
      add(p + Eigen::Vector3f(k & 1 ? r : -r, k & 2 ? r : -r, k & 4 ? r : -r), 2.0f);
  };
  for (const auto& c : v.scene.cylinders) {
    add_ball(c.a, c.radius);
    add_ball(c.b, c.radius);
  }
  for (const auto& sp : v.scene.spheres) add_ball(sp.center, sp.radius);
  for (const auto& bx : v.scene.boxes)
    for (int k = 0; k < 8; ++k)
      add(bx.center + bx.axes * Eigen::Vector3f(k & 1 ? bx.half_size.x() : -bx.half_size.x(),
                                                k & 2 ? bx.half_size.y() : -bx.half_size.y(),
                                                k & 4 ? bx.half_size.z() : -bx.half_size.z()),
          2.0f);
  for (const auto& line : v.scene.lines)
    for (std::size_t i = 1; i < line.points.size(); ++i) {
      // Segments with an end behind the eye are not drawn (draw_view_lines skips them).
      const Eigen::Vector4f c0 = vp * line.points[i - 1].homogeneous(),
                            c1 = vp * line.points[i].homogeneous();
      if (c0.w() <= 1e-6f || c1.w() <= 1e-6f) continue;
      add(line.points[i - 1], line.width_px * 0.5f + 2.0f);
      add(line.points[i], line.width_px * 0.5f + 2.0f);
    }
  if (behind) return whole;
  if (lo_x > hi_x) return {};
  PixelRect r{static_cast<int>(std::floor(lo_x)), static_cast<int>(std::floor(lo_y)),
              static_cast<int>(std::ceil(hi_x)) + 1, static_cast<int>(std::ceil(hi_y)) + 1};
  r.x0 = std::clamp(r.x0, 0, v.width);
  r.x1 = std::clamp(r.x1, 0, v.width);
  r.y0 = std::clamp(r.y0, 0, v.height);
  r.y1 = std::clamp(r.y1, 0, v.height);
  return r;
}

// [strokes] ------------------------------------------------------------------------------------

// Drops points within `tol` px of the chord between the last kept point and a later one, whose
// depth also stays within `ztol` (NDC) of the chord's (so two lines along the same path keep
// their depth order, see draw_view_lines), and coincident points. Greedy from the start, so the
// thinned prefix of a trail that grows from frame to frame stays the same; chords span at most 64
// points (bounded work). A 1 kHz path drawn at 720p has several points per pixel: most go.
void thin_polyline(std::vector<ScreenPoint>& pts, float tol, float ztol) {
  if (pts.size() < 3) return;
  std::vector<ScreenPoint> out{pts.front()};
  std::size_t anchor = 0;
  auto fits = [&](std::size_t a, std::size_t b) {  // all points strictly between within tol of a-b
    const Eigen::Vector2f d = pts[b].s - pts[a].s;
    const float len2 = d.squaredNorm();
    for (std::size_t k = a + 1; k < b; ++k) {
      const Eigen::Vector2f e = pts[k].s - pts[a].s;
      const float u = len2 > 0 ? std::clamp(e.dot(d) / len2, 0.0f, 1.0f) : 0.0f;
      if ((e - u * d).squaredNorm() > tol * tol) return false;
      if (std::abs(pts[k].z - (pts[a].z + u * (pts[b].z - pts[a].z))) > ztol) return false;
    }
    return true;
  };
  for (std::size_t j = anchor + 2; j < pts.size(); ++j) {
    if (j - anchor <= 64 && fits(anchor, j)) continue;
    anchor = j - 1;
    if ((pts[anchor].s - out.back().s).squaredNorm() > 1e-8f) out.push_back(pts[anchor]);
  }
  if ((pts.back().s - out.back().s).squaredNorm() > 1e-8f || out.size() == 1)
    out.push_back(pts.back());
  pts.swap(out);
}

// One stroke of half width hw (px) along pts as triangles: butt ends, miter joins (the quads of
// neighbouring segments share their edge, so no gaps or overlaps), bevelled where the miter
// would be longer than 2 hw (turns sharper than 120 degrees). `bias` is subtracted from depth.
void emit_polyline(const std::vector<ScreenPoint>& pts, float hw, float W, float H,
                   const float rgba[4], float bias, std::vector<LineVertex>& verts) {
  auto put = [&](const Eigen::Vector2f& p, float z) {
    verts.push_back(
        {{p.x() / (W * 0.5f), p.y() / (H * 0.5f), z - bias}, {rgba[0], rgba[1], rgba[2], rgba[3]}});
  };
  // Segment normals (left of the direction); degenerate segments were thinned away.
  std::vector<Eigen::Vector2f> normal;
  for (std::size_t i = 1; i < pts.size(); ++i) {
    const Eigen::Vector2f d = pts[i].s - pts[i - 1].s;
    const float len = d.norm();
    normal.push_back(len > 1e-6f ? Eigen::Vector2f(-d.y() / len, d.x() / len)
                                 : (normal.empty() ? Eigen::Vector2f(0, 1) : normal.back()));
  }
  if (normal.empty()) return;
  // Left and right corners where segment i starts (lo) and ends (hi).
  Eigen::Vector2f start_off = normal.front() * hw;
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    Eigen::Vector2f end_off = normal[i] * hw, next_off = end_off;
    bool bevel = false;
    if (i + 2 < pts.size()) {
      const Eigen::Vector2f m = normal[i] + normal[i + 1];
      const float mn = m.norm();
      const float c = mn > 1e-6f ? (m / mn).dot(normal[i]) : 0.0f;  // cos of half the turn
      if (c >= 0.5f) {
        end_off = next_off = (m / mn) * (hw / c);
      } else {
        next_off = normal[i + 1] * hw;
        bevel = true;
      }
    }
    const ScreenPoint& a = pts[i];
    const ScreenPoint& b = pts[i + 1];
    put(a.s + start_off, a.z);
    put(a.s - start_off, a.z);
    put(b.s - end_off, b.z);
    put(a.s + start_off, a.z);
    put(b.s - end_off, b.z);
    put(b.s + end_off, b.z);
    if (bevel) {  // fill the outer wedge between the two segments' ends
      const Eigen::Vector2f d0 = b.s - a.s, d1 = pts[i + 2].s - b.s;
      const float side =
          d0.x() * d1.y() - d0.y() * d1.x() > 0 ? -1.0f : 1.0f;  // left turn: outer is right
      put(b.s, b.z);
      put(b.s + side * end_off, b.z);
      put(b.s + side * next_off, b.z);
    }
    start_off = next_off;
  }
}

void stroke_view_lines(const View& v, std::vector<LineVertex>& verts) {
  const Eigen::Matrix4f vp = v.camera.view_projection().cast<float>();
  const float W = static_cast<float>(v.width), H = static_cast<float>(v.height);
  std::vector<ScreenPoint> run, piece;
  for (std::size_t li = 0; li < v.scene.lines.size(); ++li) {
    const Polyline& line = v.scene.lines[li];
    const float hw = line.width_px * 0.5f;
    // Lines win the depth test against the surface they lie on (among themselves the GL pass
    // draws them in order without writing depth: the later one is on top).
    const float bias = 2e-5f;
    const float rgba[4] = {line.color.r, line.color.g, line.color.b, line.color.a};
    float phase = 0;
    // Runs of points in front of the eye (a segment with an end behind it is not drawn).
    for (std::size_t i = 0; i < line.points.size();) {
      run.clear();
      for (; i < line.points.size(); ++i) {
        const Eigen::Vector4f c = vp * line.points[i].homogeneous();
        if (c.w() <= 1e-6f) {
          ++i;
          break;
        }
        run.push_back({{c.x() / c.w() * W * 0.5f, c.y() / c.w() * H * 0.5f}, c.z() / c.w()});
      }
      thin_polyline(run, 0.1f, 2.5e-7f);  // 0.1 px, 2 depth steps
      if (run.size() < 2) continue;
      if (line.dash_px <= 0) {
        emit_polyline(run, hw, W, H, rgba, bias, verts);
        continue;
      }
      // Dashes: pieces of the run that are "on", each drawn with its joins.
      const float dash = line.dash_px;
      piece.clear();
      for (std::size_t k = 1; k < run.size(); ++k) {
        const ScreenPoint& p0 = run[k - 1];
        const ScreenPoint& p1 = run[k];
        const float len = (p1.s - p0.s).norm();
        float a = 0;
        while (a < len) {
          const float m = std::fmod(phase, 2 * dash);
          const bool on = m < dash;
          const float b = std::min(len, a + (on ? dash - m : 2 * dash - m));
          if (on) {
            if (piece.empty()) piece.push_back(lerp(p0, p1, a / len));
            piece.push_back(lerp(p0, p1, b / len));
            // A dash ends inside the segment; one reaching its end goes on into the next.
            if (b < len || k + 1 == run.size()) {
              emit_polyline(piece, hw, W, H, rgba, bias, verts);
              piece.clear();
            }
          } else if (!piece.empty()) {
            emit_polyline(piece, hw, W, H, rgba, bias, verts);
            piece.clear();
          }
          phase = std::fmod(phase + (b - a), 2 * dash);
          a = b;
        }
      }
      if (piece.size() >= 2) emit_polyline(piece, hw, W, H, rgba, bias, verts);
    }
  }
}

}  // namespace softik::render
