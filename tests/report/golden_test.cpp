// Provenance files and folder comparisons (matching by name, missing / extra / size mismatch,
// the evidence written, JSON figures, HTML escaping).
#include "report/golden.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "render/media/png.hpp"
#include "report/diff_report.hpp"

namespace softik::report {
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

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(SOFTIK_TEST_TMP) / "h-diff" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(Provenance, CpuModelIsTheModelNameLine) {
  const char* x86 =
      "processor\t: 0\nvendor_id\t: AuthenticAMD\nmodel\t\t: 2\nmodel name\t: AMD EPYC 9B14\n";
  EXPECT_EQ(cpu_model_from_cpuinfo(x86), "AMD EPYC 9B14");
  const char* arm =
      "processor\t: 0\nBogoMIPS\t: 48.00\n\nHardware\t: BCM2835\nModel\t\t: Raspberry Pi 4\n";
  EXPECT_EQ(cpu_model_from_cpuinfo(arm), "Raspberry Pi 4");
  EXPECT_EQ(cpu_model_from_cpuinfo(""), "");
}

TEST(Provenance, MesaVersionIsParsedFromTheGlVersionString) {
  EXPECT_EQ(mesa_version_from("4.5 (Core Profile) Mesa 22.3.6"), "22.3.6");
  EXPECT_EQ(
      mesa_version_from("llvmpipe (LLVM 15.0.6, 256 bits); 4.5 (Core Profile) Mesa 23.1.0-devel"),
      "23.1.0-devel");
  EXPECT_EQ(mesa_version_from("NVIDIA 535.54"), "");
}

TEST(Provenance, JsonRoundTripKeepsEveryField) {
  const Provenance p{
      "llvmpipe (LLVM 15.0.6, 256 bits)", "22.3.6", "AMD EPYC", 4, 320, 180, "0.1.0 (abc)"};
  Result<Provenance> q = parse_provenance(provenance_json(p), "x.json");
  ASSERT_TRUE(q.ok()) << q.error().message;
  EXPECT_EQ(q.value().renderer, p.renderer);
  EXPECT_EQ(q.value().mesa_version, "22.3.6");
  EXPECT_EQ(q.value().cpu_model, "AMD EPYC");
  EXPECT_EQ(q.value().msaa, 4);
  EXPECT_EQ(q.value().width, 320);
  EXPECT_EQ(q.value().height, 180);
  EXPECT_EQ(q.value().softik_version, "0.1.0 (abc)");
}

TEST(Provenance, WrongTypeNamesFileAndKey) {
  Result<Provenance> q = parse_provenance(R"({"msaa": "four"})", "golden/provenance.json");
  ASSERT_FALSE(q.ok());
  EXPECT_EQ(q.error().kind, ErrorKind::InvalidInput);
  EXPECT_NE(q.error().message.find("golden/provenance.json: msaa"), std::string::npos);
  EXPECT_FALSE(parse_provenance("not json", "f").ok());
}

TEST(Provenance, ComparisonMarksTheChangedMachine) {
  const Provenance a{"llvmpipe", "22.3.6", "AMD EPYC", 4, 320, 180, "0.1.0"};
  Provenance b = a;
  b.cpu_model = "Intel Xeon";
  // Only the fields that differ
  const std::vector<std::string> lines = compare_provenance(a, b);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0], "cpu_model: AMD EPYC  !=  Intel Xeon");
  EXPECT_TRUE(compare_provenance(a, a).empty());
  b.msaa = 0;
  EXPECT_EQ(compare_provenance(a, b).at(1), "msaa: 4  !=  unknown");
}

TEST(Provenance, MachineProvenanceReadsThisCpu) {
  const Provenance p = machine_provenance("4.5 (Core Profile) Mesa 22.3.6", 4, 320, 180);
  EXPECT_EQ(p.mesa_version, "22.3.6");
  EXPECT_FALSE(p.softik_version.empty());
  std::ifstream in("/proc/cpuinfo");
  if (in) {
    EXPECT_FALSE(p.cpu_model.empty());
  }
}

TEST(FolderDiff, MissingExtraAndResizedFilesAreListedAsFailures) {
  const fs::path d = fresh_dir("folders");
  const fs::path e = d / "expected", a = d / "actual", out = d / "out";
  fs::create_directories(e), fs::create_directories(a), fs::create_directories(out);
  ASSERT_TRUE(media::write_png(e / "same.png", filled(8, 6, 100)).ok());
  ASSERT_TRUE(media::write_png(a / "same.png", filled(8, 6, 100)).ok());
  ASSERT_TRUE(media::write_png(e / "only_expected.png", filled(8, 6, 100)).ok());
  ASSERT_TRUE(media::write_png(a / "only_actual.png", filled(8, 6, 100)).ok());
  ASSERT_TRUE(media::write_png(e / "resized.png", filled(8, 6, 100)).ok());
  ASSERT_TRUE(media::write_png(a / "resized.png", filled(16, 6, 100)).ok());
  Image changed = filled(8, 6, 100);
  changed.rgba[0] = changed.rgba[1] = changed.rgba[2] = 255;
  ASSERT_TRUE(media::write_png(e / "changed.png", filled(8, 6, 100)).ok());
  ASSERT_TRUE(media::write_png(a / "changed.png", changed).ok());
  std::ofstream(e / "notes.txt") << "not an image, ignored";

  Result<DiffReport> r = compare_images(e, a, {}, {}, out);
  ASSERT_TRUE(r.ok()) << r.error().message;
  const DiffReport& rep = r.value();
  ASSERT_EQ(rep.images.size(), 5u);  // sorted by name
  EXPECT_EQ(rep.images[0].name, "changed.png");
  EXPECT_EQ(rep.images[0].verdict, Verdict::Fail);
  EXPECT_EQ(rep.images[0].stats.diff_pixels, 1);
  EXPECT_EQ(rep.images[1].name, "only_actual.png");
  EXPECT_EQ(rep.images[1].verdict, Verdict::Extra);
  EXPECT_EQ(rep.images[2].verdict, Verdict::Missing);
  EXPECT_EQ(rep.images[3].verdict, Verdict::SizeMismatch);
  EXPECT_EQ(rep.images[3].message, "sizes differ: expected 8x6, actual 16x6");
  EXPECT_EQ(rep.images[4].verdict, Verdict::Pass);
  EXPECT_TRUE(rep.images[4].stats.identical);
  EXPECT_FALSE(rep.passed());

  // Evidence: the diff picture and copies for failures only.
  EXPECT_TRUE(fs::exists(out / "changed.diff.png"));
  EXPECT_TRUE(fs::exists(out / "expected/changed.png"));
  EXPECT_TRUE(fs::exists(out / "actual/changed.png"));
  EXPECT_TRUE(fs::exists(out / "actual/only_actual.png"));
  EXPECT_TRUE(fs::exists(out / "expected/only_expected.png"));
  EXPECT_FALSE(fs::exists(out / "expected/same.png"));
  Result<Image> diff = media::read_png(out / "changed.diff.png");
  ASSERT_TRUE(diff.ok());
  EXPECT_EQ(diff.value().rgba[0], 255);  // the changed pixel is red
  EXPECT_EQ(diff.value().rgba[1], 0);

  // The console text lists each failure.
  const std::string text = diff_report_text(rep);
  EXPECT_NE(text.find("MISSING only_expected.png"), std::string::npos);
  EXPECT_NE(text.find("EXTRA only_actual.png"), std::string::npos);
  EXPECT_NE(text.find("SIZE-MISMATCH resized.png"), std::string::npos);
  EXPECT_NE(text.find("FAIL changed.png: 1 differing pixels"), std::string::npos);
}

TEST(FolderDiff, JsonHoldsEveryFigure) {
  const fs::path d = fresh_dir("json");
  Image a = filled(10, 10, 0), b = a;
  for (int i = 0; i < 5; ++i) b.rgba[i * 4] = b.rgba[i * 4 + 1] = b.rgba[i * 4 + 2] = 255;
  ASSERT_TRUE(media::write_png(d / "a.png", a).ok());
  ASSERT_TRUE(media::write_png(d / "b.png", b).ok());
  Result<DiffReport> r = compare_images(d / "a.png", d / "b.png", {},
                                        {.max_diff_pixels = 4, .max_diff_ratio = std::nullopt}, d);
  ASSERT_TRUE(r.ok()) << r.error().message;
  const nlohmann::json j = nlohmann::json::parse(diff_report_json(r.value()));
  EXPECT_FALSE(j["passed"].get<bool>());
  EXPECT_EQ(j["limits"]["max_diff_pixels"].get<int>(), 4);
  const auto& im = j["images"][0];
  EXPECT_EQ(im["verdict"], "fail");
  EXPECT_EQ(im["diff_pixels"].get<int>(), 5);
  EXPECT_DOUBLE_EQ(im["diff_ratio"].get<double>(), 0.05);
  EXPECT_EQ(im["max_channel_delta"].get<int>(), 255);
  // 15 of 400 bytes differ by 255.
  EXPECT_NEAR(im["rmse"].get<double>(), 255.0 * std::sqrt(15.0 / 400.0), 1e-9);
  EXPECT_NEAR(im["psnr_db"].get<double>(), -20.0 * std::log10(std::sqrt(15.0 / 400.0)), 1e-9);
  EXPECT_EQ(im["diff_bbox"][2].get<int>(), 4);
  EXPECT_EQ(im["files"]["diff"], "a.diff.png");
  // The five changed pixels of row 0 are one region
  ASSERT_EQ(im["regions"].size(), 1u);
  EXPECT_EQ(im["regions"][0]["box"], nlohmann::json({0, 0, 4, 0}));
  EXPECT_EQ(im["regions"][0]["pixels"], 5);
  EXPECT_NE(j["approve_command"].get<std::string>().find(" --approve --max-diff-pixels 4"),
            std::string::npos);
}

TEST(FolderDiff, ProvenanceLinesOnlyWhenBothSidesHaveOne) {
  DiffReport r;
  ImageEntry e;
  e.name = "a.png";
  e.verdict = Verdict::Fail;
  r.images.push_back(e);
  r.actual_provenance = Provenance{"llvmpipe", "22.3.6", "AMD EPYC", 4, 8, 8, "0.1.0"};
  EXPECT_EQ(diff_report_text(r).find("provenance"), std::string::npos);  // expected side unknown
  EXPECT_EQ(diff_report_html(r).find("id=\"provenance\""), std::string::npos);
  r.expected_provenance = r.actual_provenance;
  r.expected_provenance->cpu_model = "Intel Xeon";
  const std::string text = diff_report_text(r);
  EXPECT_NE(text.find("cpu_model: Intel Xeon  !=  AMD EPYC"), std::string::npos) << text;
  EXPECT_EQ(text.find("renderer"), std::string::npos) << text;  // equal fields are left out
  EXPECT_NE(diff_report_html(r).find("id=\"provenance\""), std::string::npos);
}

TEST(FolderDiff, HtmlEscapesEveryName) {
  DiffReport r;
  r.expected_path = "<script>alert('x')</script>";
  r.actual_path = "a&b";
  ImageEntry e;
  e.name = "<img onerror=x>.png";
  e.verdict = Verdict::Missing;
  e.message = "in expected, missing from actual";
  e.expected_copy = "expected/<img onerror=x>.png";
  r.images.push_back(e);
  r.expected_provenance = Provenance{"<b>gpu</b>", "", "", 0, 0, 0, ""};
  for (const std::string& html : {diff_report_html(r), visual_regression_html(r, "golden-diff/")}) {
    EXPECT_EQ(html.find("<script>alert"), std::string::npos);  // (the page has a script of its own)
    EXPECT_EQ(html.find("<img onerror"), std::string::npos);
    EXPECT_EQ(html.find("<b>gpu"), std::string::npos);
  }
  const std::string page = diff_report_html(r);
  EXPECT_NE(page.find("&lt;script&gt;alert(&apos;x&apos;)&lt;/script&gt;"), std::string::npos);
  EXPECT_NE(page.find("a&amp;b"), std::string::npos);
  // Links are percent-encoded.
  EXPECT_NE(page.find("src=\"expected/%3Cimg%20onerror%3Dx%3E.png\""), std::string::npos);
}

TEST(FolderDiff, MixedFileAndFolderIsInvalidInput) {
  const fs::path d = fresh_dir("mixed");
  ASSERT_TRUE(media::write_png(d / "a.png", filled(4, 4, 0)).ok());
  Result<DiffReport> r = compare_images(d / "a.png", d, {}, {}, {});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().kind, ErrorKind::InvalidInput);
  Result<DiffReport> missing = compare_images(d / "nope.png", d / "a.png", {}, {}, {});
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("nope.png: no such file"), std::string::npos);
}

}  // namespace
}  // namespace softik::report
