#pragma once
// Nightly reports: the results of many runs (OUT/nightly.json), their key metrics, trends across
// earlier nights from the history, regression detection that separates signal from noise, and
// the JUnit file. The pages (index, per-metric history) are in report/nightly_page.hpp.
//
// Regressions (docs/nightly.md "Regressions"):
//  - accuracy metrics (IK errors, converged %, tracking) are deterministic: tonight against the
//    best of the earlier nights in the window, worse by a factor and an absolute floor;
//  - timing metrics (IK time per point, run time) are noisy: each of the last `recent` nights
//    (tonight included, default 3) against the median of the baseline nights before them,
//    flagged only when every one of them lies outside the noise band
//    median +- max(k * 1.4826 * MAD, (factor - 1) * median, floor). One or two slow nights
//    (machine load) are never a regression; a step that persists for three nights is.
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/status.hpp"
#include "report/history.hpp"
#include "report/metrics.hpp"

namespace softik::report {

// The scene's [published] numbers beside this run's, one line per published quantity.
std::vector<std::string> published_comparison(const RunSummary& s);

// A golden-frame comparison made by a nightly run (--golden DIR: DIR/<scene name>/).
struct NightlyGolden {
  bool compared = false;
  int images = 0, failing = 0;
  std::string diff_page;   // "nights/<folder>/runs/<run>/golden-diff/index.html", or ""
  std::string golden_dir;  // the folder compared against, as given
};

// A scene's workspace report made by a nightly (`softik workspace SCENE -o
// nights/<folder>/workspace/<scene>/`, --workspace-samples). Never part of the run's verdict.
struct NightlyWorkspace {
  std::string report;  // "nights/<folder>/workspace/<scene>/index.html", empty when none
  std::string log;     // "nights/<folder>/logs/<scene>.workspace.log", empty when not started
  std::string error;   // why the child failed ("exit 3: ...", "timed out ..."), empty when fine
  std::string image;   // the page's thumbnail: "<report folder>/nightly-thumb.png" (made by the
                       // nightly from workspace.png), workspace.png itself, or ""
  bool requested() const { return !log.empty(); }
};

// One metric that moved tonight.
struct Regression {
  std::string metric;                     // key_metric_names() key
  double from = 0.0, to = 0.0;            // baseline (median or best) and tonight's (recent median)
  double ratio = 0.0;                     // to / from (inf when from == 0)
  std::string from_night, from_revision;  // the last night inside the band
  std::string to_night, to_revision;      // the first night outside it
  std::string text;  // "run time (s) 1.02 -> 2.05 (2.01x) between abc (n9) and def (n10)"
};

// One scene's run in a nightly.
struct NightlyRun {
  std::string scene;   // run name: runs/<scene> and the history key (from the scene's `name`)
  std::string source;  // scene file as given
  std::string title;
  std::string status;    // "pass" | "fail" | "visual" (golden frames differ) | "error"
  int exit_code = 0;     // the child's exit code; -N when killed by signal N
  std::string message;   // why it failed ("checks failed", "exit 2: ...", "killed by signal 9")
  std::string report;    // "nights/<folder>/runs/<scene>/index.html", empty when none was written
  std::string poster;    // ".../poster.png", or empty
  std::string log;       // "nights/<folder>/logs/<scene>.log"
  double seconds = 0.0;  // wall time of the child
  std::map<std::string, double> metrics;  // key metrics (key_metric_names())
  std::vector<std::string> paper;  // "mean IK error: paper 8.41e-06 mm, ours 2.74e-13 mm", ...
  NightlyGolden golden;
  NightlyWorkspace workspace;
  std::vector<Regression> regressions;  // filled by detect_regressions()
};

// A scene of the nightly's full (unsharded) list, as --merge checks it.
struct SceneListEntry {
  std::string source;  // scene file as given
  std::string name;    // run name
};

struct NightlyResult {
  std::string night;   // night label
  std::string folder;  // nights/<folder>/ (the label made a safe folder name)
  std::string revision, version;
  std::string shard;                        // "K/N", or empty for an unsharded / merged nightly
  std::vector<SceneListEntry> scenes;       // every scene of the night, before sharding, sorted
  std::vector<std::string> missing_shards;  // --merge: "K/N" of shards not given
  std::vector<std::string> notes;           // e.g. "shards built from different revisions"
  bool fail_on_regression = false;
  double seconds = 0.0;          // wall time of the whole nightly
  std::vector<NightlyRun> runs;  // sorted by scene
  int failed() const;            // runs whose status is not "pass"
  int regressions() const;       // metric regressions over all runs
  int exit_code() const;         // 0 all pass (and no regression with fail_on_regression), else 1
};

// The metrics a nightly tracks, in table order, and how to judge them.
struct KeyMetric {
  const char* key;    // "ik_mean_error_mm"
  const char* label;  // "IK mean error (mm)"
  bool higher_is_better;
  bool timing;    // noisy wall-clock figure: judged by median and MAD over nights
  double factor;  // accuracy: worse than the best by this factor; timing: band at least
                  // (factor - 1) * median
  double floor;   // ... and by at least this much (absolute)
};
const std::vector<KeyMetric>& key_metric_names();
const KeyMetric* find_key_metric(std::string_view key);

// Key metrics of a run summary (absent ones are left out: no simulation, no tracking metric).
std::map<std::string, double> key_metrics(const RunSummary& summary);

struct RegressionPolicy {
  std::size_t window = 14;  // earlier nights looked at
  std::size_t recent = 3;   // timing: nights that must all be outside the band (tonight included)
  std::size_t min_baseline = 5;  // timing: baseline nights needed before judging
  double mad_k = 4.0;            // timing: band half-width in robust sigmas (1.4826 MAD)
};

// One night's value of one metric.
struct NightPoint {
  std::string night, revision;
  double value = 0.0;  // NaN when the run did not measure it
};

// A metric's values for one scene: the earlier nights (oldest first, at most policy.window)
// then tonight, with the noise band and the verdict.
struct Trend {
  std::string metric;
  std::vector<NightPoint> points;  // earlier nights then tonight (last)
  bool judged = false;             // enough history to judge
  bool regressed = false;
  double band_lo = NAN, band_hi = NAN;  // values inside are not a regression (NaN: no band)
  double center = NAN;                  // the baseline median (timing) or best (accuracy)
  std::optional<Regression> regression;
  std::string note;  // why not judged ("needs 3 baseline nights, has 1")
};

// Median and median absolute deviation (MAD) of finite values; NaN for none.
double median(std::vector<double> values);
double median_absolute_deviation(const std::vector<double>& values);

// The verdict on one metric's series (earlier nights then tonight last).
Trend judge_trend(const KeyMetric& m, std::vector<NightPoint> points,
                  const RegressionPolicy& policy = {});

// The trend of every key metric of `scene`: earlier nights (history entries whose night differs
// from `tonight`, the last entry per night, the last `policy.window` nights) then tonight.
std::vector<Trend> scene_trends(const std::string& scene,
                                const std::map<std::string, double>& tonight_metrics,
                                const std::vector<HistoryEntry>& history,
                                const std::string& tonight, const std::string& tonight_revision,
                                const RegressionPolicy& policy = {});

// Fills every run's regressions from the history (earlier nights) and the policy.
void detect_regressions(NightlyResult& result, const std::vector<HistoryEntry>& history,
                        const RegressionPolicy& policy = {});

// History lines for tonight's runs.
std::vector<HistoryEntry> history_entries(const NightlyResult& result);

// A night label as a folder name: [A-Za-z0-9._-] kept, anything else becomes '-'.
std::string night_folder(const std::string& label);
// Whether a --night label is acceptable: 1..64 characters of [A-Za-z0-9._:+-], starting with a
// letter or digit.
bool is_valid_night_label(const std::string& label);

// nightly.json text and its parser (InvalidInput naming the key).
std::string nightly_json(const NightlyResult& result);
Result<NightlyResult> parse_nightly_json(std::string_view text);

// junit.xml: one <testcase> per scene (classname "softik.nightly", name = scene), a <failure>
// for failed checks, a visual regression and (with fail_on_regression) a metric regression, an
// <error> for a run that crashed, timed out, was invalid or whose shard is missing.
std::string nightly_junit(const NightlyResult& result);

}  // namespace softik::report
