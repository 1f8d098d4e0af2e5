// softik: scene file in, verified motion and evidence out.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <exception>
#include <iostream>
#include <new>
#include <string>
#include <vector>

#include "app/commands.hpp"
#include "render/render_settings.hpp"
#include "softik/version.hpp"

namespace {

// After CLI11 refused an argument it did not expect: for each `--option` the chosen subcommand
// does not know, the nearest one it does ("did you mean --golden?").
void suggest_options(const CLI::App& app, int argc, char** argv) {
  const CLI::App* sub = nullptr;
  for (int i = 1; i < argc && !sub; ++i)
    for (const CLI::App* s : app.get_subcommands({}))
      if (s->get_name() == argv[i]) sub = s;
  if (!sub) return;
  std::vector<std::string> names;
  for (const CLI::Option* o : sub->get_options({}))
    for (const std::string& n : o->get_lnames()) names.push_back(n);
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("--", 0) != 0 || a.size() < 3) continue;
    const std::string name =
        a.substr(2, a.find('=') == std::string::npos ? std::string::npos : a.find('=') - 2);
    if (std::find(names.begin(), names.end(), name) != names.end()) continue;
    const std::string near = softik::render::nearest_name(name, names);
    if (!near.empty())
      std::cerr << "softik " << sub->get_name() << ": unknown option --" << name
                << " (did you mean --" << near << "?)\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "softik: inverse kinematics, closed-loop simulation, off-screen rendering and "
      "reports for soft robots",
      "softik"};  // usage lines say `softik`, not the binary's path
  app.set_version_flag(
      "--version", std::string("softik ") + softik::kVersion + " (" + softik::kGitRevision + ")");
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
  if (argc <= 1) {  // no arguments: the subcommands and how to get each one's help
    std::cout << app.help();
    return static_cast<int>(softik::app::ExitCode::InvalidInput);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    if (rc != 0) suggest_options(app, argc, argv);
    return rc == 0 ? 0 : static_cast<int>(softik::app::ExitCode::InvalidInput);
  } catch (const std::bad_alloc&) {
    // The run budget (app/scene_budget.hpp) refuses oversized scenes at load; this is the rest.
    std::cerr << "softik: error: out of memory (see docs/limits.md for what a run needs)\n";
    return static_cast<int>(softik::app::ExitCode::RuntimeFailure);
  } catch (const std::exception& e) {
    std::cerr << "softik: internal error: " << e.what() << "\n";
    return static_cast<int>(softik::app::ExitCode::RuntimeFailure);
  }
  return exit_code;
}
