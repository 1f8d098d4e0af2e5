// softik render [SCENE] [-o DIR] [--size WxH] [--fps N] [--png] [--camera NAME] [--golden DIR]:
// IK (and the simulation when the scene has dynamics), then video.mp4, poster.png, plots/,
// keyframes/ and optionally frames/ in DIR, next to ik.* (and sim.*).
#include <iostream>
#include <memory>

#include "app/commands.hpp"
#include "app/pipeline.hpp"
#include "app/progress.hpp"
#include "app/render_options.hpp"
#include "app/scene_budget.hpp"

namespace softik::app {
namespace {

struct RenderArgs {
  std::string scene;
  std::string output;
  RenderOverrides render;
  GoldenOptions golden;
};

int run_render(const RenderArgs& args) {
  Result<Scene> loaded = load_scene_with_overrides(args.scene, args.render);
  if (!loaded.ok()) return report_error(loaded.error());
  const Scene& scene = loaded.value();
  PipelineOptions options;
  options.stop_after = Stage::Render;
  options.output = args.output;
  options.golden = args.golden;
  options.cost_option = fps_option(args.render.fps);
  Result<RunResult> run = run_with_progress(scene, options);
  if (!run.ok()) return report_error(run.error());
  // Summary on stderr, the folder on stdout (scripts read it).
  const RunResult& r = run.value();
  if (r.golden) std::cerr << r.golden->console;
  const media::RenderSummary& m = *r.render;
  std::cerr << "softik render: " << m.frames << " frames " << m.width << "x" << m.height << " @ "
            << m.fps << " fps, " << m.msaa << "x MSAA in " << stage_seconds(r, "render") << " s ("
            << m.renderer << ")\n";
  for (const auto& n : m.notes) std::cerr << "softik render: note: " << n << "\n";
  std::cout << r.folder.string() << "\n";
  return static_cast<int>(run_exit_code(r));
}

}  // namespace

void add_render_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<RenderArgs>();
  auto* cmd = app.add_subcommand(
      "render",
      "Solve (and simulate), then render DIR/video.mp4, poster.png, plots/*.png, keyframes/*.png");
  cmd->add_option("SCENE", args->scene,
                  "Scene file (.toml), or \"default\" / nothing for the built-in scene");
  cmd->add_option("-o,--out,--output", args->output, "Output folder (default: out/<scene name>)");
  add_render_overrides(*cmd, args->render);
  add_golden_options(*cmd, args->golden);
  cmd->callback([args, &exit_code] { exit_code = run_render(*args); });
}

}  // namespace softik::app
