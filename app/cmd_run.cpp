// softik run (placeholder until its issue lands).
#include "app/commands.hpp"

namespace softik::app {

void add_run_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("run", "(not implemented yet)");
  cmd->allow_extras();
  cmd->callback([&exit_code] {
    std::cerr << "softik: error: 'run' is not implemented yet\n";
    exit_code = static_cast<int>(ExitCode::RuntimeFailure);
  });
}

}  // namespace softik::app
