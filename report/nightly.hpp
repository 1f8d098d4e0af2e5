#pragma once
// Nightly reports: the results of many runs (OUT/nightly.json), their key metrics, trends across
// earlier nights from the history, regression flags, and the index page OUT/index.html.
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/status.hpp"
#include "report/history.hpp"
#include "report/metrics.hpp"

namespace softik::report {

// One scene's run in a nightly.
// The scene's [published] numbers beside this run's, one line per published quantity.
std::vector<std::string> published_comparison(const RunSummary& s);

struct NightlyRun {
  std::string scene;        // output name (runs/<scene>)
  std::string source;       // scene file as given
  std::string title;
  std::string status;       // "pass" | "fail" | "error"
  int exit_code = 0;        // the child's exit code; -N when killed by signal N
  std::string message;      // why it failed ("checks failed", "exit 2: ...", "killed by signal 9")
  std::string report;       // "runs/<scene>/index.html", empty when no report was written
  std::string poster;       // "runs/<scene>/poster.png", or empty
  std::string log;          // "logs/<scene>.log"
  double seconds = 0.0;     // wall time of the child
  std::map<std::string, double> metrics;  // key metrics (key_metric_names())
  std::vector<std::string> paper;   // "mean IK error: paper 8.41e-06 mm, ours 2.74e-13 mm", ...
};

struct NightlyResult {
  std::string night;        // night id
  std::string revision, version;
  std::string shard;        // "K/N", or empty for an unsharded / merged nightly
  double seconds = 0.0;     // wall time of the whole nightly
  std::vector<NightlyRun> runs;  // sorted by scene
  int failed() const;       // runs whose status is not "pass"
};

// The metrics a nightly tracks, in table order, and how to read them.
struct KeyMetric {
  const char* key;          // "ik_mean_error_mm"
  const char* label;        // "IK mean error (mm)"
  bool higher_is_better;
  double factor;            // regression when worse than the best of earlier nights by this factor
  double floor;             // ... and by at least this much (absolute)
};
const std::vector<KeyMetric>& key_metric_names();

// Key metrics of a run summary (absent ones are left out: no simulation, no tracking metric).
std::map<std::string, double> key_metrics(const RunSummary& summary);

// A metric's values for one scene over the earlier nights (oldest first) and tonight's value.
struct Trend {
  std::string metric;
  std::vector<double> values;  // earlier nights then tonight (last)
  bool regressed = false;      // tonight is worse than the best earlier night (factor and floor)
};

// The trend of every key metric of `scene`: earlier nights (history entries whose night differs
// from `tonight`, in file order, the last `max_nights`) followed by tonight's metrics.
std::vector<Trend> scene_trends(const std::string& scene, const std::map<std::string, double>& tonight_metrics,
                                const std::vector<HistoryEntry>& history, const std::string& tonight,
                                std::size_t max_nights = 14);

// Whether `current` regressed against the earlier `previous` values of metric `m`.
bool is_regression(const KeyMetric& m, const std::vector<double>& previous, double current);

// History lines for tonight's runs.
std::vector<HistoryEntry> history_entries(const NightlyResult& result);

// nightly.json text and its parser.
std::string nightly_json(const NightlyResult& result);
Result<NightlyResult> parse_nightly_json(std::string_view text);

// The nightly index page (assets/templates/nightly.mustache), with trends from `history`.
Result<std::string> render_nightly_index(const NightlyResult& result, const std::vector<HistoryEntry>& history);

}  // namespace softik::report
