// Guarded input reading: regular files only (a FIFO is refused without blocking, /dev/zero
// without reading), bounded size at the exact limit, byte-order marks.
#include "render/media/input_file.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>

namespace softik::media {
namespace {
namespace fs = std::filesystem;

const InputKind kKind{"test file", "a test file"};

fs::path fresh(const std::string& name) {
  const fs::path dir = fs::path(SOFTIK_TEST_TMP) / "input_file" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string refusal(const fs::path& file, std::uint64_t limit = 100) {
  const Result<std::string> r = read_input_file(file, limit, kKind);
  EXPECT_FALSE(r.ok()) << file;
  if (r.ok()) return "";
  EXPECT_EQ(r.error().kind, ErrorKind::InvalidInput);
  EXPECT_EQ(r.error().message.rfind(file.string() + ": ", 0), 0u) << r.error().message;
  return r.error().message;
}

TEST(ReadInputFile, ReadsARegularFileExactlyUpToTheLimit) {
  const fs::path dir = fresh("limit");
  std::ofstream(dir / "a", std::ios::binary) << std::string(100, 'x');
  const Result<std::string> r = read_input_file(dir / "a", 100, kKind);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r.value(), std::string(100, 'x'));
  EXPECT_NE(refusal(dir / "a", 99).find("is 100 bytes, over the 99 bytes limit of a test file"),
            std::string::npos);
  // A link to a regular file is followed.
  fs::create_symlink("a", dir / "link");
  EXPECT_TRUE(read_input_file(dir / "link", 100, kKind).ok());
  // Binary content (NUL bytes) is kept.
  std::ofstream(dir / "nul", std::ios::binary) << std::string("a\0b", 3);
  EXPECT_EQ(read_input_file(dir / "nul", 100, kKind).value(), std::string("a\0b", 3));
}

TEST(ReadInputFile, RefusesEverythingThatIsNotARegularFile) {
  const fs::path dir = fresh("kinds");
  EXPECT_NE(refusal(dir / "none").find("test file not found (expected a test file)"),
            std::string::npos);
  EXPECT_NE(refusal(dir).find("is a folder, not a regular file"), std::string::npos);
  EXPECT_NE(refusal("/dev/zero").find("is a character device"), std::string::npos);
  ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0600), 0);
  EXPECT_NE(refusal(dir / "fifo").find("is a FIFO"), std::string::npos);  // and does not block
  fs::create_symlink("nowhere", dir / "dangling");
  EXPECT_NE(refusal(dir / "dangling").find("not found"), std::string::npos);
  std::ofstream(dir / "file") << "x";
  EXPECT_NE(refusal(dir / "file" / "below").find("not found"), std::string::npos);
}

TEST(ReadInputFile, SizesAreDescribedInBinaryUnits) {
  EXPECT_EQ(describe_bytes(kMaxSceneFileBytes), "1 MiB");
  EXPECT_EQ(describe_bytes(kMaxWaypointFileBytes), "64 MiB");
  EXPECT_EQ(describe_bytes(2048), "2 KiB");
  EXPECT_EQ(describe_bytes(1000), "1000 bytes");
}

TEST(StripUtf8Bom, DropsOnlyALeadingMark) {
  EXPECT_EQ(strip_utf8_bom("\xEF\xBB\xBFx,y"), "x,y");
  EXPECT_EQ(strip_utf8_bom("x,y"), "x,y");
  EXPECT_EQ(strip_utf8_bom("\xEF\xBB"), "\xEF\xBB");
  EXPECT_EQ(strip_utf8_bom("a\xEF\xBB\xBF"), "a\xEF\xBB\xBF");
}

}  // namespace
}  // namespace softik::media
