#pragma once
// The evidence of `softik workspace`: workspace.json (the summary), workspace.csv (the kept
// samples) and index.html (assets/templates/workspace.mustache, every scene string escaped) with
// report.css, in the command's output folder. Pure text builders plus one writer.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "core/status.hpp"
#include "core/workspace.hpp"

namespace softik::report {

struct WorkspaceFigure {
  std::string file;  // relative to the output folder, e.g. "slices/xz.png"
  std::string caption;
};

struct WorkspaceReportInput {
  std::string name, title, description, source;
  std::string resolved_toml;
  const core::Workspace* workspace = nullptr;
  std::vector<std::pair<std::string, double>> stage_seconds;  // ("sampling", 0.2), ...
  double total_seconds = 0.0;                                 // end to end so far (time_s)
  WorkspaceFigure cloud;                                      // workspace.png
  std::vector<WorkspaceFigure> slices;
  std::string date_utc, version, revision;
};

// workspace.csv columns: x,y,z,manipulability,condition then s{k}_dL,s{k}_theta,s{k}_phi per
// segment k = 1..N. Units mm and rad (as ik.csv); planar robots write z = 0 and phi = 0;
// "condition" is the inverse condition number sigma_min / sigma_max in [0, 1].
std::vector<std::string> workspace_csv_columns(int segments);
// One row per kept sample (Workspace::rows), numbers in the shortest form that round-trips.
std::string workspace_csv(const core::Workspace& ws);

// workspace.json (keys documented in scenes/README.md "## [workspace]").
std::string workspace_json(const WorkspaceReportInput& in);

// index.html text.
Result<std::string> render_workspace_report(const WorkspaceReportInput& in);

// Writes index.html, report.css and workspace.json into dir (the images and workspace.csv must
// be there already: only figures that exist are linked).
Status write_workspace_report(const WorkspaceReportInput& in, const std::filesystem::path& dir);

}  // namespace softik::report
