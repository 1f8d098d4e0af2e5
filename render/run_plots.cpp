// Run data -> PlotSpecs.
#include "render/run_plots.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "core/clearance.hpp"
#include "core/kinematics.hpp"

namespace softik::render {

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;
// Marks of near-singular postures on the dexterity plots (drawn in ink there): Okabe & Ito's
// vermillion. Targets outside the workspace go in ink over the path plots (the IK is vermillion).
const Color kWarn = Color::rgb(213, 94, 0);

Series series(std::string label, Color color, std::vector<double> x, std::vector<double> y,
              float dash = 0, float width = 1.6f) {
  Series s;
  s.label = std::move(label);
  s.color = color;
  s.x = std::move(x);
  s.y = std::move(y);
  s.dash = dash;
  s.width = width;
  return s;
}

std::string seg_name(int k) { return "seg " + std::to_string(k + 1); }

// Angle of the tip tangent from the desired direction / angle (rad), as the IK measures it.
double secondary_error(const AnimationInput& in, const core::Configuration& q) {
  if (in.secondary == core::SecondaryTask::TipAngle) {
    double sum = 0;
    for (int k = 0; k < in.robot.segment_count() && 3 * k + 1 < q.size(); ++k) sum += q[3 * k + 1];
    return std::abs(in.secondary_angle_rad - sum);
  }
  const Eigen::Vector3d d = tip_tangent(in, q);
  const Eigen::Vector3d& want = in.secondary_direction;
  return std::atan2(d.cross(want).norm(), d.dot(want));
}

double arc_length(const AnimationInput& in, const core::Configuration& q, int k) {
  if (q.size() < 3 * (k + 1)) return NAN;
  if (q.size() == 3 * in.robot.segment_count()) return core::arc_length_mm(in.robot, q, k);
  return in.robot.segments[k].length_mm + q[3 * k];
}

// Bellow pressures (Pa in, kPa out) per sample: three bellows per segment get the segment's colour,
// solid / dashed / dotted; other counts one colour each.
PlotSpec pressure_plot(std::string stem, std::string title, std::string short_title,
                       const std::vector<double>& t_s,
                       const std::vector<Eigen::VectorXd>& pressures_pa, int segs) {
  PlotSpec pr;
  pr.stem = std::move(stem);
  pr.title = std::move(title);
  pr.short_title = std::move(short_title);
  pr.y_label.assign(1, 'p');  // (not = "p": GCC 12 -Wrestrict misfires here)
  pr.y_unit = "kPa";
  int channels = 0;
  for (const auto& u : pressures_pa) channels = std::max(channels, static_cast<int>(u.size()));
  const bool per_seg = channels == 3 * segs;
  static const float dashes[] = {0.0f, 5.0f, 1.8f};
  for (int c = 0; c < channels; ++c) {
    std::vector<double> v;
    for (const auto& u : pressures_pa) v.push_back(c < u.size() ? u[c] / 1000.0 : NAN);
    const Color col = per_seg ? segment_color(c / 3) : segment_color(c);
    std::string label = std::to_string(c + 1);
    label.insert(label.begin(),
                 'p');  // (not "p" + ...: a GCC 12 -Wrestrict false positive once inlined)
    pr.series.push_back(
        series(std::move(label), col, t_s, std::move(v), per_seg ? dashes[c % 3] : 0));
  }
  return pr;
}

}  // namespace

std::vector<double> unwrapped_phi_deg(const std::vector<double>& phi,
                                      const std::vector<double>& theta) {
  const std::size_t n = std::min(phi.size(), theta.size());
  double theta_max = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (std::isfinite(theta[i])) theta_max = std::max(theta_max, std::abs(theta[i]));
  const double eps = std::max(0.25 / kDeg, 2e-3 * theta_max), small = 5.0 / kDeg,
               jump = 60.0 / kDeg;
  const double two_pi = 2 * std::numbers::pi;
  std::vector<double> out(n, NAN);
  double last = NAN;   // last value shown (rad, unwrapped)
  double first = NAN;  // the first one: near-ties after a flip go the way that stays nearer to it
  std::size_t last_i = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(phi[i]) || !std::isfinite(theta[i]) || std::abs(theta[i]) < eps) continue;
    double v = phi[i];
    if (std::isfinite(last)) {
      v -= two_pi * std::round((v - last) / two_pi);
      // A flip by ~180 deg has two candidates about as near to the last value.
      const double other = v > last ? v - two_pi : v + two_pi;
      if (std::abs(std::abs(other - last) - std::abs(v - last)) < 20.0 / kDeg &&
          std::abs(other - first) < std::abs(v - first))
        v = other;
    } else {
      first = v;
    }
    if (std::isfinite(last) && last_i + 1 == i && std::abs(v - last) > jump &&
        std::min(std::abs(theta[i]), std::abs(theta[last_i])) < small) {
      // The plane flipped between two neighbours: drop the one nearer to straight.
      if (std::abs(theta[last_i]) <= std::abs(theta[i])) {
        out[last_i] = NAN;
      } else {
        continue;  // this one goes; the next sample compares with last again (not a neighbour)
      }
    }
    out[i] = v * kDeg;
    last = v;
    last_i = i;
  }
  return out;
}

void align_turns_deg(std::vector<double>& y, const std::vector<double>& t,
                     const std::vector<double>& ref_y, const std::vector<double>& ref_t) {
  std::size_t i = 0;
  while (i < std::min(y.size(), t.size()) && !(std::isfinite(y[i]) && std::isfinite(t[i]))) ++i;
  if (i >= std::min(y.size(), t.size())) return;
  const std::size_t n = std::min(ref_y.size(), ref_t.size());
  std::size_t j =
      0;  // the first finite reference sample at or after t[i] (else the last finite one)
  std::size_t last = n;
  for (; j < n; ++j) {
    if (!std::isfinite(ref_y[j])) continue;
    last = j;
    if (ref_t[j] >= t[i]) break;
  }
  if (j >= n) j = last;
  if (j >= n) return;
  const double shift = 360.0 * std::round((ref_y[j] - y[i]) / 360.0);
  if (shift != 0)
    for (double& v : y) v += shift;
}

std::vector<PlotSpec> run_plots(const AnimationInput& in, const Theme& th) {
  std::vector<PlotSpec> out;
  const bool sim = in.has_sim();
  const bool sim_q = sim && in.sim_q.size() == in.sim_t_s.size();
  const bool planar = in.robot.planar();
  const int segs = in.robot.segment_count();
  const Color ink = th.ink;
  // Per-segment variables: the simulation solid (and the IK dashed, thinner, for comparison).
  auto per_segment = [&](PlotSpec& p, auto&& value) {
    for (int k = 0; k < segs; ++k) {
      if (sim_q) {
        Series s = series(seg_name(k), segment_color(k), in.sim_t_s, value(in.sim_q, k));
        s.in_segment_legend = true;
        p.series.push_back(std::move(s));
      }
      Series s = series(sim_q ? seg_name(k) + " IK" : seg_name(k), segment_color(k), in.ik_t_s,
                        value(in.ik_q, k), sim_q ? 4.0f : 0.0f, sim_q ? 1.2f : 1.6f);
      s.in_segment_legend = !sim_q;
      if (sim_q) s.label.clear();  // told by the style legend below
      p.series.push_back(std::move(s));
    }
    if (sim_q) {  // which line style is which (colours are the segments')
      p.series.push_back(series("tracked", ink, {}, {}));
      p.series.push_back(series("IK", ink, {}, {}, 4.0f, 1.2f));
    }
  };
  auto column = [](const std::vector<core::Configuration>& qs, int index, double scale) {
    std::vector<double> v;
    v.reserve(qs.size());
    for (const auto& q : qs) v.push_back(index < q.size() ? q[index] * scale : NAN);
    return v;
  };

  PlotSpec theta;
  theta.stem = "theta";
  theta.title = "Bending angle θ per segment";
  theta.short_title = "bending θ";
  theta.y_label = "θ";
  theta.y_unit = "deg";
  per_segment(theta, [&](const auto& qs, int k) { return column(qs, 3 * k + 1, kDeg); });
  out.push_back(std::move(theta));

  if (!planar) {
    PlotSpec phi;
    phi.stem = "phi";
    phi.title = "Bending plane φ per segment (unwrapped; gaps where θ ≈ 0)";
    phi.short_title = "bending plane φ";
    phi.y_label = "φ";
    phi.y_unit = "deg";
    per_segment(phi, [&](const auto& qs, int k) {
      return unwrapped_phi_deg(column(qs, 3 * k + 2, 1.0), column(qs, 3 * k + 1, 1.0));
    });
    // Unwrapped separately, the tracked and the IK phi could start whole turns apart.
    if (sim_q)
      for (int k = 0; k < segs; ++k)
        align_turns_deg(phi.series[2 * k].y, phi.series[2 * k].x, phi.series[2 * k + 1].y,
                        phi.series[2 * k + 1].x);
    out.push_back(std::move(phi));
  }

  PlotSpec err;
  err.stem = "tip_error";
  err.title = sim ? "Tip error: IK |p_d - FK(q)| and tracking |tip - target|"
                  : "IK tip error |p_d - FK(q)|";
  err.short_title = "tip error";
  err.y_label = "error";
  err.y_unit = "mm";
  err.y_scale = YScale::Log;
  err.series.push_back(series("IK", th.role(Role::Ik), in.ik_t_s, in.ik_error_mm));
  if (sim) {
    err.series.push_back(series("tracking", th.role(Role::Tracked), in.sim_t_s, in.sim_error_mm));
  }
  out.push_back(std::move(err));

  // Dexterity along the IK track (the workspace stage, app/pipeline.cpp): the manipulability, and
  // the strain-scaled inverse condition; points below [checks] min_condition marked on both.
  if (const WorkspaceOverlay& w = in.workspace;
      w.has_dexterity() && w.manipulability.size() == in.ik_t_s.size()) {
    const bool marks = w.min_condition > 0 && w.inverse_condition.size() == w.manipulability.size();
    auto near_singular = [&](const std::vector<double>& v) {
      std::vector<double> out(v.size(), NAN);
      for (std::size_t i = 0; i < v.size(); ++i)
        if (w.inverse_condition[i] < w.min_condition) out[i] = v[i];
      return out;
    };
    char below[64];
    std::snprintf(below, sizeof below, "condition < %g", w.min_condition);
    PlotSpec man;
    man.stem = "manipulability";
    man.title = "Manipulability √det(J Jᵀ) of the IK postures";
    man.short_title = "manipulability";
    man.y_label = "w";
    man.y_unit = in.robot.planar() ? "mm²" : "mm³";
    man.in_panel = w.in_panel;
    man.steady_zoom = false;
    man.series.push_back(series("IK", ink, in.ik_t_s, w.manipulability));
    const bool any_below =
        marks && std::any_of(w.inverse_condition.begin(), w.inverse_condition.end(),
                             [&](double c) { return c < w.min_condition; });
    if (any_below)
      man.series.push_back(
          series(below, kWarn, in.ik_t_s, near_singular(w.manipulability), 0, 4.0f));
    out.push_back(std::move(man));
    if (w.inverse_condition.size() == w.manipulability.size()) {
      PlotSpec cond;
      cond.stem = "condition";
      cond.title = "Inverse condition σmin/σmax of the strain-scaled Jacobian (0: singular)";
      cond.short_title = "inverse condition";
      cond.y_label = "1/κ";
      cond.in_panel = false;
      cond.steady_zoom = false;
      cond.series.push_back(series("IK", ink, in.ik_t_s, w.inverse_condition));
      if (any_below)
        cond.series.push_back(
            series(below, kWarn, in.ik_t_s, near_singular(w.inverse_condition), 0, 4.0f));
      if (marks)
        cond.series.push_back(series("min_condition", ink, {in.ik_t_s.front(), in.ik_t_s.back()},
                                     {w.min_condition, w.min_condition}, 5.0f, 1.2f));
      out.push_back(std::move(cond));
    }
  }

  if (in.has_secondary()) {
    PlotSpec sec;
    sec.stem = "secondary_error";
    const bool angle = in.secondary == core::SecondaryTask::TipAngle;
    sec.title = angle ? "Secondary task: tip angle error |α_d - Σθ|"
                      : "Secondary task: tip direction error ∠(t, d)";
    sec.short_title = "secondary error";
    sec.y_label = "error";
    sec.y_unit = "deg";
    sec.y_scale = YScale::Auto;
    std::vector<double> e;
    for (double v : in.ik_secondary_error_rad) e.push_back(v * kDeg);
    sec.series.push_back(series("IK", th.role(Role::Ik), in.ik_t_s, std::move(e)));
    if (sim_q) {
      std::vector<double> s;
      for (const auto& q : in.sim_q) s.push_back(secondary_error(in, q) * kDeg);
      sec.series.push_back(series("tracked", th.role(Role::Tracked), in.sim_t_s, std::move(s)));
    }
    out.push_back(std::move(sec));
  }

  // The smallest gap between the body and the obstacles, with the required one as a line.
  if (in.has_obstacles()) {
    PlotSpec cl;
    cl.stem = "clearance";
    cl.title = "Clearance: the smallest gap between the body and the obstacles";
    cl.short_title = "clearance";
    cl.y_label = "gap";
    cl.y_unit = "mm";
    cl.steady_zoom = false;
    if (sim_q) {
      std::vector<double> g;
      g.reserve(in.sim_q.size());
      for (const auto& q : in.sim_q)
        g.push_back(core::min_clearance_mm(in.robot, in.obstacles, in.clearance_mm, q));
      cl.series.push_back(series("tracked", th.role(Role::Tracked), in.sim_t_s, std::move(g)));
    }
    cl.series.push_back(series("IK", th.role(Role::Ik), in.ik_t_s, in.ik_clearance_mm));
    std::vector<double> ts = in.ik_t_s;
    if (sim) ts.insert(ts.end(), in.sim_t_s.begin(), in.sim_t_s.end());
    if (!ts.empty()) {
      const auto [lo, hi] = std::minmax_element(ts.begin(), ts.end());
      cl.series.push_back(
          series("required", th.muted, {*lo, *hi}, {in.clearance_mm, in.clearance_mm}, 5.0f));
    }
    out.push_back(std::move(cl));
  }

  PlotSpec len;
  len.stem = "length";
  len.title = "Arc length L + ΔL per segment";
  len.short_title = "arc length";
  len.y_label = "L";
  len.y_unit = "mm";
  per_segment(len, [&](const auto& qs, int k) {
    std::vector<double> v;
    for (const auto& q : qs) v.push_back(arc_length(in, q, k));
    return v;
  });
  out.push_back(std::move(len));

  int channels = 0;
  for (const auto& u : in.sim_pressure_pa)
    channels = std::max(channels, static_cast<int>(u.size()));
  if (sim && channels > 0)
    out.push_back(pressure_plot("pressure", "Bellow pressures", "pressure", in.sim_t_s,
                                in.sim_pressure_pa, segs));

  // The static pressures that hold the IK's postures at rest (min_pressure), beside the simulated
  // ones of "pressure": the same colours and dashes per bellow.
  if (!in.ik_static_pressure_pa.empty()) {
    PlotSpec sp =
        pressure_plot("static_pressure", "Static bellow pressures u = H⁺(K + G) at the IK postures",
                      "static pressure", in.ik_t_s, in.ik_static_pressure_pa, segs);
    sp.in_panel = false;
    if (!sp.series.empty()) out.push_back(std::move(sp));
  }

  if (planar) {
    PlotSpec ta;
    ta.stem = "tip_angle";
    ta.title = "Tip angle Σθ from +x";
    ta.short_title = "tip angle";
    ta.y_label = "Σθ";
    ta.y_unit = "deg";
    ta.in_panel = false;
    auto sum = [&](const std::vector<core::Configuration>& qs) {
      std::vector<double> v;
      for (const auto& q : qs) {
        double s = 0;
        for (int k = 0; k < segs && 3 * k + 1 < q.size(); ++k) s += q[3 * k + 1];
        v.push_back(s * kDeg);
      }
      return v;
    };
    if (sim_q)
      ta.series.push_back(series("tracked", th.role(Role::Tracked), in.sim_t_s, sum(in.sim_q)));
    ta.series.push_back(series("IK", th.role(Role::Ik), in.ik_t_s, sum(in.ik_q)));
    if (in.secondary == core::SecondaryTask::TipAngle && !in.ik_t_s.empty())
      ta.series.push_back(
          series("desired", th.role(Role::Secondary), {in.ik_t_s.front(), in.ik_t_s.back()},
                 {in.secondary_angle_rad * kDeg, in.secondary_angle_rad * kDeg}, 5.0f));
    out.push_back(std::move(ta));
  }

  // A path in a horizontal plane (the flower at z = 60 mm, no simulation) has nothing to show in
  // x-z but a line: the x-y plot says the height instead.
  std::vector<const std::vector<Eigen::Vector3d>*> paths{&in.path_mm, &in.ik_tip_mm};
  if (sim) paths.push_back(&in.sim_tip_mm);
  double z_lo = HUGE_VAL, z_hi = -HUGE_VAL, xy_span = 0;
  for (const auto* pts : paths)
    for (const auto& q : *pts) {
      z_lo = std::min(z_lo, q.z());
      z_hi = std::max(z_hi, q.z());
      xy_span = std::max(
          {xy_span, std::abs(q.x() - pts->front().x()), std::abs(q.y() - pts->front().y())});
    }
  const bool flat_z = !planar && z_lo <= z_hi && z_hi - z_lo <= 1e-6 * std::max(1.0, xy_span);

  for (int plane = 0; plane < (planar || flat_z ? 1 : 2); ++plane) {
    const int ax = 0, ay = plane == 0 ? 1 : 2;
    PlotSpec p;
    p.stem = plane == 0 ? "path_xy" : "path_xz";
    p.title = plane == 0 ? "Tip path, x-y plane" : "Tip path, x-z plane";
    if (flat_z) {
      char z[32];
      std::snprintf(z, sizeof z, "%.4g", 0.5 * (z_lo + z_hi));
      p.title += std::string(" (z = ") + z + " mm throughout)";
    }
    p.x_label = "x";
    p.x_unit = "mm";
    p.y_label = plane == 0 ? "y" : "z";
    p.y_unit = "mm";
    p.time_axis = false;
    p.in_panel = false;
    p.equal_aspect = true;
    p.steady_zoom = false;
    auto project = [&](const std::vector<Eigen::Vector3d>& pts, std::vector<double>& x,
                       std::vector<double>& y) {
      for (const auto& q : pts) {
        x.push_back(q[ax]);
        y.push_back(q[ay]);
      }
    };
    Series d =
        series("desired", th.role(Role::Desired), {}, {}, 0, 4.5f);  // a band the IK runs inside
    project(in.path_mm, d.x, d.y);
    Series ik = series("IK", th.role(Role::Ik), {}, {});
    project(in.ik_tip_mm, ik.x, ik.y);
    if (!d.x.empty()) p.series.push_back(std::move(d));
    if (!ik.x.empty()) p.series.push_back(std::move(ik));
    // Targets outside the sampled workspace (the workspace stage), over the desired path.
    if (const auto& out_mask = in.workspace.target_outside; out_mask.size() == in.path_mm.size()) {
      Series o = series("outside workspace", ink, {}, {}, 0, 3.0f);  // not the IK's vermillion
      for (std::size_t i = 0; i < in.path_mm.size(); ++i) {
        o.x.push_back(out_mask[i] ? in.path_mm[i][ax] : NAN);
        o.y.push_back(out_mask[i] ? in.path_mm[i][ay] : NAN);
      }
      if (std::find(out_mask.begin(), out_mask.end(), true) != out_mask.end())
        p.series.push_back(std::move(o));
    }
    if (sim) {
      Series tr = series("tracked", th.role(Role::Tracked), {}, {});
      project(in.sim_tip_mm, tr.x, tr.y);
      p.series.push_back(std::move(tr));
    }
    if (!p.series.empty()) out.push_back(std::move(p));
  }
  return out;
}

Color background_of(const RenderConfig& s, bool* transparent) {
  const Theme& th = theme_or_light(s.theme);
  if (transparent) *transparent = s.background == "transparent";
  Color c = th.background;
  parse_hex(s.background, c);
  return c;
}

std::vector<std::pair<std::string, std::shared_ptr<const Figure>>> plot_figures(
    const AnimationInput& in, const RenderConfig& s) {
  const Theme& th = theme_or_light(s.theme);
  FigureStyle style;
  style.theme = &th;
  style.text_px =
      std::clamp(std::round(std::min(s.plot_width / 70.0f, s.plot_height / 26.0f)), 10.0f, 40.0f);
  bool transparent = false;
  const Color bg = background_of(s, &transparent);
  style.transparent = transparent;
  std::vector<std::pair<std::string, std::shared_ptr<const Figure>>> out;
  for (const PlotSpec& p : run_plots(in, th)) {
    // Paths at equal scales get a squarer figure (a wide one would leave them a small patch).
    const float w = p.equal_aspect
                        ? std::min(static_cast<float>(s.plot_width), 1.5f * s.plot_height)
                        : static_cast<float>(s.plot_width);
    Figure f = layout_plot(p, w, static_cast<float>(s.plot_height), style);
    if (!transparent && !f.fills.empty()) f.fills.front().fill = bg;
    f.background = transparent ? Color{0, 0, 0, 0} : bg;
    out.emplace_back(p.stem, std::make_shared<const Figure>(std::move(f)));
  }
  return out;
}

}  // namespace softik::render
