// IK stage: sample the scene's trajectory, solve IK along it, write ik.csv / ik.json.
#include <chrono>

#include "app/output_dir.hpp"
#include "app/pipeline.hpp"
#include "app/progress.hpp"
#include "report/ik_writer.hpp"

namespace softik::app {
namespace {

// Hooks the progress bar to IkOptions::on_progress (done, total) when the core offers it.
template <class Options, class Callback>
void set_progress_callback(Options& options, Callback callback) {
  if constexpr (requires { options.on_progress = callback; }) options.on_progress = callback;
}

}  // namespace

Status stage_ik(const Scene& scene, RunArtifacts& run) {
  if (!scene.has_trajectory) return Status::success();  // open-loop pressures: nothing to solve
  const auto start = std::chrono::steady_clock::now();
  // Desired path
  Result<core::Trajectory> path = core::sample_trajectory(scene.trajectory);
  if (!path.ok()) return path.error();
  run.trajectory = std::move(path).value();
  // IK along it, with a progress bar on a terminal
  ProgressBar bar("ik", run.trajectory.size());
  core::IkOptions options = scene.ik;
  set_progress_callback(options, [&bar](auto done, auto... /*total*/) {
    bar.update(static_cast<std::size_t>(done));
  });
  run.ik = core::solve_track(scene.robot, options, run.trajectory);
  bar.finish();
  if (run.ik.points.size() != run.trajectory.size())
    return runtime_error("ik: solver returned " + std::to_string(run.ik.points.size()) +
                         " points for a trajectory of " + std::to_string(run.trajectory.size()));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  run.stage_seconds.emplace_back("ik", seconds);
  return Status::success();
}

Status write_ik_outputs(const Scene& scene, const RunArtifacts& run,
                        const std::filesystem::path& dir) {
  report::IkRunInfo info;
  info.scene_name = scene.name;
  info.scene_title = scene.title;
  info.secondary = scene.ik.secondary == core::SecondaryTask::TipAngle       ? "tip_angle"
                   : scene.ik.secondary == core::SecondaryTask::TipDirection ? "tip_direction"
                                                                             : "none";
  if (Status s = write_file_atomic(dir / "ik.csv", report::ik_csv(scene.robot, run.ik)); !s.ok())
    return s;
  return write_file_atomic(dir / "ik.json", report::ik_json(scene.robot, run.ik, info));
}

ExitCode ik_exit_code(const RunArtifacts& run) {
  for (const core::IkPoint& p : run.ik.points)
    if (!p.converged) return ExitCode::NotConverged;
  return ExitCode::Ok;
}

}  // namespace softik::app
