// The run report: metrics tables, inline SVG plots, media, links, the resolved scene.
// Sections: [helpers] [plots] [tables] [render] [write]
#include "report/html_report.hpp"

#include <kainjow/mustache.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include "assets/assets.hpp"
#include "core/enum_names.hpp"
#include "render/figure.hpp"
#include "render/figure_svg.hpp"
#include "render/media/file_writer.hpp"
#include "render/palette.hpp"
#include "render/run_plots.hpp"
#include "report/svg_plot.hpp"

namespace softik::report {
namespace fs = std::filesystem;
using kainjow::mustache::data;
using kainjow::mustache::mustache;

// [helpers] ---------------------------------------------------------------------------------

namespace {

data list() { return data(data::type::list); }

data row(std::initializer_list<std::pair<const char*, std::string>> cells) {
  data d;
  for (const auto& [k, v] : cells) d.set(k, v);
  return d;
}

std::string fmt(double v) { return format_number(v); }

// [plots] -----------------------------------------------------------------------------------

struct PageFigure {
  std::string id, caption, svg;
};

// The run's plots from the one plot generator (render/run_plots.hpp): the very figures of
// plots/*.svg (same data, layout, palette and theme), inlined.
std::vector<PageFigure> run_figures(const RunReportInput& in) {
  std::vector<PageFigure> out;
  if (!in.ik) return out;
  core::RobotModel robot;
  if (in.robot) {
    robot = *in.robot;
  } else {  // only what the report knows: the segments' rest lengths and the dimension
    robot.dimension = in.dimension;
    robot.segments.resize(in.segment_lengths_mm.size());
    for (std::size_t k = 0; k < in.segment_lengths_mm.size(); ++k)
      robot.segments[k].length_mm = in.segment_lengths_mm[k];
  }
  const core::IkConfig options = in.ik_options ? *in.ik_options : core::IkConfig{};
  render::AnimationInput data = render::animation_input(
      in.name, in.title, robot, options, in.trajectory ? *in.trajectory : core::Trajectory{},
      *in.ik, in.sim, in.metrics.sim ? &*in.metrics.sim : nullptr);
  if (in.workspace) data.workspace = *in.workspace;
  const render::RenderConfig settings =
      in.render_settings ? *in.render_settings : render::RenderConfig{};
  for (const auto& [stem, fig] : render::plot_figures(data, settings)) {
    std::string id = "plot-" + stem;
    std::replace(id.begin(), id.end(), '_', '-');
    out.push_back({id, fig->title, render::figure_svg(*fig, id)});
  }
  return out;
}

// The simulation against the measured record ([compare]), one plot per compared component, in the
// look of plots/ (render::layout_plot, the scene's theme): measured in the desired path's colour,
// simulated in the tracked one's.
void add_measured_figures(const RunReportInput& in, std::vector<PageFigure>& out) {
  if (!in.measured || in.measured->t_s.empty()) return;
  const core::MeasuredComparison& c = *in.measured;
  const render::RenderConfig settings =
      in.render_settings ? *in.render_settings : render::RenderConfig{};
  const render::Theme& theme = render::theme_or_light(settings.theme);
  render::FigureStyle style;
  style.theme = &theme;
  const bool curvature = c.components == 2;
  for (int k = 0; k < c.components; ++k) {
    render::PlotSpec spec;
    spec.stem = "measured_" + std::to_string(k + 1);
    spec.title = curvature ? std::string("Curvature ") + (k == 0 ? "x" : "y") +
                                 " in the sensor frame, measured vs simulated"
                           : std::string("Bending angle, measured vs simulated");
    spec.y_label = curvature ? std::string(k == 0 ? "kx" : "ky") : std::string("angle");
    spec.y_unit = c.unit;
    spec.in_panel = false;
    spec.steady_zoom = false;
    render::Series measured{"measured", theme.role(render::Role::Desired), c.t_s, {}};
    render::Series simulated{"simulated", theme.role(render::Role::Tracked), c.t_s, {}};
    for (std::size_t i = 0; i < c.t_s.size(); ++i) {
      measured.y.push_back(c.measured[i][k]);
      simulated.y.push_back(c.simulated[i][k]);
    }
    spec.series.push_back(std::move(measured));
    spec.series.push_back(std::move(simulated));
    const render::Figure fig = render::layout_plot(spec, static_cast<float>(settings.plot_width),
                                                   static_cast<float>(settings.plot_height), style);
    const std::string id = "plot-measured-" + std::to_string(k + 1);
    out.push_back({id, spec.title, render::figure_svg(fig, id)});
  }
}

// [tables] ----------------------------------------------------------------------------------

data ik_rows(const core::IkSummary& ik_summary) {
  const core::IkSummary& m = ik_summary;
  data ik = list();
  ik.push_back(row({{"k", "points"}, {"v", std::to_string(m.points)}}));
  ik.push_back(row({{"k", "converged"},
                    {"v", std::to_string(m.converged) + " (" + fmt(m.converged_pct) + " %)"}}));
  ik.push_back(row({{"k", "mean error"}, {"v", fmt(m.mean_error_mm) + " mm"}}));
  ik.push_back(row({{"k", "max error"}, {"v", fmt(m.max_error_mm) + " mm"}}));
  ik.push_back(row({{"k", "RMS error"}, {"v", fmt(m.rms_error_mm) + " mm"}}));
  ik.push_back(row({{"k", "time per point (mean / max)"},
                    {"v", fmt(m.mean_solve_ms) + " / " + fmt(m.max_solve_ms) + " ms"}}));
  ik.push_back(row({{"k", "total solve time"}, {"v", fmt(m.total_solve_s) + " s"}}));
  ik.push_back(row({{"k", "mean iterations"}, {"v", fmt(m.mean_iterations)}}));
  ik.push_back(row({{"k", "solver"}, {"v", core::name_of(m.solver)}}));
  if (m.has_secondary) {
    ik.push_back(
        row({{"k", "secondary task met"},
             {"v", std::to_string(m.secondary_met) + " (" + fmt(m.secondary_met_pct) + " %)"}}));
    ik.push_back(
        row({{"k", "max secondary error"}, {"v", fmt(m.max_secondary_error_deg) + " deg"}}));
  } else {
    ik.push_back(row({{"k", "secondary task"}, {"v", "none"}}));
  }
  return ik;
}

// The global fallback and the obstacles (issue 11): rows appended to the IK table.
void add_ik_search_rows(data& ik, const core::IkSummary& m, const core::IkConfig* options,
                        const core::RobotModel* robot) {
  ik.push_back(
      row({{"k", "global fallback"},
           {"v", std::string(core::name_of(m.global)) + ": " + std::to_string(m.fallback_points) +
                     " points searched, " + std::to_string(m.restarts_total) + " extra starts"}}));
  if (m.converged < m.points)
    ik.push_back(row({{"k", "not converged, by reason"},
                      {"v", std::to_string(m.outside_workspace) + " outside the workspace, " +
                                std::to_string(m.blocked) + " blocked by an obstacle, " +
                                std::to_string(m.iteration_limit) + " at the iteration limit"}}));
  if (options && !options->obstacles.empty()) {
    int count[4] = {0, 0, 0, 0};
    for (const core::Obstacle& o : options->obstacles) ++count[static_cast<int>(o.kind)];
    std::string text;
    for (const auto& kind : core::kObstacleKindNames) {
      const int n = count[static_cast<int>(kind.value)];
      const std::string plural = kind.value == core::ObstacleKind::Box ? "es" : "s";
      if (n)
        text += (text.empty() ? "" : ", ") + std::to_string(n) + " " + kind.name +
                (n > 1 ? plural : "");
    }
    if (robot) text += "; body radius " + fmt(robot->radius_mm) + " mm";
    ik.push_back(row({{"k", "obstacles"}, {"v", text}}));
  }
  if (m.has_obstacles)
    ik.push_back(
        row({{"k", "min clearance to the obstacles"},
             {"v", fmt(m.min_clearance_mm) + " mm (required " + fmt(m.clearance_mm) + " mm)"}}));
}

// What a reason means, for the list of unconverged points.
const char* reason_text(core::IkReason r) {
  switch (r) {
    case core::IkReason::OutsideWorkspace:
      return "outside the workspace";
    case core::IkReason::Blocked:
      return "blocked by an obstacle";
    case core::IkReason::IterationLimit:
      return "iteration limit";
    case core::IkReason::Converged:
      break;
  }
  return "converged";
}

// The points that did not converge (IkSummary::unconverged), the first kMaxListed of them.
constexpr std::size_t kMaxListedUnconverged = 100;
data unconverged_rows(const core::IkSummary& m, const core::IkTrack* track) {
  data t = list();
  if (!track) return t;
  for (std::size_t k = 0; k < m.unconverged.size() && k < kMaxListedUnconverged; ++k) {
    const std::size_t i = static_cast<std::size_t>(m.unconverged[k]);
    if (i >= track->points.size()) break;
    const core::IkPoint& p = track->points[i];
    std::string target = "(";  // appended piecewise (GCC 12's -Wrestrict misfires on "(" + ...)
    for (int c = 0; c < 3; ++c) target.append(fmt(p.target_mm[c])).append(c < 2 ? ", " : ")");
    t.push_back(row({{"index", std::to_string(i)},
                     {"t", fmt(p.t_s)},
                     {"target", target},
                     {"error", fmt(p.error_mm)},
                     {"reason", reason_text(p.reason)},
                     {"reason_key", core::name_of(p.reason)}}));
  }
  return t;
}

data tracking_rows(const core::SimSummary& tr, const MeasuredMetrics& measured) {
  data t = list();
  t.push_back(row({{"k", "control steps"}, {"v", std::to_string(tr.steps)}}));
  t.push_back(row({{"k", "simulated time"}, {"v", fmt(tr.simulated_s) + " s"}}));
  t.push_back(row(
      {{"k", "RMS error"}, {"v", fmt(tr.rms_error_mm) + " mm (" + fmt(tr.rms_error_pct) + " %)"}}));
  t.push_back(row(
      {{"k", "max error"}, {"v", fmt(tr.max_error_mm) + " mm (" + fmt(tr.max_error_pct) + " %)"}}));
  t.push_back(
      row({{"k", "max error, second half"},
           {"v", fmt(tr.steady_max_error_mm) + " mm (" + fmt(tr.steady_max_error_pct) + " %)"}}));
  t.push_back(row({{"k", "RMS error, second half"}, {"v", fmt(tr.steady_rms_error_mm) + " mm"}}));
  t.push_back(
      row({{"k", "max path error, second half"},
           {"v", fmt(tr.steady_max_path_error_mm) + " mm (RMS " + fmt(tr.steady_rms_path_error_mm) +
                     " mm; distance to the desired path, lag along it not counted)"}}));
  t.push_back(row({{"k", "final error"}, {"v", fmt(tr.final_error_mm) + " mm"}}));
  t.push_back(row({{"k", "% refer to"}, {"v", "maximum length " + fmt(tr.reference_mm) + " mm"}}));
  t.push_back(row({{"k", "numerical warnings"}, {"v", std::to_string(tr.warnings)}}));
  if (tr.failed) t.push_back(row({{"k", "failure"}, {"v", tr.failure}}));
  if (measured.present) {
    const MeasuredMetrics& me = measured;
    t.push_back(row({{"k", "RMS error vs measured " + me.quantity},
                     {"v", fmt(me.rms_error) + " " + me.unit + " (max " + fmt(me.max_error) + " " +
                               me.unit + ", " + std::to_string(me.samples) + " samples)"}}));
  }
  return t;
}

data pressure_rows(const core::PressureSummary& p) {
  data t = list();
  t.push_back(row({{"k", "bellows"}, {"v", std::to_string(p.bellows)}}));
  t.push_back(row({{"k", "range"}, {"v", fmt(p.min_kpa) + " … " + fmt(p.max_kpa) + " kPa"}}));
  t.push_back(row({{"k", "limit"}, {"v", "± " + fmt(p.limit_kpa) + " kPa"}}));
  t.push_back(row({{"k", "saturated samples"}, {"v", fmt(p.saturated_pct) + " %"}}));
  return t;
}

// Ours beside the paper's, for every published number.
data published_rows(const PublishedConfig& pub, const RunMetrics& m) {
  data t = list();
  for (const PublishedComparison& c : compare_with_published(pub, m))
    t.push_back(row({{"k", c.quantity},
                     {"paper", fmt(c.paper) + " " + c.unit},
                     {"ours", c.ours ? fmt(*c.ours) + " " + c.unit : "not measured"}}));
  return t;
}

}  // namespace

double total_length_mm(const std::vector<double>& lengths) {
  return std::accumulate(lengths.begin(), lengths.end(), 0.0);
}

bool is_safe_relative_path(const std::string& path) {
  if (path.empty() || path.front() == '/' || path.back() == '/') return false;
  for (char c : path)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-' ||
          c == '/'))
      return false;
  std::stringstream parts(path);
  std::string part;
  while (std::getline(parts, part, '/'))
    if (part.empty() || part == "." || part == "..") return false;
  return true;
}

std::string report_stylesheet() {
  const auto css = assets::find("assets/report.css");
  return css ? std::string(*css) : std::string();
}

RunSummary make_run_summary(const RunReportInput& in) {
  RunSummary s;
  s.scene = in.name;
  s.title = in.title;
  s.source = in.source;
  s.date_utc = in.date_utc;
  s.version = in.version;
  s.revision = in.revision;
  s.passed = in.verdict.passed;
  s.metrics = in.metrics;
  s.checks = in.verdict;
  s.published = in.checks.published;
  const std::string poster = in.render && in.files ? in.files->first(media::FileKind::Poster) : "";
  if (is_safe_relative_path(poster)) s.poster = poster;
  return s;
}

// The IK table's rows on the path against the sampled workspace (issue 17).
void add_workspace_rows(const WorkspaceMetrics& w, data& rows) {
  if (w.present) {
    std::string v = std::to_string(w.outside) + " of " + std::to_string(w.targets);
    if (w.outside > 0)
      v += " (the farthest at most " + fmt(w.max_outside_mm) + " mm from a reachable tip)";
    v += "; outside = farther than " + fmt(w.cell_mm) + " mm from every one of " +
         std::to_string(w.samples) + " sampled tips, and not reached by the IK";
    if (w.sampled_outside > w.outside)
      v += " (" + std::to_string(w.sampled_outside - w.outside) +
           " more lie outside the sampled set but the IK reached them: the sampling misses there)";
    if (!w.warning.empty()) v += "; sampling: " + w.warning;
    rows.push_back(row({{"k", "targets outside the sampled workspace"}, {"v", v}}));
  }
  if (w.dexterity) {
    rows.push_back(row({{"k", "min manipulability √det(J Jᵀ)"}, {"v", fmt(w.min_manipulability)}}));
    std::string v = fmt(w.min_inverse_condition) + " (strain-scaled J; 0: singular)";
    if (w.near_singular > 0)
      v += "; " + std::to_string(w.near_singular) + " points below min_condition";
    rows.push_back(row({{"k", "min inverse condition"}, {"v", v}}));
  }
}

// [render] ----------------------------------------------------------------------------------

Result<std::string> render_run_report(const RunReportInput& in) {
  const auto tmpl_text = assets::find("assets/templates/run.mustache");
  if (!tmpl_text)
    return runtime_error("report template assets/templates/run.mustache is not embedded");
  mustache tmpl{std::string(*tmpl_text)};
  if (!tmpl.is_valid()) return runtime_error("run.mustache: " + tmpl.error_message());

  data d;
  // Header
  d.set("title", in.title.empty() ? in.name : in.title);
  d.set("name", in.name);
  d.set("description", in.description);
  d.set("has_description", !in.description.empty());
  d.set("source", in.source);
  d.set("date", in.date_utc);
  d.set("version", in.version);
  d.set("revision", in.revision);
  d.set("renderer", in.render ? in.render->renderer : std::string("not rendered"));
  d.set("passed", in.verdict.passed);
  d.set("badge", in.verdict.passed ? "PASS" : "FAIL");
  // Checks
  data checks = list();
  for (const auto& o : in.verdict.outcomes)
    checks.push_back(row({{"label", o.label},
                          {"key", o.key},
                          {"rule", o.comparison + " " + fmt(o.threshold) + " " + o.unit},
                          {"value", o.value ? fmt(*o.value) + " " + o.unit : "not measured"},
                          {"result", o.passed ? "pass" : "fail"}}));
  d.set("checks", checks);
  d.set("has_checks", !in.verdict.outcomes.empty());
  data notes = list();
  for (const auto& n : in.verdict.notes) notes.push_back(row({{"text", n}}));
  d.set("notes", notes);
  // Published numbers
  data pub = published_rows(in.checks.published, in.metrics);
  d.set("has_published", in.checks.published.any());
  d.set("visual_regression", in.visual_regression_html);
  d.set("has_visual_regression", !in.visual_regression_html.empty());
  d.set("published_source", in.checks.published.source);
  d.set("published", pub);
  // Media (only files that are safe relative paths)
  const media::Manifest none;
  const media::Manifest& files = in.files ? *in.files : none;
  const media::RenderSummary r = in.render ? *in.render : media::RenderSummary{};
  const std::string video = files.first(media::FileKind::Video);
  const std::string poster = files.first(media::FileKind::Poster);
  d.set("has_video", in.render && is_safe_relative_path(video));
  d.set("video", video);
  d.set("poster", is_safe_relative_path(poster) ? poster : std::string());
  d.set("has_poster", in.render && is_safe_relative_path(poster));
  d.set("video_info", std::to_string(r.width) + "×" + std::to_string(r.height) + ", " +
                          std::to_string(r.fps) + " fps, " + std::to_string(r.frames) +
                          " frames, " + std::to_string(r.msaa) + "× MSAA");
  data keys = list();
  for (const auto& k : files.paths(media::FileKind::KeyFrame))
    if (is_safe_relative_path(k))
      keys.push_back(row({{"src", k}, {"alt", "key frame " + fs::path(k).stem().string()}}));
  d.set("key_frames", keys);
  d.set("has_key_frames", !keys.list_value().empty());
  data rplots = list();
  for (const auto& p : files.paths(media::FileKind::Plot))
    if (is_safe_relative_path(p))
      rplots.push_back(row({{"src", p}, {"alt", fs::path(p).stem().string()}}));
  d.set("render_plots", rplots);
  data rnotes = list();
  if (in.render)
    for (const auto& n : in.render->notes) rnotes.push_back(row({{"text", n}}));
  d.set("render_notes", rnotes);
  d.set("has_render_plots", !rplots.list_value().empty());
  // Plots
  std::vector<PageFigure> figures = run_figures(in);
  add_measured_figures(in, figures);
  data figs = list();
  for (const auto& f : figures)
    figs.push_back(row({{"id", f.id}, {"caption", f.caption}, {"svg", f.svg}}));
  d.set("figures", figs);
  // Metrics tables
  const core::SimSummary no_sim;
  const core::SimSummary& sim = in.metrics.sim ? *in.metrics.sim : no_sim;
  data ik_table = ik_rows(in.metrics.ik);
  add_workspace_rows(in.metrics.workspace, ik_table);
  add_ik_search_rows(ik_table, in.metrics.ik, in.ik_options, in.robot);
  d.set("ik_rows", ik_table);
  // The points that did not converge, listed (issue 11)
  const std::size_t unconverged = in.metrics.ik.unconverged.size();
  d.set("has_unconverged", unconverged > 0 && in.ik != nullptr);
  d.set("unconverged", unconverged_rows(in.metrics.ik, in.ik));
  d.set("unconverged_count", std::to_string(unconverged));
  d.set("unconverged_more", unconverged > kMaxListedUnconverged);
  d.set("unconverged_shown", std::to_string(std::min(unconverged, kMaxListedUnconverged)));
  d.set("has_tracking", in.metrics.sim.has_value());
  d.set("tracking_rows", tracking_rows(sim, in.metrics.measured));
  d.set("has_pressure", sim.pressure.present);
  d.set("pressure_rows", pressure_rows(sim.pressure));
  data warnings = list();
  if (in.sim)
    for (const auto& w : in.sim->warnings) warnings.push_back(row({{"text", w}}));
  d.set("warnings", warnings);
  data stages = list();
  for (const auto& [name, sec] : in.metrics.stage_seconds)
    stages.push_back(row({{"stage", name}, {"seconds", fmt(sec)}}));
  d.set("stages", stages);
  d.set("total_seconds", fmt(in.metrics.total_seconds));
  // Files and scene: the data files, sorted, then summary.json
  std::vector<std::string> data_files = files.paths(media::FileKind::Data);
  std::sort(data_files.begin(), data_files.end());
  data_files.push_back("summary.json");
  data links = list();
  for (const auto& f : data_files)
    if (is_safe_relative_path(f)) links.push_back(row({{"href", f}}));
  d.set("files", links);
  d.set("resolved_toml", in.resolved_toml);

  std::string html = tmpl.render(d);
  if (!tmpl.is_valid()) return runtime_error("run.mustache: " + tmpl.error_message());
  return html;
}

// [write] -----------------------------------------------------------------------------------

Status write_run_report(const RunReportInput& in, const fs::path& dir) {
  if (auto s =
          media::write_file_atomic(dir / "summary.json", run_summary_json(make_run_summary(in)));
      !s.ok())
    return s;
  if (auto s = media::write_file_atomic(dir / "report.css", report_stylesheet()); !s.ok()) return s;
  auto html = render_run_report(in);
  if (!html.ok()) return html.error();
  return media::write_file_atomic(dir / "index.html", html.value());
}

}  // namespace softik::report
