#pragma once
// One run of a scene, top to bottom, in one function (MuJoCo's mj_step for a whole run):
//
//   check the options -> sample the path -> create the staged output folder
//     -> IK (ik.csv, ik.json) -> the path against the workspace (in memory)
//     -> simulation (sim.csv, sim.json) -> render (video.mp4, PNGs)
//     -> golden frames (golden-diff/) -> report (index.html, report.css, summary.json) -> commit
//
// run_pipeline() is the only sequence of stages: `softik ik`, `simulate`, `render` and `run` are
// adapters (app/cmd_*.cpp) that choose where it stops and print its result. Stages return data
// and never print: progress goes through PipelineOptions::progress, stage times are measured
// here only, every summary is computed once and kept in the RunResult that the writers, the
// page and the verdict all read; every file written is recorded in RunResult::files.
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "app/exit_code.hpp"
#include "app/golden_options.hpp"
#include "app/scene.hpp"
#include "core/ik_solver.hpp"
#include "core/ik_summary.hpp"
#include "core/measured.hpp"
#include "core/sim_summary.hpp"
#include "core/simulation.hpp"
#include "core/status.hpp"
#include "core/trajectory.hpp"
#include "core/workspace.hpp"
#include "render/media/manifest.hpp"
#include "render/media/render_summary.hpp"
#include "render/run_data.hpp"
#include "report/metrics.hpp"

namespace softik::app {

// The last stage a run performs (each includes the ones before it).
enum class Stage { Ik, Simulation, Render, Report };

// Progress of a long stage: its name ("ik", "render"), items done, items in all; called last with
// done == total. Called on the thread that runs the pipeline.
using ProgressFn = std::function<void(std::string_view stage, std::size_t done, std::size_t total)>;

struct PipelineOptions {
  Stage stop_after = Stage::Report;
  std::filesystem::path
      output;            // the folder the run replaces when complete ("" = out/<scene name>)
  bool simulate = true;  // simulate when the scene has [dynamics] (and the run goes that far)
  bool render = true;    // render when the run goes that far (false: `run --no-render`)
  GoldenOptions golden;  // compare or update golden frames after the render
  // A simulation that ends early (NaN, divergence) is a runtime failure; with this set the run
  // still commits its folder (ik.*, the partial sim.csv, sim.json saying "failed") when it stops
  // after the simulation: `softik simulate` keeps the evidence.
  bool commit_failed_simulation = false;
  // What on the command line changed the run's cost since the scene's own check at load
  // ("--fps 60", "`simulate`'s default [dynamics]"; "" = nothing), for check_run_cost's messages.
  std::string cost_option;
  ProgressFn progress;  // null: no progress
};

// One stage's wall time, in the order run.
struct StageTime {
  std::string stage;  // "ik", "write ik", "simulate", "write sim", "render"
  double seconds = 0.0;
};

// Everything a run produced, in memory (nothing is read back from its files).
struct RunResult {
  std::filesystem::path folder;  // the output folder (committed)
  core::Trajectory trajectory;
  core::IkTrack ik;
  core::IkSummary ik_summary;
  std::optional<core::SimLog> sim;  // when simulated
  std::optional<core::SimSummary> sim_summary;
  std::optional<core::MeasuredComparison> measured;  // [compare]: the simulation against the record
  // The path against the robot's sampled workspace (stage "workspace", run_workspace_options):
  // sampled when the run renders with [render] workspace = true or writes the report; dexterity
  // along the IK track whenever the run renders or reports.
  std::optional<core::Workspace> workspace;
  render::WorkspaceOverlay workspace_overlay;  // outline, targets outside, dexterity per IK point
  report::WorkspaceMetrics workspace_metrics;  // its summary (report, summary.json, [checks])
  std::optional<media::RenderSummary> render;  // when rendered
  std::optional<GoldenOutcome> golden;         // with --golden / --update-golden
  std::optional<report::CheckReport> verdict;  // with the report: [checks], golden frames
  media::Manifest files;                       // every file written, relative to `folder`
  std::vector<StageTime> stage_times;
};

// Runs the scene through the stages up to options.stop_after. Bad input (render settings, golden
// options, the path) is found before the output folder is touched. Errors: InvalidInput (exit 2),
// Runtime (exit 3, e.g. no GL context, a failed simulation); the staged folder is then discarded
// (except with commit_failed_simulation, see above).
Result<RunResult> run_pipeline(const Scene& scene, const PipelineOptions& options);

// How a run samples the workspace: the scene's [workspace] with at most kRunWorkspaceSamples
// samples, cells no finer than 1/100 of the robot's longest reach (so every cell holds enough
// samples), no rows and no voxel cross-check: about 0.1 s of CPU for one segment.
inline constexpr std::int64_t kRunWorkspaceSamples = 200'000;
core::WorkspaceOptions run_workspace_options(const Scene& scene);

// The current UTC time in ISO 8601 ("2024-05-01T12:00:00Z"), for the pages' headers.
std::string utc_now_iso();

// The wall time of a stage ("render"), s; 0 when it did not run.
double stage_seconds(const RunResult& run, std::string_view stage);

// The exit code of a finished run: the verdict when the report ran, else 1 when an IK point did
// not converge or a golden frame failed, else 0.
ExitCode run_exit_code(const RunResult& run);

}  // namespace softik::app
