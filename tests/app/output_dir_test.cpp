// StagedDir: outputs appear in DIR only on commit, an earlier DIR survives a run that does not
// commit, and folders softik did not write are never replaced.
#include "app/output_dir.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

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

}  // namespace
}  // namespace softik::app
