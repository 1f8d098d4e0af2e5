#include "app/output_dir.hpp"

#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <unistd.h>

#include <fstream>
#include <string>
#include <system_error>

#include "render/media/file_writer.hpp"

namespace softik::app {
namespace fs = std::filesystem;
namespace {

// Removes staging folders of earlier runs whose process is gone (killed runs).
void remove_stale_staging(const fs::path& target) {
  std::error_code ec;
  const fs::path parent = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  const std::string prefix = target.filename().string() + ".partial-";
  for (const auto& e : fs::directory_iterator(parent, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string pid_text = name.substr(prefix.size());
    char* end = nullptr;
    const long pid = std::strtol(pid_text.c_str(), &end, 10);
    if (end == pid_text.c_str() || *end != '\0') continue;
    if (pid > 0 && (::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM)) continue;
    fs::remove_all(e.path(), ec);
  }
}

}  // namespace

StagedDir::StagedDir(fs::path target, fs::path staging)
    : target_(std::move(target)), staging_(std::move(staging)) {}

StagedDir::StagedDir(StagedDir&& other) noexcept
    : target_(std::move(other.target_)), staging_(std::move(other.staging_)),
      committed_(other.committed_) {
  other.committed_ = true;  // the moved-from object owns nothing
}

StagedDir::~StagedDir() {
  if (committed_ || staging_.empty()) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

Result<StagedDir> StagedDir::create(const fs::path& target_in) {
  std::error_code ec;
  fs::path target = target_in.lexically_normal();
  if (target.filename().empty()) target = target.parent_path();  // "out/" -> "out"
  if (target.empty() || target == "." || target == ".." || target == "/")
    return invalid_input("output folder " + target_in.string() +
                         ": refusing to replace this folder (name a new or softik-written folder)");
  if (fs::exists(target, ec)) {
    if (!fs::is_directory(target, ec))
      return invalid_input("output folder " + target.string() + ": exists and is not a folder");
    const bool empty = fs::is_empty(target, ec);
    const bool ours = fs::exists(target / kOutputMarker, ec);
    if (!empty && !ours)
      return invalid_input("output folder " + target.string() +
                           ": exists, is not empty and was not written by softik (no " +
                           kOutputMarker + "); refusing to replace it");
  }
  const fs::path parent = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  fs::create_directories(parent, ec);
  if (ec) return runtime_error("output folder " + target.string() + ": cannot create " +
                               parent.string() + ": " + ec.message());
  remove_stale_staging(target);
  fs::path staging = parent / (target.filename().string() + ".partial-" + std::to_string(::getpid()));
  fs::remove_all(staging, ec);
  fs::create_directory(staging, ec);
  if (ec) return runtime_error("output folder " + target.string() + ": cannot create " +
                               staging.string() + ": " + ec.message());
  std::ofstream(staging / kOutputMarker) << "written by softik\n";
  return StagedDir(target, staging);
}

Status StagedDir::commit() {
  std::error_code ec;
  if (committed_) return runtime_error("output folder " + target_.string() + ": committed twice");
  if (fs::exists(target_, ec)) {
    // Swap the finished folder and the old one in one step, then remove the old one.
    if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, target_.c_str(), RENAME_EXCHANGE) != 0)
      return runtime_error("output folder " + target_.string() + ": cannot replace: " +
                           std::generic_category().message(errno));
    fs::remove_all(staging_, ec);
  } else {
    fs::rename(staging_, target_, ec);
    if (ec) return runtime_error("output folder " + target_.string() + ": cannot move " +
                                 staging_.string() + " into place: " + ec.message());
  }
  committed_ = true;
  return Status::success();
}

Status write_file_atomic(const fs::path& file, std::string_view content) {
  return media::write_file_atomic(file, content);
}

}  // namespace softik::app
