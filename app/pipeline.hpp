#pragma once
// The stages of a run, top to bottom: IK -> simulation -> rendering -> report. Each stage takes the
// scene and what earlier stages produced; each writer puts its files into an output folder
// (normally a StagedDir's staging path). Stages never print; app/cmd_*.cpp map Errors to exit codes.
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "app/scene.hpp"
#include "core/ik_solver.hpp"
#include "core/simulation.hpp"
#include "core/status.hpp"
#include "core/trajectory.hpp"

namespace softik::app {

// What the render stage produced (paths relative to the output folder).
struct RenderSummary {
  bool done = false;
  std::string renderer;      // GL_RENDERER / GL_VERSION string
  int frames = 0;
  int width = 0, height = 0, fps = 0, msaa = 0;
  double seconds = 0.0;      // wall time of the stage
  std::string video;         // "video.mp4"
  std::string poster;        // "poster.png"
  std::vector<std::string> plots;      // "plots/theta.png", ...
  std::vector<std::string> key_frames; // "keyframes/frame_00010.png", ...
  std::vector<std::string> notes;      // what the frames leave out (render::MovieOutputs::notes)
};

// The golden-frame comparison of a run (--golden DIR), for the report and the verdict.
struct GoldenCheck {
  bool compared = false;
  bool passed = true;
  int images = 0;          // golden images compared (missing and extra ones count as failing)
  int failing = 0;         // images over the limits, missing or extra
  std::string html;        // the report's visual-regression section (links into golden-diff/)
};

struct RunArtifacts {
  core::Trajectory trajectory;
  core::IkTrack ik;
  std::optional<core::SimLog> sim;
  std::optional<core::MeasuredComparison> measured;  // [compare]: the simulation against the record
  RenderSummary render;
  GoldenCheck golden;
  std::vector<std::pair<std::string, double>> stage_seconds;  // ("ik", 0.12), ...
};

// Samples the trajectory and solves IK along it.            app/stage_ik.cpp
Status stage_ik(const Scene& scene, RunArtifacts& run);
// ik.csv and ik.json into dir.                                app/stage_ik.cpp
Status write_ik_outputs(const Scene& scene, const RunArtifacts& run, const std::filesystem::path& dir);
// Exit code of an IK run: 0 all converged, 1 some not.       app/stage_ik.cpp
ExitCode ik_exit_code(const RunArtifacts& run);

// Simulates the closed loop when scene.has_dynamics.         app/stage_simulate.cpp
Status stage_simulate(const Scene& scene, RunArtifacts& run);
// sim.csv and sim.json into dir.                              app/stage_simulate.cpp
Status write_sim_outputs(const Scene& scene, const RunArtifacts& run, const std::filesystem::path& dir);

// Renders video.mp4, poster.png, plots/*.png (and frames/ when asked) into dir.  app/stage_render.cpp
Status stage_render(const Scene& scene, RunArtifacts& run, const std::filesystem::path& dir);

// index.html (and its assets) into dir.                      app/stage_report.cpp
Status stage_report(const Scene& scene, const RunArtifacts& run, const std::filesystem::path& dir);

}  // namespace softik::app
