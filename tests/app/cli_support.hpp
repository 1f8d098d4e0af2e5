#pragma once
// What the CLI tests share: a fresh scratch folder, whole-file read/write, and running `softik`
// (or any shell command) in a folder with its stdout, stderr and exit code captured.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace softik::test {

namespace fs = std::filesystem;

// SOFTIK_TEST_TMP/<area>/<name>, emptied.
inline fs::path scratch_dir(const std::string& area, const std::string& name) {
  const fs::path dir = fs::path(SOFTIK_TEST_TMP) / area / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

inline std::string read_file(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

inline void write_file(const fs::path& file, const std::string& text) {
  std::ofstream(file) << text;
}

struct CliRun {
  int code = -1;  // exit code; -1 when killed by a signal
  std::string out, err;
};

// Runs a shell command in `cwd`, capturing stdout, stderr and the exit code.
inline CliRun shell(const std::string& command, const fs::path& cwd) {
  const fs::path out = cwd / ".stdout", err = cwd / ".stderr";
  const std::string cmd = "cd '" + cwd.string() + "' && " + command + " >'" + out.string() +
                          "' 2>'" + err.string() + "'";
  const int status = std::system(cmd.c_str());
  CliRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_file(out);
  r.err = read_file(err);
  fs::remove(out);
  fs::remove(err);
  return r;
}

// Runs `softik <args>` in `cwd`.
inline CliRun softik(const std::string& args, const fs::path& cwd) {
  return shell("'" + std::string(SOFTIK_BINARY) + "' " + args, cwd);
}

}  // namespace softik::test
