// Render stage: run artifacts -> render::AnimationInput -> video.mp4, poster.png, plots/, keyframes/.
#include <chrono>
#include <memory>

#include "app/pipeline.hpp"
#include "app/progress.hpp"
#include "core/kinematics.hpp"
#include "render/animation.hpp"
#include "render/movie.hpp"
#include "render/video_probe.hpp"

namespace softik::app {

namespace {

// Copies what the renderer draws out of the run (the simulation's SI state becomes postures).
render::AnimationInput animation_input(const Scene& scene, const RunArtifacts& run) {
  render::AnimationInput in;
  in.scene_name = scene.name;
  in.title = scene.title;
  in.robot = scene.robot;
  in.path_t_s = run.trajectory.t_s;
  in.path_mm = run.trajectory.p_mm;
  for (const core::IkPoint& p : run.ik.points) {
    in.ik_t_s.push_back(p.t_s);
    in.ik_q.push_back(p.q);
    in.ik_tip_mm.push_back(p.tip_mm);
    in.ik_error_mm.push_back(p.error_mm);
  }
  if (run.sim && run.sim->size() > 0) {
    const core::SimLog& log = *run.sim;
    const std::size_t n = std::min(log.t_s.size(), log.q.size());
    for (std::size_t i = 0; i < n; ++i) {
      in.sim_t_s.push_back(log.t_s[i]);
      in.sim_q.push_back(core::from_dynamics_state(scene.robot, log.q[i]));
      in.sim_tip_mm.push_back(i < log.tip_mm.size() ? log.tip_mm[i] : Eigen::Vector3d::Zero());
      in.sim_target_mm.push_back(i < log.target_mm.size() ? log.target_mm[i] : Eigen::Vector3d::Zero());
      in.sim_pressure_pa.push_back(i < log.u_pa.size() ? Eigen::VectorXd(log.u_pa[i]) : Eigen::VectorXd());
    }
  }
  return in;
}

}  // namespace

Status stage_render(const Scene& scene, RunArtifacts& run, const std::filesystem::path& dir) {
  const auto start = std::chrono::steady_clock::now();
  if (Status v = render::validate(scene.render); !v.ok()) return v;
  const render::Animation animation(animation_input(scene, run), scene.render);

  // Draw, encode and write with a progress bar on a terminal.
  ProgressBar bar("render", static_cast<std::size_t>(animation.frame_count()));
  auto out = render::render_movie(animation, scene.render, dir, [&bar](int done, int) {
    bar.update(static_cast<std::size_t>(done));
  });
  bar.finish();
  if (!out.ok()) return out.error();
  // The files must be what the render claims (a stream, every frame): never a PASS otherwise.
  if (Status s = render::verify_movie_outputs(dir, out.value()); !s.ok()) return s;

  RenderSummary& r = run.render;
  const render::MovieOutputs& m = out.value();
  r.done = true;
  r.renderer = m.renderer;
  r.frames = m.frames;
  r.width = m.width;
  r.height = m.height;
  r.fps = m.fps;
  r.msaa = m.msaa;
  r.video = m.video;
  r.poster = m.poster;
  r.plots = m.plots;
  r.key_frames = m.key_frames;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  run.stage_seconds.emplace_back("render", r.seconds);
  return Status::success();
}

}  // namespace softik::app
