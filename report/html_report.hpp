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
#include "render/render_settings.hpp"
#include "report/checks.hpp"
#include "report/metrics.hpp"

namespace softik::report {

// What the renderer wrote (paths relative to the output folder).
struct RenderInfo {
  bool done = false;
  std::string renderer;
  int frames = 0, width = 0, height = 0, fps = 0, msaa = 0;
  std::string video, poster;
  std::vector<std::string> plots, key_frames;
  std::vector<std::string> notes;  // what the frames leave out (render::MovieOutputs::notes)
};

struct RunReportInput {
  // Scene
  std::string name, title, description, source;
  std::string resolved_toml;                 // the resolved scene, shown verbatim (escaped)
  int dimension = 3;                         // 2: planar (X-Y), no phi plot
  std::vector<double> segment_lengths_mm;    // rest length per segment
  Checks checks;
  // Run data (pointers may be null when a stage did not run)
  const core::Trajectory* trajectory = nullptr;
  const core::IkTrack* ik = nullptr;
  const core::SimLog* sim = nullptr;
  // For the plots (the same figures as plots/*.svg; null: what the fields above say, defaults)
  const core::RobotModel* robot = nullptr;
  const core::IkOptions* ik_options = nullptr;
  const render::RenderSettings* render_settings = nullptr;
  const core::MeasuredComparison* measured = nullptr;  // [compare]: simulated vs measured
  RenderInfo render;
  std::string visual_regression_html;        // a golden-frame comparison's section ("" = none);
                                             // made by report::visual_regression_html, inserted raw
  RunMetrics metrics;
  CheckReport verdict;
  std::string date_utc;                      // ISO 8601, shown in the header
  std::string version, revision;
};

// The summed rest length of the robot (what tracking % refer to), mm.
double total_length_mm(const std::vector<double>& segment_lengths_mm);

// A relative path that stays inside its folder: not absolute, no "..", no empty parts, only
// [A-Za-z0-9._/-]. Report links are made only from such paths.
bool is_safe_relative_path(const std::string& path);

// The report page as HTML text. `data_files` are the CSV/JSON files to link (relative).
Result<std::string> render_run_report(const RunReportInput& in, const std::vector<std::string>& data_files);

// Writes index.html, report.css and summary.json into `dir`, linking every *.csv / *.json found
// there and only media files that exist inside `dir`.
Status write_run_report(const RunReportInput& in, const std::filesystem::path& dir);

// The summary nightly reads back (summary.json).
RunSummary make_run_summary(const RunReportInput& in);

// The embedded stylesheet (assets/report.css).
std::string report_stylesheet();

}  // namespace softik::report
