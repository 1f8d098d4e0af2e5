// Report stage: metrics and checks of the run, then index.html, report.css and summary.json.
#include <chrono>
#include <ctime>

#include "app/pipeline.hpp"
#include "app/scene_loader.hpp"
#include "report/html_report.hpp"
#include "report/metrics.hpp"
#include "softik/version.hpp"

namespace softik::app {
namespace {

std::string utc_now_iso() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

}  // namespace

Status stage_report(const Scene& scene, const RunArtifacts& run, const std::filesystem::path& dir) {
  report::RunReportInput in;
  // Scene facts
  in.name = scene.name;
  in.title = scene.title;
  in.description = scene.description;
  in.source = scene.source;
  in.resolved_toml = resolved_scene_toml(scene);
  in.dimension = scene.robot.dimension;
  for (const auto& s : scene.robot.segments) in.segment_lengths_mm.push_back(s.length_mm);
  in.checks = scene.checks;
  // Run data
  in.trajectory = &run.trajectory;
  in.ik = &run.ik;
  in.sim = run.sim ? &*run.sim : nullptr;
  in.robot = &scene.robot;
  in.ik_options = &scene.ik;
  in.render_settings = &scene.render;
  in.measured = run.measured ? &*run.measured : nullptr;
  const RenderSummary& r = run.render;
  in.render = {r.done, r.renderer, r.frames, r.width, r.height, r.fps, r.msaa, r.video, r.poster,
               r.plots, r.key_frames, r.notes};
  // Metrics and verdict
  const double length = report::total_length_mm(in.segment_lengths_mm);
  report::RunMetrics& m = in.metrics;
  m.ik = report::ik_metrics(run.ik, scene.ik.secondary != core::SecondaryTask::None);
  if (run.sim) {
    // Tracking % refer to the robot's maximum length, as sim.json's
    m.tracking = report::tracking_metrics(*run.sim, run.sim->max_length_mm);
    m.pressure = report::pressure_metrics(*run.sim);
  }
  if (run.measured) {
    const bool curvature = run.measured->components == 2;
    m.measured = {true, curvature ? "curvature" : "bending angle", run.measured->unit,
                  static_cast<int>(run.measured->t_s.size()), run.measured->rms_error, run.measured->max_error};
  }
  m.stage_seconds = run.stage_seconds;
  for (const auto& st : run.stage_seconds) m.total_seconds += st.second;
  m.robot_length_mm = length;
  in.verdict = report::evaluate_checks(scene.checks, m);
  if (run.golden.compared) {
    // --golden: one more check row, and the visual-regression section
    report::CheckOutcome o;
    o.key = "golden";
    o.label = "golden frames over the diff limits";
    o.comparison = "<=";
    o.threshold = 0.0;
    o.value = static_cast<double>(run.golden.failing);
    o.unit = "of " + std::to_string(run.golden.images) + " frames";
    o.passed = run.golden.passed;
    in.verdict.passed = in.verdict.passed && o.passed;
    in.verdict.outcomes.push_back(std::move(o));
    in.visual_regression_html = run.golden.html;
  }
  in.date_utc = utc_now_iso();
  in.version = kVersion;
  in.revision = kGitRevision;
  return report::write_run_report(in, dir);
}

}  // namespace softik::app
