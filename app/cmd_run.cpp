// softik run [SCENE] [-o DIR] [render options] [--golden DIR [--update-golden]]: IK, simulation
// (when the scene has dynamics), rendering and the HTML report, written into one staged folder
// that replaces DIR only when complete.
#include <iostream>
#include <memory>

#include "app/commands.hpp"
#include "app/pipeline.hpp"
#include "app/progress.hpp"
#include "app/render_options.hpp"
#include "app/scene_budget.hpp"
#include "report/verdict_line.hpp"

namespace softik::app {
namespace {

struct RunArgs {
  std::string scene = "default";
  std::string out;
  bool no_render = false;
  RenderOverrides render;
  GoldenOptions golden;
};

int run_scene(const RunArgs& args) {
  Result<Scene> loaded = load_scene_with_overrides(args.scene, args.render);
  if (!loaded.ok()) return report_error(loaded.error());
  const Scene& scene = loaded.value();
  PipelineOptions options;
  options.stop_after = Stage::Report;
  options.output = args.out;
  options.render = !args.no_render;
  options.golden = args.golden;
  options.cost_option = fps_option(args.render.fps);
  Result<RunResult> run = run_with_progress(scene, options);
  if (!run.ok()) return report_error(run.error());
  // The page on stdout; the verdict decides the exit code.
  const RunResult& r = run.value();
  if (r.render)
    for (const auto& n : r.render->notes) std::cerr << "softik run: note: " << n << "\n";
  if (r.golden) std::cerr << r.golden->console;
  const std::filesystem::path dir = args.out.empty() ? std::filesystem::path("out") / scene.name
                                                     : std::filesystem::path(args.out);
  std::cout << (dir / "index.html").string() << std::endl;
  const ExitCode code = run_exit_code(r);
  if (code != ExitCode::Ok) {
    // Names each failing check (the golden frames' among them)
    const std::string what = r.verdict ? report::failed_checks(*r.verdict) : "";
    std::cerr << "softik: run " << scene.name
              << ": checks failed: " << (what.empty() ? "see the report" : what) << "\n";
  }
  return static_cast<int>(code);
}

}  // namespace

void add_run_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<RunArgs>();
  auto* cmd = app.add_subcommand(
      "run",
      "IK, simulation, rendering and an HTML report of one scene (exit 0 checks pass, "
      "1 a check failed, 2 invalid input, 3 runtime failure)");
  cmd->add_option("scene", args->scene, "scene file, or 'default' for the built-in scene")
      ->capture_default_str();
  cmd->add_option("-o,--out,--output", args->out, "output folder (default out/<scene name>)");
  cmd->add_flag("--no-render", args->no_render,
                "skip the video and images (report with plots only)");
  add_render_overrides(*cmd, args->render);
  add_golden_options(*cmd, args->golden);
  cmd->callback([args, &exit_code] { exit_code = run_scene(*args); });
}

}  // namespace softik::app
