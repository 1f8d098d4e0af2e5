#pragma once
// The HTML report of one run: index.html (from assets/templates/run.mustache, every scene string
// escaped), report.css and summary.json, written into the run's output folder. No network, no
// JavaScript framework: plots are inline SVG, the video a plain <video>.
#include <filesystem>
#include <string>
#include <vector>

#include "core/ik_solver.hpp"
#include "core/measured.hpp"
#include "core/simulation.hpp"
#include "core/status.hpp"
#include "core/trajectory.hpp"
#include "render/media/manifest.hpp"
#include "render/media/render_summary.hpp"
#include "render/render_settings.hpp"
#include "render/run_data.hpp"
#include "report/checks.hpp"
#include "report/metrics.hpp"

namespace softik::report {

struct RunReportInput {
  // Scene
  std::string name, title, description, source;
  std::string resolved_toml;               // the resolved scene, shown verbatim (escaped)
  int dimension = 3;                       // 2: planar (X-Y), no phi plot
  std::vector<double> segment_lengths_mm;  // rest length per segment
  ChecksConfig checks;
  // Stage records (null when a stage did not run)
  const core::Trajectory* trajectory = nullptr;
  const core::IkTrack* ik = nullptr;
  const core::SimLog* sim = nullptr;
  // For the plots (the same figures as plots/*.svg; null: what the fields above say, defaults)
  const core::RobotModel* robot = nullptr;
  const core::IkConfig* ik_options = nullptr;
  const render::RenderConfig* render_settings = nullptr;
  const core::MeasuredComparison* measured = nullptr;  // [compare]: simulated vs measured
  // The path against the sampled workspace: dexterity plots, targets outside marked on the path
  // plots (null: none; the numbers are in metrics.workspace)
  const render::WorkspaceOverlay* workspace = nullptr;
  const media::RenderSummary* render = nullptr;  // null: not rendered
  // The files the run wrote before the report (the page links its data files and media from it;
  // null: none).
  const media::Manifest* files = nullptr;
  std::string visual_regression_html;  // a golden-frame comparison's section ("" = none);
                                       // made by report::visual_regression_html, inserted raw
  RunMetrics metrics;                  // the stage summaries (computed once, by the pipeline)
  CheckReport verdict;
  std::string date_utc;  // ISO 8601, shown in the header
  std::string version, revision;
};

// The summed rest length of the robot (what tracking % refer to), mm.
double total_length_mm(const std::vector<double>& segment_lengths_mm);

// A relative path that stays inside its folder: not absolute, no "..", no empty parts, only
// [A-Za-z0-9._/-]. Report links are made only from such paths.
bool is_safe_relative_path(const std::string& path);

// The report page as HTML text, linking the manifest's data files and media (only safe relative
// paths) and summary.json.
Result<std::string> render_run_report(const RunReportInput& in);

// Writes summary.json, report.css and index.html into `dir` (atomically, each).
Status write_run_report(const RunReportInput& in, const std::filesystem::path& dir);

// The summary nightly reads back (summary.json).
RunSummary make_run_summary(const RunReportInput& in);

// The embedded stylesheet (assets/report.css).
std::string report_stylesheet();

}  // namespace softik::report
