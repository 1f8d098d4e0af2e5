// StagedDir: outputs appear in DIR only on commit, an earlier DIR survives a run that does not
// commit, and folders softik did not write are never replaced.
#include "app/output_dir.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace softik::app {
namespace {
namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::path(SOFTIK_TEST_TMP) / "app-ik" / "output_dir" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string read(const fs::path& file) {
  std::ifstream in(file);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

// Number of entries in a folder (staging leftovers show up here).
int entries(const fs::path& dir) {
  int n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

TEST(StagedDir, TargetAppearsOnlyOnCommit) {
  const fs::path root = fresh_dir("commit");
  const fs::path target = root / "run";
  Result<StagedDir> d = StagedDir::create(target);
  ASSERT_TRUE(d.ok()) << d.error().message;
  ASSERT_TRUE(write_file_atomic(d.value().path() / "a.txt", "hello").ok());
  EXPECT_FALSE(fs::exists(target));
  ASSERT_TRUE(d.value().commit().ok());
  EXPECT_EQ(read(target / "a.txt"), "hello");
  EXPECT_TRUE(fs::exists(target / kOutputMarker));
  EXPECT_EQ(entries(root), 1);  // no staging folder left beside it
}

TEST(StagedDir, EarlierOutputSurvivesARunThatDoesNotCommit) {
  const fs::path root = fresh_dir("survive");
  const fs::path target = root / "run";
  {
    Result<StagedDir> d = StagedDir::create(target);
    ASSERT_TRUE(d.ok());
    ASSERT_TRUE(write_file_atomic(d.value().path() / "a.txt", "first").ok());
    ASSERT_TRUE(d.value().commit().ok());
  }
  {
    Result<StagedDir> d = StagedDir::create(target);
    ASSERT_TRUE(d.ok());
    ASSERT_TRUE(write_file_atomic(d.value().path() / "a.txt", "second").ok());
    // destroyed without commit: a failed run
  }
  EXPECT_EQ(read(target / "a.txt"), "first");
  EXPECT_EQ(entries(root), 1);
}

TEST(StagedDir, CommitReplacesAnEarlierSoftikOutput) {
  const fs::path root = fresh_dir("replace");
  const fs::path target = root / "run";
  for (const char* text : {"first", "second"}) {
    Result<StagedDir> d = StagedDir::create(target);
    ASSERT_TRUE(d.ok());
    ASSERT_TRUE(write_file_atomic(d.value().path() / "a.txt", text).ok());
    ASSERT_TRUE(d.value().commit().ok());
  }
  EXPECT_EQ(read(target / "a.txt"), "second");
  EXPECT_EQ(entries(root), 1);
}

TEST(StagedDir, RefusesToReplaceAFolderSoftikDidNotWrite) {
  const fs::path root = fresh_dir("foreign");
  const fs::path target = root / "mine";
  fs::create_directories(target);
  std::ofstream(target / "thesis.tex") << "precious";
  Result<StagedDir> d = StagedDir::create(target);
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.error().kind, ErrorKind::InvalidInput);
  EXPECT_EQ(read(target / "thesis.tex"), "precious");
  EXPECT_EQ(entries(root), 1);
}

TEST(StagedDir, RefusesTheCurrentFolder) {
  Result<StagedDir> d = StagedDir::create(".");
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.error().kind, ErrorKind::InvalidInput);
}

TEST(WriteFileAtomic, WritesExactBytesAndLeavesNoTemporary) {
  const fs::path root = fresh_dir("atomic");
  const std::string content("a\0b\nc", 5);
  ASSERT_TRUE(write_file_atomic(root / "f.bin", content).ok());
  EXPECT_EQ(read(root / "f.bin"), content);
  EXPECT_EQ(entries(root), 1);
}

// ---- Staging folders left by killed runs (issue 15, item 4) ----

// The pid of a process that has just exited (reaped): no process has it now.
long dead_pid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  int status = 0;
  ::waitpid(child, &status, 0);
  return child;
}

void make_staging(const fs::path& dir, long marker_pid) {
  fs::create_directories(dir);
  std::ofstream(dir / kStagingMarker) << "softik staging folder of process " << marker_pid << "\n";
  std::ofstream(dir / "ik.csv") << "half written";
}

TEST(StagedDir, RemovesTheStagingFolderOfADeadSoftikRun) {
  const fs::path root = fresh_dir("stale");
  const long pid = dead_pid();
  const fs::path stale = root / ("run.partial-" + std::to_string(pid));
  make_staging(stale, pid);
  Result<StagedDir> d = StagedDir::create(root / "run");
  ASSERT_TRUE(d.ok()) << d.error().message;
  EXPECT_FALSE(fs::exists(stale));
}

// A run killed right after mkdir (no marker yet) or between creating and writing the marker.
TEST(StagedDir, RemovesAFolderLeftWhileBeingCreated) {
  const fs::path root = fresh_dir("stale-new");
  const long pid = dead_pid();
  const fs::path bare = root / ("run.partial-" + std::to_string(pid));
  const fs::path empty_marker = root / ("other.partial-" + std::to_string(pid));
  fs::create_directories(bare);
  fs::create_directories(empty_marker);
  std::ofstream(empty_marker / kStagingMarker).flush();
  ASSERT_TRUE(StagedDir::create(root / "run").ok());
  ASSERT_TRUE(StagedDir::create(root / "other").ok());
  EXPECT_FALSE(fs::exists(bare));
  EXPECT_FALSE(fs::exists(empty_marker));
}

TEST(StagedDir, NeverRemovesAFolderSoftikDidNotStage) {
  const fs::path root = fresh_dir("not-stale");
  const long pid = dead_pid();
  const std::string name = "run.partial-" + std::to_string(pid);
  // The case: a user's folder that merely has the name (no marker).
  fs::create_directories(root / name / "sub");
  std::ofstream(root / name / "sub" / "important.txt") << "x";
  // A marker naming another process, a marker that is a folder, an output marker only.
  const long other = dead_pid();
  make_staging(root / ("a.partial-" + std::to_string(pid)), other);
  fs::create_directories(root / ("b.partial-" + std::to_string(pid)) / kStagingMarker);
  fs::create_directories(root / ("c.partial-" + std::to_string(pid)));
  std::ofstream(root / ("c.partial-" + std::to_string(pid)) / kOutputMarker)
      << "written by softik\n";
  // A link named like a staging folder, pointing at a real staging folder elsewhere.
  make_staging(root / "elsewhere", pid);
  fs::create_directory_symlink("elsewhere", root / ("d.partial-" + std::to_string(pid)));
  // A live owner (this process).
  make_staging(root / ("e.partial-" + std::to_string(::getpid())), ::getpid());
  for (const char* target : {"run", "a", "b", "c", "d"}) {
    Result<StagedDir> d = StagedDir::create(root / target);
    ASSERT_TRUE(d.ok()) << d.error().message;
  }
  EXPECT_EQ(read(root / name / "sub" / "important.txt"), "x");
  for (const char* kept : {"a", "b", "c", "d"})
    EXPECT_TRUE(fs::exists(
        fs::symlink_status(root / (std::string(kept) + ".partial-" + std::to_string(pid)))))
        << kept;
  EXPECT_TRUE(fs::exists(root / "elsewhere" / "ik.csv"));
  EXPECT_TRUE(fs::exists(root / ("e.partial-" + std::to_string(::getpid())) / "ik.csv"));
}

TEST(StagedDir, ACommittedFolderCarriesNoStagingMarker) {
  const fs::path root = fresh_dir("marker");
  Result<StagedDir> d = StagedDir::create(root / "run");
  ASSERT_TRUE(d.ok());
  EXPECT_TRUE(fs::exists(d.value().path() / kStagingMarker));
  ASSERT_TRUE(d.value().commit().ok());
  EXPECT_FALSE(fs::exists(root / "run" / kStagingMarker));
  EXPECT_TRUE(fs::exists(root / "run" / kOutputMarker));
}

// ---- The output folder, checked before any work (items 5 and 11) ----

std::string target_error(const fs::path& target, const std::vector<fs::path>& inputs = {}) {
  const Status s = check_output_target(target, inputs);
  EXPECT_FALSE(s.ok()) << target;
  if (s.ok()) return "";
  EXPECT_EQ(s.error().kind, ErrorKind::InvalidInput);
  return s.error().message;
}

TEST(CheckOutputTarget, RefusesInputsInsideTheFolderItWouldReplace) {
  const fs::path root = fresh_dir("inputs");
  fs::create_directories(root / "out" / "golden");
  std::ofstream(root / "out" / kOutputMarker) << "written by softik\n";
  std::ofstream(root / "out" / "scene.toml") << "name = \"x\"\n";
  std::ofstream(root / "scene.toml") << "name = \"x\"\n";
  EXPECT_NE(target_error(root / "out", {root / "scene.toml", root / "out" / "scene.toml"})
                .find("scene.toml lies inside the output folder"),
            std::string::npos);
  EXPECT_NE(target_error(root / "out", {root / "out" / "golden"}).find("golden lies inside"),
            std::string::npos);
  EXPECT_NE(target_error(root / "out", {root / "out"}).find("lies inside"), std::string::npos);
  // Through a relative path with "..", and through a link to the folder.
  fs::create_directory_symlink("out", root / "link");
  EXPECT_NE(target_error(root / "out", {root / "link" / "scene.toml"}).find("lies inside"),
            std::string::npos);
  EXPECT_NE(
      target_error(root / "out", {root / "out" / ".." / "out" / "scene.toml"}).find("lies inside"),
      std::string::npos);
  // Beside it (a name with the same prefix) is fine.
  fs::create_directories(root / "out2");
  std::ofstream(root / "out2" / "scene.toml") << "x";
  EXPECT_TRUE(
      check_output_target(root / "out", {root / "scene.toml", root / "out2" / "scene.toml"}).ok());
  // A new folder cannot hold inputs yet.
  EXPECT_TRUE(check_output_target(root / "new", {root / "scene.toml"}).ok());
}

TEST(CheckOutputTarget, RefusesLinksAndPathsUnderFiles) {
  const fs::path root = fresh_dir("paths");
  fs::create_symlink("nowhere", root / "dangling");
  EXPECT_NE(target_error(root / "dangling").find("is a dangling symbolic link (to nowhere)"),
            std::string::npos);
  fs::create_directories(root / "real");
  fs::create_directory_symlink("real", root / "link");
  EXPECT_NE(target_error(root / "link").find("is a symbolic link (to real)"), std::string::npos);
  std::ofstream(root / "notes.txt") << "x";
  EXPECT_NE(target_error(root / "notes.txt" / "out").find("notes.txt is a file, not a folder"),
            std::string::npos);
  EXPECT_NE(target_error(root / "notes.txt" / "a" / "b").find("is a file, not a folder"),
            std::string::npos);
  fs::create_symlink("gone", root / "dlink");
  EXPECT_NE(target_error(root / "dlink" / "out").find("dangling symbolic link"), std::string::npos);
  EXPECT_TRUE(check_output_target(root / "new" / "deeper" / "out").ok());
}

}  // namespace
}  // namespace softik::app
