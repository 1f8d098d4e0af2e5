// softik check [SCENE]: validate a scene and print it resolved (every default filled in).
#include <iostream>
#include <memory>

#include "app/commands.hpp"
#include "app/scene_loader.hpp"

namespace softik::app {

void add_check_command(CLI::App& app, int& exit_code) {
  auto scene_arg = std::make_shared<std::string>();
  auto* cmd = app.add_subcommand(
      "check", "Validate a scene and print the resolved scene (every default filled in) as TOML");
  cmd->add_option("SCENE", *scene_arg,
                  "Scene file (.toml), or \"default\" / nothing for the built-in scene");
  cmd->callback([scene_arg, &exit_code] {
    Result<Scene> scene = load_scene_argument(*scene_arg);
    if (!scene.ok()) {
      exit_code = report_error(scene.error());
      return;
    }
    std::cout << resolved_scene_toml(scene.value());
    exit_code = static_cast<int>(ExitCode::Ok);
  });
}

}  // namespace softik::app
