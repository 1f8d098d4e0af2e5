// softik render [SCENE] [-o DIR] [--size WxH] [--fps N] [--png] [--camera NAME] [--golden DIR]: IK (and the
// simulation when the scene has dynamics), then video.mp4, poster.png, plots/, keyframes/ and
// optionally frames/ in DIR, next to ik.* (and sim.*).
#include <iostream>
#include <memory>
#include <algorithm>

#include "app/commands.hpp"
#include "app/output_dir.hpp"
#include "app/pipeline.hpp"
#include "app/scene_budget.hpp"
#include "app/render_options.hpp"
#include "app/scene_loader.hpp"

namespace softik::app {
namespace {

struct RenderArgs {
  std::string scene;
  std::string output;
  RenderOverrides render;
  GoldenOptions golden;
};

int run_render(const RenderArgs& args) {
  // Bad input (scene, size, fps, camera, golden folder) is rejected before any folder is touched.
  Result<Scene> loaded = load_scene_argument(args.scene);
  if (!loaded.ok()) return report_error(loaded.error());
  Scene scene = std::move(loaded).value();
  render::RenderSettings& rs = scene.render;
  if (Status s = apply_render_overrides(args.render, rs); !s.ok()) return report_error(s.error());
  if (Status s = check_golden_options(args.golden); !s.ok()) return report_error(s.error());
  if (Status s = check_run_cost(scene, scene.has_dynamics, true, fps_option(args.render.fps)); !s.ok())
    return report_error(s.error());
  if (Status s = check_render_support(scene); !s.ok()) return report_error(s.error());
  const std::filesystem::path target =
      args.output.empty() ? std::filesystem::path("out") / scene.name : std::filesystem::path(args.output);
  const std::vector<std::filesystem::path> inputs = run_input_paths(scene, args.golden);
  if (Status s = check_run_output(target, inputs, args.golden); !s.ok()) return report_error(s.error());

  // Stages.
  RunArtifacts run;
  if (Status s = stage_ik(scene, run); !s.ok()) return report_error(s.error());
  if (scene.has_dynamics)
    if (Status s = stage_simulate(scene, run); !s.ok()) return report_error(s.error());
  Result<StagedDir> dir = StagedDir::create(target, inputs);
  if (!dir.ok()) return report_error(dir.error());
  if (Status s = write_ik_outputs(scene, run, dir.value().path()); !s.ok()) return report_error(s.error());
  if (scene.has_dynamics)
    if (Status s = write_sim_outputs(scene, run, dir.value().path()); !s.ok()) return report_error(s.error());
  if (Status s = stage_render(scene, run, dir.value().path()); !s.ok()) return report_error(s.error());
  Result<int> golden = run_golden(args.golden, rs, run, dir.value().path(), target);
  if (!golden.ok()) return report_error(golden.error());
  if (Status s = dir.value().commit(); !s.ok()) return report_error(s.error());

  // Summary on stderr, the folder on stdout (scripts read it).
  const RenderSummary& r = run.render;
  std::cerr << "softik render: " << r.frames << " frames " << r.width << "x" << r.height << " @ " << r.fps
            << " fps, " << r.msaa << "x MSAA in " << r.seconds << " s (" << r.renderer << ")\n";
  for (const auto& n : r.notes) std::cerr << "softik render: note: " << n << "\n";
  std::cout << dir.value().target().string() << "\n";
  return std::max(static_cast<int>(ik_exit_code(run)), golden.value());
}

}  // namespace

void add_render_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<RenderArgs>();
  auto* cmd = app.add_subcommand(
      "render", "Solve (and simulate), then render DIR/video.mp4, poster.png, plots/*.png, keyframes/*.png");
  cmd->add_option("SCENE", args->scene, "Scene file (.toml), or \"default\" / nothing for the built-in scene");
  cmd->add_option("-o,--out,--output", args->output, "Output folder (default: out/<scene name>)");
  add_render_overrides(*cmd, args->render);
  add_golden_options(*cmd, args->golden);
  cmd->callback([args, &exit_code] { exit_code = run_render(*args); });
}

}  // namespace softik::app
