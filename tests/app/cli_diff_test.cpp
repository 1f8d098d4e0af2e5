// `softik diff` through the real binary (exit codes, output folder, messages) and the golden
// update/compare function of render/run.
// Sections: [helpers] (images, folders, the binary) [exit codes and evidence] [masks, approve,
// junit, provenance] [golden update/compare] [browser]
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include <sys/wait.h>

#include "app/golden_options.hpp"
#include "render/media/png.hpp"

namespace softik::app {
namespace {
namespace fs = std::filesystem;
using media::Image;

// [helpers]
// ----------------------------------------------------------------------------------------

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

// [exit codes and evidence]
// ------------------------------------------------------------------------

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
  const CliRun missing =
      softik("diff " + q(d / "a.png") + " " + q(d / "nope.png") + " -o " + q(d / "out"));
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
  for (const char* n : {"f1.png", "f2.png"})
    ASSERT_TRUE(media::write_png(d / "e" / n, filled(8, 8, 9)).ok());
  for (const char* n : {"f1.png", "f3.png"})
    ASSERT_TRUE(media::write_png(d / "a" / n, filled(8, 8, 9)).ok());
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

// [masks, approve, junit, provenance]
// --------------------------------------------------------------

std::string read_text(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  std::stringstream t;
  t << in.rdbuf();
  return t.str();
}

// A grey image with a black square [x, x + n) x [y, y + n).
Image with_square(int w, int h, int x, int y, int n) {
  Image im = filled(w, h, 200);
  for (int j = y; j < y + n; ++j)
    for (int i = x; i < x + n; ++i) {
      std::uint8_t* p = &im.rgba[(static_cast<std::size_t>(j) * w + i) * 4];
      p[0] = p[1] = p[2] = 0;
    }
  return im;
}

TEST(CliDiff, MaskTurnsAPlantedChangeInsideIntoAPassAndOutsideStillFails) {
  const fs::path d = fresh_dir("cli_mask");
  ASSERT_TRUE(media::write_png(d / "a.png", filled(64, 48, 200)).ok());
  ASSERT_TRUE(media::write_png(d / "b.png", with_square(64, 48, 20, 20, 6)).ok());
  const std::string files = q(d / "a.png") + " " + q(d / "b.png") + " -o " + q(d / "out");
  EXPECT_EQ(softik("diff " + files).rc, 1);
  CliRun in = softik("diff " + files + " --mask 18,18,10,10");
  EXPECT_EQ(in.rc, 0) << in.out;
  const nlohmann::json j = nlohmann::json::parse(read_text(d / "out/diff.json"));
  EXPECT_EQ(j["images"][0]["masked_pixels"], 100);
  EXPECT_EQ(j["masks"][0], nlohmann::json({18, 18, 10, 10}));
  // Two masks, neither covering the whole square: the uncovered part counts
  CliRun part = softik("diff " + files + " --mask 0,0,4,4 --mask 18,18,5,10");
  EXPECT_EQ(part.rc, 1) << part.out;
  EXPECT_NE(part.out.find("18 differing pixels"), std::string::npos)
      << part.out;  // columns x = 23..25
  EXPECT_EQ(softik("diff " + files + " --mask 1,2,3").rc, 2);
  EXPECT_EQ(softik("diff " + files + " --mask 1,2,0,4").rc, 2);
}

TEST(CliDiff, ApproveCopiesOnlyTheFailingActualImagesWithThePagesCommand) {
  const fs::path d = fresh_dir("cli_approve");
  fs::create_directories(d / "e"), fs::create_directories(d / "a");
  ASSERT_TRUE(media::write_png(d / "e/same.png", with_dots(20, 10, 2)).ok());
  ASSERT_TRUE(media::write_png(d / "a/same.png", with_dots(20, 10, 2)).ok());
  ASSERT_TRUE(media::write_png(d / "e/changed.png", with_dots(20, 10, 0)).ok());
  ASSERT_TRUE(media::write_png(d / "a/changed.png", with_dots(20, 10, 5)).ok());
  ASSERT_TRUE(media::write_png(d / "e/gone.png", with_dots(20, 10, 1)).ok());
  ASSERT_TRUE(media::write_png(d / "a/new.png", with_dots(20, 10, 3)).ok());
  const auto same_time = fs::last_write_time(d / "e/same.png");
  const std::string same_bytes = read_text(d / "e/same.png"),
                    gone_bytes = read_text(d / "e/gone.png");
  // Never implicitly: a failing diff changes nothing and names the command
  CliRun r = softik("diff " + q(d / "e") + " " + q(d / "a") + " -o " + q(d / "out") +
                    " --max-diff-pixels 1");
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(read_text(d / "e/changed.png"), read_text(d / "a/changed.png"));
  const nlohmann::json j = nlohmann::json::parse(read_text(d / "out/diff.json"));
  const std::string command = j["approve_command"];
  EXPECT_EQ(command, "softik diff " + (d / "e").string() + " " + (d / "a").string() +
                         " --approve --max-diff-pixels 1");
  EXPECT_NE(r.out.find(command), std::string::npos) << r.out;
  EXPECT_NE(read_text(d / "out/index.html").find(command), std::string::npos);  // the page shows it
  // The page's command, run as it is shown (with this build's binary)
  ASSERT_EQ(command.rfind("softik ", 0), 0u);
  CliRun ok = softik(command.substr(std::string("softik ").size()) + " -o " + q(d / "out2"));
  EXPECT_EQ(ok.rc, 0) << ok.out;
  EXPECT_NE(ok.out.find("approved 2 images"), std::string::npos) << ok.out;
  EXPECT_NE(ok.out.find("not approved: gone.png"), std::string::npos) << ok.out;
  // Only the failing ones changed: changed.png and new.png are the actual bytes now
  EXPECT_EQ(read_text(d / "e/changed.png"), read_text(d / "a/changed.png"));
  EXPECT_EQ(read_text(d / "e/new.png"), read_text(d / "a/new.png"));
  EXPECT_EQ(read_text(d / "e/same.png"), same_bytes);
  EXPECT_EQ(fs::last_write_time(d / "e/same.png"), same_time);
  EXPECT_EQ(read_text(d / "e/gone.png"), gone_bytes);  // missing from actual: left for the user
  for (const auto& e : fs::directory_iterator(d / "e"))
    EXPECT_EQ(e.path().string().find(".approve-"), std::string::npos) << e.path();
  // What is left failing is the missing image only
  CliRun again = softik("diff " + q(d / "e") + " " + q(d / "a") + " -o " + q(d / "out3") +
                        " --max-diff-pixels 1");
  EXPECT_EQ(again.rc, 1);
  EXPECT_NE(again.out.find("1 missing"), std::string::npos) << again.out;
  EXPECT_NE(again.out.find("0 fail"), std::string::npos) << again.out;
}

TEST(CliDiff, JunitFileIsValidAndJunitparserReadsOneCasePerImage) {
  const fs::path d = fresh_dir("cli_junit");
  fs::create_directories(d / "e"), fs::create_directories(d / "a");
  ASSERT_TRUE(media::write_png(d / "e/f1.png", with_dots(20, 10, 0)).ok());
  ASSERT_TRUE(media::write_png(d / "a/f1.png", with_dots(20, 10, 0)).ok());
  ASSERT_TRUE(media::write_png(d / "e/f2.png", with_dots(20, 10, 0)).ok());
  ASSERT_TRUE(media::write_png(d / "a/f2.png", with_dots(20, 10, 4)).ok());
  ASSERT_TRUE(media::write_png(d / "e/f3.png", with_dots(20, 10, 0)).ok());
  CliRun r = softik("diff " + q(d / "e") + " " + q(d / "a") + " -o " + q(d / "out") + " --junit " +
                    q(d / "junit.xml"));
  EXPECT_EQ(r.rc, 1) << r.out;
  FILE* p = ::popen(("xmllint -noout -schema '" + std::string(SOFTIK_SOURCE_DIR) +
                     "/tests/report/junit.xsd' " + q(d / "junit.xml") + " 2>&1")
                        .c_str(),
                    "r");
  ASSERT_NE(p, nullptr);
  char buf[512];
  std::string xl;
  while (std::fgets(buf, sizeof buf, p)) xl += buf;
  EXPECT_EQ(WEXITSTATUS(::pclose(p)), 0) << xl;
  p = ::popen(("/usr/bin/python3 '" + std::string(SOFTIK_SOURCE_DIR) +
               "/tests/report/junit_check.py' " + q(d / "junit.xml"))
                  .c_str(),
              "r");
  ASSERT_NE(p, nullptr);
  std::string out;
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  const int rc = WEXITSTATUS(::pclose(p));
  if (rc == 2) GTEST_SKIP() << "python3-junitparser is not installed";
  ASSERT_EQ(rc, 0) << out;
  const auto j = nlohmann::json::parse(out);
  ASSERT_EQ(j["cases"].size(), 3u);
  EXPECT_EQ(j["suites"][0]["failures"], 2);
  EXPECT_EQ(j["cases"][0]["name"], "f1.png");
  EXPECT_EQ(j["cases"][0]["outcome"], "pass");
  EXPECT_EQ(j["cases"][1]["outcome"], "failure");
  EXPECT_EQ(j["cases"][1]["type"], "fail");
  EXPECT_NE(j["cases"][1]["message"].get<std::string>().find("4 differing pixels"),
            std::string::npos);
  EXPECT_EQ(j["cases"][2]["type"], "missing");
}

TEST(CliDiff, NoProvenanceLinesUnlessBothSidesHaveOne) {
  const fs::path d = fresh_dir("cli_prov");
  fs::create_directories(d / "e"), fs::create_directories(d / "a");
  ASSERT_TRUE(media::write_png(d / "e/f.png", with_dots(20, 10, 0)).ok());
  ASSERT_TRUE(media::write_png(d / "a/f.png", with_dots(20, 10, 3)).ok());
  ASSERT_TRUE(
      report::write_provenance(d / "a", {"llvmpipe", "22.3.6", "AMD EPYC", 4, 20, 10, "0.1.0"})
          .ok());
  const CliRun r =
      softik("diff " + q(d / "e/f.png") + " " + q(d / "a/f.png") + " -o " + q(d / "out"));
  EXPECT_EQ(r.rc, 1);
  EXPECT_EQ(r.out.find("provenance"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("unknown"), std::string::npos) << r.out;
  EXPECT_EQ(read_text(d / "out/index.html").find("id=\"provenance\""), std::string::npos);
}

// apply_golden ----------------------------------------------------------------------------------

// [golden update/compare]
// --------------------------------------------------------------------------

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
  EXPECT_NE(
      bad.value().console.find("golden diff page: " + (d / "run2/golden-diff/index.html").string()),
      std::string::npos)
      << bad.value().console;
  // Same machine on both sides: no provenance lines (only differing fields are printed)
  EXPECT_EQ(bad.value().console.find("provenance (expected vs actual)"), std::string::npos);
  EXPECT_TRUE(fs::exists(d / "run2/golden-diff/frame_00001.diff.png"));
  EXPECT_NE(bad.value().html_fragment.find("src=\"golden-diff/frame_00001.diff.png\""),
            std::string::npos);

  // Without --golden nothing happens; a missing golden folder is invalid input.
  EXPECT_EQ(apply_golden({}, d / "frames", summary, d / "x").value().mode,
            GoldenOutcome::Mode::Off);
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

#include "browser/browser_support.hpp"

namespace softik::app {
namespace {

// A failing softik diff page (regions, a size mismatch, a missing image) and a run report with a
// visual-regression strip in headless Chromium at 1280 and 420 px, through every view; the Nu
// checker on both. Also: the run's page and diff.json name the run's real folder, never the
// staging folder it was written in, and a [render] golden_mask turns the planted change into a
// pass. [browser]
// ----------------------------------------------------------------------------------------

TEST(CliDiffBrowser, DiffPageAndRunStripFitValidateAndNameRealPaths) {
  std::string why;
  const fs::path deps = softik::test::browser_deps(&why);
  if (deps.empty()) GTEST_SKIP() << why;
  const fs::path d = fresh_dir("browser");
  fs::create_directories(d / "e"), fs::create_directories(d / "a");
  ASSERT_TRUE(media::write_png(d / "e/f1.png", with_square(320, 180, 68, 166, 11)).ok());
  ASSERT_TRUE(media::write_png(d / "a/f1.png", with_square(320, 180, 70, 166, 11)).ok());
  ASSERT_TRUE(media::write_png(d / "e/f2.png", filled(320, 180, 200)).ok());
  ASSERT_TRUE(media::write_png(d / "a/f2.png", filled(160, 90, 200)).ok());
  ASSERT_TRUE(media::write_png(d / "e/f3.png", filled(320, 180, 200)).ok());
  ASSERT_TRUE(media::write_png(d / "e/f4.png", filled(320, 180, 200)).ok());
  ASSERT_TRUE(media::write_png(d / "a/f4.png", filled(320, 180, 200)).ok());
  EXPECT_EQ(softik("diff " + q(d / "e") + " " + q(d / "a") + " -o " + q(d / "out")).rc, 1);
  EXPECT_NE(read_text(d / "out/index.html").find("class=\"crop\""), std::string::npos);

  // A run with golden frames and a planted change
  const fs::path scene = d / "s.toml";
  const std::string toml =
      "name = \"strip\"\n[robot]\ndimension = 3\nlinks = 6\n[[robot.segments]]\nlength_mm = 64.4\n"
      "extension_mm = [-6.44, 6.44]\nbending_deg = [0.0, 140.0]\n[trajectory]\nkind = \"flower\"\npoints = 8\n"
      "duration_s = 0.5\n[render]\nwidth = 96\nheight = 64\nfps = 8\nmsaa = 1\n";
  std::ofstream(scene) << toml;
  ASSERT_EQ(softik("run " + q(scene) + " -o " + q(d / "r0") + " --golden " + q(d / "golden") +
                   " --update-golden")
                .rc,
            0);
  fs::path first;
  for (const auto& e : fs::directory_iterator(d / "golden"))
    if (e.path().extension() == ".png" && (first.empty() || e.path() < first)) first = e.path();
  ASSERT_EQ(
      std::system(("convert " + q(first) + " -fill black -draw 'rectangle 20,20 25,25' " + q(first))
                      .c_str()),
      0);
  const CliRun run =
      softik("run " + q(scene) + " -o " + q(d / "r1") + " --golden " + q(d / "golden"));
  EXPECT_EQ(run.rc, 1) << run.out;
  const std::string report = read_text(d / "r1/index.html"),
                    diff_page = read_text(d / "r1/golden-diff/index.html");
  const nlohmann::json dj = nlohmann::json::parse(read_text(d / "r1/golden-diff/diff.json"));
  EXPECT_EQ(dj["actual"], (d / "r1/keyframes").string());
  EXPECT_TRUE(fs::is_directory(dj["actual"].get<std::string>()));
  for (const std::string* text : {&report, &diff_page})
    EXPECT_EQ(text->find(".partial-"), std::string::npos);
  EXPECT_EQ(dj.dump().find(".partial-"), std::string::npos);
  EXPECT_NE(report.find("class=\"vr-strip\""), std::string::npos);
  EXPECT_NE(report.find("href=\"golden-diff/index.html\""), std::string::npos);
  EXPECT_NE(diff_page.find("--approve"), std::string::npos);
  // The same change inside a [render] golden_mask passes
  std::ofstream(scene) << toml << "golden_mask = [[18, 18, 10, 10]]\n";
  const CliRun masked =
      softik("run " + q(scene) + " -o " + q(d / "r2") + " --golden " + q(d / "golden"));
  EXPECT_EQ(masked.rc, 0) << masked.out;

  const std::vector<fs::path> pages = {d / "out/index.html", d / "r1/index.html",
                                       d / "r1/golden-diff/index.html"};
  const auto page = softik::test::check_pages(deps, d / "shots", pages);
  EXPECT_EQ(page.code, 0) << page.out;
  const auto j = nlohmann::json::parse(page.out.substr(page.out.find('{')), nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << page.out;
  EXPECT_EQ(softik::test::page_problems(page.out), "");
  EXPECT_EQ(j["pages"][0]["modes"].size(), 4u);  // overlay, blink, slider, side by side
  const auto nu = softik::test::nu_check(deps, pages);
  EXPECT_EQ(nu.code, 0) << nu.out;
  EXPECT_EQ(nu.out, "");
}

}  // namespace
}  // namespace softik::app
