#pragma once
// One file per subcommand (app/cmd_<name>.cpp). Each adds its subcommand to the CLI; its callback
// stores the process exit code in `exit_code` (see app/exit_code.hpp).
#include <CLI/CLI.hpp>
#include <cstdint>
#include <iostream>

#include "app/exit_code.hpp"
#include "app/terminal_text.hpp"
#include "core/status.hpp"

namespace softik::app {

void add_ik_command(CLI::App& app, int& exit_code);         // cmd_ik.cpp
void add_check_command(CLI::App& app, int& exit_code);      // cmd_check.cpp
void add_simulate_command(CLI::App& app, int& exit_code);   // cmd_simulate.cpp
void add_render_command(CLI::App& app, int& exit_code);     // cmd_render.cpp
void add_run_command(CLI::App& app, int& exit_code);        // cmd_run.cpp
void add_nightly_command(CLI::App& app, int& exit_code);    // cmd_nightly.cpp
void add_diff_command(CLI::App& app, int& exit_code);       // cmd_diff.cpp
void add_workspace_command(CLI::App& app, int& exit_code);  // cmd_workspace.cpp

// softik workspace --samples' range (the nightly's --workspace-samples takes it, or 0).
constexpr std::int64_t kMinWorkspaceSamples = 1000, kMaxWorkspaceSamples = 100'000'000;

// Prints "softik: error: <message>" to stderr (control characters escaped) and returns the
// error's exit code.
inline int report_error(const Error& e) {
  std::cerr << "softik: error: " << escape_for_terminal(e.message) << "\n";
  return static_cast<int>(exit_code_of(e));
}

}  // namespace softik::app
