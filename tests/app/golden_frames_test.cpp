// Golden frames: renders small frames of the paper scenes afresh (`softik render --size 320x180`,
// its keyframes/ at fixed frame indices) and diffs them against tests/golden/<case>/ with
// `softik diff`. A failure names the HTML diff page. Regenerate after an intended visual change:
//   SOFTIK_UPDATE_GOLDEN=1 build/<dir>/tests/softik_app_tests --gtest_filter='*GoldenFrames*'
// which writes the fresh keyframes and provenance.json into tests/golden/<case>/ (through
// app::apply_golden, the code behind --update-golden).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <string>

#include "app/golden_options.hpp"
#include "report/golden.hpp"

namespace {
namespace fs = std::filesystem;

struct CliRun {
  int rc = -1;
  std::string out;
};

CliRun run(const std::string& cmd) {
  CliRun r;
  FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return r;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) r.out += buf;
  const int status = ::pclose(p);
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

// What `softik render` says on stderr: "... N frames WxH @ F fps, Mx MSAA in S s (RENDERER)".
softik::media::RenderSummary parse_render_line(const std::string& out) {
  softik::media::RenderSummary s;
  static const std::regex re(
      R"((\d+) frames (\d+)x(\d+) @ (\d+) fps, (\d+)x MSAA in \S+ s \((.*)\))");
  std::smatch m;
  if (std::regex_search(out, m, re)) {
    s.frames = std::stoi(m[1]), s.width = std::stoi(m[2]), s.height = std::stoi(m[3]);
    s.fps = std::stoi(m[4]), s.msaa = std::stoi(m[5]), s.renderer = m[6];
  }
  return s;
}

struct GoldenCase {
  const char* name;   // tests/golden/<name>/
  const char* scene;  // relative to the source tree
  const char* args;   // render options besides the output folder
};

// 31 frames each (10 s at 3 fps); keyframes/ holds frames 0, 10, 20, 30 (t = 0, 3.33, 6.67, 10 s).
const GoldenCase kCases[] = {
    {"fig4-flower-1seg", "scenes/paper/fig4-flower-1seg.toml", "--size 320x180 --fps 3"},
    {"fig5-path-2seg", "scenes/paper/fig5-path-2seg.toml", "--size 320x180 --fps 3"},
    {"fig6-circle-4seg", "scenes/paper/fig6-circle-4seg.toml", "--size 320x180 --fps 3"},
};

class GoldenFrames : public ::testing::TestWithParam<GoldenCase> {};

TEST_P(GoldenFrames, FreshRenderMatchesGoldenFrames) {
  const GoldenCase& c = GetParam();
  const fs::path src = SOFTIK_SOURCE_DIR;
  const fs::path golden = src / "tests/golden" / c.name;
  const char* update = std::getenv("SOFTIK_UPDATE_GOLDEN");
  const bool updating = update && std::string(update) == "1";
  if (!updating) {
    ASSERT_TRUE(fs::exists(golden / "provenance.json")) << golden << " has no provenance.json";
  }
  const fs::path tmp = fs::path(SOFTIK_TEST_TMP) / "h-diff" / "golden" / c.name;
  fs::remove_all(tmp);
  fs::create_directories(tmp);

  // Render afresh.
  const CliRun r = run(std::string(SOFTIK_BINARY) + " render " + q(src / c.scene) + " " + c.args +
                       " -o " + q(tmp / "render"));
  ASSERT_EQ(r.rc, 0) << "softik render failed:\n" << r.out;
  ASSERT_TRUE(fs::is_directory(tmp / "render/keyframes")) << r.out;
  const softik::media::RenderSummary summary = parse_render_line(r.out);
  EXPECT_FALSE(summary.renderer.empty()) << "no renderer line in:\n" << r.out;

  // SOFTIK_UPDATE_GOLDEN=1: write the golden folder instead of comparing (never implicit).
  if (updating) {
    softik::app::GoldenOptions o;
    o.dir = golden.string();
    o.update = true;
    auto g = softik::app::apply_golden(o, tmp / "render/keyframes", summary, tmp / "unused");
    ASSERT_TRUE(g.ok()) << g.error().message;
    GTEST_SKIP() << g.value().console;
  }
  // This run's provenance beside its frames, so a failing diff prints expected vs actual.
  ASSERT_TRUE(softik::report::write_provenance(tmp / "render/keyframes",
                                               softik::app::render_provenance(summary))
                  .ok());

  // Diff against the golden frames: llvmpipe may differ by a few levels across CPUs (below the
  // 0.1 YIQ threshold) and re-rasterised edges are anti-aliasing; a regression moves whole
  // links (hundreds of pixels).
  const fs::path page = tmp / "diff" / "index.html";
  const CliRun d =
      run(std::string(SOFTIK_BINARY) + " diff " + q(golden) + " " + q(tmp / "render/keyframes") +
          " -o " + q(tmp / "diff") + " --max-diff-pixels 16");
  EXPECT_EQ(d.rc, 0) << "golden frames of " << c.name << " differ; see the diff page " << page
                     << "\n"
                     << d.out;
  EXPECT_TRUE(fs::exists(page));
}

INSTANTIATE_TEST_SUITE_P(PaperScenes, GoldenFrames, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<GoldenCase>& info) {
                           std::string n = info.param.name;
                           for (char& ch : n)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return n;
                         });

}  // namespace
