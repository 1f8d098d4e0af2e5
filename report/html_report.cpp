// The run report: metrics tables, inline SVG plots, media, links, the resolved scene.
// Sections: [helpers] [plots] [tables] [render] [write]
#include "report/html_report.hpp"

#include <kainjow/mustache.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numeric>
#include <sstream>
#include <system_error>

#include "assets/assets.hpp"
#include "render/figure.hpp"
#include "render/figure_svg.hpp"
#include "render/palette.hpp"
#include "render/run_plots.hpp"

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

// Writes `text` to `file` (whole file); Runtime error naming the file on failure.
Status write_text(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) return runtime_error(file.string() + ": cannot write");
  out << text;
  if (!out) return runtime_error(file.string() + ": write failed");
  return Status::success();
}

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
    for (std::size_t k = 0; k < in.segment_lengths_mm.size(); ++k) robot.segments[k].length_mm = in.segment_lengths_mm[k];
  }
  const core::IkOptions options = in.ik_options ? *in.ik_options : core::IkOptions{};
  const render::AnimationInput data = render::animation_input(
      in.name, in.title, robot, options, in.trajectory ? *in.trajectory : core::Trajectory{}, *in.ik, in.sim);
  const render::RenderSettings settings = in.render_settings ? *in.render_settings : render::RenderSettings{};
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
  const render::RenderSettings settings = in.render_settings ? *in.render_settings : render::RenderSettings{};
  const render::Theme& theme = render::theme_or_light(settings.theme);
  render::FigureStyle style;
  style.theme = &theme;
  const bool curvature = c.components == 2;
  for (int k = 0; k < c.components; ++k) {
    render::PlotSpec spec;
    spec.stem = "measured_" + std::to_string(k + 1);
    spec.title = curvature ? std::string("Curvature ") + (k == 0 ? "x" : "y") + " in the sensor frame, measured vs simulated"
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

data metrics_rows(const RunMetrics& m) {
  data ik = list();
  ik.push_back(row({{"k", "points"}, {"v", std::to_string(m.ik.points)}}));
  ik.push_back(row({{"k", "converged"}, {"v", std::to_string(m.ik.converged) + " (" + fmt(m.ik.converged_pct) + " %)"}}));
  ik.push_back(row({{"k", "mean error"}, {"v", fmt(m.ik.mean_error_mm) + " mm"}}));
  ik.push_back(row({{"k", "max error"}, {"v", fmt(m.ik.max_error_mm) + " mm"}}));
  ik.push_back(row({{"k", "RMS error"}, {"v", fmt(m.ik.rms_error_mm) + " mm"}}));
  ik.push_back(row({{"k", "time per point (mean / max)"}, {"v", fmt(m.ik.mean_solve_ms) + " / " + fmt(m.ik.max_solve_ms) + " ms"}}));
  ik.push_back(row({{"k", "total solve time"}, {"v", fmt(m.ik.total_solve_s) + " s"}}));
  ik.push_back(row({{"k", "mean iterations"}, {"v", fmt(m.ik.mean_iterations)}}));
  ik.push_back(row({{"k", "solver"}, {"v", m.ik.solver}}));
  if (m.ik.has_secondary) {
    ik.push_back(row({{"k", "secondary task met"}, {"v", std::to_string(m.ik.secondary_met) + " (" + fmt(m.ik.secondary_met_pct) + " %)"}}));
    ik.push_back(row({{"k", "max secondary error"}, {"v", fmt(m.ik.max_secondary_error_deg) + " deg"}}));
  } else {
    ik.push_back(row({{"k", "secondary task"}, {"v", "none"}}));
  }
  return ik;
}

data tracking_rows(const RunMetrics& m) {
  data t = list();
  const auto& tr = m.tracking;
  t.push_back(row({{"k", "control steps"}, {"v", std::to_string(tr.steps)}}));
  t.push_back(row({{"k", "simulated time"}, {"v", fmt(tr.duration_s) + " s"}}));
  t.push_back(row({{"k", "RMS error"}, {"v", fmt(tr.rms_error_mm) + " mm (" + fmt(tr.rms_error_pct) + " %)"}}));
  t.push_back(row({{"k", "max error"}, {"v", fmt(tr.max_error_mm) + " mm (" + fmt(tr.max_error_pct) + " %)"}}));
  t.push_back(row({{"k", "max error, second half"}, {"v", fmt(tr.steady_max_error_mm) + " mm (" + fmt(tr.steady_max_error_pct) + " %)"}}));
  t.push_back(row({{"k", "RMS error, second half"}, {"v", fmt(tr.steady_rms_error_mm) + " mm"}}));
  t.push_back(row({{"k", "max path error, second half"},
                   {"v", fmt(tr.steady_max_path_error_mm) + " mm (RMS " + fmt(tr.steady_rms_path_error_mm) +
                             " mm; distance to the desired path, lag along it not counted)"}}));
  t.push_back(row({{"k", "final error"}, {"v", fmt(tr.final_error_mm) + " mm"}}));
  t.push_back(row({{"k", "% refer to"}, {"v", "maximum length " + fmt(tr.reference_mm) + " mm"}}));
  t.push_back(row({{"k", "numerical warnings"}, {"v", std::to_string(tr.warnings)}}));
  if (tr.failed) t.push_back(row({{"k", "failure"}, {"v", tr.failure}}));
  if (m.measured.present) {
    const auto& me = m.measured;
    t.push_back(row({{"k", "RMS error vs measured " + me.quantity},
                     {"v", fmt(me.rms_error) + " " + me.unit + " (max " + fmt(me.max_error) + " " + me.unit + ", " +
                               std::to_string(me.samples) + " samples)"}}));
  }
  return t;
}

data pressure_rows(const RunMetrics& m) {
  data t = list();
  const auto& p = m.pressure;
  t.push_back(row({{"k", "bellows"}, {"v", std::to_string(p.bellows)}}));
  t.push_back(row({{"k", "range"}, {"v", fmt(p.min_kpa) + " … " + fmt(p.max_kpa) + " kPa"}}));
  t.push_back(row({{"k", "limit"}, {"v", "± " + fmt(p.limit_kpa) + " kPa"}}));
  t.push_back(row({{"k", "saturated samples"}, {"v", fmt(p.saturated_pct) + " %"}}));
  return t;
}

// Ours beside the paper's, for every published number.
data published_rows(const Published& pub, const RunMetrics& m) {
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
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-' || c == '/'))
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
  if (in.render.done && is_safe_relative_path(in.render.poster)) s.poster = in.render.poster;
  return s;
}

// [render] ----------------------------------------------------------------------------------

Result<std::string> render_run_report(const RunReportInput& in, const std::vector<std::string>& data_files) {
  const auto tmpl_text = assets::find("assets/templates/run.mustache");
  if (!tmpl_text) return runtime_error("report template assets/templates/run.mustache is not embedded");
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
  d.set("renderer", in.render.done ? in.render.renderer : std::string("not rendered"));
  d.set("passed", in.verdict.passed);
  d.set("badge", in.verdict.passed ? "PASS" : "FAIL");
  // Checks
  data checks = list();
  for (const auto& o : in.verdict.outcomes)
    checks.push_back(row({{"label", o.label}, {"key", o.key},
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
  const bool video = in.render.done && is_safe_relative_path(in.render.video);
  d.set("has_video", video);
  d.set("video", in.render.video);
  d.set("poster", is_safe_relative_path(in.render.poster) ? in.render.poster : std::string());
  d.set("has_poster", in.render.done && is_safe_relative_path(in.render.poster));
  d.set("video_info", std::to_string(in.render.width) + "×" + std::to_string(in.render.height) + ", " +
                          std::to_string(in.render.fps) + " fps, " + std::to_string(in.render.frames) +
                          " frames, " + std::to_string(in.render.msaa) + "× MSAA");
  data keys = list();
  for (const auto& k : in.render.key_frames)
    if (is_safe_relative_path(k)) keys.push_back(row({{"src", k}, {"alt", "key frame " + fs::path(k).stem().string()}}));
  d.set("key_frames", keys);
  d.set("has_key_frames", !keys.list_value().empty());
  data rplots = list();
  for (const auto& p : in.render.plots)
    if (is_safe_relative_path(p)) rplots.push_back(row({{"src", p}, {"alt", fs::path(p).stem().string()}}));
  d.set("render_plots", rplots);
  data rnotes = list();
  for (const auto& n : in.render.notes) rnotes.push_back(row({{"text", n}}));
  d.set("render_notes", rnotes);
  d.set("has_render_plots", !rplots.list_value().empty());
  // Plots
  std::vector<PageFigure> figures = run_figures(in);
  add_measured_figures(in, figures);
  data figs = list();
  for (const auto& f : figures) figs.push_back(row({{"id", f.id}, {"caption", f.caption}, {"svg", f.svg}}));
  d.set("figures", figs);
  // Metrics tables
  d.set("ik_rows", metrics_rows(in.metrics));
  d.set("has_tracking", in.metrics.tracking.present);
  d.set("tracking_rows", tracking_rows(in.metrics));
  d.set("has_pressure", in.metrics.pressure.present);
  d.set("pressure_rows", pressure_rows(in.metrics));
  data warnings = list();
  if (in.sim)
    for (const auto& w : in.sim->warnings) warnings.push_back(row({{"text", w}}));
  d.set("warnings", warnings);
  data stages = list();
  for (const auto& [name, sec] : in.metrics.stage_seconds)
    stages.push_back(row({{"stage", name}, {"seconds", fmt(sec)}}));
  d.set("stages", stages);
  d.set("total_seconds", fmt(in.metrics.total_seconds));
  // Files and scene
  data files = list();
  for (const auto& f : data_files)
    if (is_safe_relative_path(f)) files.push_back(row({{"href", f}}));
  d.set("files", files);
  d.set("resolved_toml", in.resolved_toml);

  std::string html = tmpl.render(d);
  if (!tmpl.is_valid()) return runtime_error("run.mustache: " + tmpl.error_message());
  return html;
}

// [write] -----------------------------------------------------------------------------------

Status write_run_report(const RunReportInput& in_arg, const fs::path& dir) {
  RunReportInput in = in_arg;
  std::error_code ec;
  // Media the renderer listed but that is not inside dir is dropped rather than linked
  auto exists = [&](const std::string& rel) {
    return is_safe_relative_path(rel) && fs::is_regular_file(dir / rel, ec);
  };
  if (!exists(in.render.video)) in.render.done = false;
  if (!exists(in.render.poster)) in.render.poster.clear();
  std::erase_if(in.render.key_frames, [&](const std::string& k) { return !exists(k); });
  std::erase_if(in.render.plots, [&](const std::string& k) { return !exists(k); });
  // Data files to link: every CSV / JSON in the folder, and the summary written below
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string ext = e.path().extension().string();
    const std::string name = e.path().filename().string();
    if (e.is_regular_file() && (ext == ".csv" || ext == ".json") && name != "summary.json") files.push_back(name);
  }
  std::sort(files.begin(), files.end());
  files.push_back("summary.json");
  if (auto s = write_text(dir / "summary.json", run_summary_json(make_run_summary(in))); !s.ok()) return s;
  if (auto s = write_text(dir / "report.css", report_stylesheet()); !s.ok()) return s;
  auto html = render_run_report(in, files);
  if (!html.ok()) return html.error();
  return write_text(dir / "index.html", html.value());
}

}  // namespace softik::report
