// The scan before toml++ parses a scene: it refuses what would crash or exhaust the parser (a
// 50,000-part header segfaulted toml++ 3.3), names the place, and lets every real scene through
// (quotes, comments, multi-line strings and arrays do not confuse it).
#include "app/toml_prescan.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "app/scene_loader.hpp"

namespace softik::app {
namespace {
namespace fs = std::filesystem;

std::string repeat(const std::string& s, std::size_t n) {
  std::string out;
  for (std::size_t i = 0; i < n; ++i) out += s;
  return out;
}

std::string scan_error(const std::string& text) {
  const Status s = prescan_toml(text, "t.toml");
  EXPECT_FALSE(s.ok()) << text.substr(0, 200);
  if (s.ok()) return "";
  EXPECT_EQ(s.error().kind, ErrorKind::InvalidInput);
  return s.error().message;
}

void expect_passes(const std::string& text) {
  const Status s = prescan_toml(text, "t.toml");
  EXPECT_TRUE(s.ok()) << s.error().message << "\nfor: " << text.substr(0, 300);
}

TEST(TomlPrescan, EveryShippedSceneAndTheSyntaxOfRealFilesPass) {
  for (const auto& e : fs::recursive_directory_iterator(fs::path(SOFTIK_SOURCE_DIR) / "scenes")) {
    if (e.path().extension() != ".toml") continue;
    std::ifstream in(e.path());
    std::stringstream text;
    text << in.rdbuf();
    SCOPED_TRACE(e.path().string());
    expect_passes(text.str());
  }
  // Brackets, dots and quotes inside strings and comments are not structure.
  expect_passes("x = \"" + repeat("[{", 100) + "\"  # " + repeat("[a.b.c]", 50) + "\n");
  expect_passes("x = '" + repeat("a.", 100) + "'\n");
  expect_passes("x = \"\"\"\n" + repeat("[[[\n", 60) + "\"\"\"\ny = 1\n");
  expect_passes("x = '''\n" + repeat("{{{\n", 60) + "'''\n");
  expect_passes("x = \"\"\"a\"\"\"\"\"\n[t]\ny = 2\n");  // a closing run of 5 quotes
  expect_passes("x = \"esc \\\" [[[[ \"\n");
  expect_passes("[\"" + repeat("a.", 100) + "\"]\nk = 1\n");  // dots inside a quoted header part
  expect_passes("a = [\n  1,\n  [2, 3],\n]\nb.c = {d = 1, e.f = [4]}\n");
  expect_passes("x = 1.5e3\ny = 3.14\n");  // dots in values are not key parts
  expect_passes(std::string("\xEF\xBB\xBF") + "name = \"bom\"\n");
  expect_passes("");
}

TEST(TomlPrescan, DeepHeadersAndDottedKeysAreRefusedWithThePlace) {
  const std::string header = "name = \"x\"\n[" + repeat("a.", 49999) + "a]\n";
  const std::string m = scan_error(header);
  EXPECT_NE(m.find("t.toml:2:"), std::string::npos) << m;
  EXPECT_NE(m.find("more than 32 dotted parts"), std::string::npos) << m;
  EXPECT_NE(scan_error("[[" + repeat("a.", 40) + "a]]\n").find("dotted parts"), std::string::npos);
  EXPECT_NE(scan_error(repeat("a.", 50000) + "a = 1\n").find("t.toml:1:"), std::string::npos);
  EXPECT_NE(scan_error("t = {" + repeat("a.", 40) + "b = 1}\n").find("dotted parts"),
            std::string::npos);
  // 32 parts is the limit, not less.
  expect_passes(std::string("[") + repeat("a.", 31) + "a]\n");
}

TEST(TomlPrescan, DeepNestingLongKeysAndHugeTextAreRefused) {
  EXPECT_NE(
      scan_error("x = " + repeat("[", 33) + repeat("]", 33) + "\n").find("nested more than 32"),
      std::string::npos);
  EXPECT_NE(scan_error("x = " + repeat("{a = ", 40) + "1" + repeat("}", 40) + "\n").find("nested"),
            std::string::npos);
  expect_passes("x = " + repeat("[", 32) + repeat("]", 32) + "\n");
  EXPECT_NE(scan_error(repeat("k", 2000) + " = 1\n").find("longer than 1024"), std::string::npos);
  const std::string big(std::size_t{1} << 20 | 1, '#');
  EXPECT_NE(scan_error(big).find("over the 1 MiB limit"), std::string::npos);
}

// Through the loader: the deep header is exit 2 with a message, not a segfault (exit 139).
TEST(TomlPrescan, TheLoaderRefusesADeepHeaderInsteadOfCrashing) {
  const Result<Scene> r =
      load_scene_text("name = \"x\"\n[" + repeat("a.", 50000) + "a]\n", "deep.toml");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().kind, ErrorKind::InvalidInput);
  EXPECT_EQ(r.error().message.rfind("deep.toml:2:", 0), 0u) << r.error().message;
}

}  // namespace
}  // namespace softik::app
