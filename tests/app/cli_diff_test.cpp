// `softik diff` through the real binary (exit codes, output folder, messages) and the golden
// update/compare function of render/run.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "app/golden_options.hpp"
#include "render/media/png.hpp"

namespace softik::app {
namespace {
namespace fs = std::filesystem;
using media::Image;

Image filled(int w, int h, std::uint8_t v) {
  Image im;
  im.width = w, im.height = h;
  im.rgba.assign(static_cast<std::size_t>(w) * h * 4, v);
  for (std::size_t k = 3; k < im.rgba.size(); k += 4) im.rgba[k] = 255;
  return im;
}

// A grey image with an n-pixel black run in row 2.
Image with_dots(int w, int h, int n) {
  Image im = filled(w, h, 200);
  for (int x = 0; x < n; ++x) {
    std::uint8_t* p = &im.rgba[(2 * static_cast<std::size_t>(w) + x) * 4];
    p[0] = p[1] = p[2] = 0;
  }
  return im;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(SOFTIK_TEST_TMP) / "h-diff" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

struct CliRun {
  int rc = -1;
  std::string out;  // stdout + stderr
};

CliRun softik(const std::string& args) {
  CliRun r;
  FILE* p = ::popen((std::string(SOFTIK_BINARY) + " " + args + " 2>&1").c_str(), "r");
  if (!p) return r;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) r.out += buf;
  const int status = ::pclose(p);
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

TEST(CliDiff, IdenticalFilesExitZero) {
  const fs::path d = fresh_dir("cli_same");
  ASSERT_TRUE(media::write_png(d / "a.png", with_dots(20, 10, 3)).ok());
  ASSERT_TRUE(media::write_png(d / "b.png", with_dots(20, 10, 3)).ok());
  const CliRun r = softik("diff " + q(d / "a.png") + " " + q(d / "b.png") + " -o " + q(d / "out"));
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_TRUE(fs::exists(d / "out/diff.json"));
  EXPECT_FALSE(fs::exists(d / "out/a.diff.png"));  // evidence only for failures
}

TEST(CliDiff, DifferenceOverTheLimitExitsOneAndWritesEvidence) {
  const fs::path d = fresh_dir("cli_diff");
  ASSERT_TRUE(media::write_png(d / "a.png", with_dots(20, 10, 0)).ok());
  ASSERT_TRUE(media::write_png(d / "b.png", with_dots(20, 10, 3)).ok());
  const std::string files = q(d / "a.png") + " " + q(d / "b.png");
  CliRun r = softik("diff " + files + " -o " + q(d / "out"));
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find("3 differing pixels"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find((d / "out/index.html").string()), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(d / "out/a.diff.png"));
  EXPECT_TRUE(fs::exists(d / "out/expected/a.png"));
  EXPECT_TRUE(fs::exists(d / "out/actual/a.png"));
  std::ifstream in(d / "out/diff.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["images"][0]["diff_pixels"].get<int>(), 3);
  // Within a limit of 3 pixels, or a ratio of 3/200, it passes (and replaces the folder).
  EXPECT_EQ(softik("diff " + files + " -o " + q(d / "out") + " --max-diff-pixels 3").rc, 0);
  EXPECT_EQ(softik("diff " + files + " -o " + q(d / "out") + " --max-diff-ratio 0.015").rc, 0);
  EXPECT_EQ(softik("diff " + files + " -o " + q(d / "out") + " --max-diff-pixels 2").rc, 1);
  // The two limits exclude each other.
  EXPECT_EQ(softik("diff " + files + " --max-diff-pixels 1 --max-diff-ratio 0.1").rc, 2);
}

TEST(CliDiff, CorruptedPngExitsTwoAndCreatesNoFolder) {
  const fs::path d = fresh_dir("cli_corrupt");
  ASSERT_TRUE(media::write_png(d / "a.png", filled(8, 8, 0)).ok());
  {
    // A real PNG signature and header, then garbage.
    std::ifstream in(d / "a.png", std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), {});
    bytes.resize(40);
    std::ofstream(d / "b.png", std::ios::binary) << bytes << "garbage";
    std::ofstream(d / "c.png", std::ios::binary) << "this is not a png";
  }
  for (const char* bad : {"b.png", "c.png"}) {
    const CliRun r = softik("diff " + q(d / "a.png") + " " + q(d / bad) + " -o " + q(d / "out"));
    EXPECT_EQ(r.rc, 2) << r.out;
    EXPECT_NE(r.out.find(bad), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(d / "out"));
  }
  const CliRun missing = softik("diff " + q(d / "a.png") + " " + q(d / "nope.png") + " -o " + q(d / "out"));
  EXPECT_EQ(missing.rc, 2);
  EXPECT_NE(missing.out.find("nope.png: no such file or folder"), std::string::npos) << missing.out;
  EXPECT_FALSE(fs::exists(d / "out"));
}

TEST(CliDiff, SizeMismatchIsAClearFailure) {
  const fs::path d = fresh_dir("cli_size");
  ASSERT_TRUE(media::write_png(d / "a.png", filled(32, 18, 0)).ok());
  ASSERT_TRUE(media::write_png(d / "b.png", filled(64, 36, 0)).ok());
  const CliRun r = softik("diff " + q(d / "a.png") + " " + q(d / "b.png") + " -o " + q(d / "out"));
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.out.find("sizes differ: expected 32x18, actual 64x36"), std::string::npos) << r.out;
}

TEST(CliDiff, FoldersListMissingAndExtraFramesAndPrintProvenance) {
  const fs::path d = fresh_dir("cli_folders");
  fs::create_directories(d / "e"), fs::create_directories(d / "a");
  for (const char* n : {"f1.png", "f2.png"}) ASSERT_TRUE(media::write_png(d / "e" / n, filled(8, 8, 9)).ok());
  for (const char* n : {"f1.png", "f3.png"}) ASSERT_TRUE(media::write_png(d / "a" / n, filled(8, 8, 9)).ok());
  report::Provenance p{"llvmpipe", "22.3.6", "AMD EPYC", 4, 8, 8, "0.1.0"};
  ASSERT_TRUE(report::write_provenance(d / "e", p).ok());
  p.cpu_model = "Other CPU";
  ASSERT_TRUE(report::write_provenance(d / "a", p).ok());
  const CliRun r = softik("diff " + q(d / "e") + " " + q(d / "a") + " -o " + q(d / "out"));
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.out.find("MISSING f2.png"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("EXTRA f3.png"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("cpu_model: AMD EPYC  !=  Other CPU"), std::string::npos) << r.out;
}

TEST(CliDiff, ExistingForeignFolderIsNotReplaced) {
  const fs::path d = fresh_dir("cli_foreign");
  ASSERT_TRUE(media::write_png(d / "a.png", filled(8, 8, 0)).ok());
  fs::create_directories(d / "mine");
  std::ofstream(d / "mine/keep.txt") << "precious";
  const CliRun r = softik("diff " + q(d / "a.png") + " " + q(d / "a.png") + " -o " + q(d / "mine"));
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_TRUE(fs::exists(d / "mine/keep.txt"));
}

// apply_golden ----------------------------------------------------------------------------------

TEST(Golden, UpdateThenCompareDetectsAPlantedRegression) {
  const fs::path d = fresh_dir("golden_apply");
  fs::create_directories(d / "frames");
  ASSERT_TRUE(media::write_png(d / "frames/frame_00000.png", with_dots(16, 9, 0)).ok());
  ASSERT_TRUE(media::write_png(d / "frames/frame_00001.png", with_dots(16, 9, 0)).ok());
  media::RenderSummary summary;
  summary.renderer = "llvmpipe (LLVM 15.0.6, 256 bits); 4.5 (Core Profile) Mesa 22.3.6";
  summary.msaa = 4, summary.width = 16, summary.height = 9;

  GoldenOptions o;
  o.dir = (d / "golden").string();
  o.update = true;
  Result<GoldenOutcome> up = apply_golden(o, d / "frames", summary, d / "run/golden-diff");
  ASSERT_TRUE(up.ok()) << up.error().message;
  EXPECT_EQ(up.value().mode, GoldenOutcome::Mode::Updated);
  EXPECT_TRUE(fs::exists(d / "golden/frame_00001.png"));
  auto prov = report::read_provenance(d / "golden");
  ASSERT_TRUE(prov.ok() && prov.value().has_value());
  EXPECT_EQ(prov.value()->mesa_version, "22.3.6");
  EXPECT_EQ(prov.value()->msaa, 4);
  EXPECT_EQ(prov.value()->width, 16);

  // Same frames: pass.
  o.update = false;
  Result<GoldenOutcome> same = apply_golden(o, d / "frames", summary, d / "run1/golden-diff");
  ASSERT_TRUE(same.ok()) << same.error().message;
  EXPECT_EQ(same.value().exit_code, ExitCode::Ok);
  EXPECT_TRUE(same.value().report.passed());

  // A regression in one frame: exit 1, the page named, the fragment links into golden-diff/.
  ASSERT_TRUE(media::write_png(d / "frames/frame_00001.png", with_dots(16, 9, 4)).ok());
  Result<GoldenOutcome> bad = apply_golden(o, d / "frames", summary, d / "run2/golden-diff");
  ASSERT_TRUE(bad.ok()) << bad.error().message;
  EXPECT_EQ(bad.value().exit_code, ExitCode::NotConverged);
  EXPECT_EQ(bad.value().report.images[1].stats.diff_pixels, 4);
  EXPECT_NE(bad.value().console.find("golden diff page: " + (d / "run2/golden-diff/index.html").string()),
            std::string::npos) << bad.value().console;
  EXPECT_NE(bad.value().console.find("provenance (expected vs actual)"), std::string::npos);
  EXPECT_TRUE(fs::exists(d / "run2/golden-diff/frame_00001.diff.png"));
  EXPECT_NE(bad.value().html_fragment.find("src=\"golden-diff/frame_00001.diff.png\""), std::string::npos);

  // Without --golden nothing happens; a missing golden folder is invalid input.
  EXPECT_EQ(apply_golden({}, d / "frames", summary, d / "x").value().mode, GoldenOutcome::Mode::Off);
  o.dir = (d / "no_such_golden").string();
  Result<GoldenOutcome> none = apply_golden(o, d / "frames", summary, d / "run3/golden-diff");
  ASSERT_FALSE(none.ok());
  EXPECT_EQ(none.error().kind, ErrorKind::InvalidInput);
}

TEST(Golden, UpdateGoldenRequiresGolden) {
  CLI::App app;
  GoldenOptions o;
  add_golden_options(app, o);
  EXPECT_THROW(app.parse("--update-golden", false), CLI::ParseError);
  GoldenOptions o2;
  CLI::App app2;
  add_golden_options(app2, o2);
  app2.parse("--update-golden --golden g", false);
  EXPECT_TRUE(o2.update);
  EXPECT_EQ(o2.dir, "g");
}

}  // namespace
}  // namespace softik::app
