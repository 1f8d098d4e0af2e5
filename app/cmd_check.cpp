// softik check (placeholder).
#include "app/commands.hpp"
namespace softik::app {
void add_check_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("check", "(not implemented yet)");
  cmd->allow_extras();
  cmd->callback([&exit_code] { exit_code = 3; });
}
}  // namespace softik::app
