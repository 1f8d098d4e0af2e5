// softik ik [SCENE] [-o DIR]: IK along the scene's trajectory -> DIR/ik.csv, DIR/ik.json.
#include <iostream>
#include <memory>

#include "app/commands.hpp"
#include "app/pipeline.hpp"
#include "app/progress.hpp"
#include "app/scene_loader.hpp"

namespace softik::app {
namespace {

struct IkArgs {
  std::string scene;
  std::string output;
};

int run_ik(const IkArgs& args) {
  Result<Scene> scene = load_scene_argument(args.scene);
  if (!scene.ok()) return report_error(scene.error());
  PipelineOptions options;
  options.stop_after = Stage::Ik;
  options.output = args.output;
  Result<RunResult> run = run_with_progress(scene.value(), options);
  if (!run.ok()) return report_error(run.error());
  // Summary on stderr, the folder on stdout (scripts read it).
  const RunResult& r = run.value();
  std::cerr << "softik ik: " << r.ik_summary.converged << "/" << r.ik_summary.points
            << " points converged\n";
  std::cout << r.folder.string() << "\n";
  return static_cast<int>(run_exit_code(r));
}

}  // namespace

void add_ik_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<IkArgs>();
  auto* cmd = app.add_subcommand(
      "ik",
      "Solve inverse kinematics along the scene's trajectory; write DIR/ik.csv and DIR/ik.json");
  cmd->add_option("SCENE", args->scene,
                  "Scene file (.toml), or \"default\" / nothing for the built-in scene");
  cmd->add_option("-o,--out,--output", args->output, "Output folder (default: out/<scene name>)");
  cmd->callback([args, &exit_code] { exit_code = run_ik(*args); });
}

}  // namespace softik::app
