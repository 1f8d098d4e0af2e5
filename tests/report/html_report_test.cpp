// The run report: escaping, links that exist, metrics shown, inline SVG.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>

#include "app/cli_support.hpp"
#include "core/ik_summary.hpp"
#include "core/sim_summary.hpp"
#include "report/html_report.hpp"

namespace softik::report {
namespace {
namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) { return test::scratch_dir("h-report", name); }
std::string read(const fs::path& f) { return test::read_file(f); }

// Every href="..." and src="..." / poster="..." value of a page.
std::vector<std::string> references(const std::string& html) {
  std::vector<std::string> out;
  const std::regex attr(R"re((?:href|src|poster)="([^"]*)")re");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), attr); it != std::sregex_iterator();
       ++it)
    out.push_back((*it)[1]);
  return out;
}

struct Synthetic {
  core::Trajectory path;
  core::IkTrack ik;
  core::SimLog sim;
  media::RenderSummary render;
  media::Manifest files;
  RunReportInput in;
};

// A small 1-segment run: circle of radius 10 mm, IK error 1e-6 mm, tracking offset 0.5 mm.
void make_synthetic(Synthetic& s, bool with_sim) {
  for (int i = 0; i < 20; ++i) {
    const double t = i * 0.1, a = t * 3.0;
    const Eigen::Vector3d p(10 * std::cos(a), 10 * std::sin(a), 60.0);
    s.path.t_s.push_back(t);
    s.path.p_mm.push_back(p);
    core::IkPoint pt;
    pt.t_s = t;
    pt.target_mm = p;
    pt.tip_mm = p + Eigen::Vector3d(1e-6, 0, 0);
    pt.error_mm = 1e-6;
    pt.converged = true;
    pt.solve_us = 150.0;
    pt.q = Eigen::Vector3d(1.0, 0.3, a);
    s.ik.points.push_back(pt);
    if (with_sim) {
      s.sim.t_s.push_back(t);
      s.sim.target_mm.push_back(p);
      s.sim.tip_mm.push_back(p + Eigen::Vector3d(0, 0.5, 0));
      Eigen::VectorXd u(3);
      u << 10e3 * i, -5e3, 100e3;
      s.sim.u_pa.push_back(u);
    }
  }
  RunReportInput& in = s.in;
  in.name = "synthetic";
  in.title = "Synthetic run";
  in.description = "A hand-made run";
  in.source = "synthetic.toml";
  in.resolved_toml = "name = \"synthetic\"\n";
  in.segment_lengths_mm = {64.4};
  in.trajectory = &s.path;
  in.ik = &s.ik;
  in.sim = with_sim ? &s.sim : nullptr;
  in.files = &s.files;
  in.metrics.ik = core::summarize(s.ik, core::IkConfig{});
  if (with_sim) {
    s.sim.max_length_mm = 64.4;
    in.metrics.sim = core::summarize(s.sim, core::SimulationConfig{});
  }
  in.metrics.stage_seconds = {{"ik", 0.01}, {"render", 0.2}};
  in.metrics.total_seconds = 0.21;
  in.checks.max_ik_error_mm = 1e-3;
  in.checks.published.mean_ik_error_mm = 8.41e-6;
  in.checks.published.source = "Keyvanara et al. 2023, Fig. 4";
  in.verdict = evaluate_checks(in.checks, in.metrics);
  in.date_utc = "2026-12-13T00:00:00Z";
  in.version = "0.1.0";
  in.revision = "abc";
}

TEST(HtmlReport, SceneStringsAreEscapedNotMarkup) {
  Synthetic s;
  make_synthetic(s, false);
  s.in.title = "<script>alert(1)</script>";
  s.in.description = "a & b <img src=x onerror=alert(2)>";
  s.in.resolved_toml = "title = \"</pre><script>alert(3)</script>\"";
  auto html = render_run_report(s.in);
  ASSERT_TRUE(html.ok()) << html.error().message;
  const std::string& h = html.value();
  EXPECT_EQ(h.find("<script>alert"), std::string::npos);
  EXPECT_EQ(h.find("<img src=x"), std::string::npos);
  EXPECT_NE(h.find("&lt;script&gt;alert(1)&lt;/script&gt;"), std::string::npos);
  EXPECT_NE(h.find("a &amp; b &lt;img"), std::string::npos);
}

// The page links what the manifest lists (data files, video, poster, key frames) and nothing
// else: no folder is scanned (a CSV lying in the folder but not in the manifest is not linked),
// and unsafe paths in the manifest are dropped.
TEST(HtmlReport, LinksTheManifestsFilesAndDropsUnsafePaths) {
  Synthetic s;
  make_synthetic(s, true);
  const fs::path dir = fresh_dir("links");
  for (const char* f : {"ik.csv", "ik.json", "sim.csv", "video.mp4", "poster.png", "stray.csv"})
    std::ofstream(dir / f) << "x";
  fs::create_directories(dir / "keyframes");
  std::ofstream(dir / "keyframes/frame_00001.png") << "x";
  for (const char* f : {"ik.csv", "ik.json", "sim.csv"}) s.files.add(f, media::FileKind::Data);
  s.files.add("video.mp4", media::FileKind::Video);
  s.files.add("poster.png", media::FileKind::Poster);
  for (const char* f : {"keyframes/frame_00001.png", "../outside.png", "/etc/passwd"})
    s.files.add(f, media::FileKind::KeyFrame);
  s.in.render = &s.render;
  ASSERT_TRUE(write_run_report(s.in, dir).ok());
  const std::string html = read(dir / "index.html");
  const auto refs = references(html);
  std::set<std::string> unique(refs.begin(), refs.end());
  for (const char* expected : {"ik.csv", "ik.json", "sim.csv", "summary.json", "video.mp4",
                               "poster.png", "report.css", "keyframes/frame_00001.png"})
    EXPECT_TRUE(unique.count(expected)) << expected;
  for (const auto& r : unique) {
    EXPECT_TRUE(is_safe_relative_path(r)) << r;
    EXPECT_TRUE(fs::is_regular_file(dir / r)) << r;
  }
  EXPECT_EQ(html.find("stray.csv"), std::string::npos);
  EXPECT_EQ(html.find("outside.png"), std::string::npos);
  EXPECT_EQ(html.find("/etc/passwd"), std::string::npos);
}

TEST(HtmlReport, FailBadgeAndMetricsShown) {
  Synthetic s;
  make_synthetic(s, true);
  s.in.checks.max_tracking_error_pct = 0.1;  // 0.5 / 64.4 = 0.78 %: fails
  s.in.verdict = evaluate_checks(s.in.checks, s.in.metrics);
  ASSERT_FALSE(s.in.verdict.passed);
  auto html = render_run_report(s.in);
  ASSERT_TRUE(html.ok());
  const std::string& h = html.value();
  EXPECT_NE(h.find("class=\"badge fail\" id=\"badge\">FAIL"), std::string::npos);
  EXPECT_NE(h.find(format_number(0.5 / 64.4 * 100.0) + " %"), std::string::npos);  // max tracking %
  EXPECT_NE(h.find("8.41e-06 mm"), std::string::npos);                             // published
  EXPECT_NE(h.find("1e-06 mm"), std::string::npos);                                // ours
  EXPECT_NE(h.find("id=\"plot-pressure\""), std::string::npos);
  EXPECT_NE(h.find("id=\"plot-theta\""), std::string::npos);
  EXPECT_NE(h.find("id=\"plot-path-xy\""), std::string::npos);
  // Every tip stays at z = 60 mm: no x-z plot (a line), the x-y one says the height.
  EXPECT_EQ(h.find("id=\"plot-path-xz\""), std::string::npos);
  EXPECT_NE(h.find("z = 60 mm throughout"), std::string::npos);
}

TEST(SafePath, RejectsEscapesAndOddCharacters) {
  EXPECT_TRUE(is_safe_relative_path("plots/theta.png"));
  EXPECT_FALSE(is_safe_relative_path("../x.png"));
  EXPECT_FALSE(is_safe_relative_path("a/../../x"));
  EXPECT_FALSE(is_safe_relative_path("/abs.png"));
  EXPECT_FALSE(is_safe_relative_path("a//b"));
  EXPECT_FALSE(is_safe_relative_path("x\" onload=\"y"));
  EXPECT_FALSE(is_safe_relative_path(""));
}

}  // namespace
}  // namespace softik::report
