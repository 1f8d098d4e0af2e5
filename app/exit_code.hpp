#pragma once
// Process exit codes, shared by every subcommand: a process concept, so it lives in app/ (core
// and the libraries below report an Error's kind, never an exit code).
#include "core/status.hpp"

namespace softik::app {

enum class ExitCode : int { Ok = 0, NotConverged = 1, InvalidInput = 2, RuntimeFailure = 3 };

// InvalidInput -> 2, Runtime -> 3.
inline ExitCode exit_code_of(const Error& e) {
  return e.kind == ErrorKind::InvalidInput ? ExitCode::InvalidInput : ExitCode::RuntimeFailure;
}

}  // namespace softik::app
