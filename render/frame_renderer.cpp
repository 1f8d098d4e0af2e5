// GL pass: instanced shaded cylinders and spheres, screen-space polylines, ImGui text and plots.
//
// [SECTION] meshes (unit cylinder, unit sphere)
// [SECTION] shaders
// [SECTION] framebuffers (MSAA colour + depth, resolve target)
// [SECTION] per-frame drawing
#include "render/frame_renderer.hpp"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>

#include "assets/assets.hpp"
#include "render/gl_context.hpp"
#include "render/plot_panel.hpp"

namespace softik::render {

namespace {

// [SECTION] meshes ------------------------------------------------------------------------------
struct MeshVertex {
  float p[3];
  float n[3];
};

// Meshes come in levels of detail: `sides` segments around (and sides / 2 stacks for spheres).
// The polygon's vertices sit a little outside the unit circle, at 2 / (1 + cos(pi / sides)), so
// that the outline straddles the circle: its largest deviation from the round shape is then
// r (1 - cos(pi / sides)) / (1 + cos(pi / sides)), half that of an inscribed polygon.
constexpr int kMeshLevels[] = {8, 10, 12, 16, 20, 24, 32, 48, 64};
float straddle_scale(int sides) { return 2.0f / (1.0f + std::cos(std::numbers::pi_v<float> / sides)); }

// The level whose outline deviates by at most `tol_px` from a circle of radius r_px pixels.
int mesh_level(float r_px, float tol_px = 0.15f) {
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
    const float a0 = 2 * std::numbers::pi_v<float> * i / sides, a1 = 2 * std::numbers::pi_v<float> * (i + 1) / sides;
    const float n0x = std::cos(a0), n0y = std::sin(a0), n1x = std::cos(a1), n1y = std::sin(a1);
    const float c0 = k * n0x, s0 = k * n0y, c1 = k * n1x, s1 = k * n1y;
    const MeshVertex q[4] = {{{c0, s0, 0}, {n0x, n0y, 0}}, {{c1, s1, 0}, {n1x, n1y, 0}},
                             {{c1, s1, 1}, {n1x, n1y, 0}}, {{c0, s0, 1}, {n0x, n0y, 0}}};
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
    const float th = std::numbers::pi_v<float> * j / stacks, ph = 2 * std::numbers::pi_v<float> * i / slices;
    const float x = std::sin(th) * std::cos(ph), y = std::sin(th) * std::sin(ph), z = std::cos(th);
    return MeshVertex{{k * x, k * y, k * z}, {x, y, z}};
  };
  for (int j = 0; j < stacks; ++j)
    for (int i = 0; i < slices; ++i) {
      const MeshVertex a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
      if (j > 0) { v.push_back(a); v.push_back(d); v.push_back(b); }
      if (j < stacks - 1) { v.push_back(b); v.push_back(d); v.push_back(c); }
    }
  return v;
}

// Per-instance data: rotation columns, scale, offset, colour.
struct Instance {
  float ax[3], ay[3], az[3], scale[3], offset[3], color[4];
};

Instance make_instance(const Eigen::Matrix3f& r, const Eigen::Vector3f& s, const Eigen::Vector3f& o, const Color& c) {
  Instance in{};
  for (int i = 0; i < 3; ++i) {
    in.ax[i] = r(i, 0);
    in.ay[i] = r(i, 1);
    in.az[i] = r(i, 2);
    in.scale[i] = s[i];
    in.offset[i] = o[i];
  }
  in.color[0] = c.r; in.color[1] = c.g; in.color[2] = c.b; in.color[3] = c.a;
  return in;
}

// A rotation whose z column is `axis` (unit).
Eigen::Matrix3f frame_from_axis(const Eigen::Vector3f& axis) {
  const Eigen::Vector3f helper = std::abs(axis.z()) < 0.9f ? Eigen::Vector3f::UnitZ() : Eigen::Vector3f::UnitX();
  const Eigen::Vector3f x = helper.cross(axis).normalized();
  const Eigen::Vector3f y = axis.cross(x);
  Eigen::Matrix3f r;
  r.col(0) = x;
  r.col(1) = y;
  r.col(2) = axis;
  return r;
}

// [SECTION] shaders -------------------------------------------------------------------------------
const char* kMeshVs = R"(#version 330 core
layout(location=0) in vec3 p; layout(location=1) in vec3 n;
layout(location=2) in vec3 ax; layout(location=3) in vec3 ay; layout(location=4) in vec3 az;
layout(location=5) in vec3 sc; layout(location=6) in vec3 off; layout(location=7) in vec4 col;
uniform mat4 vp;
out vec3 wn; out vec3 wp; out vec4 c;
void main() {
  mat3 r = mat3(ax, ay, az);
  wp = r * (sc * p) + off;
  wn = normalize(r * (n / sc));
  c = col;
  gl_Position = vp * vec4(wp, 1.0);
})";
const char* kMeshFs = R"(#version 330 core
in vec3 wn; in vec3 wp; in vec4 c;
uniform vec3 eye; uniform vec3 key;
out vec4 o;
void main() {
  vec3 n = normalize(wn);
  vec3 v = normalize(eye - wp);
  if (dot(n, v) < 0.0) n = -n;
  float d1 = max(dot(n, key), 0.0);
  float d2 = max(dot(n, v), 0.0);
  vec3 h = normalize(key + v);
  float sp = pow(max(dot(n, h), 0.0), 40.0);
  vec3 rgb = c.rgb * (0.28 + 0.45 * d1 + 0.35 * d2) + vec3(0.22 * sp);
  o = vec4(min(rgb, vec3(1.0)), c.a);
})";
const char* kLineVs = R"(#version 330 core
layout(location=0) in vec3 p; layout(location=1) in vec4 col;
out vec4 c;
void main() { c = col; gl_Position = vec4(p, 1.0); })";
const char* kLineFs = R"(#version 330 core
in vec4 c; out vec4 o; void main() { o = c; })";

GLuint compile(GLenum type, const char* src, std::string& log) {
  const GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char buf[1024];
    glGetShaderInfoLog(s, sizeof buf, nullptr, buf);
    log += buf;
  }
  return s;
}

GLuint link_program(const char* vs, const char* fs, std::string& log) {
  const GLuint p = glCreateProgram();
  const GLuint a = compile(GL_VERTEX_SHADER, vs, log), b = compile(GL_FRAGMENT_SHADER, fs, log);
  glAttachShader(p, a);
  glAttachShader(p, b);
  glLinkProgram(p);
  glDeleteShader(a);
  glDeleteShader(b);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char buf[1024];
    glGetProgramInfoLog(p, sizeof buf, nullptr, buf);
    log += buf;
  }
  return p;
}

// Pixels a view's geometry can touch, conservatively, as [x0, x1) x [y0, y1) in the view's own
// GL window coordinates (origin bottom-left); the whole view when anything is behind the eye.
struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool empty() const { return x1 <= x0 || y1 <= y0; }
};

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
  for (const auto& line : v.scene.lines)
    for (std::size_t i = 1; i < line.points.size(); ++i) {
      // Segments with an end behind the eye are not drawn (draw_view_lines skips them).
      const Eigen::Vector4f c0 = vp * line.points[i - 1].homogeneous(), c1 = vp * line.points[i].homogeneous();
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

struct LineVertex {
  float p[3];
  float c[4];
};

// A polyline point in pixels from the view's centre (y up) with its NDC depth.
struct ScreenPoint {
  Eigen::Vector2f s;
  float z;
};

ScreenPoint lerp(const ScreenPoint& a, const ScreenPoint& b, float t) {
  return {a.s + (b.s - a.s) * t, a.z + (b.z - a.z) * t};
}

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
  if ((pts.back().s - out.back().s).squaredNorm() > 1e-8f || out.size() == 1) out.push_back(pts.back());
  pts.swap(out);
}

// One stroke of half width hw (px) along pts as triangles: butt ends, miter joins (the quads of
// neighbouring segments share their edge, so no gaps or overlaps), bevelled where the miter
// would be longer than 2 hw (turns sharper than 120 degrees). `bias` is subtracted from depth.
void emit_polyline(const std::vector<ScreenPoint>& pts, float hw, float W, float H, const float rgba[4], float bias,
                   std::vector<LineVertex>& verts) {
  auto put = [&](const Eigen::Vector2f& p, float z) {
    verts.push_back({{p.x() / (W * 0.5f), p.y() / (H * 0.5f), z - bias}, {rgba[0], rgba[1], rgba[2], rgba[3]}});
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
      const float side = d0.x() * d1.y() - d0.y() * d1.x() > 0 ? -1.0f : 1.0f;  // left turn: outer is right
      put(b.s, b.z);
      put(b.s + side * end_off, b.z);
      put(b.s + side * next_off, b.z);
    }
    start_off = next_off;
  }
}

bool intersect(const PixelRect& a, const PixelRect& b) {
  return !a.empty() && !b.empty() && a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1;
}

// Pixels a draw list's triangle can touch: its box clipped to its command's clip rectangle, with a
// pixel of margin (top-left origin).
PixelRect triangle_pixels(const ImDrawList* dl, const ImDrawCmd& cmd, unsigned first_index) {
  float lo_x = 1e30f, lo_y = 1e30f, hi_x = -1e30f, hi_y = -1e30f;
  for (unsigned k = first_index; k < first_index + 3; ++k) {
    const ImVec2 p = dl->VtxBuffer[cmd.VtxOffset + dl->IdxBuffer[cmd.IdxOffset + k]].pos;
    lo_x = std::min(lo_x, p.x);
    lo_y = std::min(lo_y, p.y);
    hi_x = std::max(hi_x, p.x);
    hi_y = std::max(hi_y, p.y);
  }
  lo_x = std::max(lo_x, cmd.ClipRect.x);
  lo_y = std::max(lo_y, cmd.ClipRect.y);
  hi_x = std::min(hi_x, cmd.ClipRect.z);
  hi_y = std::min(hi_y, cmd.ClipRect.w);
  if (lo_x > hi_x || lo_y > hi_y) return {};
  return {static_cast<int>(std::floor(lo_x)) - 1, static_cast<int>(std::floor(lo_y)) - 1,
          static_cast<int>(std::ceil(hi_x)) + 1, static_cast<int>(std::ceil(hi_y)) + 1};
}

// Box of the pixels everything in the draw list can touch, clipped to [0, w) x [0, h).
PixelRect touched_pixels(const ImDrawList* dl, int w, int h) {
  PixelRect out;
  for (const ImDrawCmd& cmd : dl->CmdBuffer)
    for (unsigned k = 0; k + 3 <= cmd.ElemCount; k += 3) {
      const PixelRect t = triangle_pixels(dl, cmd, k);
      if (t.empty()) continue;
      out = out.empty() ? t : PixelRect{std::min(out.x0, t.x0), std::min(out.y0, t.y0), std::max(out.x1, t.x1),
                                        std::max(out.y1, t.y1)};
    }
  if (out.empty()) return {};
  return {std::clamp(out.x0, 0, w), std::clamp(out.y0, 0, h), std::clamp(out.x1, 0, w), std::clamp(out.y1, 0, h)};
}

// Whether any triangle in the draw list can touch a pixel of r.
bool touches(const ImDrawList* dl, const PixelRect& r) {
  for (const ImDrawCmd& cmd : dl->CmdBuffer)
    for (unsigned k = 0; k + 3 <= cmd.ElemCount; k += 3)
      if (intersect(triangle_pixels(dl, cmd, k), r)) return true;
  return false;
}

}  // namespace

struct FrameRenderer::Impl {
  std::unique_ptr<GlContext> gl;
  int msaa = 4;
  ImGuiContext* imgui = nullptr;
  PanelFonts fonts;
  ImFont* big = nullptr;
  float big_px = 20;
  GLuint mesh_prog = 0, line_prog = 0;
  GLint u_vp = -1, u_eye = -1, u_key = -1;
  // One vertex array per level of detail (kMeshLevels) and shape.
  struct Mesh {
    GLuint vao = 0, vbo = 0;
    GLsizei count = 0;
  };
  std::vector<Mesh> cylinders, spheres;
  GLuint vao_line = 0, vbo_inst = 0, vbo_line = 0;
  // Framebuffers for the current size: the multisampled pair covers only the 3D views' bounding
  // box (ms_w x ms_h); the single-sample target (fb_w x fb_h) is the whole frame.
  int fb_w = 0, fb_h = 0, ms_w = 0, ms_h = 0;
  GLuint fbo_ms = 0, rb_color_ms = 0, rb_depth = 0, fbo_res = 0, rb_res = 0;
  // The first plot panel without its cursor, drawn over the background into a frame-sized buffer
  // and copied into every frame while it stays the same: a movie's frames differ only in the
  // cursor, and the panel's thousands of antialiased line triangles and glyphs cost about as much
  // GL time as the multisampled views. `panel_rect` (top-left origin) bounds the panel's pixels.
  GLuint fbo_panel = 0, rb_panel = 0;
  bool panel_cache = true, panel_cached = false;
  PlotPanel cached_panel;
  Color cached_background;
  PixelRect panel_rect;
  std::vector<std::uint8_t> readback;
  bool record_text = false;
  std::vector<DrawnText> drawn_text, cached_panel_text;  // the last frame's texts; the cached panel's
  std::string font_data;  // ImGui keeps pointers into it

  ~Impl() {
    if (!gl) return;
    (void)gl->make_current();
    if (imgui) {
      ImGui::SetCurrentContext(imgui);
      ImGui_ImplOpenGL3_Shutdown();
      ImGui::DestroyContext(imgui);
    }
    release_framebuffers();
    for (auto* meshes : {&cylinders, &spheres})
      for (Mesh& mesh : *meshes) {
        glDeleteBuffers(1, &mesh.vbo);
        glDeleteVertexArrays(1, &mesh.vao);
      }
    GLuint bufs[] = {vbo_inst, vbo_line};
    glDeleteBuffers(2, bufs);
    glDeleteVertexArrays(1, &vao_line);
    glDeleteProgram(mesh_prog);
    glDeleteProgram(line_prog);
  }

  void release_framebuffers() {
    if (fbo_ms) glDeleteFramebuffers(1, &fbo_ms);
    if (fbo_res) glDeleteFramebuffers(1, &fbo_res);
    if (fbo_panel) glDeleteFramebuffers(1, &fbo_panel);
    GLuint rbs[] = {rb_color_ms, rb_depth, rb_res, rb_panel};
    glDeleteRenderbuffers(4, rbs);
    fbo_ms = fbo_res = fbo_panel = rb_color_ms = rb_depth = rb_res = rb_panel = 0;
    fb_w = fb_h = ms_w = ms_h = 0;
    panel_cached = false;
  }

  // [SECTION] framebuffers ---------------------------------------------------------------------------
  Status ensure_framebuffers(int w, int h, int mw, int mh) {
    if (w == fb_w && h == fb_h && mw == ms_w && mh == ms_h) return Status::success();
    release_framebuffers();
    if (w > gl->max_size() || h > gl->max_size())
      return invalid_input("frame " + std::to_string(w) + "x" + std::to_string(h) + " exceeds the GL maximum " +
                           std::to_string(gl->max_size()));
    mw = std::max(mw, 1);
    mh = std::max(mh, 1);
    glGenRenderbuffers(1, &rb_color_ms);
    glBindRenderbuffer(GL_RENDERBUFFER, rb_color_ms);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, msaa > 1 ? msaa : 0, GL_RGBA8, mw, mh);
    glGenRenderbuffers(1, &rb_depth);
    glBindRenderbuffer(GL_RENDERBUFFER, rb_depth);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, msaa > 1 ? msaa : 0, GL_DEPTH_COMPONENT24, mw, mh);
    glGenFramebuffers(1, &fbo_ms);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_ms);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, rb_color_ms);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, rb_depth);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      return runtime_error("multisample framebuffer incomplete (" + std::to_string(w) + "x" + std::to_string(h) + ")");
    // Single-sample RGBA8 targets: the resolve (what is read back) and the cached plot panel.
    auto color_target = [w, h](GLuint& rb, GLuint& fbo) {
      glGenRenderbuffers(1, &rb);
      glBindRenderbuffer(GL_RENDERBUFFER, rb);
      glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
      glGenFramebuffers(1, &fbo);
      glBindFramebuffer(GL_FRAMEBUFFER, fbo);
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, rb);
      return glCheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE;
    };
    if (!color_target(rb_res, fbo_res)) return runtime_error("resolve framebuffer incomplete");
    if (!color_target(rb_panel, fbo_panel)) return runtime_error("plot panel framebuffer incomplete");
    fb_w = w;
    fb_h = h;
    ms_w = mw;
    ms_h = mh;
    return check_gl_errors("framebuffer setup");
  }

  // [SECTION] per-frame drawing ------------------------------------------------------------------------
  // An instance with its view depth (for sorting) and level of detail.
  struct Placed {
    float depth;
    int level;
    Instance inst;
  };

  // Draws the instances in order, one instanced call per run of the same level (GL 3.3 has no
  // base instance: each run's instances are uploaded for its call).
  void draw_meshes(const std::vector<Placed>& xs, const std::vector<Mesh>& meshes) {
    std::vector<Instance> inst;
    for (std::size_t i = 0; i < xs.size();) {
      inst.clear();
      std::size_t j = i;
      for (; j < xs.size() && xs[j].level == xs[i].level; ++j) inst.push_back(xs[j].inst);
      const Mesh& mesh = meshes[xs[i].level];
      glBindVertexArray(mesh.vao);
      glBindBuffer(GL_ARRAY_BUFFER, vbo_inst);
      glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(inst.size() * sizeof(Instance)), inst.data(), GL_STREAM_DRAW);
      glDrawArraysInstanced(GL_TRIANGLES, 0, mesh.count, static_cast<GLsizei>(inst.size()));
      i = j;
    }
  }

  // Robot meshes of one view; translucent ones (alpha < 1) after the opaque ones, far to near.
  // Each instance gets the coarsest mesh whose outline stays within 0.15 px of the round shape
  // at its projected size (robot links are a few pixels wide: 20 segments were ~4x too many).
  void draw_view_meshes(const View& v, bool translucent) {
    std::vector<Placed> cyl, sph;
    const Eigen::Matrix4d vm = v.camera.view();
    const Camera& cam = v.camera;
    const double focal_px = cam.orthographic ? 0.5 * cam.height / cam.ortho_half_h
                                             : 0.5 * cam.height / std::tan(0.5 * cam.fov_y_deg * std::numbers::pi / 180.0);
    auto depth = [&](const Eigen::Vector3f& p) {
      return static_cast<float>((vm * p.cast<double>().homogeneous()).z());
    };
    // Pixels per mm at view depth z (negative in front of the camera).
    auto px_per_mm = [&](float z) {
      return static_cast<float>(cam.orthographic ? focal_px : focal_px / std::max(-static_cast<double>(z), 1e-3));
    };
    for (const auto& c : v.scene.cylinders) {
      if ((c.color.a < 1.0f) != translucent) continue;
      Eigen::Vector3f d = c.b - c.a;
      const float len = d.norm();
      if (len <= 1e-6f) continue;
      const float za = depth(c.a), zb = depth(c.b);
      const int level = mesh_level(c.radius * std::max(px_per_mm(za), px_per_mm(zb)));
      cyl.push_back({depth(0.5f * (c.a + c.b)), level,
                     make_instance(frame_from_axis(d / len), Eigen::Vector3f(c.radius, c.radius, len), c.a, c.color)});
    }
    for (const auto& s : v.scene.spheres) {
      if ((s.color.a < 1.0f) != translucent) continue;
      const float z = depth(s.center);
      sph.push_back({z, mesh_level(s.radius * px_per_mm(z)),
                     make_instance(Eigen::Matrix3f::Identity(), Eigen::Vector3f::Constant(s.radius), s.center, s.color)});
    }
    for (auto* xs : {&cyl, &sph}) {
      if (translucent)
        std::stable_sort(xs->begin(), xs->end(), [](const Placed& a, const Placed& b) { return a.depth < b.depth; });
      else  // any order: group the levels
        std::stable_sort(xs->begin(), xs->end(), [](const Placed& a, const Placed& b) { return a.level < b.level; });
    }
    draw_meshes(cyl, cylinders);
    draw_meshes(sph, spheres);
  }

  // Polylines as screen-space triangles in NDC (pixel widths, optional dashes), depth tested.
  void draw_view_lines(const View& v) {
    std::vector<LineVertex> verts;
    const Eigen::Matrix4f vp = v.camera.view_projection().cast<float>();
    const float W = static_cast<float>(v.width), H = static_cast<float>(v.height);
    std::vector<ScreenPoint> run, piece;
    for (std::size_t li = 0; li < v.scene.lines.size(); ++li) {
      const Polyline& line = v.scene.lines[li];
      const float hw = line.width_px * 0.5f;
      // Lines win the depth test against the surface they lie on, and a later line wins over an
      // earlier one along the same path (a trail over the desired path: thinned differently,
      // their depths would otherwise fight and speckle): 16 more 24-bit depth steps per line.
      const float bias = 2e-5f + 2e-6f * static_cast<float>(li);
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
            phase += b - a;
            a = b;
          }
        }
        if (piece.size() >= 2) emit_polyline(piece, hw, W, H, rgba, bias, verts);
      }
    }
    if (verts.empty()) return;
    glUseProgram(line_prog);
    glBindVertexArray(vao_line);
    glBindBuffer(GL_ARRAY_BUFFER, vbo_line);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(verts.size() * sizeof(LineVertex)), verts.data(), GL_STREAM_DRAW);
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(verts.size()));
  }

  ImDrawList* begin_imgui_frame(const FrameDrawList& f) {
    ImGui::SetCurrentContext(imgui);
    ImGuiIO& io = ImGui::GetIO();
    io.DisplaySize = ImVec2(static_cast<float>(f.width), static_cast<float>(f.height));
    io.DeltaTime = 1.0f / 30.0f;
    ImGui_ImplOpenGL3_NewFrame();
    ImGui::NewFrame();
    return ImGui::GetBackgroundDrawList();
  }

  // Draws the static part of f's first panel into fbo_panel unless it is there already. The same
  // display size and ImGui geometry as in the frame: the copy holds the very pixels drawing the
  // panel over the background in the frame would give.
  void update_panel_cache(const FrameDrawList& f) {
    const PlotPanel& p = f.panels.front();
    const Color& bg = f.background;
    if (panel_cached && bg.r == cached_background.r && bg.g == cached_background.g && bg.b == cached_background.b &&
        same_static_part(cached_panel, p))
      return;
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_panel);
    glViewport(0, 0, f.width, f.height);
    glClearColor(bg.r, bg.g, bg.b, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    ImDrawList* dl = begin_imgui_frame(f);
    cached_panel_text.clear();
    PanelFonts panel_fonts = fonts;
    panel_fonts.record = &cached_panel_text;
    draw_plot_panel(dl, p, panel_fonts, PanelPart::Static);
    panel_rect = touched_pixels(dl, f.width, f.height);
    ImGui::Render();
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_res);
    cached_panel = p;
    cached_background = bg;
    panel_cached = true;
  }

  // Text and plots over the resolved frame; `views_box` (top-left origin) is the multisampled box.
  void draw_overlay(const FrameDrawList& f, const PixelRect& views_box) {
    const bool cache = panel_cache && !f.panels.empty();
    if (cache) update_panel_cache(f);
    ImDrawList* dl = begin_imgui_frame(f);
    auto col = [](const Color& c) {
      auto b = [](float v) { return static_cast<int>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); };
      return IM_COL32(b(c.r), b(c.g), b(c.b), b(c.a));
    };
    const float tp = fonts.text_px;
    std::vector<DrawnText>* rec = record_text ? &drawn_text : nullptr;
    drawn_text.clear();
    // Labels of every view, clipped to the view.
    for (const auto& v : f.views) {
      dl->PushClipRect(ImVec2(v.x, v.y), ImVec2(v.x + v.width, v.y + v.height), true);
      for (const auto& l : v.scene.labels) {
        const Eigen::Vector3d p = v.camera.project(l.anchor.cast<double>());
        if (p.z() > 1.0 || p.z() < -1.0) continue;
        const ImVec2 sz = fonts.text->CalcTextSizeA(tp, 1e9f, 0, l.text.c_str());
        add_text(dl, fonts.text, tp, std::round(v.x + p.x() + l.dx_px - sz.x * 0.5f),
                 std::round(v.y + p.y() + l.dy_px - sz.y * 0.5f), col(l.color), l.text, "view label", rec);
      }
      if (!v.caption.empty())
        add_text(dl, fonts.text, tp, v.x + tp * 0.6f, v.y + tp * 0.4f, IM_COL32(110, 110, 110, 255), v.caption,
                 "caption", rec);
      dl->PopClipRect();
      if (v.x > 0) dl->AddLine(ImVec2(v.x + 0.5f, v.y), ImVec2(v.x + 0.5f, v.y + v.height), IM_COL32(210, 210, 210, 255), 1.0f);
    }
    // Title strip.
    if (!f.title.empty() || !f.subtitle.empty()) {
      add_text(dl, big, big_px, std::round(big_px * 0.6f), std::round(big_px * 0.35f), IM_COL32(25, 25, 25, 255),
               f.title, "title", rec);
      const ImVec2 sz = fonts.text->CalcTextSizeA(fonts.title_px, 1e9f, 0, f.subtitle.c_str());
      add_text(dl, fonts.title, fonts.title_px, std::round(f.width - sz.x - big_px * 0.6f), std::round(big_px * 0.5f),
               IM_COL32(60, 60, 60, 255), f.subtitle, "time", rec);
    }
    // The cached panel is drawn first, as a copy; that equals drawing it here when nothing drawn
    // so far (views, labels, title) touches its pixels. Its cursor comes in the usual order.
    const bool copy_panel = cache && !intersect(panel_rect, views_box) && !touches(dl, panel_rect);
    if (copy_panel && rec) rec->insert(rec->end(), cached_panel_text.begin(), cached_panel_text.end());
    PanelFonts panel_fonts = fonts;
    panel_fonts.record = rec;
    for (std::size_t i = 0; i < f.panels.size(); ++i)
      draw_plot_panel(dl, f.panels[i], panel_fonts, i == 0 && copy_panel ? PanelPart::Cursor : PanelPart::All);
    ImGui::Render();
    if (copy_panel && !panel_rect.empty()) {
      const PixelRect& r = panel_rect;
      glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_panel);
      glBindFramebuffer(GL_DRAW_FRAMEBUFFER, fbo_res);
      glBlitFramebuffer(r.x0, f.height - r.y1, r.x1, f.height - r.y0, r.x0, f.height - r.y1, r.x1, f.height - r.y0,
                        GL_COLOR_BUFFER_BIT, GL_NEAREST);
      glBindFramebuffer(GL_FRAMEBUFFER, fbo_res);
    }
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  }
};

FrameRenderer::FrameRenderer() : impl_(std::make_unique<Impl>()) {}
FrameRenderer::~FrameRenderer() = default;
const std::string& FrameRenderer::description() const { return impl_->gl->description(); }
int FrameRenderer::msaa() const { return impl_->msaa; }
void FrameRenderer::set_record_text(bool enabled) { impl_->record_text = enabled; }
const std::vector<DrawnText>& FrameRenderer::drawn_text() const { return impl_->drawn_text; }
void FrameRenderer::set_panel_cache(bool enabled) {
  impl_->panel_cache = enabled;
  impl_->panel_cached = false;
}

Result<std::unique_ptr<FrameRenderer>> FrameRenderer::create(int msaa, int text_height) {
  std::unique_ptr<FrameRenderer> r(new FrameRenderer());
  Impl& m = *r->impl_;
  auto gl = GlContext::create();
  if (!gl.ok()) return gl.error();
  m.gl = std::move(gl).value();
  if (msaa > 1 && msaa > m.gl->max_samples())
    return invalid_input("msaa " + std::to_string(msaa) + " exceeds the driver's maximum of " +
                         std::to_string(m.gl->max_samples()) + " samples");
  m.msaa = msaa;

  // Shaders.
  std::string log;
  m.mesh_prog = link_program(kMeshVs, kMeshFs, log);
  m.line_prog = link_program(kLineVs, kLineFs, log);
  if (!log.empty()) return runtime_error("shader compilation failed: " + log);
  m.u_vp = glGetUniformLocation(m.mesh_prog, "vp");
  m.u_eye = glGetUniformLocation(m.mesh_prog, "eye");
  m.u_key = glGetUniformLocation(m.mesh_prog, "key");

  // Meshes with instance attributes 2..7.
  glGenBuffers(1, &m.vbo_inst);
  auto make_mesh = [&](const std::vector<MeshVertex>& verts) {
    Impl::Mesh mesh;
    glGenVertexArrays(1, &mesh.vao);
    glBindVertexArray(mesh.vao);
    glGenBuffers(1, &mesh.vbo);
    glBindBuffer(GL_ARRAY_BUFFER, mesh.vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(verts.size() * sizeof(MeshVertex)), verts.data(), GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(MeshVertex), reinterpret_cast<void*>(0));
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(MeshVertex), reinterpret_cast<void*>(12));
    glBindBuffer(GL_ARRAY_BUFFER, m.vbo_inst);
    for (int a = 0; a < 6; ++a) {
      glEnableVertexAttribArray(2 + a);
      glVertexAttribPointer(2 + a, a == 5 ? 4 : 3, GL_FLOAT, GL_FALSE, sizeof(Instance),
                            reinterpret_cast<void*>(static_cast<std::uintptr_t>(a * 12)));
      glVertexAttribDivisor(2 + a, 1);
    }
    mesh.count = static_cast<GLsizei>(verts.size());
    return mesh;
  };
  for (int sides : kMeshLevels) {
    m.cylinders.push_back(make_mesh(cylinder_mesh(sides)));
    m.spheres.push_back(make_mesh(sphere_mesh(sides)));
  }
  glGenVertexArrays(1, &m.vao_line);
  glBindVertexArray(m.vao_line);
  glGenBuffers(1, &m.vbo_line);
  glBindBuffer(GL_ARRAY_BUFFER, m.vbo_line);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(LineVertex), reinterpret_cast<void*>(0));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, sizeof(LineVertex), reinterpret_cast<void*>(12));
  glBindVertexArray(0);

  // ImGui with the embedded font at sizes derived from the frame height.
  const auto font = softik::assets::find("assets/DejaVuSans.ttf");
  if (!font) return runtime_error("embedded font assets/DejaVuSans.ttf is missing");
  m.font_data.assign(font->data(), font->size());
  IMGUI_CHECKVERSION();
  m.imgui = ImGui::CreateContext();
  ImGui::SetCurrentContext(m.imgui);
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;
  io.LogFilename = nullptr;
  ImFontConfig cfg;
  cfg.FontDataOwnedByAtlas = false;
  cfg.OversampleH = 2;
  const float base = std::clamp(text_height / 52.0f, 11.0f, 40.0f);
  m.fonts.text_px = std::round(base);
  m.fonts.title_px = std::round(base * 1.15f);
  m.big_px = std::round(base * 1.5f);
  auto add = [&](float px) {
    return io.Fonts->AddFontFromMemoryTTF(m.font_data.data(), static_cast<int>(m.font_data.size()), px, &cfg);
  };
  m.fonts.text = add(m.fonts.text_px);
  m.fonts.title = add(m.fonts.title_px);
  m.big = add(m.big_px);
  if (!m.fonts.text || !m.fonts.title || !m.big) return runtime_error("cannot load the embedded font");
  if (!ImGui_ImplOpenGL3_Init("#version 330 core")) return runtime_error("ImGui OpenGL3 backend failed to initialise");
  if (Status s = check_gl_errors("renderer setup"); !s.ok()) return s.error();
  return r;
}

Status FrameRenderer::render(const FrameDrawList& f, Image& out) {
  Impl& m = *impl_;
  if (f.width <= 0 || f.height <= 0) return invalid_input("empty frame size");
  // Bounding box of the 3D views (top-left origin, clipped to the frame). Only the views need
  // multisampling: text and plots are ImGui geometry with their own antialiasing, so they are
  // drawn after the resolve into the single-sample frame, and the multisampled buffers (clear,
  // per-sample depth and colour, resolve) cover just this box.
  int bx0 = f.width, by0 = f.height, bx1 = 0, by1 = 0;
  for (const auto& v : f.views) {
    const int x0 = std::max(v.x, 0), y0 = std::max(v.y, 0);
    const int x1 = std::min(v.x + v.width, f.width), y1 = std::min(v.y + v.height, f.height);
    if (x1 <= x0 || y1 <= y0) continue;
    bx0 = std::min(bx0, x0);
    by0 = std::min(by0, y0);
    bx1 = std::max(bx1, x1);
    by1 = std::max(by1, y1);
  }
  const bool any_view = bx1 > bx0 && by1 > by0;
  const int bw = any_view ? bx1 - bx0 : 0, bh = any_view ? by1 - by0 : 0;
  const int gx0 = bx0, gy0 = f.height - by1;  // the box's lower-left corner in GL coordinates
  if (Status s = m.ensure_framebuffers(f.width, f.height, bw, bh); !s.ok()) return s;

  glDisable(GL_SCISSOR_TEST);
  glClearColor(f.background.r, f.background.g, f.background.b, 1.0f);
  glClearDepth(1.0);
  PixelRect drawn;  // in the box's coordinates: where the views' geometry may be
  if (any_view) {
    // Clear the views' box once (colour and depth; views do not overlap, so no per-view depth
    // clear: a scissored clear is a full-screen quad on llvmpipe).
    glBindFramebuffer(GL_FRAMEBUFFER, m.fbo_ms);
    glViewport(0, 0, bw, bh);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

    // Each 3D view: opaque meshes, lines, translucent meshes (ghost).
    glEnable(GL_SCISSOR_TEST);
    for (std::size_t i = 0; i < f.views.size(); ++i) {
      const View& v = f.views[i];
      const int vx = v.x - gx0, vy = f.height - v.y - v.height - gy0;
      // What the resolve has to cover (the rest of the box is background in every sample).
      if (PixelRect g = geometry_rect(v); !g.empty()) {
        g = {std::max(vx + g.x0, 0), std::max(vy + g.y0, 0), std::min(vx + g.x1, bw), std::min(vy + g.y1, bh)};
        if (!g.empty()) {
          if (drawn.empty()) drawn = g;
          drawn = {std::min(drawn.x0, g.x0), std::min(drawn.y0, g.y0), std::max(drawn.x1, g.x1), std::max(drawn.y1, g.y1)};
        }
      }
      glViewport(vx, vy, v.width, v.height);
      glScissor(vx, vy, v.width, v.height);
      bool overlaps = false;
      for (std::size_t j = 0; j < i; ++j) {
        const View& u = f.views[j];
        overlaps = overlaps || (v.x < u.x + u.width && u.x < v.x + v.width && v.y < u.y + u.height && u.y < v.y + v.height);
      }
      if (overlaps) glClear(GL_DEPTH_BUFFER_BIT);
      glEnable(GL_DEPTH_TEST);
      glDepthFunc(GL_LEQUAL);
      glDepthMask(GL_TRUE);
      glDisable(GL_BLEND);
      glUseProgram(m.mesh_prog);
      const Eigen::Matrix4f vp = v.camera.view_projection().cast<float>();
      glUniformMatrix4fv(m.u_vp, 1, GL_FALSE, vp.data());
      const Eigen::Vector3f eye = v.camera.eye.cast<float>();
      glUniform3f(m.u_eye, eye.x(), eye.y(), eye.z());
      // Key light from the upper left of the camera.
      const Eigen::Vector3d fwd = (v.camera.target - v.camera.eye).normalized();
      const Eigen::Vector3d right = fwd.cross(v.camera.up).normalized(), up = right.cross(fwd);
      const Eigen::Vector3f key = (-fwd - 0.6 * right + 0.9 * up).normalized().cast<float>();
      glUniform3f(m.u_key, key.x(), key.y(), key.z());
      // Opaque meshes are closed and wound counter-clockwise seen from outside (the instance
      // frames are rotations, scales positive): their back faces are always hidden behind their
      // front faces, so culling them changes no pixel and halves the multisampled triangles.
      glEnable(GL_CULL_FACE);
      glCullFace(GL_BACK);
      glFrontFace(GL_CCW);
      m.draw_view_meshes(v, false);
      glDisable(GL_CULL_FACE);
      glEnable(GL_BLEND);
      glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
      m.draw_view_lines(v);
      glUseProgram(m.mesh_prog);
      glDepthMask(GL_FALSE);
      m.draw_view_meshes(v, true);  // both faces: the far side shows through the ghost
      glDepthMask(GL_TRUE);
    }
    glDisable(GL_SCISSOR_TEST);
    glDisable(GL_DEPTH_TEST);
  }

  // The single-sample frame: background, the resolved views' box, then text and plots on top.
  glBindFramebuffer(GL_FRAMEBUFFER, m.fbo_res);
  glViewport(0, 0, f.width, f.height);
  glClear(GL_COLOR_BUFFER_BIT);
  if (!drawn.empty()) {
    // Resolve only where geometry may be (the resolve is a per-sample shader pass on llvmpipe);
    // elsewhere the box holds the background colour in every sample, as the clear just wrote.
    glBindFramebuffer(GL_READ_FRAMEBUFFER, m.fbo_ms);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, m.fbo_res);
    glBlitFramebuffer(drawn.x0, drawn.y0, drawn.x1, drawn.y1, gx0 + drawn.x0, gy0 + drawn.y0, gx0 + drawn.x1,
                      gy0 + drawn.y1, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    glBindFramebuffer(GL_FRAMEBUFFER, m.fbo_res);
  }
  glDisable(GL_BLEND);
  m.draw_overlay(f, any_view ? PixelRect{bx0, by0, bx1, by1} : PixelRect{});

  // Read back (GL rows are bottom-up: flip while copying).
  glBindFramebuffer(GL_READ_FRAMEBUFFER, m.fbo_res);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  const std::size_t row = static_cast<std::size_t>(f.width) * 4;
  m.readback.resize(row * f.height);
  glReadPixels(0, 0, f.width, f.height, GL_RGBA, GL_UNSIGNED_BYTE, m.readback.data());
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  if (Status s = check_gl_errors("frame drawing"); !s.ok()) return s;
  out.width = f.width;
  out.height = f.height;
  out.rgba.resize(row * f.height);
  // Flip and make opaque in one pass (blending may leave alpha < 255 where translucent geometry
  // was drawn): RGBA8 as little-endian 32-bit words, alpha in the top byte.
  static_assert(sizeof(std::uint32_t) == 4);
  const std::size_t words = static_cast<std::size_t>(f.width);
  for (int y = 0; y < f.height; ++y) {
    const std::uint8_t* src = m.readback.data() + row * (f.height - 1 - y);
    std::uint8_t* dst = out.rgba.data() + row * y;
    for (std::size_t i = 0; i < words; ++i) {
      std::uint32_t px;
      std::memcpy(&px, src + 4 * i, 4);
      px |= 0xff000000u;
      std::memcpy(dst + 4 * i, &px, 4);
    }
  }
  return Status::success();
}

}  // namespace softik::render
