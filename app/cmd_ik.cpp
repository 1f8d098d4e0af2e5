// softik ik [SCENE] [-o DIR]: IK along the scene's trajectory -> DIR/ik.csv, DIR/ik.json.
#include <iostream>
#include <memory>

#include "app/commands.hpp"
#include "app/output_dir.hpp"
#include "app/pipeline.hpp"
#include "app/scene_budget.hpp"
#include "app/scene_loader.hpp"

namespace softik::app {
namespace {

struct IkArgs {
  std::string scene;
  std::string output;
};

int run_ik(const IkArgs& args) {
  // Everything that can be bad input is checked before the output folder is touched.
  Result<Scene> scene = load_scene_argument(args.scene);
  if (!scene.ok()) return report_error(scene.error());
  const std::filesystem::path target =
      args.output.empty() ? std::filesystem::path("out") / scene.value().name
                          : std::filesystem::path(args.output);
  const std::vector<std::filesystem::path> inputs = scene_input_paths(scene.value());
  if (Status s = check_output_target(target, inputs); !s.ok()) return report_error(s.error());
  RunArtifacts run;
  if (Status s = stage_ik(scene.value(), run); !s.ok()) return report_error(s.error());
  // Outputs go to a staging folder that replaces DIR only when complete.
  Result<StagedDir> dir = StagedDir::create(target, inputs);
  if (!dir.ok()) return report_error(dir.error());
  if (Status s = write_ik_outputs(scene.value(), run, dir.value().path()); !s.ok())
    return report_error(s.error());
  if (Status s = dir.value().commit(); !s.ok()) return report_error(s.error());
  // Summary on stderr, the folder on stdout (scripts read it).
  int converged = 0;
  for (const core::IkPoint& p : run.ik.points) converged += p.converged ? 1 : 0;
  std::cerr << "softik ik: " << converged << "/" << run.ik.points.size()
            << " points converged\n";
  std::cout << dir.value().target().string() << "\n";
  return static_cast<int>(ik_exit_code(run));
}

}  // namespace

void add_ik_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<IkArgs>();
  auto* cmd = app.add_subcommand(
      "ik", "Solve inverse kinematics along the scene's trajectory; write DIR/ik.csv and DIR/ik.json");
  cmd->add_option("SCENE", args->scene,
                  "Scene file (.toml), or \"default\" / nothing for the built-in scene");
  cmd->add_option("-o,--out,--output", args->output, "Output folder (default: out/<scene name>)");
  cmd->callback([args, &exit_code] { exit_code = run_ik(*args); });
}

}  // namespace softik::app
