#include "app/output_dir.hpp"

#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <string>
#include <system_error>

#include "render/media/file_writer.hpp"

namespace softik::app {
namespace fs = std::filesystem;
namespace {

// "out/" -> "out", "a/./b" -> "a/b".
fs::path normal_target(const fs::path& target_in) {
  fs::path target = target_in.lexically_normal();
  if (target.filename().empty()) target = target.parent_path();
  return target;
}

fs::path parent_of(const fs::path& target) {
  return target.parent_path().empty() ? fs::path(".") : target.parent_path();
}

std::string staging_marker_text(long pid) {
  return "softik staging folder of process " + std::to_string(pid) + "\n";
}

std::string read_small_file(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::string text(256, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  return text;
}

// A folder softik staged for process `pid`: a real folder (not a link) whose marker (a regular
// file) names that pid; or one left by a run killed while creating it, before the marker was
// written (nothing in it but, at most, an empty marker): such a folder holds nothing to lose.
bool is_softik_staging(const fs::path& dir, long pid) {
  std::error_code ec;
  if (fs::symlink_status(dir, ec).type() != fs::file_type::directory) return false;
  const fs::path marker = dir / kStagingMarker;
  const fs::file_type marker_type = fs::symlink_status(marker, ec).type();
  if (marker_type == fs::file_type::regular && read_small_file(marker) == staging_marker_text(pid))
    return true;
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    ++entries;
    if (e.path().filename() != kStagingMarker || marker_type != fs::file_type::regular ||
        fs::file_size(marker, ec) != 0)
      return false;
  }
  return !ec && entries <= 1;
}

// Writes the staging marker in one write() (a kill leaves no marker, an empty one or all of it).
bool write_staging_marker(const fs::path& dir, long pid) {
  const std::string text = staging_marker_text(pid);
  const int fd =
      ::open((dir / kStagingMarker).c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) return false;
  const bool ok = ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
  return ::close(fd) == 0 && ok;
}

// Removes staging folders of earlier runs into `target` whose process is gone (killed runs);
// only folders softik made (is_softik_staging), never a user's folder of the same name.
void remove_stale_staging(const fs::path& target) {
  std::error_code ec;
  const std::string prefix = target.filename().string() + ".partial-";
  for (const auto& e : fs::directory_iterator(parent_of(target), ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string pid_text = name.substr(prefix.size());
    char* end = nullptr;
    const long pid = std::strtol(pid_text.c_str(), &end, 10);
    if (end == pid_text.c_str() || *end != '\0' || pid <= 0) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // alive, or unknown
    if (!is_softik_staging(e.path(), pid)) continue;
    fs::remove_all(e.path(), ec);
  }
}

}  // namespace

bool path_is_inside(const fs::path& inner, const fs::path& outer) {
  std::error_code ec;
  const fs::path a = fs::weakly_canonical(fs::absolute(inner, ec), ec);
  const fs::path b = fs::weakly_canonical(fs::absolute(outer, ec), ec);
  if (ec) return false;
  auto ia = a.begin();
  for (auto ib = b.begin(); ib != b.end(); ++ib, ++ia) {
    if (ib->empty()) continue;  // a trailing separator
    if (ia == a.end() || *ia != *ib) return false;
  }
  return true;
}

Status check_output_target(const fs::path& target_in, const std::vector<fs::path>& inputs) {
  std::error_code ec;
  const fs::path target = normal_target(target_in);
  const std::string name = "output folder " + target_in.string();
  if (target.empty() || target == "." || target == ".." || target == "/")
    return invalid_input(name +
                         ": refusing to replace this folder (name a new or softik-written folder)");
  const fs::file_status link = fs::symlink_status(target, ec);
  if (fs::is_symlink(link)) {
    const fs::path to = fs::read_symlink(target, ec);
    const bool dangling = !fs::exists(target, ec);
    return invalid_input(name + ": is a " + std::string(dangling ? "dangling " : "") +
                         "symbolic link (to " + to.string() +
                         "); name the folder itself, the link would be replaced by a folder");
  }
  // The nearest existing ancestor must be a folder (not `notes.txt` in `-o notes.txt/out`).
  for (fs::path up = target.parent_path(); !up.empty(); up = up.parent_path()) {
    const fs::file_status st = fs::status(up, ec);
    if (fs::exists(st)) {
      if (!fs::is_directory(st))
        return invalid_input(name + ": " + up.string() + " is a file, not a folder");
      break;
    }
    if (fs::is_symlink(fs::symlink_status(up, ec)))
      return invalid_input(name + ": " + up.string() + " is a dangling symbolic link");
    if (up == up.parent_path()) break;
  }
  if (fs::exists(link)) {
    if (!fs::is_directory(link)) return invalid_input(name + ": exists and is not a folder");
    const bool empty = fs::is_empty(target, ec);
    const bool ours = fs::exists(target / kOutputMarker, ec);
    if (!empty && !ours)
      return invalid_input(name + ": exists, is not empty and was not written by softik (no " +
                           kOutputMarker + "); refusing to replace it");
    for (const fs::path& input : inputs)
      if (!input.empty() && path_is_inside(input, target))
        return invalid_input(input.string() + " lies inside the output folder " + target.string() +
                             ", which this run would replace; choose another -o folder or move "
                             "the input out of it");
  }
  return Status::success();
}

StagedDir::StagedDir(fs::path target, fs::path staging)
    : target_(std::move(target)), staging_(std::move(staging)) {}

StagedDir::StagedDir(StagedDir&& other) noexcept
    : target_(std::move(other.target_)),
      staging_(std::move(other.staging_)),
      committed_(other.committed_) {
  other.committed_ = true;  // the moved-from object owns nothing
}

StagedDir::~StagedDir() {
  if (committed_ || staging_.empty()) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

Result<StagedDir> StagedDir::create(const fs::path& target_in,
                                    const std::vector<fs::path>& inputs) {
  if (Status s = check_output_target(target_in, inputs); !s.ok()) return s.error();
  std::error_code ec;
  const fs::path target = normal_target(target_in);
  const fs::path parent = parent_of(target);
  fs::create_directories(parent, ec);
  if (ec)
    return runtime_error("output folder " + target.string() + ": cannot create " + parent.string() +
                         ": " + ec.message());
  remove_stale_staging(target);
  const long pid = static_cast<long>(::getpid());
  fs::path staging = parent / (target.filename().string() + ".partial-" + std::to_string(pid));
  // A folder of this name is a dead process's staging (the pid was reused) or not softik's.
  if (fs::symlink_status(staging, ec).type() != fs::file_type::not_found) {
    if (!is_softik_staging(staging, pid))
      return invalid_input("output folder " + target.string() + ": " + staging.string() +
                           " exists and was not made by softik; move it away");
    fs::remove_all(staging, ec);
  }
  fs::create_directory(staging, ec);
  if (ec)
    return runtime_error("output folder " + target.string() + ": cannot create " +
                         staging.string() + ": " + ec.message());
  // The staging marker first: a run killed from here on leaves a folder the next run removes.
  if (!write_staging_marker(staging, pid)) {
    const int error = errno;
    fs::remove_all(staging, ec);
    return runtime_error("output folder " + target.string() + ": cannot write " +
                         (staging / kStagingMarker).string() + ": " +
                         std::generic_category().message(error));
  }
  std::ofstream(staging / kOutputMarker) << "written by softik\n";
  return StagedDir(target, staging);
}

Status StagedDir::commit() {
  std::error_code ec;
  if (committed_) return runtime_error("output folder " + target_.string() + ": committed twice");
  fs::remove(staging_ / kStagingMarker, ec);  // a committed folder is an output, not a staging one
  if (fs::exists(target_, ec)) {
    // Swap the finished folder and the old one in one step, then remove the old one.
    if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, target_.c_str(), RENAME_EXCHANGE) != 0)
      return runtime_error("output folder " + target_.string() +
                           ": cannot replace: " + std::generic_category().message(errno));
    fs::remove_all(staging_, ec);
  } else {
    fs::rename(staging_, target_, ec);
    if (ec)
      return runtime_error("output folder " + target_.string() + ": cannot move " +
                           staging_.string() + " into place: " + ec.message());
  }
  committed_ = true;
  return Status::success();
}

}  // namespace softik::app
