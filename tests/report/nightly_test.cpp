// Nightly history, regression detection (noise versus a planted slowdown), nightly.json,
// junit.xml (validated with xmllint against tests/report/junit.xsd and read by junitparser) and
// the index and history pages.
// Sections: [History] [Statistics] [Accuracy metrics] [Timing metrics] [Files] (nightly.json with
// the workspace reports, the thumbnail's shrink, night labels, junit.xml, the pages)
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include <nlohmann/json.hpp>

#include "render/media/image.hpp"
#include "report/history.hpp"
#include "report/nightly.hpp"
#include "report/nightly_page.hpp"

namespace softik::report {
namespace {
namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(SOFTIK_TEST_TMP) / "h-report" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string run(const std::string& cmd, int* rc) {
  std::string out;
  FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return out;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  const int status = ::pclose(p);
  *rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

const KeyMetric& metric(const std::string& key) {
  const KeyMetric* m = find_key_metric(key);
  if (!m) throw std::logic_error("no metric " + key);
  return *m;
}

HistoryEntry entry(const std::string& night, const std::string& scene, double mean_error) {
  return {
      night, scene, "pass", "rev", {{"ik_mean_error_mm", mean_error}, {"converged_pct", 100.0}}};
}

// Nights "n0".."nK" of one metric, revision "r<i>", tonight last.
std::vector<NightPoint> series(const std::vector<double>& values) {
  std::vector<NightPoint> p;
  for (std::size_t i = 0; i < values.size(); ++i)
    p.push_back({"n" + std::to_string(i), "r" + std::to_string(i), values[i]});
  return p;
}

// History ----------------------------------------------------------------------------------

TEST(History, AppendsAccumulateAndReadBackInOrder) {
  const fs::path file = fresh_dir("history") / "history.jsonl";
  ASSERT_TRUE(append_history(file, {entry("n1", "a", 1e-6), entry("n1", "b", 2e-6)}).ok());
  ASSERT_TRUE(append_history(file, {entry("n2", "a", 3e-6)}).ok());
  const auto h = read_history(file);
  ASSERT_EQ(h.size(), 3u);
  EXPECT_EQ(h[0].night, "n1");
  EXPECT_EQ(h[2].night, "n2");
  EXPECT_DOUBLE_EQ(h[2].metrics.at("ik_mean_error_mm"), 3e-6);
}

TEST(History, PartialLastLineFromAKilledNightIsSkippedAndNextAppendStartsFresh) {
  const fs::path file = fresh_dir("history-partial") / "history.jsonl";
  ASSERT_TRUE(append_history(file, {entry("n1", "a", 1e-6)}).ok());
  std::ofstream(file, std::ios::app) << "{\"night\": \"n2\", \"sce";  // killed mid-write
  ASSERT_TRUE(append_history(file, {entry("n3", "a", 2e-6)}).ok());
  int skipped = -1;
  const auto h = read_history(file, &skipped);
  EXPECT_EQ(skipped, 1);
  ASSERT_EQ(h.size(), 2u);
  EXPECT_EQ(h[1].night, "n3");
}

TEST(History, MissingFileIsEmpty) {
  EXPECT_TRUE(read_history(fresh_dir("history-none") / "nope.jsonl").empty());
}

// Statistics -------------------------------------------------------------------------------

TEST(Statistics, MedianAndMadOfSmallSetsByHand) {
  EXPECT_DOUBLE_EQ(median({3.0, 1.0, 2.0}), 2.0);
  EXPECT_DOUBLE_EQ(median({4.0, 1.0, 3.0, 2.0}), 2.5);
  EXPECT_DOUBLE_EQ(median({NAN, 5.0}), 5.0);
  EXPECT_TRUE(std::isnan(median({})));
  // |x - 3| of {1, 2, 3, 4, 100} = {2, 1, 0, 1, 97}: median 1 (the outlier does not count)
  EXPECT_DOUBLE_EQ(median_absolute_deviation({1.0, 2.0, 3.0, 4.0, 100.0}), 1.0);
}

// Accuracy metrics -------------------------------------------------------------------------

TEST(Regression, AccuracyNeedsFactorAndFloorAgainstTheBestNight) {
  const KeyMetric& err = metric("ik_mean_error_mm");        // factor 1.25, floor 1e-9 mm
  EXPECT_FALSE(judge_trend(err, series({1.0})).regressed);  // nothing to compare with
  EXPECT_FALSE(
      judge_trend(err, series({1e-6, 2e-6, 1.2e-6})).regressed);   // within 25 % of the best
  const Trend t = judge_trend(err, series({1e-6, 2e-6, 1.3e-6}));  // 30 % worse than the best
  ASSERT_TRUE(t.regressed);
  ASSERT_TRUE(t.regression);
  EXPECT_DOUBLE_EQ(t.regression->from, 1e-6);
  EXPECT_DOUBLE_EQ(t.regression->to, 1.3e-6);
  EXPECT_EQ(t.regression->from_revision, "r0");  // the best night
  EXPECT_EQ(t.regression->to_revision, "r2");
  EXPECT_FALSE(judge_trend(err, series({1e-12, 1e-10})).regressed);  // 100x but below the floor
}

TEST(Regression, ConvergedPercentDropIsARegression) {
  const KeyMetric& conv = metric("converged_pct");
  EXPECT_FALSE(judge_trend(conv, series({100.0, 99.6})).regressed);
  EXPECT_TRUE(judge_trend(conv, series({100.0, 98.0, 99.0})).regressed);
}

// Timing metrics ---------------------------------------------------------------------------

// Run times of identical nights on a shared machine: +-20 % jitter and, when `load`, machine-load
// outliers of 1.5..1.9x (the 7.48 -> 11.44 s of issue 14) on about one night in four, at most two
// nights in a row (three slow nights in a row are what a real slowdown looks like).
std::vector<double> noisy_nights(std::mt19937& rng, int n, double base, bool load = true) {
  std::uniform_real_distribution<double> jitter(0.8, 1.2), outlier(1.5, 1.9);
  std::uniform_int_distribution<int> die(0, 3);
  std::vector<double> v;
  int in_a_row = 0;
  for (int i = 0; i < n; ++i) {
    const bool loaded = load && die(rng) == 0 && in_a_row < 2;
    in_a_row = loaded ? in_a_row + 1 : 0;
    v.push_back(base * jitter(rng) * (loaded ? outlier(rng) : 1.0));
  }
  return v;
}

TEST(Regression, NoisyTimingHistoryGivesNoRegressionOnAnyNight) {
  std::mt19937 rng(20261213);
  int judged = 0;
  for (const char* key : {"total_seconds", "ms_per_point"}) {
    const KeyMetric& m = metric(key);
    for (int history = 0; history < 40; ++history) {
      const std::vector<double> v =
          noisy_nights(rng, 30, key == std::string("total_seconds") ? 7.5 : 0.8, history % 2 == 0);
      for (std::size_t night = 1; night <= v.size(); ++night) {
        // Each night sees at most the 14 earlier nights (the window) and itself
        const std::size_t from = night > 15 ? night - 15 : 0;
        const Trend t = judge_trend(
            m, series({v.begin() + static_cast<long>(from), v.begin() + static_cast<long>(night)}));
        judged += t.judged;
        EXPECT_FALSE(t.regressed) << key << " history " << history << " night " << night << ": "
                                  << (t.regression ? t.regression->text : "");
      }
    }
  }
  EXPECT_GT(judged, 1800);  // most nights were judged (not skipped for lack of history)
}

TEST(Regression, PlantedTwofoldSlowdownIsFlaggedOnItsThirdNightWithItsRevisions) {
  std::mt19937 rng(7);
  const KeyMetric& m = metric("total_seconds");
  const std::vector<double> v = noisy_nights(rng, 10, 7.5);
  for (int slow = 1; slow <= 4; ++slow) {
    std::vector<double> w = v;
    for (int k = 0; k < slow; ++k) w.push_back(2.0 * 7.5 * (k % 2 ? 1.05 : 0.97));
    const Trend t = judge_trend(m, series(w));
    // One or two slow nights could be machine load; the third makes it a regression
    if (slow < 3) {
      EXPECT_FALSE(t.regressed) << slow << " slow nights";
      continue;
    }
    ASSERT_TRUE(t.regressed) << slow << " slow nights";
    ASSERT_TRUE(t.regression);
    EXPECT_NEAR(t.regression->ratio, 2.0, 0.25);
    // The step is between the last fast night (n9) and the first slow one (n10) while it is in
    // the window of three
    if (slow == 3) {
      EXPECT_EQ(t.regression->from_revision, "r9");
      EXPECT_EQ(t.regression->to_revision, "r10");
      EXPECT_NE(t.regression->text.find("between r9 (n9) and r10 (n10)"), std::string::npos)
          << t.regression->text;
    }
    EXPECT_NE(t.regression->text.find("run time (s)"), std::string::npos) << t.regression->text;
    // The band is around the baseline median, and the slow nights are above it
    EXPECT_LT(t.band_hi, 2.0 * 7.5 * 0.97);
    EXPECT_GT(t.band_hi, 7.5);
  }
}

TEST(Regression, TimingIsNotJudgedWithoutEnoughNights) {
  const Trend t = judge_trend(metric("total_seconds"), series({1.0, 1.0, 1.0, 1.0, 5.0, 5.0, 5.0}));
  EXPECT_FALSE(t.judged);
  EXPECT_FALSE(t.regressed);
  EXPECT_NE(t.note.find("needs 8 nights"), std::string::npos) << t.note;
}

TEST(Trends, EarlierNightsThenTonightWithRegressionFlag) {
  const std::vector<HistoryEntry> h = {entry("n1", "a", 1e-6), entry("n1", "b", 5.0),
                                       entry("n2", "a", 1.1e-6), entry("n3", "a", 9e-6)};
  const auto trends = scene_trends("a", {{"ik_mean_error_mm", 9e-6}}, h, "n3", "tonight-rev");
  ASSERT_EQ(trends.size(), key_metric_names().size());
  const Trend& t = trends[0];
  ASSERT_EQ(t.metric, "ik_mean_error_mm");
  ASSERT_EQ(t.points.size(), 3u);  // n1, n2, tonight (n3's own history line is not "earlier")
  EXPECT_DOUBLE_EQ(t.points[0].value, 1e-6);
  EXPECT_DOUBLE_EQ(t.points[2].value, 9e-6);
  EXPECT_EQ(t.points[2].revision, "tonight-rev");
  EXPECT_TRUE(t.regressed);
}

// Files ------------------------------------------------------------------------------------

NightlyResult four_runs() {
  NightlyResult r;
  r.night = "2026-12-13T00:00:00.000Z";
  r.folder = night_folder(r.night);
  r.revision = "abc";
  r.version = "0.1.0";
  r.scenes = {{"s/broken.toml", "broken"},
              {"s/good.toml", "good"},
              {"s/pic.toml", "pic"},
              {"s/slow.toml", "slow"}};
  NightlyRun good;
  good.scene = "good";
  good.title = "<b>good</b>";
  good.status = "pass";
  good.report = "nights/" + r.folder + "/runs/good/index.html";
  good.poster = "nights/" + r.folder + "/runs/good/poster.png";
  good.log = "nights/" + r.folder + "/logs/good.log";
  good.seconds = 1.5;
  good.metrics = {{"ik_mean_error_mm", 1e-6}, {"converged_pct", 100.0}};
  NightlyRun bad;
  bad.scene = "broken";
  bad.status = "error";
  bad.exit_code = 2;
  bad.message = "exit 2: broken.toml:1:1: unknown key";
  bad.log = "logs/broken.log";
  NightlyRun pic = good;
  pic.scene = "pic";
  pic.status = "visual";
  pic.message = "1 of 4 golden frames differ";
  pic.golden = {true, 4, 1, "nights/x/runs/pic/golden-diff/index.html", "golden/pic"};
  NightlyRun slow = good;
  slow.scene = "slow";
  slow.regressions.push_back(
      {"total_seconds", 1.0, 2.0, 2.0, "n9", "r9", "n10", "r10", "run time (s) 1 -> 2 (2x)"});
  r.runs = {bad, good, pic, slow};
  return r;
}

TEST(NightlyJson, RoundTripKeepsRunsGoldenRegressionsAndTheSceneList) {
  const NightlyResult r = four_runs();
  auto back = parse_nightly_json(nightly_json(r));
  ASSERT_TRUE(back.ok()) << back.error().message;
  const NightlyResult& b = back.value();
  ASSERT_EQ(b.runs.size(), 4u);
  EXPECT_EQ(b.runs[0].message, r.runs[0].message);
  EXPECT_DOUBLE_EQ(b.runs[1].metrics.at("ik_mean_error_mm"), 1e-6);
  EXPECT_EQ(b.failed(), 2);
  EXPECT_EQ(b.regressions(), 1);
  EXPECT_TRUE(b.runs[2].golden.compared);
  EXPECT_EQ(b.runs[2].golden.failing, 1);
  EXPECT_EQ(b.runs[3].regressions.at(0).to_revision, "r10");
  ASSERT_EQ(b.scenes.size(), 4u);
  EXPECT_EQ(b.scenes[3].source, "s/slow.toml");
  EXPECT_EQ(b.folder, "2026-12-13T00-00-00.000Z");
}

// Two runs with a workspace report, one whose workspace child failed (its run still passes) and
// one without any (--workspace-samples 0, or a scene that does not load).
NightlyResult workspace_runs() {
  NightlyResult r = four_runs();
  const std::string night = "nights/" + r.folder;
  r.runs[1].workspace = {night + "/workspace/good/index.html", night + "/logs/good.workspace.log",
                         "", night + "/workspace/good/nightly-thumb.png"};
  r.runs[2].workspace = {"", night + "/logs/pic.workspace.log", "exit 3: out of memory", ""};
  return r;
}

TEST(NightlyJson, WorkspaceIsThePathOrNullWithTheLogAndTheError) {
  const NightlyResult r = workspace_runs();
  const auto j = nlohmann::json::parse(nightly_json(r));
  EXPECT_TRUE(j["runs"][0]["workspace"].is_null());
  EXPECT_TRUE(j["runs"][0]["workspace_log"].is_null());
  EXPECT_EQ(j["runs"][1]["workspace"], "nights/" + r.folder + "/workspace/good/index.html");
  EXPECT_TRUE(j["runs"][1]["workspace_error"].is_null());
  EXPECT_TRUE(j["runs"][2]["workspace"].is_null());
  EXPECT_EQ(j["runs"][2]["workspace_error"], "exit 3: out of memory");
  auto back = parse_nightly_json(nightly_json(r));
  ASSERT_TRUE(back.ok()) << back.error().message;
  for (std::size_t i = 0; i < r.runs.size(); ++i) {
    EXPECT_EQ(back.value().runs[i].workspace.report, r.runs[i].workspace.report) << i;
    EXPECT_EQ(back.value().runs[i].workspace.log, r.runs[i].workspace.log) << i;
    EXPECT_EQ(back.value().runs[i].workspace.error, r.runs[i].workspace.error) << i;
    EXPECT_EQ(back.value().runs[i].workspace.image, r.runs[i].workspace.image) << i;
  }
  // A workspace failure is not a failed run
  EXPECT_EQ(back.value().failed(), r.failed());
  EXPECT_EQ(back.value().runs[2].status, "visual");
}

TEST(NightlyIndex, RowsLinkTheWorkspaceReportWithItsPictureOrSayItFailed) {
  const NightlyResult r = workspace_runs();
  auto html = render_nightly_index(r, {});
  ASSERT_TRUE(html.ok()) << html.error().message;
  const std::string& h = html.value();
  const std::string night = "nights/" + r.folder;
  EXPECT_NE(h.find("workspace: <a href=\"" + night + "/workspace/good/index.html\">report</a>"),
            std::string::npos);
  EXPECT_NE(h.find("src=\"" + night + "/workspace/good/nightly-thumb.png\""), std::string::npos);
  EXPECT_NE(
      h.find("workspace: failed, see <a href=\"" + night + "/logs/pic.workspace.log\">log</a>"),
      std::string::npos);
  EXPECT_NE(h.find("title=\"exit 3: out of memory\""), std::string::npos);
  // One link and one picture: the rows without a workspace report show neither
  auto count = [&](const std::string& needle) {
    std::size_t n = 0;
    for (auto at = h.find(needle); at != std::string::npos; at = h.find(needle, at + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count("/workspace/"), 3u);  // good's two links (picture, result) and its picture
  EXPECT_EQ(count("workspace: failed"), 1u);
  EXPECT_NE(h.find("2 of 4 runs passed"), std::string::npos);  // the verdicts are unchanged
}

// The workspace thumbnail's box filter: each output pixel is the rounded mean of its block.
TEST(NightlyThumbnail, ShrinkAveragesEveryBlockAndDropsPartialOnes) {
  media::Image in;
  in.width = 5, in.height = 4;  // factor 2: 2 x 2 out, the fifth column dropped
  for (int y = 0; y < in.height; ++y)
    for (int x = 0; x < in.width; ++x)
      for (int c = 0; c < 4; ++c)
        in.rgba.push_back(static_cast<std::uint8_t>(c == 3 ? 255 : 10 * x + 50 * y + c));
  const media::Image out = media::shrink(in, 2);
  ASSERT_EQ(out.width, 2);
  ASSERT_EQ(out.height, 2);
  ASSERT_EQ(out.rgba.size(), 16u);
  // Block (0,0): x 0..1, y 0..1 -> mean of 0, 10, 50, 60 = 30 (+ channel)
  EXPECT_EQ(out.rgba[0], 30);
  EXPECT_EQ(out.rgba[1], 31);
  EXPECT_EQ(out.rgba[3], 255);
  // Block (1,1): x 2..3, y 2..3 -> mean of 120, 130, 170, 180 = 150
  EXPECT_EQ(out.rgba[4 * 3 + 0], 150);
  // Rounded: 0, 0, 0, 1 -> 0.25 -> 0; 0, 1, 1, 1 -> 0.75 -> 1
  media::Image tiny{2, 2, {0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1}};
  EXPECT_EQ(media::shrink(tiny, 2).rgba, (std::vector<std::uint8_t>{0, 0, 0, 1}));
  EXPECT_TRUE(media::shrink(tiny, 3).empty());  // smaller than one block
  EXPECT_EQ(media::shrink(in, 1).rgba, in.rgba);
}

TEST(NightLabels, FoldersAreSafeAndLabelsAreChecked) {
  EXPECT_EQ(night_folder("2026-12-13T00:00:00.000Z"), "2026-12-13T00-00-00.000Z");
  EXPECT_EQ(night_folder("../x"), "n..-x");
  EXPECT_TRUE(is_valid_night_label("2026-12-13"));
  EXPECT_TRUE(is_valid_night_label("12345"));
  EXPECT_FALSE(is_valid_night_label(""));
  EXPECT_FALSE(is_valid_night_label("../etc"));
  EXPECT_FALSE(is_valid_night_label("a/b"));
  EXPECT_FALSE(is_valid_night_label(std::string(65, 'a')));
}

TEST(NightlyJunit, ValidatesAgainstTheSchemaAndJunitparserReadsEveryOutcome) {
  NightlyResult r = four_runs();
  r.fail_on_regression = true;
  const fs::path dir = fresh_dir("junit");
  std::ofstream(dir / "junit.xml") << nightly_junit(r);
  int rc = 0;
  run("command -v xmllint", &rc);
  if (rc == 0) {
    const std::string out =
        run("xmllint -noout -schema '" + std::string(SOFTIK_SOURCE_DIR) +
                "/tests/report/junit.xsd' '" + (dir / "junit.xml").string() + "'",
            &rc);
    EXPECT_EQ(rc, 0) << out;
  } else {
    ADD_FAILURE() << "xmllint is missing (.ci/packages.txt lists libxml2-utils)";
  }
  const std::string out =
      run("/usr/bin/python3 '" + std::string(SOFTIK_SOURCE_DIR) +
              "/tests/report/junit_check.py' '" + (dir / "junit.xml").string() + "'",
          &rc);
  if (rc == 2) GTEST_SKIP() << out;
  ASSERT_EQ(rc, 0) << out;
  const auto j = nlohmann::json::parse(out);
  EXPECT_EQ(j["suites"][0]["tests"], 4);
  EXPECT_EQ(j["suites"][0]["failures"],
            2);                            // pic (visual), slow (regression, --fail-on-regression)
  EXPECT_EQ(j["suites"][0]["errors"], 1);  // broken
  std::map<std::string, nlohmann::json> by_name;
  for (const auto& c : j["cases"]) by_name[c["name"]] = c;
  EXPECT_EQ(by_name["broken"]["outcome"], "error");
  EXPECT_EQ(by_name["broken"]["message"], "exit 2: broken.toml:1:1: unknown key");
  EXPECT_EQ(by_name["good"]["outcome"], "pass");
  EXPECT_DOUBLE_EQ(by_name["good"]["time"].get<double>(), 1.5);
  EXPECT_EQ(by_name["pic"]["outcome"], "failure");
  EXPECT_EQ(by_name["pic"]["type"], "visual regression");
  EXPECT_EQ(by_name["slow"]["outcome"], "failure");
  EXPECT_EQ(by_name["slow"]["type"], "metric regression");
  // Without --fail-on-regression the regression is reported, not failed
  r.fail_on_regression = false;
  std::ofstream(dir / "junit2.xml") << nightly_junit(r);
  const auto j2 = nlohmann::json::parse(run("/usr/bin/python3 '" + std::string(SOFTIK_SOURCE_DIR) +
                                                "/tests/report/junit_check.py' '" +
                                                (dir / "junit2.xml").string() + "'",
                                            &rc));
  EXPECT_EQ(j2["suites"][0]["failures"], 1);
  EXPECT_NE(j2["cases"][3]["system_out"].get<std::string>().find("regression: run time"),
            std::string::npos);
}

TEST(NightlyIndex, ShowsStatesEscapedTitleRegressionsAndTrendCharts) {
  const NightlyResult r = four_runs();
  const std::vector<HistoryEntry> history = {entry("n0", "good", 1e-7)};  // tonight is 10x worse
  auto html = render_nightly_index(r, history);
  ASSERT_TRUE(html.ok()) << html.error().message;
  const std::string& h = html.value();
  EXPECT_NE(h.find("data-scene=\"broken\" data-status=\"error\""), std::string::npos);
  EXPECT_NE(h.find("data-scene=\"pic\" data-status=\"visual\""), std::string::npos);
  EXPECT_NE(h.find("visual regression"), std::string::npos);
  EXPECT_NE(h.find("href=\"nights/x/runs/pic/golden-diff/index.html\""), std::string::npos);
  EXPECT_NE(h.find("2 of 4 runs passed"), std::string::npos);
  EXPECT_NE(h.find("&lt;b&gt;good&lt;/b&gt;"), std::string::npos);
  EXPECT_NE(h.find("run time (s) 1 -&gt; 2 (2x)"), std::string::npos);  // the regression list
  EXPECT_NE(h.find("href=\"history/good/ik_mean_error_mm.html\""), std::string::npos);
  // The trend: an SVG with a band, axes and a point whose hover text names night, revision, value
  EXPECT_NE(h.find("<svg class=\"trend"), std::string::npos);
  EXPECT_NE(h.find("class=\"band\""), std::string::npos);
  EXPECT_NE(h.find("<title>night n0\nrevision rev\nIK mean error (mm): " + format_number(1e-7) +
                   "</title>"),
            std::string::npos);
  EXPECT_NE(h.find("src=\"nights/" + r.folder + "/runs/good/poster.png\""), std::string::npos);
}

TEST(NightlyHistory, OnePagePerMetricLinkingTheKeptNightsOnly) {
  const NightlyResult r = four_runs();
  const std::vector<HistoryEntry> history = {entry("n0", "good", 1e-7),
                                             entry("n1", "good", 1.1e-7)};
  auto pages = render_history_pages(r, history, {"n1", r.folder});
  ASSERT_TRUE(pages.ok()) << pages.error().message;
  const HistoryPage* mean = nullptr;
  for (const auto& p : pages.value())
    if (p.path == "history/good/ik_mean_error_mm.html") mean = &p;
  ASSERT_NE(mean, nullptr);
  EXPECT_NE(mean->html.find("href=\"../../nights/n1/runs/good/index.html\""), std::string::npos);
  EXPECT_EQ(mean->html.find("href=\"../../nights/n0/runs/good/index.html\""),
            std::string::npos);  // pruned
  EXPECT_NE(mean->html.find("pruned"), std::string::npos);
  EXPECT_NE(mean->html.find("class=\"trend large"), std::string::npos);
}

}  // namespace
}  // namespace softik::report

namespace softik::report {
namespace {

// Each published number gives one line with the paper's value and ours; unmeasured ones say so.
TEST(Published, ComparisonLinesPairThePapersNumbersWithOurs) {
  RunSummary s;
  s.published.mean_ik_error_mm = 8.41e-6;
  s.published.max_tracking_error_pct = 2.5;
  s.metrics.ik.points = 10;
  s.metrics.ik.mean_error_mm = 3e-13;
  const auto lines = published_comparison(s);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0], "mean IK error: paper " + format_number(8.41e-6) + " mm, ours " +
                          format_number(3e-13) + " mm");
  EXPECT_EQ(lines[1],
            "max tracking error (2nd half): paper " + format_number(2.5) + " %, ours not measured");
}

}  // namespace
}  // namespace softik::report
