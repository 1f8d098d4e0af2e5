// Nightly history, trends, regressions and the index page.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "report/history.hpp"
#include "report/nightly.hpp"

namespace softik::report {
namespace {
namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(SOFTIK_TEST_TMP) / "h-report" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

const KeyMetric& metric(const std::string& key) {
  for (const auto& m : key_metric_names())
    if (m.key == key) return m;
  throw std::logic_error("no metric " + key);
}

HistoryEntry entry(const std::string& night, const std::string& scene, double mean_error) {
  return {night, scene, "pass", "rev", {{"ik_mean_error_mm", mean_error}, {"converged_pct", 100.0}}};
}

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

TEST(Regression, LowerIsBetterNeedsFactorAndFloor) {
  const KeyMetric& err = metric("ik_mean_error_mm");  // factor 1.25, floor 1e-9 mm
  EXPECT_FALSE(is_regression(err, {}, 1.0));
  EXPECT_FALSE(is_regression(err, {1e-6, 2e-6}, 1.2e-6));   // within 25 % of the best
  EXPECT_TRUE(is_regression(err, {1e-6, 2e-6}, 1.3e-6));    // 30 % worse than the best
  EXPECT_FALSE(is_regression(err, {1e-12}, 1e-10));         // 100x but below the 1e-9 mm floor
}

TEST(Regression, ConvergedPercentDropIsARegression) {
  const KeyMetric& conv = metric("converged_pct");
  EXPECT_FALSE(is_regression(conv, {100.0}, 99.6));
  EXPECT_TRUE(is_regression(conv, {100.0, 98.0}, 99.0));
}

TEST(Trends, EarlierNightsThenTonightWithRegressionFlag) {
  const std::vector<HistoryEntry> h = {entry("n1", "a", 1e-6), entry("n1", "b", 5.0), entry("n2", "a", 1.1e-6),
                                       entry("n3", "a", 9e-6)};
  const auto trends = scene_trends("a", {{"ik_mean_error_mm", 9e-6}}, h, "n3");
  ASSERT_EQ(trends.size(), key_metric_names().size());
  const Trend& t = trends[0];
  ASSERT_EQ(t.metric, "ik_mean_error_mm");
  ASSERT_EQ(t.values.size(), 3u);  // n1, n2, tonight (n3's own history line is not "earlier")
  EXPECT_DOUBLE_EQ(t.values[0], 1e-6);
  EXPECT_DOUBLE_EQ(t.values[2], 9e-6);
  EXPECT_TRUE(t.regressed);
}

NightlyResult two_runs() {
  NightlyResult r;
  r.night = "2026-12-13T00:00:00.000Z";
  r.revision = "abc";
  r.version = "0.1.0";
  NightlyRun good;
  good.scene = "good";
  good.title = "<b>good</b>";
  good.status = "pass";
  good.report = "runs/good/index.html";
  good.poster = "runs/good/poster.png";
  good.log = "logs/good.log";
  good.metrics = {{"ik_mean_error_mm", 1e-6}, {"converged_pct", 100.0}};
  NightlyRun bad;
  bad.scene = "broken";
  bad.status = "error";
  bad.exit_code = 2;
  bad.message = "exit 2: broken.toml:1:1: unknown key";
  bad.log = "logs/broken.log";
  r.runs = {bad, good};
  return r;
}

TEST(NightlyJson, RoundTripKeepsRuns) {
  const NightlyResult r = two_runs();
  auto back = parse_nightly_json(nightly_json(r));
  ASSERT_TRUE(back.ok()) << back.error().message;
  ASSERT_EQ(back.value().runs.size(), 2u);
  EXPECT_EQ(back.value().runs[0].message, r.runs[0].message);
  EXPECT_DOUBLE_EQ(back.value().runs[1].metrics.at("ik_mean_error_mm"), 1e-6);
  EXPECT_EQ(back.value().failed(), 1);
}

TEST(NightlyIndex, ShowsFailedRunEscapedTitleAndRegressedCell) {
  const NightlyResult r = two_runs();
  const std::vector<HistoryEntry> history = {entry("n0", "good", 1e-7)};  // tonight is 10x worse
  auto html = render_nightly_index(r, history);
  ASSERT_TRUE(html.ok()) << html.error().message;
  const std::string& h = html.value();
  EXPECT_NE(h.find("data-scene=\"broken\" data-status=\"error\""), std::string::npos);
  EXPECT_NE(h.find("data-scene=\"good\" data-status=\"pass\""), std::string::npos);
  EXPECT_NE(h.find("1 of 2 runs passed"), std::string::npos);
  EXPECT_NE(h.find("&lt;b&gt;good&lt;/b&gt;"), std::string::npos);
  EXPECT_NE(h.find("class=\"num regressed\""), std::string::npos);
  EXPECT_NE(h.find("href=\"runs/good/index.html\""), std::string::npos);
  EXPECT_NE(h.find("src=\"runs/good/poster.png\""), std::string::npos);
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
  EXPECT_EQ(lines[0], "mean IK error: paper " + format_number(8.41e-6) + " mm, ours " + format_number(3e-13) + " mm");
  EXPECT_EQ(lines[1], "max tracking error (2nd half): paper " + format_number(2.5) + " %, ours not measured");
}

}  // namespace
}  // namespace softik::report
