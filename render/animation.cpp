// Run data -> per-frame draw lists.
#include "render/animation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "core/kinematics.hpp"
#include "core/status.hpp"

namespace softik::render {

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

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

// Every `stride`-th sample (and the last), at most ~max_points.
PlotSeries decimated(std::string label, Color color, const std::vector<double>& t,
                     const std::vector<double>& v, bool dashed = false, std::size_t max_points = 1500) {
  PlotSeries s{std::move(label), color, {}, {}, dashed};
  const std::size_t n = std::min(t.size(), v.size());
  const std::size_t stride = std::max<std::size_t>(1, (n + max_points - 1) / max_points);
  for (std::size_t i = 0; i < n; i += stride) {
    s.t_s.push_back(static_cast<float>(t[i]));
    s.value.push_back(static_cast<float>(v[i]));
  }
  if (n > 0 && (n - 1) % stride != 0) {
    s.t_s.push_back(static_cast<float>(t[n - 1]));
    s.value.push_back(static_cast<float>(v[n - 1]));
  }
  return s;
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

FrameLayout frame_layout(const RenderSettings& s) {
  FrameLayout l;
  l.title_h = std::max(24, static_cast<int>(std::lround(s.height * 0.065)));
  l.views_w = s.plots ? static_cast<int>(std::lround(s.width * 0.6)) : s.width;
  l.panel_x = l.views_w;
  l.panel_w = s.width - l.views_w;
  return l;
}

Animation::Animation(AnimationInput input, const RenderSettings& settings)
    : in_(std::move(input)), settings_(settings) {
  const auto& robot = in_.robot;
  const bool planar = robot.planar();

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
  SOFTIK_CHECK(frames >= 1.0 && frames < 2147483647.0, "expected a frame count that fits an int, got " << frames);
  frames_ = static_cast<int>(frames);

  // Scale of the robot: total rest length.
  double total = 0;
  for (const auto& seg : robot.segments) total += seg.length_mm + std::max(0.0, seg.extension_max_mm);
  if (total <= 0) total = 100;
  link_radius_ = static_cast<float>(std::max(0.5, total * 0.028 / std::sqrt(std::max(1, robot.segment_count()))));

  // Workspace: paths, tips, every drawn posture, the base.
  Bounds b;
  b.extend(Eigen::Vector3d::Zero());
  for (const auto& p : in_.path_mm) b.extend(p);
  for (const auto& p : in_.ik_tip_mm) b.extend(p);
  for (const auto& p : in_.sim_tip_mm) b.extend(p);
  bool any_nodes = false;
  for (int f = 0; f < frames_; f += std::max(1, frames_ / 120)) {
    for (const auto& p : nodes(f)) {
      b.extend(p);
      any_nodes = true;
    }
  }
  if (!any_nodes) b.extend(planar ? Eigen::Vector3d(total, 0, 0) : Eigen::Vector3d(0, 0, total));
  bounds_ = b;

  // Views: the main camera and an optional second one side by side.
  const FrameLayout lay = frame_layout(settings_);
  std::vector<std::string> cams = {settings_.camera == "auto" ? (planar ? "plane" : "iso") : settings_.camera};
  if (!settings_.second_camera.empty()) cams.push_back(settings_.second_camera);
  const int n = static_cast<int>(cams.size());
  for (int i = 0; i < n; ++i) {
    View v;
    v.x = lay.views_w * i / n;
    v.width = lay.views_w * (i + 1) / n - v.x;
    v.y = lay.title_h;
    v.height = settings_.height - lay.title_h;
    v.caption = cams[i];
    // Framing includes the ground grid drawn under the workspace.
    Bounds framed = bounds_;
    const GridSpec g = grid_spec();
    framed.extend({g.x0, g.y0, g.z});
    framed.extend({g.x1, g.y1, g.z});
    auto cam = make_camera(cams[i], framed, v.width, v.height);
    v.camera = cam.ok() ? cam.value() : make_camera("iso", framed, v.width, v.height).value();
    const bool planar_view = planar || cams[i] == "plane";
    add_static(v.scene, planar_view);
    view_templates_.push_back(std::move(v));
  }

  // Plots, computed once: source is the simulation when present, else the IK.
  const bool sim = in_.has_sim();
  const auto& qs = sim ? in_.sim_q : in_.ik_q;
  const auto& ts = sim ? in_.sim_t_s : in_.ik_t_s;
  const int segs = robot.segment_count();
  Plot theta{"bending theta", "deg", {}}, phi{"bending plane phi", "deg", {}}, len{"arc length", "mm", {}};
  for (int k = 0; k < segs; ++k) {
    std::vector<double> th, ph, ln;
    for (const auto& q : qs) {
      if (q.size() < 3 * (k + 1)) {
        th.push_back(0);
        ph.push_back(0);
        ln.push_back(0);
        continue;
      }
      th.push_back(q[3 * k + 1] * kDeg);
      ph.push_back(q[3 * k + 2] * kDeg);
      ln.push_back(robot.segments[k].length_mm + q[3 * k]);  // rest length + extension
    }
    const std::string name = "seg " + std::to_string(k + 1);
    theta.series.push_back(decimated(name, segment_color(k), ts, th));
    phi.series.push_back(decimated(name, segment_color(k), ts, ph));
    len.series.push_back(decimated(name, segment_color(k), ts, ln));
  }
  Plot err{"tip error", "mm", {}};
  err.series.push_back(decimated("IK", Color::rgb(90, 90, 90), in_.ik_t_s, in_.ik_error_mm));
  if (sim) {
    std::vector<double> e;
    for (std::size_t i = 0; i < in_.sim_t_s.size(); ++i)
      e.push_back(i < in_.sim_target_mm.size() && i < in_.sim_tip_mm.size()
                      ? (in_.sim_tip_mm[i] - in_.sim_target_mm[i]).norm() : 0.0);
    err.series.push_back(decimated("tracking", Color::rgb(214, 39, 40), in_.sim_t_s, e));
  }
  plots_.push_back(std::move(theta));
  if (!planar) plots_.push_back(std::move(phi));
  plots_.push_back(std::move(len));
  plots_.push_back(std::move(err));
  int channels = 0;
  for (const auto& u : in_.sim_pressure_pa) channels = std::max(channels, static_cast<int>(u.size()));
  if (sim && channels > 0) {
    Plot pr{"bellow pressure", "kPa", {}};
    for (int c = 0; c < channels; ++c) {
      std::vector<double> v;
      for (const auto& u : in_.sim_pressure_pa) v.push_back(c < u.size() ? u[c] / 1000.0 : 0.0);
      pr.series.push_back(decimated("p" + std::to_string(c + 1), segment_color(c), in_.sim_t_s, v));
    }
    plots_.push_back(std::move(pr));
  }
}

double Animation::frame_time(int frame) const { return t0_ + static_cast<double>(frame) / settings_.fps; }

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

// Grid on the ground (3D) or behind the plane (2D), axes with mm labels, the desired path.
Animation::GridSpec Animation::grid_spec() const {
  const Bounds& b = bounds_;
  GridSpec g;
  const double extent = std::max(b.hi.x() - b.lo.x(), b.hi.y() - b.lo.y());
  g.step = nice_step(std::max(extent, 20.0) / 8.0);
  g.x0 = std::floor(b.lo.x() / g.step) * g.step;
  g.x1 = std::ceil(b.hi.x() / g.step) * g.step;
  g.y0 = std::floor(b.lo.y() / g.step) * g.step;
  g.y1 = std::ceil(b.hi.y() / g.step) * g.step;
  g.z = in_.robot.planar() ? -0.5 : std::min(0.0, b.lo.z());
  return g;
}

void Animation::add_static(SceneDrawList& scene, bool planar_view) const {
  const GridSpec g = grid_spec();
  const double step = g.step, x0 = g.x0, x1 = g.x1, y0 = g.y0, y1 = g.y1, zg = g.z;
  const Color grid = Color::rgb(200, 200, 196), axis_label = Color::rgb(70, 70, 70);
  for (double x = x0; x <= x1 + 1e-9; x += step)
    scene.lines.push_back({{Eigen::Vector3f(x, y0, zg), Eigen::Vector3f(x, y1, zg)}, grid, 1.0f, 0});
  for (double y = y0; y <= y1 + 1e-9; y += step)
    scene.lines.push_back({{Eigen::Vector3f(x0, y, zg), Eigen::Vector3f(x1, y, zg)}, grid, 1.0f, 0});
  // Tick labels (mm) along the grid's near edges, every other line when crowded.
  const int every = (x1 - x0) / step > 8 ? 2 : 1;
  int i = 0;
  for (double x = x0; x <= x1 + 1e-9; x += step, ++i)
    if (i % every == 0) scene.labels.push_back({Eigen::Vector3f(x, y0, zg), format_mm(x), axis_label, 0, 12});
  i = 0;
  for (double y = y0; y <= y1 + 1e-9; y += step, ++i)
    if (i % every == 0 && std::abs(y - y0) > 1e-9)
      scene.labels.push_back({Eigen::Vector3f(x1, y, zg), format_mm(y), axis_label, 18, 0});
  // Axes from the origin.
  const float a = static_cast<float>(step * 1.5);
  scene.lines.push_back({{Eigen::Vector3f(0, 0, zg), Eigen::Vector3f(a, 0, zg)}, Color::rgb(200, 40, 40), 2.5f, 0});
  scene.lines.push_back({{Eigen::Vector3f(0, 0, zg), Eigen::Vector3f(0, a, zg)}, Color::rgb(40, 150, 40), 2.5f, 0});
  scene.labels.push_back({Eigen::Vector3f(a, 0, zg), "x [mm]", Color::rgb(200, 40, 40), 18, 8});
  scene.labels.push_back({Eigen::Vector3f(0, a, zg), "y [mm]", Color::rgb(40, 150, 40), 18, -8});
  if (!planar_view) {
    scene.lines.push_back({{Eigen::Vector3f(0, 0, zg), Eigen::Vector3f(0, 0, zg + a)}, Color::rgb(40, 70, 200), 2.5f, 0});
    scene.labels.push_back({Eigen::Vector3f(0, 0, zg + a), "z [mm]", Color::rgb(40, 70, 200), 0, -10});
  }
  // Desired trajectory, whole, grey.
  Polyline desired{{}, Color::rgb(150, 150, 150), 2.0f, 0};
  for (const auto& p : in_.path_mm) desired.points.push_back(f3(p));
  if (desired.points.size() >= 2) scene.lines.push_back(std::move(desired));
}

// Links (cylinders, one colour per segment), joints (spheres), base, backbone.
void Animation::add_robot(SceneDrawList& scene, const core::Configuration& q, float alpha) const {
  const auto& robot = in_.robot;
  const std::vector<Eigen::Vector3d> nodes = nodes_of(q);
  const int n = robot.links;
  const bool ghost = alpha < 1.0f;
  if (!ghost) {
    // The base: a flat grey disc under the first node.
    const Eigen::Vector3f axis = robot.planar() ? Eigen::Vector3f::UnitX() : Eigen::Vector3f::UnitZ();
    scene.cylinders.push_back({-axis * link_radius_ * 0.8f, Eigen::Vector3f::Zero(), link_radius_ * 2.6f,
                               Color::rgb(110, 110, 115)});
  }
  for (int k = 0; k < robot.segment_count(); ++k) {
    const Color c = ghost ? segment_color(k).with_alpha(alpha) : segment_color(k);
    const float r = link_radius_ * (1.0f - 0.08f * std::min(k, 5));
    for (int j = 0; j < n; ++j) {
      const std::size_t a = static_cast<std::size_t>(k * n + j);
      if (a + 1 >= nodes.size()) break;
      scene.cylinders.push_back({f3(nodes[a]), f3(nodes[a + 1]), r, c});
      if (!ghost) scene.spheres.push_back({f3(nodes[a + 1]), r * 1.3f, c.scaled(0.7f)});
    }
  }
  if (!ghost && settings_.backbone) {
    const auto pts = in_.backbone ? in_.backbone(q) : core::backbone_points(robot, q, 24);
    Polyline bb{{}, Color::rgb(30, 30, 30), 1.5f, 0};
    for (const auto& p : pts) bb.points.push_back(f3(p));
    if (bb.points.size() >= 2) scene.lines.push_back(std::move(bb));
  }
}

FrameDrawList Animation::frame(int frame) const {
  const double t = frame_time(frame);
  FrameDrawList out;
  out.width = settings_.width;
  out.height = settings_.height;
  out.views = view_templates_;
  const bool sim = in_.has_sim();

  // Trails up to t (or whole) for the IK tip and, dashed, the simulated (tracked) tip.
  auto trail = [&](const std::vector<double>& ts, const std::vector<Eigen::Vector3d>& ps, Color c,
                   float dash) {
    Polyline line{{}, c, 2.5f, dash};
    const std::size_t n = std::min(ts.size(), ps.size());
    const std::size_t stride = std::max<std::size_t>(1, n / 2000);
    for (std::size_t i = 0; i < n; i += stride) {
      if (settings_.trail && ts[i] > t + 1e-12) break;
      line.points.push_back(f3(ps[i]));
    }
    return line;
  };
  const Polyline ik_trail = trail(in_.ik_t_s, in_.ik_tip_mm, Color::rgb(31, 119, 180), 0);
  const Polyline sim_trail = sim ? trail(in_.sim_t_s, in_.sim_tip_mm, Color::rgb(20, 20, 20), 7) : Polyline{};

  for (auto& v : out.views) {
    if (sim) add_robot(v.scene, posture(frame), 1.0f);
    else add_robot(v.scene, posture(frame), 1.0f);
    if (sim && settings_.ghost && !in_.ik_q.empty())
      add_robot(v.scene, in_.ik_q[nearest_index(in_.ik_t_s, t)], 0.3f);
    if (ik_trail.points.size() >= 2) v.scene.lines.push_back(ik_trail);
    if (sim_trail.points.size() >= 2) v.scene.lines.push_back(sim_trail);
    // Current target marker.
    if (!in_.path_mm.empty())
      v.scene.spheres.push_back({f3(in_.path_mm[nearest_index(in_.path_t_s, t)]), link_radius_ * 0.9f,
                                 Color::rgb(230, 30, 30)});
  }

  // Plot panel with a cursor at t; title and time.
  if (settings_.plots) {
    const FrameLayout lay = frame_layout(settings_);
    PlotPanel panel;
    panel.x = lay.panel_x;
    panel.y = lay.title_h;
    panel.width = lay.panel_w;
    panel.height = settings_.height - lay.title_h;
    panel.t0_s = t0_;
    panel.t1_s = std::max(t1_, t0_ + 1e-6);
    panel.cursor_s = t;
    panel.plots = plots_;
    out.panels.push_back(std::move(panel));
  }
  out.title = (in_.title.empty() ? in_.scene_name : in_.title);
  char buf[96];
  std::snprintf(buf, sizeof buf, "%s   t = %.2f s / %.2f s", in_.scene_name.c_str(), t, t1_);
  out.subtitle = buf;
  return out;
}

std::vector<std::pair<std::string, FrameDrawList>> Animation::still_plots() const {
  static const std::pair<const char*, const char*> stems[] = {
      {"bending theta", "theta"}, {"bending plane phi", "phi"}, {"arc length", "length"},
      {"tip error", "tip_error"}, {"bellow pressure", "pressure"}};
  std::vector<std::pair<std::string, FrameDrawList>> out;
  for (const auto& p : plots_) {
    std::string stem = "plot";
    for (const auto& [title, s] : stems)
      if (p.title == title) stem = s;
    FrameDrawList f;
    f.width = settings_.plot_width;
    f.height = settings_.plot_height;
    f.background = Color::rgb(255, 255, 255);
    PlotPanel panel;
    panel.width = f.width;
    panel.height = f.height;
    panel.t0_s = t0_;
    panel.t1_s = std::max(t1_, t0_ + 1e-6);
    panel.plots = {p};
    f.panels.push_back(std::move(panel));
    out.emplace_back(stem, std::move(f));
  }
  return out;
}

}  // namespace softik::render
