// softik render (placeholder until its issue lands).
#include "app/commands.hpp"

namespace softik::app {

void add_render_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("render", "(not implemented yet)");
  cmd->allow_extras();
  cmd->callback([&exit_code] {
    std::cerr << "softik: error: 'render' is not implemented yet\n";
    exit_code = static_cast<int>(ExitCode::RuntimeFailure);
  });
}

}  // namespace softik::app
