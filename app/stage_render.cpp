// Render stage: run artifacts -> render::AnimationInput -> video.mp4, poster.png, plots/, keyframes/.
#include <chrono>
#include <memory>

#include "app/pipeline.hpp"
#include "app/progress.hpp"
#include "render/animation.hpp"
#include "render/movie.hpp"
#include "render/video_probe.hpp"

namespace softik::app {

Status stage_render(const Scene& scene, RunArtifacts& run, const std::filesystem::path& dir) {
  const auto start = std::chrono::steady_clock::now();
  if (Status v = render::validate(scene.render); !v.ok()) return v;
  const render::Animation animation(
      render::animation_input(scene.name, scene.title, scene.robot, scene.ik, run.trajectory, run.ik,
                              run.sim ? &*run.sim : nullptr),
      scene.render);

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
  r.notes = m.notes;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  run.stage_seconds.emplace_back("render", r.seconds);
  return Status::success();
}

}  // namespace softik::app
