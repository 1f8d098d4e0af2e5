#pragma once
// Atomic output folders. A run writes into a staging folder beside DIR (DIR.partial-<pid>) and
// commit() swaps it into place, so a crash, a kill or Ctrl-C never leaves a half-written DIR and
// an earlier DIR survives a failed run. An existing DIR is only replaced when it is empty or was
// written by softik (it holds the marker file .softik-output).
//
// Staging folders left by killed runs are removed by the next run into the same DIR, but only
// when softik made them: a folder named DIR.partial-<pid>, a real folder (not a link), holding
// the marker .softik-staging that names that pid (written first, in one write()), whose process
// no longer exists; or such a folder with nothing in it but an empty marker (a run killed while
// creating it). Anything else with such a name (a user's folder) is never touched.
#include <filesystem>
#include <vector>

#include "core/status.hpp"
#include "render/media/file_writer.hpp"

namespace softik::app {

inline constexpr const char* kOutputMarker = ".softik-output";
inline constexpr const char* kStagingMarker = ".softik-staging";

// Checks, before any work, that `target` can become a run's output folder: InvalidInput (exit 2)
// when it is ".", "..", "/" or empty; a symbolic link (dangling or not: the link would be
// replaced by a folder); an existing file; a folder that is not empty and was not written by
// softik; under an existing path that is not a folder (`-o notes.txt/out`); or when one of
// `inputs` (scene file, waypoint file, golden folder, images) is `target` or lies inside it, so
// replacing the folder would delete the run's own input.
Status check_output_target(const std::filesystem::path& target,
                           const std::vector<std::filesystem::path>& inputs = {});

// True when `inner` is `outer` or lies inside it, after resolving "..", links and relative paths
// (paths that do not exist yet are compared by name).
bool path_is_inside(const std::filesystem::path& inner, const std::filesystem::path& outer);

class StagedDir {
 public:
  // check_output_target(target, inputs), then creates the staging folder (and DIR's parents).
  // Runtime error when the parent cannot be written.
  static Result<StagedDir> create(const std::filesystem::path& target,
                                  const std::vector<std::filesystem::path>& inputs = {});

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

// Writes a file via a temporary sibling and rename (never a half file): the media layer's one
// writer, named here so the commands that write next to a StagedDir need not spell the layer.
using media::write_file_atomic;

}  // namespace softik::app
