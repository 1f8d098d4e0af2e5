// GL pass: instanced shaded cylinders and spheres, screen-space polylines (render/geometry.hpp
// builds them on the CPU), ImGui text, figures and markers; MSAA only where the views are.
//
// [SECTION] shaders
// [SECTION] ImGui draw-list pixel boxes
// [SECTION] the renderer's state (GL objects, fonts, framebuffers)
// [SECTION] meshes and lines of a view
// [SECTION] overlay (markers, 2D lines, texts, figures, the cached plot panel)
// [SECTION] render and read back
#include "render/frame_renderer.hpp"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <numbers>

#include "assets/assets.hpp"
#include "render/animation.hpp"
#include "render/geometry.hpp"
#include "render/gl_context.hpp"
#include "render/gl_handles.hpp"

namespace softik::render {

namespace {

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

// [SECTION] ImGui draw-list pixel boxes ----------------------------------------------------------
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
      out = out.empty() ? t
                        : PixelRect{std::min(out.x0, t.x0), std::min(out.y0, t.y0),
                                    std::max(out.x1, t.x1), std::max(out.y1, t.y1)};
    }
  if (out.empty()) return {};
  return {std::clamp(out.x0, 0, w), std::clamp(out.y0, 0, h), std::clamp(out.x1, 0, w),
          std::clamp(out.y1, 0, h)};
}

// Whether any triangle in the draw list can touch a pixel of r.
bool touches(const ImDrawList* dl, const PixelRect& r) {
  for (const ImDrawCmd& cmd : dl->CmdBuffer)
    for (unsigned k = 0; k + 3 <= cmd.ElemCount; k += 3)
      if (intersect(triangle_pixels(dl, cmd, k), r)) return true;
  return false;
}

ImU32 to_u32(const Color& c) {
  auto b = [](float v) {
    return static_cast<int>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
  };
  return IM_COL32(b(c.r), b(c.g), b(c.b), b(c.a));
}

}  // namespace

// [SECTION] the renderer's state ----------------------------------------------------------------
struct FrameRenderer::Impl {
  // Declared first, destroyed last: every GL name below dies while its context is current.
  std::unique_ptr<GlContext> gl;
  int msaa = 4;
  ImGuiContext* imgui = nullptr;
  bool backend_ready = false;  // ImGui's GL backend initialised
  std::string font_data;       // ImGui keeps pointers into it
  std::map<int, ImFont*> fonts_by_px;
  FontTable fonts;
  GlProgram mesh_prog, line_prog;
  GLint u_vp = -1, u_eye = -1, u_key = -1;
  // One vertex array per level of detail (kMeshLevels) and shape.
  struct Mesh {
    GlVertexArray vao;
    GlBuffer vbo;
    GLsizei count = 0;
  };
  std::vector<Mesh> cylinders, spheres;
  std::vector<Mesh> boxes;  // one level: the unit cube
  GlVertexArray vao_line;
  GlBuffer vbo_inst, vbo_line;
  // Framebuffers for the current size: the multisampled pair covers only the 3D views' bounding
  // box (ms_w x ms_h); the single-sample target (fb_w x fb_h) is the whole frame.
  int fb_w = 0, fb_h = 0, ms_w = 0, ms_h = 0;
  GlFramebuffer fbo_ms, fbo_res, fbo_panel;
  GlRenderbuffer rb_color_ms, rb_depth, rb_res, rb_panel;
  // The first figure without its cursor, drawn over the background into a frame-sized buffer and
  // copied into every frame while it stays the same: a movie's frames differ only in the cursor,
  // and the panel's thousands of antialiased line triangles and glyphs cost about as much GL time
  // as the multisampled views. `panel_rect` (top-left origin) bounds the panel's pixels.
  bool panel_cache = true, panel_cached = false;
  PlacedFigure cached_figure;
  Color cached_background;
  bool cached_transparent = false;
  PixelRect panel_rect;
  std::vector<std::uint8_t> readback;
  bool record_text = false;
  std::vector<DrawnText> drawn_text,
      cached_panel_text;  // the last frame's texts; the cached panel's

  ~Impl() {
    if (!gl) return;
    (void)gl->make_current();
    if (imgui) {
      ImGui::SetCurrentContext(imgui);
      if (backend_ready) ImGui_ImplOpenGL3_Shutdown();
      ImGui::DestroyContext(imgui);
    }
  }

  void release_framebuffers() {
    fbo_ms.reset();
    fbo_res.reset();
    fbo_panel.reset();
    rb_color_ms.reset();
    rb_depth.reset();
    rb_res.reset();
    rb_panel.reset();
    fb_w = fb_h = ms_w = ms_h = 0;
    panel_cached = false;
  }

  Status ensure_framebuffers(int w, int h, int mw, int mh) {
    if (w == fb_w && h == fb_h && mw == ms_w && mh == ms_h) return Status::success();
    release_framebuffers();
    if (w > gl->max_size() || h > gl->max_size())
      return invalid_input("frame " + std::to_string(w) + "x" + std::to_string(h) +
                           " exceeds the GL maximum " + std::to_string(gl->max_size()));
    mw = std::max(mw, 1);
    mh = std::max(mh, 1);
    rb_color_ms.reset(gen_renderbuffer());
    glBindRenderbuffer(GL_RENDERBUFFER, rb_color_ms.get());
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, msaa > 1 ? msaa : 0, GL_RGBA8, mw, mh);
    rb_depth.reset(gen_renderbuffer());
    glBindRenderbuffer(GL_RENDERBUFFER, rb_depth.get());
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, msaa > 1 ? msaa : 0, GL_DEPTH_COMPONENT24, mw,
                                     mh);
    fbo_ms.reset(gen_framebuffer());
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_ms.get());
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                              rb_color_ms.get());
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, rb_depth.get());
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      return runtime_error("multisample framebuffer incomplete (" + std::to_string(w) + "x" +
                           std::to_string(h) + ")");
    // Single-sample RGBA8 targets: the resolve (what is read back) and the cached plot panel.
    auto color_target = [w, h](GlRenderbuffer& rb, GlFramebuffer& fbo) {
      rb.reset(gen_renderbuffer());
      glBindRenderbuffer(GL_RENDERBUFFER, rb.get());
      glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
      fbo.reset(gen_framebuffer());
      glBindFramebuffer(GL_FRAMEBUFFER, fbo.get());
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, rb.get());
      return glCheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE;
    };
    if (!color_target(rb_res, fbo_res)) return runtime_error("resolve framebuffer incomplete");
    if (!color_target(rb_panel, fbo_panel))
      return runtime_error("plot panel framebuffer incomplete");
    fb_w = w;
    fb_h = h;
    ms_w = mw;
    ms_h = mh;
    return check_gl_errors("framebuffer setup");
  }

  // Bakes the embedded font at every size in `sizes` not baked yet (outside an ImGui frame), and
  // uploads the grown atlas.
  void ensure_fonts(std::vector<int> sizes) {
    std::sort(sizes.begin(), sizes.end());
    sizes.erase(std::unique(sizes.begin(), sizes.end()), sizes.end());
    ImGui::SetCurrentContext(imgui);
    ImGuiIO& io = ImGui::GetIO();
    bool added = false;
    for (int px : sizes) {
      px = std::clamp(px, 6, 200);
      if (fonts_by_px.count(px)) continue;
      ImFontConfig cfg;
      cfg.FontDataOwnedByAtlas = false;
      cfg.OversampleH = 2;
      ImFont* f =
          io.Fonts->AddFontFromMemoryTTF(font_data.data(), static_cast<int>(font_data.size()),
                                         static_cast<float>(px), &cfg, text_glyph_ranges());
      if (!f) continue;
      fonts_by_px[px] = f;
      added = true;
    }
    if (!added) return;
    fonts.fonts.assign(fonts_by_px.begin(), fonts_by_px.end());
    // Adding a font invalidates the atlas' pixels; the backend's texture is made again from them.
    if (backend_ready) {
      ImGui_ImplOpenGL3_DestroyFontsTexture();
      ImGui_ImplOpenGL3_CreateFontsTexture();
    }
  }

  // [SECTION] meshes and lines of a view --------------------------------------------------------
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
      glBindVertexArray(mesh.vao.get());
      glBindBuffer(GL_ARRAY_BUFFER, vbo_inst.get());
      glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(inst.size() * sizeof(Instance)),
                   inst.data(), GL_STREAM_DRAW);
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
    const double focal_px =
        cam.orthographic
            ? 0.5 * cam.height / cam.ortho_half_h
            : 0.5 * cam.height / std::tan(0.5 * cam.fov_y_deg * std::numbers::pi / 180.0);
    auto depth = [&](const Eigen::Vector3f& p) {
      return static_cast<float>((vm * p.cast<double>().homogeneous()).z());
    };
    // Pixels per mm at view depth z (negative in front of the camera).
    auto px_per_mm = [&](float z) {
      return static_cast<float>(
          cam.orthographic ? focal_px : focal_px / std::max(-static_cast<double>(z), 1e-3));
    };
    for (const auto& c : v.scene.cylinders) {
      if ((c.color.a < 1.0f) != translucent) continue;
      Eigen::Vector3f d = c.b - c.a;
      const float len = d.norm();
      if (len <= 1e-6f) continue;
      const float za = depth(c.a), zb = depth(c.b);
      const int level = mesh_level(c.radius * std::max(px_per_mm(za), px_per_mm(zb)));
      cyl.push_back({depth(0.5f * (c.a + c.b)), level,
                     make_instance(frame_from_axis(d / len),
                                   Eigen::Vector3f(c.radius, c.radius, len), c.a, c.color)});
    }
    for (const auto& s : v.scene.spheres) {
      if ((s.color.a < 1.0f) != translucent) continue;
      const float z = depth(s.center);
      sph.push_back({z, mesh_level(s.radius * px_per_mm(z)),
                     make_instance(Eigen::Matrix3f::Identity(), Eigen::Vector3f::Constant(s.radius),
                                   s.center, s.color)});
    }
    std::vector<Placed> bxs;
    for (const auto& b : v.scene.boxes) {
      if ((b.color.a < 1.0f) != translucent) continue;
      bxs.push_back({depth(b.center), 0, make_instance(b.axes, b.half_size, b.center, b.color)});
    }
    if (translucent)
      std::stable_sort(bxs.begin(), bxs.end(),
                       [](const Placed& a, const Placed& b) { return a.depth < b.depth; });
    for (auto* xs : {&cyl, &sph}) {
      if (translucent)
        std::stable_sort(xs->begin(), xs->end(),
                         [](const Placed& a, const Placed& b) { return a.depth < b.depth; });
      else  // any order: group the levels
        std::stable_sort(xs->begin(), xs->end(),
                         [](const Placed& a, const Placed& b) { return a.level < b.level; });
    }
    draw_meshes(cyl, cylinders);
    draw_meshes(sph, spheres);
    draw_meshes(bxs, boxes);
  }

  void draw_view_lines(const View& v) {
    std::vector<LineVertex> verts;
    stroke_view_lines(v, verts);
    if (verts.empty()) return;
    glUseProgram(line_prog.get());
    glBindVertexArray(vao_line.get());
    glBindBuffer(GL_ARRAY_BUFFER, vbo_line.get());
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(verts.size() * sizeof(LineVertex)),
                 verts.data(), GL_STREAM_DRAW);
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(verts.size()));
  }

  // [SECTION] overlay ---------------------------------------------------------------------------
  ImDrawList* begin_imgui_frame(const FrameDrawList& f) {
    ImGui::SetCurrentContext(imgui);
    ImGuiIO& io = ImGui::GetIO();
    io.DisplaySize = ImVec2(static_cast<float>(f.width), static_cast<float>(f.height));
    io.DeltaTime = 1.0f / 30.0f;
    ImGui_ImplOpenGL3_NewFrame();
    ImGui::NewFrame();
    return ImGui::GetBackgroundDrawList();
  }

  static bool same_placement(const PlacedFigure& a, const PlacedFigure& b) {
    return a.figure == b.figure && a.x == b.x && a.y == b.y && a.scale == b.scale;
  }

  // Draws the static part of f's first figure into fbo_panel unless it is there already. The same
  // display size and ImGui geometry as in the frame: the copy holds the very pixels drawing the
  // figure over the background in the frame would give.
  void update_panel_cache(const FrameDrawList& f) {
    const PlacedFigure& p = f.figures.front();
    const Color& bg = f.background;
    if (panel_cached && bg == cached_background && f.transparent == cached_transparent &&
        same_placement(cached_figure, p))
      return;
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_panel.get());
    glViewport(0, 0, f.width, f.height);
    if (f.transparent)
      glClearColor(0, 0, 0, 0);
    else
      glClearColor(bg.r, bg.g, bg.b, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    ImDrawList* dl = begin_imgui_frame(f);
    cached_panel_text.clear();
    draw_figure(dl, *p.figure, fonts,
                {p.x, p.y, p.scale, FigurePart::Static, NAN, f.cursor, &cached_panel_text});
    panel_rect = touched_pixels(dl, f.width, f.height);
    ImGui::Render();
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_res.get());
    cached_figure = p;
    cached_background = bg;
    cached_transparent = f.transparent;
    panel_cached = true;
  }

  // Markers, 2D lines, texts and figures over the resolved frame; `views_box` (top-left origin)
  // is the multisampled box.
  void draw_overlay(const FrameDrawList& f, const PixelRect& views_box) {
    const bool cache = panel_cache && !f.figures.empty() && f.figures.front().figure;
    if (cache) update_panel_cache(f);
    ImDrawList* dl = begin_imgui_frame(f);
    std::vector<DrawnText>* rec = record_text ? &drawn_text : nullptr;
    drawn_text.clear();
    // Markers of every view, over its geometry, clipped to the view.
    for (const auto& v : f.views) {
      if (v.scene.markers.empty()) continue;
      dl->PushClipRect(ImVec2(v.x, v.y), ImVec2(v.x + v.width, v.y + v.height), true);
      for (const Marker& mk : v.scene.markers) {
        const Eigen::Vector3d p = v.camera.project(mk.center.cast<double>());
        if (p.z() > 1.0 || p.z() < -1.0) continue;
        const ImVec2 c(static_cast<float>(v.x + p.x()), static_cast<float>(v.y + p.y()));
        dl->AddCircle(c, mk.radius_px, to_u32(mk.halo), 0, 4.5f);
        dl->AddCircle(c, mk.radius_px, to_u32(mk.ring), 0, 2.0f);
      }
      dl->PopClipRect();
    }
    for (std::size_t i = 1; i < f.views.size(); ++i) {
      const View& v = f.views[i];
      dl->AddLine(ImVec2(v.x + 0.5f, v.y), ImVec2(v.x + 0.5f, v.y + v.height),
                  to_u32(f.cursor.with_alpha(0.25f)), 1.0f);
    }
    std::vector<ImVec2> pts;
    for (const FigLine& l : f.overlay) {
      pts.clear();
      for (const auto& p : l.points) pts.emplace_back(p.x(), p.y());
      if (pts.size() >= 2)
        dl->AddPolyline(pts.data(), static_cast<int>(pts.size()), to_u32(l.color), ImDrawFlags_None,
                        l.width);
    }
    for (const TextItem& t : f.texts) draw_text(dl, t, fonts, 0, 0, 1, rec);
    // The cached figure is drawn first, as a copy; that equals drawing it here when nothing drawn
    // so far (views, markers, texts) touches its pixels. Its cursor comes in the usual order.
    const bool copy_panel = cache && !intersect(panel_rect, views_box) && !touches(dl, panel_rect);
    if (copy_panel && rec)
      rec->insert(rec->end(), cached_panel_text.begin(), cached_panel_text.end());
    for (std::size_t i = 0; i < f.figures.size(); ++i) {
      const PlacedFigure& p = f.figures[i];
      if (!p.figure) continue;
      const FigurePart part = i == 0 && copy_panel ? FigurePart::Cursor : FigurePart::All;
      draw_figure(dl, *p.figure, fonts,
                  {p.x, p.y, p.scale, part, i == 0 ? f.cursor_s : NAN, f.cursor, rec});
    }
    ImGui::Render();
    if (copy_panel && !panel_rect.empty()) {
      const PixelRect& r = panel_rect;
      glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_panel.get());
      glBindFramebuffer(GL_DRAW_FRAMEBUFFER, fbo_res.get());
      glBlitFramebuffer(r.x0, f.height - r.y1, r.x1, f.height - r.y0, r.x0, f.height - r.y1, r.x1,
                        f.height - r.y0, GL_COLOR_BUFFER_BIT, GL_NEAREST);
      glBindFramebuffer(GL_FRAMEBUFFER, fbo_res.get());
    }
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  }
};

// [SECTION] render and read back -----------------------------------------------------------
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
  m.mesh_prog = GlProgram(link_program(kMeshVs, kMeshFs, log));
  m.line_prog = GlProgram(link_program(kLineVs, kLineFs, log));
  if (!log.empty()) return runtime_error("shader compilation failed: " + log);
  m.u_vp = glGetUniformLocation(m.mesh_prog.get(), "vp");
  m.u_eye = glGetUniformLocation(m.mesh_prog.get(), "eye");
  m.u_key = glGetUniformLocation(m.mesh_prog.get(), "key");

  // Meshes with instance attributes 2..7.
  m.vbo_inst.reset(gen_buffer());
  auto make_mesh = [&](const std::vector<MeshVertex>& verts) {
    Impl::Mesh mesh;
    mesh.vao.reset(gen_vertex_array());
    glBindVertexArray(mesh.vao.get());
    mesh.vbo.reset(gen_buffer());
    glBindBuffer(GL_ARRAY_BUFFER, mesh.vbo.get());
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(verts.size() * sizeof(MeshVertex)),
                 verts.data(), GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(MeshVertex), reinterpret_cast<void*>(0));
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(MeshVertex),
                          reinterpret_cast<void*>(12));
    glBindBuffer(GL_ARRAY_BUFFER, m.vbo_inst.get());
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
  m.boxes.push_back(make_mesh(box_mesh()));
  m.vao_line.reset(gen_vertex_array());
  glBindVertexArray(m.vao_line.get());
  m.vbo_line.reset(gen_buffer());
  glBindBuffer(GL_ARRAY_BUFFER, m.vbo_line.get());
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(LineVertex), reinterpret_cast<void*>(0));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, sizeof(LineVertex), reinterpret_cast<void*>(12));
  glBindVertexArray(0);

  // ImGui with the embedded font, baked at the sizes a frame of that height uses (more on demand).
  const auto font = softik::assets::find("assets/DejaVuSans.ttf");
  if (!font) return runtime_error("embedded font assets/DejaVuSans.ttf is missing");
  m.font_data.assign(font->data(), font->size());
  IMGUI_CHECKVERSION();
  m.imgui = ImGui::CreateContext();
  ImGui::SetCurrentContext(m.imgui);
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;
  io.LogFilename = nullptr;
  RenderConfig sized;
  sized.height = std::max(16, text_height);
  const FrameLayout lay = frame_layout(sized);
  m.ensure_fonts({static_cast<int>(lay.text_px), static_cast<int>(std::round(1.1f * lay.text_px)),
                  static_cast<int>(lay.title_px),
                  static_cast<int>(std::round(1.15f * lay.text_px))});
  if (m.fonts.fonts.empty()) return runtime_error("cannot load the embedded font");
  if (!ImGui_ImplOpenGL3_Init("#version 330 core"))
    return runtime_error("ImGui OpenGL3 backend failed to initialise");
  m.backend_ready = true;
  if (Status s = check_gl_errors("renderer setup"); !s.ok()) return s.error();
  return r;
}

Status FrameRenderer::render(const FrameDrawList& f, Image& out) {
  Impl& m = *impl_;
  if (f.width <= 0 || f.height <= 0) return invalid_input("empty frame size");
  // Every text size the frame needs, baked before the ImGui frame begins.
  std::vector<int> sizes;
  for (const TextItem& t : f.texts) sizes.push_back(static_cast<int>(std::lround(t.px)));
  for (const PlacedFigure& p : f.figures)
    if (p.figure) collect_text_sizes(*p.figure, p.scale, sizes);
  m.ensure_fonts(std::move(sizes));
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
  // Transparent frames accumulate premultiplied colour over (0, 0, 0, 0): opaque meshes write
  // alpha 1, and straight-alpha sources blended with (SRC_ALPHA, 1 - SRC_ALPHA) for colour and
  // (1, 1 - SRC_ALPHA) for alpha give exactly premultiplied "over"; read back, it is divided out.
  if (f.transparent)
    glClearColor(0, 0, 0, 0);
  else
    glClearColor(f.background.r, f.background.g, f.background.b, 1.0f);
  glClearDepth(1.0);
  PixelRect drawn;  // in the box's coordinates: where the views' geometry may be
  if (any_view) {
    // Clear the views' box once (colour and depth; views do not overlap, so no per-view depth
    // clear: a scissored clear is a full-screen quad on llvmpipe).
    glBindFramebuffer(GL_FRAMEBUFFER, m.fbo_ms.get());
    glViewport(0, 0, bw, bh);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

    // Each 3D view: opaque meshes, lines, translucent meshes (ghost).
    glEnable(GL_SCISSOR_TEST);
    for (std::size_t i = 0; i < f.views.size(); ++i) {
      const View& v = f.views[i];
      const int vx = v.x - gx0, vy = f.height - v.y - v.height - gy0;
      // What the resolve has to cover (the rest of the box is background in every sample).
      if (PixelRect g = geometry_rect(v); !g.empty()) {
        g = {std::max(vx + g.x0, 0), std::max(vy + g.y0, 0), std::min(vx + g.x1, bw),
             std::min(vy + g.y1, bh)};
        if (!g.empty()) {
          if (drawn.empty()) drawn = g;
          drawn = {std::min(drawn.x0, g.x0), std::min(drawn.y0, g.y0), std::max(drawn.x1, g.x1),
                   std::max(drawn.y1, g.y1)};
        }
      }
      glViewport(vx, vy, v.width, v.height);
      glScissor(vx, vy, v.width, v.height);
      bool overlaps = false;
      for (std::size_t j = 0; j < i; ++j) {
        const View& u = f.views[j];
        overlaps = overlaps || (v.x < u.x + u.width && u.x < v.x + v.width &&
                                v.y < u.y + u.height && u.y < v.y + v.height);
      }
      if (overlaps) glClear(GL_DEPTH_BUFFER_BIT);
      glEnable(GL_DEPTH_TEST);
      glDepthFunc(GL_LEQUAL);
      glDepthMask(GL_TRUE);
      glDisable(GL_BLEND);
      glUseProgram(m.mesh_prog.get());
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
      // Lines test depth against the meshes but write none: among themselves the later one is on
      // top (a tracked trail over the IK's along the same path, a shadow over the grid), so two
      // nearly coincident ribbons cannot fight and speckle.
      glDepthMask(GL_FALSE);
      m.draw_view_lines(v);
      glUseProgram(m.mesh_prog.get());
      m.draw_view_meshes(v, true);  // both faces: the far side shows through the ghost
      glDepthMask(GL_TRUE);
    }
    glDisable(GL_SCISSOR_TEST);
    glDisable(GL_DEPTH_TEST);
  }

  // The single-sample frame: background, the resolved views' box, then text and plots on top.
  glBindFramebuffer(GL_FRAMEBUFFER, m.fbo_res.get());
  glViewport(0, 0, f.width, f.height);
  glClear(GL_COLOR_BUFFER_BIT);
  if (!drawn.empty()) {
    // Resolve only where geometry may be (the resolve is a per-sample shader pass on llvmpipe);
    // elsewhere the box holds the background colour in every sample, as the clear just wrote.
    glBindFramebuffer(GL_READ_FRAMEBUFFER, m.fbo_ms.get());
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, m.fbo_res.get());
    glBlitFramebuffer(drawn.x0, drawn.y0, drawn.x1, drawn.y1, gx0 + drawn.x0, gy0 + drawn.y0,
                      gx0 + drawn.x1, gy0 + drawn.y1, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    glBindFramebuffer(GL_FRAMEBUFFER, m.fbo_res.get());
  }
  glDisable(GL_BLEND);
  m.draw_overlay(f, any_view ? PixelRect{bx0, by0, bx1, by1} : PixelRect{});

  // Read back (GL rows are bottom-up: flip while copying).
  glBindFramebuffer(GL_READ_FRAMEBUFFER, m.fbo_res.get());
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  const std::size_t row = static_cast<std::size_t>(f.width) * 4;
  m.readback.resize(row * f.height);
  glReadPixels(0, 0, f.width, f.height, GL_RGBA, GL_UNSIGNED_BYTE, m.readback.data());
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  if (Status s = check_gl_errors("frame drawing"); !s.ok()) return s;
  out.width = f.width;
  out.height = f.height;
  out.rgba.resize(row * f.height);
  const std::size_t words = static_cast<std::size_t>(f.width);
  if (f.transparent) {
    // Premultiplied -> straight alpha (PNG), rounding to nearest.
    for (int y = 0; y < f.height; ++y) {
      const std::uint8_t* src = m.readback.data() + row * (f.height - 1 - y);
      std::uint8_t* dst = out.rgba.data() + row * y;
      for (std::size_t i = 0; i < words; ++i) {
        const unsigned a = src[4 * i + 3];
        for (int c = 0; c < 3; ++c)
          dst[4 * i + c] =
              a == 0
                  ? 0
                  : static_cast<std::uint8_t>(std::min(255u, (src[4 * i + c] * 255u + a / 2) / a));
        dst[4 * i + 3] = static_cast<std::uint8_t>(a);
      }
    }
    return Status::success();
  }
  // Flip and make opaque in one pass (blending may leave alpha < 255 where translucent geometry
  // was drawn): RGBA8 as little-endian 32-bit words, alpha in the top byte.
  static_assert(sizeof(std::uint32_t) == 4);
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
