#pragma once
// Atomic output folders. A run writes into a staging folder beside DIR (DIR.partial-<pid>) and
// commit() swaps it into place, so a crash, a kill or Ctrl-C never leaves a half-written DIR and
// an earlier DIR survives a failed run. An existing DIR is only replaced when it is empty or was
// written by softik (it holds the marker file .softik-output).
#include <filesystem>

#include "core/status.hpp"

namespace softik::app {

inline constexpr const char* kOutputMarker = ".softik-output";

class StagedDir {
 public:
  // Checks that `target` may be (re)placed and creates the staging folder. InvalidInput when
  // target exists and is not a softik output folder; Runtime when the parent cannot be written.
  static Result<StagedDir> create(const std::filesystem::path& target);

  StagedDir(StagedDir&& other) noexcept;
  StagedDir& operator=(StagedDir&&) = delete;
  StagedDir(const StagedDir&) = delete;
  ~StagedDir();  // removes the staging folder unless committed

  // Where to write now.
  const std::filesystem::path& path() const { return staging_; }
  const std::filesystem::path& target() const { return target_; }

  // Moves the staging folder to `target` (an earlier target is replaced only now).
  Status commit();

 private:
  StagedDir(std::filesystem::path target, std::filesystem::path staging);
  std::filesystem::path target_;
  std::filesystem::path staging_;
  bool committed_ = false;
};

// Writes `content` to `file` via a temporary sibling and rename (never a half file).
Status write_file_atomic(const std::filesystem::path& file, std::string_view content);

}  // namespace softik::app
