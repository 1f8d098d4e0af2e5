// softik ik (placeholder).
#include "app/commands.hpp"
namespace softik::app {
void add_ik_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("ik", "(not implemented yet)");
  cmd->allow_extras();
  cmd->callback([&exit_code] { exit_code = 3; });
}
}  // namespace softik::app
