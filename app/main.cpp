// softik: scene file in, verified motion and evidence out.
#include <CLI/CLI.hpp>
#include <exception>
#include <new>
#include <iostream>

#include "app/commands.hpp"
#include "softik/version.hpp"

int main(int argc, char** argv) {
  CLI::App app{"softik: inverse kinematics, closed-loop simulation, off-screen rendering and "
               "reports for soft robots"};
  app.set_version_flag("--version", std::string("softik ") + softik::kVersion + " (" +
                                        softik::kGitRevision + ")");
  app.require_subcommand(1);
  int exit_code = 0;
  softik::app::add_ik_command(app, exit_code);
  softik::app::add_check_command(app, exit_code);
  softik::app::add_simulate_command(app, exit_code);
  softik::app::add_render_command(app, exit_code);
  softik::app::add_run_command(app, exit_code);
  softik::app::add_nightly_command(app, exit_code);
  softik::app::add_diff_command(app, exit_code);
  softik::app::add_workspace_command(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : static_cast<int>(softik::ExitCode::InvalidInput);
  } catch (const std::bad_alloc&) {
    // The run budget (app/scene_budget.hpp) refuses oversized scenes at load; this is the rest.
    std::cerr << "softik: error: out of memory (see docs/limits.md for what a run needs)\n";
    return static_cast<int>(softik::ExitCode::RuntimeFailure);
  } catch (const std::exception& e) {
    std::cerr << "softik: internal error: " << e.what() << "\n";
    return static_cast<int>(softik::ExitCode::RuntimeFailure);
  }
  return exit_code;
}
