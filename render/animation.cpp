// Run data -> per-frame draw lists.
//
// [SECTION] helpers (time, steps, formats)
// [SECTION] frame layout and construction
// [SECTION] cameras (presets, [render.camera], follow and orbit)
// [SECTION] the robot's screen region
// [SECTION] view decorations (grid, walls, axes, tick and axis labels, caption, legend)
// [SECTION] robot, shadows, markers
// [SECTION] frames and stills
#include "render/animation.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "core/kinematics.hpp"
#include "core/status.hpp"
#include "render/geometry.hpp"

namespace softik::render {

namespace {

// [SECTION] helpers -----------------------------------------------------------------------------
Eigen::Vector3f f3(const Eigen::Vector3d& v) { return v.cast<float>(); }

// 1, 2, 5 x 10^k not below x.
double nice_step(double x) {
  const double p = std::pow(10.0, std::floor(std::log10(std::max(x, 1e-9))));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= x) return m * p;
  return 10 * p;
}

std::string format_mm(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", std::abs(v) < 1e-9 ? 0.0 : v);
  return buf;
}

std::string time_text(const std::string& name, double t, double t1) {
  char buf[160];
  if (name.empty())
    std::snprintf(buf, sizeof buf, "t = %.2f s / %.2f s", t, t1);
  else
    std::snprintf(buf, sizeof buf, "%s   t = %.2f s / %.2f s", name.c_str(), t, t1);
  return buf;
}

// Pixels of a view (frame coordinates) of world point p, and whether it is in front of the eye.
struct ScreenPos {
  Eigen::Vector2f p;
  bool ok;
};
ScreenPos on_screen(const View& v, const Camera& cam, const Eigen::Vector3d& p) {
  const Eigen::Vector3d s = cam.project(p);
  return {Eigen::Vector2f(static_cast<float>(v.x + s.x()), static_cast<float>(v.y + s.y())),
          s.z() > -1 && s.z() < 1};
}

// Where a box sits around an anchor point offset along the screen direction d (unit): its side
// facing the point at the point.
Anchor outward_anchor(const Eigen::Vector2f& p, const Eigen::Vector2f& d, float offset) {
  const float m = std::max({std::abs(d.x()), std::abs(d.y()), 1e-6f});
  return {p.x() + d.x() * offset, p.y() + d.y() * offset, 0.5f - 0.5f * d.x() / m,
          0.5f - 0.5f * d.y() / m};
}

}  // namespace

std::size_t nearest_index(const std::vector<double>& t_s, double t) {
  if (t_s.empty()) return 0;
  const auto it = std::lower_bound(t_s.begin(), t_s.end(), t);
  if (it == t_s.begin()) return 0;
  if (it == t_s.end()) return t_s.size() - 1;
  const std::size_t i = static_cast<std::size_t>(it - t_s.begin());
  return (t - t_s[i - 1] <= t_s[i] - t) ? i - 1 : i;
}

// [SECTION] frame layout and construction -------------------------------------------------------
FrameLayout frame_layout(const RenderConfig& s) {
  FrameLayout l;
  l.text_px = std::clamp(std::round(s.height / 52.0f), 11.0f, 40.0f);
  l.title_px = std::round(1.45f * l.text_px);
  l.title_h = static_cast<int>(std::round(1.75f * l.title_px));
  l.views_w = s.plots ? static_cast<int>(std::lround(s.width * 0.6)) : s.width;
  l.panel_x = l.views_w;
  l.panel_w = s.width - l.views_w;
  return l;
}

struct Animation::ViewState {
  View view;           // rectangle and the camera at frame 0; scene empty
  std::string preset;  // iso, top, front, side, plane
  ViewSpec spec;
  Margins margins;
  bool planar_view = false;  // the robot's x-y plane seen face-on
  bool moving = false;
  // Decorations of a still camera (a moving one gets them per frame).
  std::vector<Polyline> lines;
  std::vector<TextItem> texts;
  std::vector<FigLine> overlay;
  bool floor = false;  // the floor grid is in view (shadows go on it)
  CoverageMask robot;  // the robot's swept screen region (still cameras)
};

Animation::~Animation() = default;

Animation::Animation(AnimationInput input, const RenderConfig& settings)
    : in_(std::move(input)), settings_(settings) {
  const auto& robot = in_.robot;
  const bool planar = robot.planar();
  theme_ = &theme_or_light(settings_.theme);
  background_ = background_of(settings_);
  layout_ = frame_layout(settings_);

  // Time span and frame count.
  auto span = [&](const std::vector<double>& t) {
    if (t.empty()) return;
    t0_ = std::min(t0_, t.front());
    t1_ = std::max(t1_, t.back());
  };
  t0_ = 1e300;
  t1_ = -1e300;
  span(in_.ik_t_s);
  span(in_.sim_t_s);
  if (t0_ > t1_) span(in_.path_t_s);
  if (t0_ > t1_) t0_ = t1_ = 0;
  // In doubles first: the app caps the count (app/scene_budget.hpp, kMaxFrames) well below 2^31.
  const double frames = 1.0 + std::floor((t1_ - t0_) * settings_.fps + 1e-9);
  SOFTIK_CHECK(frames >= 1.0 && frames < 2147483647.0,
               "expected a frame count that fits an int, got " << frames);
  frames_ = static_cast<int>(frames);

  // Scale of the robot: total rest length.
  double total = 0;
  for (const auto& seg : robot.segments)
    total += seg.length_mm + std::max(0.0, seg.extension_max_mm);
  if (total <= 0) total = 100;
  link_radius_ = static_cast<float>(
      std::max(0.5, total * 0.028 / std::sqrt(std::max(1, robot.segment_count()))));

  // Workspace: paths, tips, every drawn posture (and the ghost), the base.
  Bounds b;
  b.extend(Eigen::Vector3d::Zero());
  for (const auto& p : in_.path_mm) b.extend(p);
  for (const auto& p : in_.ik_tip_mm) b.extend(p);
  for (const auto& p : in_.sim_tip_mm) b.extend(p);
  bool any_nodes = false;
  for (int f = 0; f < frames_; f += std::max(1, frames_ / 240)) {
    for (const auto& p : nodes(f)) {
      b.extend(p);
      any_nodes = true;
    }
  }
  if (!any_nodes) b.extend(planar ? Eigen::Vector3d(total, 0, 0) : Eigen::Vector3d(0, 0, total));
  // [render] workspace: the outline is in view too.
  for (const auto& line : in_.workspace.outline)
    for (const auto& p : line) b.extend(p);
  // The solid obstacles in full (a plane is a half-space: it shows where the rest is).
  for (const core::Obstacle& o : in_.obstacles) {
    const Eigen::Vector3d r = Eigen::Vector3d::Constant(o.radius_mm);
    switch (o.kind) {
      case core::ObstacleKind::Sphere:
        b.extend(o.center_mm - r);
        b.extend(o.center_mm + r);
        break;
      case core::ObstacleKind::Capsule:
        for (const Eigen::Vector3d& e : {o.a_mm, o.b_mm}) {
          b.extend(e - r);
          b.extend(e + r);
        }
        break;
      case core::ObstacleKind::Box:
        for (int k = 0; k < 8; ++k)
          b.extend(o.center_mm + 0.5 * o.rotation *
                                     Eigen::Vector3d(k & 1 ? o.size_mm.x() : -o.size_mm.x(),
                                                     k & 2 ? o.size_mm.y() : -o.size_mm.y(),
                                                     k & 4 ? o.size_mm.z() : -o.size_mm.z()));
        break;
      case core::ObstacleKind::Plane:
        break;
    }
  }
  floor_z_ =
      b.lo.z() > -1e-9 ? 0.0 : b.lo.z();  // the floor under the base, or under the lowest point
  // Room for the link radius around the nodes.
  const double margin =
      std::max(1.3 * link_radius_, robot.radius_mm);  // a body radius may be larger
  b.extend(b.lo - Eigen::Vector3d::Constant(margin));
  b.extend(b.hi + Eigen::Vector3d::Constant(margin));
  if (planar) {
    b.lo.z() = -0.5;
    b.hi.z() = 0.5;
  }
  bounds_ = b;
  grid_ = grid_spec();

  // The workspace's outline: thin translucent lines, the same in every view and frame.
  for (const auto& line : in_.workspace.outline) {
    Polyline pl{{}, theme_->muted.with_alpha(0.35f), 1.2f * theme_->line_scale, 0};
    for (const auto& p : line) pl.points.push_back(f3(p));
    if (pl.points.size() >= 2) outline_.push_back(std::move(pl));
  }
  // With the outline: the targets outside it, as runs in ink over the desired path.
  if (!outline_.empty() && in_.workspace.target_outside.size() == in_.path_mm.size()) {
    Polyline run{{}, theme_->ink, 3.0f * theme_->line_scale, 0};
    auto flush = [&] {
      if (run.points.size() == 1) run.points.push_back(run.points.front());  // a dot
      if (!run.points.empty()) outline_.push_back(run);
      run.points.clear();
    };
    for (std::size_t i = 0; i < in_.path_mm.size(); ++i) {
      if (in_.workspace.target_outside[i])
        run.points.push_back(f3(in_.path_mm[i]));
      else
        flush();
    }
    flush();
  }

  // Plots: the panel (one figure for every frame) and the stills.
  plots_ = run_plots(in_, *theme_);
  int views_w = settings_.width;
  if (settings_.plots) {
    std::vector<const PlotSpec*> panel_plots;
    for (const PlotSpec& p : plots_)
      if (p.in_panel && p.time_axis) panel_plots.push_back(&p);
    FigureStyle style;
    style.text_px = layout_.text_px;
    style.theme = theme_;
    style.transparent = true;  // over the frame's own background
    Figure panel = layout_panel(panel_plots, t0_, std::max(t1_, t0_ + 1e-6),
                                static_cast<float>(layout_.panel_w),
                                static_cast<float>(settings_.height - layout_.title_h), style);
    for (const auto& n : panel.notes) notes_.push_back(n);
    if (!panel.axes.empty()) {
      views_w = layout_.views_w;
      panel_ = std::make_shared<const Figure>(std::move(panel));
    } else {
      notes_.push_back(
          "frame " + std::to_string(settings_.width) + "x" + std::to_string(settings_.height) +
          ": no plot panel (the smallest frame that holds it is about 480x270); the 3D view takes the width");
    }
  }
  for (auto& [stem, fig] : plot_figures(in_, settings_)) {
    for (const auto& n : fig->notes) notes_.push_back(n);
    stills_.push_back({stem, fig});
  }

  // Title strip: the time on the right (as wide as its widest text), the title in what is left.
  const TextMetrics& tm = TextMetrics::embedded();
  const float m = std::round(0.6f * layout_.text_px);
  time_px_ = std::round(1.1f * layout_.text_px);
  TextLayout strip(
      tm, {0, 0, static_cast<float>(settings_.width), static_cast<float>(layout_.title_h)});
  const std::string widest = time_text(in_.scene_name, t1_, t1_);
  const float title_min = std::round(0.75f * layout_.title_px);
  const std::string title =
      settings_.title.empty() ? (in_.title.empty() ? in_.scene_name : in_.title) : settings_.title;
  const float title_need = std::min(tm.width(title, title_min), 0.5f * settings_.width);
  time_with_name_ = tm.width(widest, time_px_) + title_need + 3 * m <= settings_.width;
  const std::string time_widest = time_with_name_ ? widest : time_text("", t1_, t1_);
  const float mid = 0.5f * layout_.title_h;
  if (const TextItem* t = strip.place({time_widest,
                                       time_px_,
                                       std::round(0.85f * time_px_),
                                       {{settings_.width - m, mid, 1.0f, 0.5f}},
                                       theme_->muted,
                                       TextKind::Time})) {
    time_box_ = t->box;
    time_px_ = t->px;
  }
  if (const TextItem* t = strip.place({title,
                                       layout_.title_px,
                                       title_min,
                                       {{m, mid, 0.0f, 0.5f}},
                                       theme_->ink,
                                       TextKind::Title,
                                       false,
                                       std::max(0.0f, time_box_.x0 - 2 * m)}))
    title_ = *t;

  // Views: the main camera and an optional second one side by side.
  std::vector<std::string> cams = {settings_.camera == "auto" ? (planar ? "plane" : "iso")
                                                              : settings_.camera};
  if (!settings_.second_camera.empty()) cams.push_back(settings_.second_camera);
  const int n = static_cast<int>(cams.size());
  const float t = layout_.text_px;
  for (int i = 0; i < n; ++i) {
    auto vs = std::make_unique<ViewState>();
    View& v = vs->view;
    v.x = views_w * i / n;
    v.width = views_w * (i + 1) / n - v.x;
    v.y = layout_.title_h;
    v.height = settings_.height - layout_.title_h;
    vs->preset = cams[i];
    vs->planar_view = planar && (cams[i] == "plane" || cams[i] == "top");
    auto spec = preset_view(cams[i]);
    vs->spec = spec.ok() ? spec.value() : preset_view("iso").value();
    if (i == 0) {  // [render.camera] changes the main view
      const CameraView& cv = settings_.view;
      if (cv.azimuth_deg) vs->spec.azimuth_deg = *cv.azimuth_deg;
      if (cv.elevation_deg) vs->spec.elevation_deg = *cv.elevation_deg;
      if (cv.fov_deg) {
        vs->spec.fov_deg = *cv.fov_deg;
        vs->spec.orthographic = false;
      }
      vs->spec.zoom = cv.zoom;
      vs->spec.distance_mm = cv.distance_mm;
      vs->spec.target_mm = cv.target_mm;
      vs->moving = cv.moving();
      if (cv.azimuth_deg || cv.elevation_deg)
        vs->planar_view = planar && std::abs(vs->spec.elevation_deg) > 89.5;
    }
    // Room for tick labels and axis labels outside the grid.
    vs->margins = {4.6f * t, 3.0f * t, 1.2f * t, 3.4f * t};
    views_.push_back(std::move(vs));
  }
  // Follow: the tip, smoothed (first order, 0.4 s), frame by frame.
  if (settings_.view.follow) {
    follow_target_.resize(static_cast<std::size_t>(frames_));
    Eigen::Vector3d s = Eigen::Vector3d::Zero();
    for (int f = 0; f < frames_; ++f) {
      const auto nd = nodes(f);
      const Eigen::Vector3d tip = nd.empty() ? bounds_.center() : nd.back();
      const double a = f == 0 ? 1.0 : 1.0 - std::exp(-1.0 / (settings_.fps * 0.4));
      s += a * (tip - s);
      follow_target_[static_cast<std::size_t>(f)] = s;
    }
  }
  for (auto& vs : views_) {
    const Camera cam = camera_at(*vs, 0);
    vs->view.camera = cam;
    if (!vs->moving) {
      vs->robot = robot_mask(vs->view, cam, 0, frames_ - 1);
      decorate(*vs, cam, vs->robot);
    }
    View v0 = vs->view;
    if (vs->moving) {
      ViewState tmp = *vs;
      decorate(tmp, cam, robot_mask(v0, cam, 0, 0));
      v0.scene.lines = tmp.lines;
    } else {
      v0.scene.lines = vs->lines;
    }
    views0_.push_back(std::move(v0));
  }
}

double Animation::frame_time(int frame) const {
  return t0_ + static_cast<double>(frame) / settings_.fps;
}

core::Configuration Animation::posture(int frame) const {
  const double t = frame_time(frame);
  if (in_.has_sim() && !in_.sim_q.empty()) return in_.sim_q[nearest_index(in_.sim_t_s, t)];
  if (!in_.ik_q.empty()) return in_.ik_q[nearest_index(in_.ik_t_s, t)];
  return core::Configuration::Zero(3 * in_.robot.segment_count());
}

std::vector<Eigen::Vector3d> Animation::nodes(int frame) const { return nodes_of(posture(frame)); }

std::vector<Eigen::Vector3d> Animation::nodes_of(const core::Configuration& q) const {
  return in_.link_nodes ? in_.link_nodes(q) : core::link_nodes(in_.robot, q);
}

Animation::GridSpec Animation::grid_spec() const {
  const Bounds& b = bounds_;
  GridSpec g;
  const double extent = std::max(b.hi.x() - b.lo.x(), b.hi.y() - b.lo.y());
  g.step = nice_step(std::max(extent, 20.0) / 8.0);
  g.x0 = std::floor(b.lo.x() / g.step) * g.step;
  g.x1 = std::ceil(b.hi.x() / g.step) * g.step;
  g.y0 = std::floor(b.lo.y() / g.step) * g.step;
  g.y1 = std::ceil(b.hi.y() / g.step) * g.step;
  g.z = in_.robot.planar() ? -0.5 : (floor_z_ >= 0 ? 0.0 : std::floor(floor_z_ / g.step) * g.step);
  const double zr = std::max(b.hi.z() - g.z, 10.0);
  g.z_step = nice_step(zr / 5.0);
  g.z_top = in_.robot.planar() ? 0.0 : g.z + std::ceil(zr / g.z_step - 1e-9) * g.z_step;
  return g;
}

// [SECTION] cameras -----------------------------------------------------------------------------
Camera Animation::camera_at(const ViewState& vs, int frame) const {
  ViewSpec spec = vs.spec;
  Bounds framed = bounds_;
  framed.extend({grid_.x0, grid_.y0, grid_.z});
  framed.extend({grid_.x1, grid_.y1, in_.robot.planar() ? 0.0 : grid_.z_top});
  if (vs.moving) {
    spec.azimuth_deg += settings_.view.orbit_deg_per_s * (frame_time(frame) - t0_);
    if (!follow_target_.empty()) {
      // Framed as a still camera would be, then aimed at the smoothed tip.
      ViewSpec still = spec;
      still.target_mm.reset();
      const Camera c = frame_box(still, framed, vs.view.width, vs.view.height, vs.margins);
      spec.distance_mm = spec.distance_mm.value_or(
          still.orthographic ? (c.eye - c.target).norm() : (c.eye - c.target).norm() * spec.zoom);
      spec.target_mm = follow_target_[static_cast<std::size_t>(std::clamp(frame, 0, frames_ - 1))];
      Camera out = frame_box(spec, framed, vs.view.width, vs.view.height, vs.margins);
      if (out.orthographic) out.ortho_half_h = c.ortho_half_h;
      return out;
    }
  }
  return frame_box(spec, framed, vs.view.width, vs.view.height, vs.margins);
}

// [SECTION] the robot's screen region -----------------------------------------------------------
// Link capsules (joint radius) and the base disc of every frame in [first, last] (the drawn posture
// and, with a simulation, the IK's ghost), as screen boxes in the view's frame pixels.
CoverageMask Animation::robot_mask(const View& v, const Camera& cam, int first, int last) const {
  CoverageMask mask({static_cast<float>(v.x), static_cast<float>(v.y),
                     static_cast<float>(v.x + v.width), static_cast<float>(v.y + v.height)},
                    3.0f);
  const Eigen::Vector3d right = (cam.target - cam.eye).cross(cam.up).normalized();
  // A link as the capsule of its ends' projections, the larger of their radii in pixels (+1).
  auto add = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r_mm) {
    const Eigen::Vector3d pa = cam.project(a), pb = cam.project(b);
    const double ra = (cam.project(a + right * r_mm) - pa).head<2>().norm();
    const double rb = (cam.project(b + right * r_mm) - pb).head<2>().norm();
    mask.add_capsule(static_cast<float>(v.x + pa.x()), static_cast<float>(v.y + pa.y()),
                     static_cast<float>(v.x + pb.x()), static_cast<float>(v.y + pb.y()),
                     static_cast<float>(std::max(ra, rb) + 1.0));
  };
  auto add_posture = [&](const std::vector<Eigen::Vector3d>& nodes) {
    for (std::size_t i = 1; i < nodes.size(); ++i)
      add(nodes[i - 1], nodes[i], std::max(1.3 * link_radius_, in_.robot.radius_mm));
  };
  const Eigen::Vector3d axis =
      in_.robot.planar() ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitZ();
  add(-axis * 0.8 * link_radius_, Eigen::Vector3d::Zero(), 2.6 * link_radius_);
  const bool ghost = in_.has_sim() && settings_.ghost && !in_.ik_q.empty();
  const int count = last - first + 1;
  const int stride = std::max(1, count / 1500);
  for (int f = first; f <= last; f += stride) {
    add_posture(nodes(f));
    if (ghost) add_posture(nodes_of(in_.ik_q[nearest_index(in_.ik_t_s, frame_time(f))]));
  }
  if ((count - 1) % stride != 0) add_posture(nodes(last));
  return mask;
}

// [SECTION] view decorations --------------------------------------------------------------------
void Animation::decorate(ViewState& vs, const Camera& cam, const CoverageMask& robot) const {
  const View& v = vs.view;
  const Theme& th = *theme_;
  const GridSpec& g = grid_;
  const float t = layout_.text_px;
  const bool planar = in_.robot.planar();
  vs.lines.clear();
  vs.texts.clear();
  vs.overlay.clear();
  const Eigen::Vector3d dir = (cam.eye - cam.target).normalized();
  const bool floor = planar || std::abs(dir.z()) > 0.2;
  const bool wall = !planar && std::abs(dir.z()) < 0.35;
  vs.floor = floor && !planar;
  const Color axis_col = th.plot_frame, grid_col = th.grid;
  const float lw = th.line_scale;
  auto line = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, Color c, float w) {
    vs.lines.push_back({{f3(a), f3(b)}, c, w, 0});
  };
  auto screen = [&](const Eigen::Vector3d& p) { return on_screen(v, cam, p); };

  TextLayout layout(TextMetrics::embedded(),
                    {static_cast<float>(v.x), static_cast<float>(v.y),
                     static_cast<float>(v.x + v.width), static_cast<float>(v.y + v.height)},
                    std::max(2.0f, 0.25f * t));
  layout.block(&robot);

  // Ticks along a world edge a -> b at `values` (positions along the edge's axis), outward along
  // `out` (world, unit): tick marks, then labels (every k-th, the smallest k that drops none).
  // Returns how far the labels reach out from the edge (px) for the axis label.
  struct Edge {
    Eigen::Vector3d a, b;  // the edge
    int axis;              // 0 x, 1 y, 2 z: which coordinate the ticks mark
    Eigen::Vector3d out;   // outward, unit
  };
  auto ticks = [&](const Edge& e, const std::vector<double>& values, double mark_mm) -> float {
    vs.lines.push_back({{f3(e.a), f3(e.b)}, axis_col, 1.5f * lw, 0});
    const auto sa = screen(e.a), sb = screen(e.b);
    if (!sa.ok || !sb.ok) return 0;
    std::vector<LabelRequest> reqs;
    std::vector<std::pair<Eigen::Vector2f, Eigen::Vector2f>>
        at;  // each label's tick point and direction
    for (double val : values) {
      Eigen::Vector3d p = e.a;
      p[e.axis] = val;
      line(p, p + e.out * mark_mm, axis_col, 1.5f * lw);
      const auto s0 = screen(p), s1 = screen(p + e.out * mark_mm * 3);
      if (!s0.ok || !s1.ok) continue;
      Eigen::Vector2f d = s1.p - s0.p;
      if (d.norm() < 1e-3f) d = Eigen::Vector2f(0, 1);
      d.normalize();
      const float mark_px = (screen(p + e.out * mark_mm).p - s0.p).norm();
      reqs.push_back({format_mm(val),
                      t,
                      0,
                      {outward_anchor(s0.p, d, mark_px + 0.35f * t)},
                      th.muted,
                      TextKind::TickLabel});
      at.emplace_back(s0.p, d);
    }
    // Every k-th label: the smallest k that drops none, else the k that shows the most.
    std::size_t best_every = 1, best_placed = 0;
    for (std::size_t every = 1; every <= std::max<std::size_t>(1, reqs.size()); ++every) {
      TextLayout trial = layout;
      std::size_t placed = 0, tried = 0;
      for (std::size_t i = 0; i < reqs.size(); i += every, ++tried)
        placed += trial.place(reqs[i]) != nullptr;
      if (placed > best_placed) {
        best_placed = placed;
        best_every = every;
      }
      if (placed == tried) {
        best_every = every;
        break;
      }
    }
    // How far out the labels reach from their ticks, along the outward direction.
    float reach = 0;
    for (std::size_t i = 0; i < reqs.size(); i += best_every)
      if (const TextItem* it = layout.place(reqs[i])) {
        const auto& [p0, d] = at[i];
        const Eigen::Vector2f c(0.5f * (it->box.x0 + it->box.x1), 0.5f * (it->box.y0 + it->box.y1));
        reach = std::max(reach, (c - p0).dot(d) + 0.5f * (std::abs(d.x()) * it->box.width() +
                                                          std::abs(d.y()) * it->box.height()));
      }
    return reach;
  };
  // The axis label beyond the edge's tick labels, at its middle or nearer either end.
  auto axis_label = [&](const Edge& e, const std::string& text, bool vertical_text, float reach) {
    const auto sa = screen(e.a), sb = screen(e.b);
    if (!sa.ok || !sb.ok) return;
    const Eigen::Vector3d mid = 0.5 * (e.a + e.b);
    Eigen::Vector2f d = screen(mid + e.out * g.step).p - screen(mid).p;
    if (d.norm() < 1e-3f) d = Eigen::Vector2f(0, 1);
    d.normalize();
    LabelRequest r{text, t, std::round(0.85f * t), {}, th.ink, TextKind::AxisLabel, vertical_text};
    const float base = std::max(reach, 0.6f * t) + 0.35f * t;
    for (float off : {base, base + 1.2f * t, base + 2.4f * t})
      for (float f : {0.5f, 0.7f, 0.3f, 0.85f, 0.15f}) {
        const Eigen::Vector2f p = sa.p + (sb.p - sa.p) * f;
        r.anchors.push_back(outward_anchor(p, d, off));
      }
    layout.place(r);
  };
  auto range = [](double lo, double hi, double step) {
    std::vector<double> out;
    for (double x = lo; x <= hi + 1e-9 * step; x += step)
      out.push_back(std::abs(x) < 1e-9 * step ? 0.0 : x);
    return out;
  };
  const std::vector<double> xs = range(g.x0, g.x1, g.step), ys = range(g.y0, g.y1, g.step);
  const std::vector<double> zs = range(g.z, g.z_top, g.z_step);
  const double mark =
      0.5 * t / std::max(cam.pixels_per_mm(), 1e-6);  // tick marks half a text height long

  // Floor grid, x ticks on its lower-on-screen y edge, y ticks on its lower (else left) x edge.
  if (floor) {
    for (double x : xs) line({x, g.y0, g.z}, {x, g.y1, g.z}, grid_col, 1.0f);
    for (double y : ys) line({g.x0, y, g.z}, {g.x1, y, g.z}, grid_col, 1.0f);
    auto lower = [&](const Eigen::Vector3d& a0, const Eigen::Vector3d& a1,
                     const Eigen::Vector3d& b0, const Eigen::Vector3d& b1) {
      const Eigen::Vector2f ma = 0.5f * (screen(a0).p + screen(a1).p),
                            mb = 0.5f * (screen(b0).p + screen(b1).p);
      if (std::abs(ma.y() - mb.y()) < 2.0f) return ma.x() <= mb.x();
      return ma.y() > mb.y();
    };
    const bool y_low =
        lower({g.x0, g.y0, g.z}, {g.x1, g.y0, g.z}, {g.x0, g.y1, g.z}, {g.x1, g.y1, g.z});
    const double ye = y_low ? g.y0 : g.y1;
    const bool x_low =
        lower({g.x0, g.y0, g.z}, {g.x0, g.y1, g.z}, {g.x1, g.y0, g.z}, {g.x1, g.y1, g.z});
    const double xe = x_low ? g.x0 : g.x1;
    const Edge ex{{g.x0, ye, g.z}, {g.x1, ye, g.z}, 0, Eigen::Vector3d(0, y_low ? -1 : 1, 0)};
    const Edge ey{{xe, g.y0, g.z}, {xe, g.y1, g.z}, 1, Eigen::Vector3d(x_low ? -1 : 1, 0, 0)};
    // Low views tick the wall instead (below).
    if (!wall) {
      axis_label(ex, "x [mm]", false, ticks(ex, xs, mark));
      axis_label(ey, "y [mm]", vs.planar_view, ticks(ey, ys, mark));
    }
    // The vertical axis at a side corner (not the front one) when there is no wall.
    if (!planar && !wall && std::abs(dir.z()) < 0.95) {
      const Eigen::Vector3d corners[4] = {
          {g.x0, g.y0, g.z}, {g.x1, g.y0, g.z}, {g.x0, g.y1, g.z}, {g.x1, g.y1, g.z}};
      int front = 0, pick = -1;
      for (int c = 1; c < 4; ++c)
        if (screen(corners[c]).p.y() > screen(corners[front]).p.y()) front = c;
      for (int c = 0; c < 4; ++c)
        if (c != front && (pick < 0 || screen(corners[c]).p.x() < screen(corners[pick]).p.x()))
          pick = c;
      const Eigen::Vector3d base = corners[pick];
      Eigen::Vector3d out(base.x() == g.x0 ? -1 : 1, base.y() == g.y0 ? -1 : 1, 0);
      out.normalize();
      const Edge ez{base, {base.x(), base.y(), g.z_top}, 2, out};
      axis_label(ez, "z [mm]", false, ticks(ez, zs, mark));
    }
  }
  // The wall behind the robot (low views): its grid, ticks along its bottom (when the floor has
  // none) and along its left side for z.
  if (wall) {
    const bool along_x = std::abs(dir.x()) > std::abs(dir.y());  // the eye looks mainly along x
    const double w_at = along_x ? (dir.x() > 0 ? g.x0 : g.x1) : (dir.y() > 0 ? g.y0 : g.y1);
    const double b0 = along_x ? g.y0 : g.x0, b1 = along_x ? g.y1 : g.x1;
    auto P = [&](double bcoord, double z) {
      return along_x ? Eigen::Vector3d(w_at, bcoord, z) : Eigen::Vector3d(bcoord, w_at, z);
    };
    for (double bc : along_x ? ys : xs) line(P(bc, g.z), P(bc, g.z_top), grid_col, 1.0f);
    for (double z : zs) line(P(b0, z), P(b1, z), grid_col, 1.0f);
    const int baxis = along_x ? 1 : 0;
    const bool left_is_b0 = screen(P(b0, g.z)).p.x() <= screen(P(b1, g.z)).p.x();
    const double bl = left_is_b0 ? b0 : b1;
    Eigen::Vector3d out_b = Eigen::Vector3d::Zero();
    out_b[baxis] = left_is_b0 ? -1 : 1;
    const Edge eb{P(b0, g.z), P(b1, g.z), baxis, Eigen::Vector3d(0, 0, -1)};
    axis_label(eb, along_x ? "y [mm]" : "x [mm]", false, ticks(eb, along_x ? ys : xs, mark));
    const Edge ez{P(bl, g.z), P(bl, g.z_top), 2, out_b};
    axis_label(ez, "z [mm]", true, ticks(ez, zs, mark));
  }
  // The desired path: a wide translucent band (the IK's thin trail runs inside it), its shadow.
  Polyline desired{{}, th.role(Role::Desired), 5.0f * lw, 0};
  for (const auto& p : in_.path_mm) desired.points.push_back(f3(p));
  if (desired.points.size() >= 2) {
    if (vs.floor && settings_.shadow) {
      Polyline sh{{}, th.shadow, 2.0f * lw, 0};
      for (const auto& p : in_.path_mm) sh.points.push_back(Eigen::Vector3f(p.x(), p.y(), g.z));
      vs.lines.insert(vs.lines.begin() + static_cast<std::ptrdiff_t>(xs.size() + ys.size()),
                      std::move(sh));
    }
    vs.lines.push_back(std::move(desired));
  }

  // The caption in a free corner, the legend of the paths in another.
  const float m = std::round(0.5f * t);
  const float X0 = static_cast<float>(v.x) + m, Y0 = static_cast<float>(v.y) + m;
  const float X1 = static_cast<float>(v.x + v.width) - m,
              Y1 = static_cast<float>(v.y + v.height) - m;
  layout.place({vs.preset,
                t,
                0,
                {{X0, Y0, 0, 0}, {X1, Y0, 1, 0}, {X0, Y1, 0, 1}, {X1, Y1, 1, 1}},
                th.muted,
                TextKind::Caption});
  struct Entry {
    std::string label;
    Color color;
    float width;
    bool ring;
  };
  std::vector<Entry> entries;
  if (!in_.path_mm.empty()) entries.push_back({"desired", th.role(Role::Desired), 5.0f, false});
  if (!in_.ik_tip_mm.empty()) entries.push_back({"IK", th.role(Role::Ik), 2.5f, false});
  if (in_.has_sim()) entries.push_back({"tracked", th.role(Role::Tracked), 2.5f, false});
  if (!in_.path_mm.empty()) entries.push_back({"target", th.ink, 0, true});
  if (in_.has_secondary())
    entries.push_back(
        {in_.secondary == core::SecondaryTask::TipAngle ? "tip angle" : "tip direction",
         th.role(Role::Secondary), 2.0f, false});
  if (!entries.empty()) {
    const TextMetrics& tm = layout.metrics();
    const float sw = std::round(1.6f * t), row = std::round(1.3f * t);
    float w = 0;
    for (const Entry& e : entries) w = std::max(w, sw + 0.4f * t + std::ceil(tm.width(e.label, t)));
    const float h = row * static_cast<float>(entries.size());
    for (const Anchor& a : {Anchor{X1, Y0, 1, 0}, Anchor{X1, Y1, 1, 1}, Anchor{X0, Y1, 0, 1},
                            Anchor{X0, Y0, 0, 0}, Anchor{X0, Y0 + 1.6f * t, 0, 0}}) {
      const Rect box = TextLayout::box_at(a, w, h);
      if (!layout.fits(box)) continue;
      for (std::size_t i = 0; i < entries.size(); ++i) {
        const Entry& e = entries[i];
        const float y = box.y0 + row * static_cast<float>(i);
        layout.place(
            {e.label, t, 0, {{box.x0 + sw + 0.4f * t, y, 0, 0}}, th.ink, TextKind::Legend});
        const float my = std::round(y + 0.55f * t) + 0.5f;
        if (e.ring) {
          // A small ring, as the marker (approximated by a polygon).
          FigLine ring{{}, e.color, 2.0f, 0, -1};
          const float r = 0.4f * t, cx = box.x0 + 0.5f * sw;
          for (int k = 0; k <= 24; ++k) {
            const float a2 = 2 * std::numbers::pi_v<float> * k / 24;
            ring.points.emplace_back(cx + r * std::cos(a2), my + r * std::sin(a2));
          }
          vs.overlay.push_back(std::move(ring));
        } else {
          vs.overlay.push_back({{{box.x0, my}, {box.x0 + sw, my}}, e.color, e.width * lw, 0, -1});
        }
      }
      layout.block(box);
      break;
    }
  }
  vs.texts = layout.take();
}

// [SECTION] robot, shadows, markers -------------------------------------------------------------
// Links (cylinders, one colour per segment), joints (spheres), base, backbone.
void Animation::add_robot(SceneDrawList& scene, const core::Configuration& q, float alpha) const {
  const auto& robot = in_.robot;
  const std::vector<Eigen::Vector3d> nodes = nodes_of(q);
  const int n = robot.links;
  const bool ghost = alpha < 1.0f;
  if (!ghost) {
    // The base: a flat grey disc under the first node.
    const Eigen::Vector3f axis =
        robot.planar() ? Eigen::Vector3f::UnitX() : Eigen::Vector3f::UnitZ();
    scene.cylinders.push_back({-axis * link_radius_ * 0.8f, Eigen::Vector3f::Zero(),
                               link_radius_ * 2.6f, Color::rgb(110, 110, 115)});
  }
  for (int k = 0; k < robot.segment_count(); ++k) {
    const Color c = ghost ? segment_color(k).with_alpha(alpha) : segment_color(k);
    // A body with a radius (for [[obstacles]]) is drawn as the IK sees it: capsules of that radius.
    const bool body = robot.radius_mm > 0.0;
    const float r =
        body ? static_cast<float>(robot.radius_mm) : link_radius_ * (1.0f - 0.08f * std::min(k, 5));
    for (int j = 0; j < n; ++j) {
      const std::size_t a = static_cast<std::size_t>(k * n + j);
      if (a + 1 >= nodes.size()) break;
      scene.cylinders.push_back({f3(nodes[a]), f3(nodes[a + 1]), r, c});
      if (!ghost) scene.spheres.push_back({f3(nodes[a + 1]), body ? r : r * 1.3f, c.scaled(0.7f)});
    }
  }
  if (!ghost && settings_.backbone) {
    const auto pts = in_.backbone ? in_.backbone(q) : core::backbone_points(robot, q, 24);
    Polyline bb{
        {}, theme_->name == "dark" ? Color::rgb(235, 235, 235) : Color::rgb(30, 30, 30), 1.5f, 0};
    for (const auto& p : pts) bb.points.push_back(f3(p));
    if (bb.points.size() >= 2) scene.lines.push_back(std::move(bb));
  }
}

// Spheres, capsules (a cylinder between two balls), boxes; a plane as a thin slab on its obstacle
// side over the workspace's extent. Translucent, so the robot shows through from every camera.
void Animation::add_obstacles(SceneDrawList& scene) const {
  const Color c = Color::rgb(196, 92, 64, 0.38f);
  for (const core::Obstacle& o : in_.obstacles) {
    const float r = static_cast<float>(o.radius_mm);
    switch (o.kind) {
      case core::ObstacleKind::Sphere:
        scene.spheres.push_back({f3(o.center_mm), r, c});
        break;
      case core::ObstacleKind::Capsule:
        scene.cylinders.push_back({f3(o.a_mm), f3(o.b_mm), r, c});
        scene.spheres.push_back({f3(o.a_mm), r, c});
        scene.spheres.push_back({f3(o.b_mm), r, c});
        break;
      case core::ObstacleKind::Box:
        scene.boxes.push_back(
            {f3(o.center_mm), o.rotation.cast<float>(), (0.5 * o.size_mm).cast<float>(), c});
        break;
      case core::ObstacleKind::Plane: {
        // The point of the plane nearest the workspace's centre, a slab 6 % of the extent thick on
        // the obstacle side (a planar robot's view sees it edge on: a band below the line).
        const Eigen::Vector3d n = o.normal.normalized();
        const Eigen::Vector3d center = bounds_.center() - n * n.dot(bounds_.center() - o.point_mm);
        const double extent = std::max(1.0, 0.5 * (bounds_.hi - bounds_.lo).norm());
        const double thick = 0.06 * extent;
        Eigen::Matrix3f axes = frame_from_axis(n.cast<float>());
        scene.boxes.push_back(
            {f3(center - 0.5 * thick * n), axes,
             Eigen::Vector3f(static_cast<float>(extent), static_cast<float>(extent),
                             static_cast<float>(0.5 * thick)),
             c});
        break;
      }
    }
  }
}

// The robot's shadow on the floor: each segment's nodes dropped to the floor, as wide as a link.
void Animation::add_shadow(SceneDrawList& scene, const std::vector<Eigen::Vector3d>& nodes,
                           const Camera& cam) const {
  const int n = in_.robot.links;
  const float w = static_cast<float>(2.0 * link_radius_ * cam.pixels_per_mm());
  for (int k = 0; k < in_.robot.segment_count(); ++k) {
    Polyline sh{{}, theme_->shadow, std::max(1.5f, w), 0};
    for (int j = 0; j <= n; ++j) {
      const std::size_t a = static_cast<std::size_t>(k * n + j);
      if (a >= nodes.size()) break;
      sh.points.emplace_back(static_cast<float>(nodes[a].x()), static_cast<float>(nodes[a].y()),
                             static_cast<float>(grid_.z));
    }
    if (sh.points.size() >= 2) scene.lines.push_back(std::move(sh));
  }
}

// [SECTION] frames and stills -------------------------------------------------------------------
FrameDrawList Animation::frame(int frame) const {
  const double t = frame_time(frame);
  const Theme& th = *theme_;
  FrameDrawList out;
  out.width = settings_.width;
  out.height = settings_.height;
  out.background = background_;
  out.transparent = settings_.background == "transparent";
  out.cursor = th.ink.with_alpha(0.7f);
  const bool sim = in_.has_sim();
  const float lw = th.line_scale;

  // Trails up to t (or whole) for the IK tip and the simulated (tracked) tip.
  auto trail = [&](const std::vector<double>& ts, const std::vector<Eigen::Vector3d>& ps, Color c) {
    Polyline line{{}, c, 2.5f * lw, 0};
    const std::size_t n = std::min(ts.size(), ps.size());
    const std::size_t stride = std::max<std::size_t>(1, n / 2000);
    for (std::size_t i = 0; i < n; i += stride) {
      if (settings_.trail && ts[i] > t + 1e-12) break;
      line.points.push_back(f3(ps[i]));
    }
    return line;
  };
  const Polyline ik_trail = trail(in_.ik_t_s, in_.ik_tip_mm, th.role(Role::Ik));
  const Polyline sim_trail =
      sim ? trail(in_.sim_t_s, in_.sim_tip_mm, th.role(Role::Tracked)) : Polyline{};
  const core::Configuration q = posture(frame);
  const std::vector<Eigen::Vector3d> nd = nodes_of(q);

  for (const auto& vsp : views_) {
    const ViewState* vs = vsp.get();
    ViewState moving;
    View v = vs->view;
    if (vs->moving) {
      v.camera = camera_at(*vs, frame);
      moving = *vs;
      decorate(moving, v.camera, robot_mask(v, v.camera, frame, frame));
      vs = &moving;
    }
    v.scene.lines = vs->lines;
    // The workspace's outline, behind everything the frame adds.
    v.scene.lines.insert(v.scene.lines.end(), outline_.begin(), outline_.end());
    // Shadows on the floor (robot, trails), after the grid so they win its depth ties.
    if (vs->floor && settings_.shadow) {
      for (const Polyline* tr : {&ik_trail, &sim_trail}) {
        if (tr->points.size() < 2) continue;
        Polyline sh{{}, th.shadow, 2.0f * lw, 0};
        for (const auto& p : tr->points)
          sh.points.emplace_back(p.x(), p.y(), static_cast<float>(grid_.z));
        v.scene.lines.push_back(std::move(sh));
      }
      add_shadow(v.scene, nd, v.camera);
    }
    add_obstacles(v.scene);
    add_robot(v.scene, q, 1.0f);
    if (sim && settings_.ghost && !in_.ik_q.empty())
      add_robot(v.scene, in_.ik_q[nearest_index(in_.ik_t_s, t)], 0.3f);
    if (ik_trail.points.size() >= 2) v.scene.lines.push_back(ik_trail);
    if (sim_trail.points.size() >= 2) v.scene.lines.push_back(sim_trail);
    // The secondary task: an arrow along the desired tip direction / angle from the tip.
    if (in_.has_secondary() && !nd.empty()) {
      const Eigen::Vector3d tip = nd.back();
      const Eigen::Vector3d d = in_.secondary == core::SecondaryTask::TipAngle
                                    ? Eigen::Vector3d(std::cos(in_.secondary_angle_rad),
                                                      std::sin(in_.secondary_angle_rad), 0)
                                    : in_.secondary_direction.normalized();
      double total = 0;
      for (const auto& seg : in_.robot.segments) total += seg.length_mm;
      const double len = std::max(0.22 * total, 6.0 * link_radius_);
      const Eigen::Vector3d end = tip + d * len;
      Eigen::Vector3d side = d.cross(v.camera.eye - end);
      if (side.norm() < 1e-9) side = d.unitOrthogonal();
      side.normalize();
      const double head = 0.28 * len;
      const Color c = th.role(Role::Secondary);
      v.scene.lines.push_back({{f3(tip + d * 1.3 * link_radius_), f3(end)}, c, 2.0f * lw, 0});
      v.scene.lines.push_back({{f3(end - d * head + side * 0.45 * head), f3(end),
                                f3(end - d * head - side * 0.45 * head)},
                               c,
                               2.0f * lw,
                               0});
    }
    // The current target: a ring over everything.
    if (!in_.path_mm.empty()) {
      const float r = std::max(0.55f * layout_.text_px,
                               static_cast<float>(1.9 * link_radius_ * v.camera.pixels_per_mm()));
      v.scene.markers.push_back({f3(in_.path_mm[nearest_index(in_.path_t_s, t)]), r,
                                 th.role(Role::Target), th.background.with_alpha(0.9f)});
    }
    out.views.push_back(std::move(v));
    out.texts.insert(out.texts.end(), vs->texts.begin(), vs->texts.end());
    out.overlay.insert(out.overlay.end(), vs->overlay.begin(), vs->overlay.end());
  }

  if (panel_) {
    out.figures.push_back(
        {panel_, static_cast<float>(layout_.panel_x), static_cast<float>(layout_.title_h), 1.0f});
    out.cursor_s = t;
  }
  if (!title_.text.empty()) out.texts.push_back(title_);
  if (!time_box_.empty()) {
    TextItem time{time_text(time_with_name_ ? in_.scene_name : "", t, t1_), time_box_, time_px_,
                  th.muted, TextKind::Time};
    const float w = std::ceil(TextMetrics::embedded().width(time.text, time_px_));
    time.box.x0 = time.box.x1 - w;
    out.texts.push_back(std::move(time));
  }
  return out;
}

FrameDrawList Animation::still_frame(const Still& still) const {
  FrameDrawList f;
  const float s = static_cast<float>(settings_.plot_scale);
  f.width = static_cast<int>(std::lround(still.figure->width * s));
  f.height = static_cast<int>(std::lround(still.figure->height * s));
  f.background = background_;
  f.transparent = settings_.background == "transparent";
  f.figures.push_back({still.figure, 0, 0, s});
  return f;
}

}  // namespace softik::render
