// Nightly results, trends, regression detection, nightly.json and junit.xml.
// Sections: [metrics] [statistics] [trends] [labels] [json] [junit]
#include "report/nightly.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include <nlohmann/json.hpp>

#include "report/junit.hpp"

namespace softik::report {
namespace {
using nlohmann::json;
}  // namespace

// [metrics] ---------------------------------------------------------------------------------

int NightlyResult::failed() const {
  return static_cast<int>(std::count_if(runs.begin(), runs.end(),
                                        [](const NightlyRun& r) { return r.status != "pass"; }));
}

int NightlyResult::regressions() const {
  int n = 0;
  for (const auto& r : runs) n += static_cast<int>(r.regressions.size());
  return n;
}

int NightlyResult::exit_code() const {
  return failed() > 0 || (fail_on_regression && regressions() > 0) ? 1 : 0;
}

const std::vector<KeyMetric>& key_metric_names() {
  static const std::vector<KeyMetric> k = {
      {"ik_mean_error_mm", "IK mean error (mm)", false, false, 1.25, 1e-9},
      {"ik_max_error_mm", "IK max error (mm)", false, false, 1.25, 1e-9},
      {"converged_pct", "converged (%)", true, false, 1.0, 0.5},
      {"ms_per_point", "IK time per point (ms)", false, true, 1.5, 0.05},
      {"tracking_steady_max_error_pct", "max tracking error, 2nd half (%)", false, false, 1.25,
       0.01},
      {"total_seconds", "run time (s)", false, true, 1.5, 0.5},
  };
  return k;
}

const KeyMetric* find_key_metric(std::string_view key) {
  for (const auto& m : key_metric_names())
    if (key == m.key) return &m;
  return nullptr;
}

std::map<std::string, double> key_metrics(const RunSummary& s) {
  std::map<std::string, double> m;
  const auto& x = s.metrics;
  auto put = [&](const char* k, double v) {
    if (std::isfinite(v)) m[k] = v;
  };
  if (x.ik.points > 0) {
    put("ik_mean_error_mm", x.ik.mean_error_mm);
    put("ik_max_error_mm", x.ik.max_error_mm);
    put("converged_pct", x.ik.converged_pct);
    put("ms_per_point", x.ik.mean_solve_ms);
  }
  if (x.sim) put("tracking_steady_max_error_pct", x.sim->steady_max_error_pct);
  put("total_seconds", x.total_seconds);
  return m;
}

std::vector<std::string> published_comparison(const RunSummary& s) {
  std::vector<std::string> out;
  for (const PublishedComparison& c : compare_with_published(s.published, s.metrics))
    out.push_back(c.quantity + ": paper " + format_number(c.paper) + " " + c.unit + ", ours " +
                  (c.ours ? format_number(*c.ours) + " " + c.unit : std::string("not measured")));
  return out;
}

// [statistics] ------------------------------------------------------------------------------

double median(std::vector<double> v) {
  std::erase_if(v, [](double x) { return !std::isfinite(x); });
  if (v.empty()) return NAN;
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(mid), v.end());
  const double hi = v[mid];
  if (v.size() % 2 == 1) return hi;
  const double lo = *std::max_element(v.begin(), v.begin() + static_cast<long>(mid));
  return 0.5 * (lo + hi);
}

double median_absolute_deviation(const std::vector<double>& v) {
  const double m = median(v);
  if (!std::isfinite(m)) return NAN;
  std::vector<double> dev;
  for (double x : v)
    if (std::isfinite(x)) dev.push_back(std::abs(x - m));
  return median(dev);
}

// [trends] ----------------------------------------------------------------------------------
namespace {

std::string revision_and_night(const NightPoint& p) {
  return (p.revision.empty() ? std::string("?") : p.revision.substr(0, 12)) + " (" + p.night + ")";
}

Regression make_regression(const KeyMetric& m, double from, double to, const NightPoint& before,
                           const NightPoint& after) {
  Regression r;
  r.metric = m.key;
  r.from = from, r.to = to;
  r.ratio = from != 0.0 ? to / from : std::numeric_limits<double>::infinity();
  r.from_night = before.night, r.from_revision = before.revision;
  r.to_night = after.night, r.to_revision = after.revision;
  const std::string change =
      m.higher_is_better ? format_number(to - from) : format_number(r.ratio) + "x";
  r.text = std::string(m.label) + " " + format_number(from) + " -> " + format_number(to) + " (" +
           change + ") between " + revision_and_night(before) + " and " + revision_and_night(after);
  return r;
}

// Accuracy: tonight against the best earlier night, worse by the factor and the floor.
void judge_accuracy(const KeyMetric& m, Trend& t) {
  const NightPoint& now = t.points.back();
  const NightPoint* best = nullptr;
  for (std::size_t i = 0; i + 1 < t.points.size(); ++i) {
    const NightPoint& p = t.points[i];
    if (!std::isfinite(p.value)) continue;
    if (!best || (m.higher_is_better ? p.value > best->value : p.value < best->value)) best = &p;
  }
  if (!best) {
    t.note = "no earlier night to compare with";
    return;
  }
  if (!std::isfinite(now.value)) {
    t.note = "not measured tonight";
    return;
  }
  t.judged = true;
  t.center = best->value;
  if (m.higher_is_better) {
    t.band_lo = best->value - m.floor;
    t.band_hi = std::numeric_limits<double>::infinity();
    t.regressed = now.value < t.band_lo;
  } else {
    t.band_lo = -std::numeric_limits<double>::infinity();
    t.band_hi = std::max(best->value * m.factor, best->value + m.floor);
    t.regressed = now.value > t.band_hi;
  }
  if (t.regressed) t.regression = make_regression(m, best->value, now.value, *best, now);
}

// Timing: the median of the recent nights against the baseline's median and noise band.
void judge_timing(const KeyMetric& m, Trend& t, const RegressionPolicy& policy) {
  std::vector<std::size_t> finite;  // indices of measured nights
  for (std::size_t i = 0; i < t.points.size(); ++i)
    if (std::isfinite(t.points[i].value)) finite.push_back(i);
  if (!std::isfinite(t.points.back().value)) {
    t.note = "not measured tonight";
    return;
  }
  const std::size_t recent = std::min(policy.recent, finite.size());
  const std::size_t baseline_n = finite.size() - recent;
  std::vector<double> base, rec;
  for (std::size_t j = 0; j < baseline_n; ++j) base.push_back(t.points[finite[j]].value);
  for (std::size_t j = baseline_n; j < finite.size(); ++j) rec.push_back(t.points[finite[j]].value);
  const double med = median(base);
  if (baseline_n < policy.min_baseline) {
    t.note = "needs " + std::to_string(policy.min_baseline + policy.recent) +
             " nights to judge, has " + std::to_string(finite.size());
    return;
  }
  const double sigma = 1.4826 * median_absolute_deviation(base);
  const double half = std::max({policy.mad_k * sigma, (m.factor - 1.0) * std::abs(med), m.floor});
  t.judged = true;
  t.center = med;
  t.band_lo = med - half, t.band_hi = med + half;
  const double recent_median = median(rec);
  auto outside = [&](double v) { return m.higher_is_better ? v < t.band_lo : v > t.band_hi; };
  // Every recent night outside the band: fewer consecutive slow nights are machine load
  t.regressed = rec.size() == policy.recent && std::all_of(rec.begin(), rec.end(), outside);
  if (!t.regressed) return;
  // The step: the first recent night outside the band, and the night before it.
  std::size_t step = finite[baseline_n];
  for (std::size_t j = baseline_n; j < finite.size(); ++j)
    if (outside(t.points[finite[j]].value)) {
      step = finite[j];
      break;
    }
  std::size_t before = finite.front();
  for (std::size_t i : finite)
    if (i < step) before = i;
  t.regression = make_regression(m, med, recent_median, t.points[before], t.points[step]);
}

}  // namespace

Trend judge_trend(const KeyMetric& m, std::vector<NightPoint> points,
                  const RegressionPolicy& policy) {
  Trend t;
  t.metric = m.key;
  t.points = std::move(points);
  if (t.points.empty()) return t;
  if (m.timing)
    judge_timing(m, t, policy);
  else
    judge_accuracy(m, t);
  return t;
}

std::vector<Trend> scene_trends(const std::string& scene,
                                const std::map<std::string, double>& tonight_metrics,
                                const std::vector<HistoryEntry>& history,
                                const std::string& tonight, const std::string& tonight_revision,
                                const RegressionPolicy& policy) {
  // Earlier nights of this scene, oldest first (the last entry per night counts)
  std::vector<const HistoryEntry*> earlier;
  std::map<std::string, std::size_t> index_of_night;
  for (const auto& e : history) {
    if (e.scene != scene || e.night == tonight) continue;
    const auto it = index_of_night.find(e.night);
    if (it != index_of_night.end()) {
      earlier[it->second] = &e;
      continue;
    }
    index_of_night[e.night] = earlier.size();
    earlier.push_back(&e);
  }
  if (earlier.size() > policy.window)
    earlier.erase(earlier.begin(), earlier.end() - static_cast<long>(policy.window));
  std::vector<Trend> out;
  for (const auto& km : key_metric_names()) {
    std::vector<NightPoint> points;
    for (const auto* e : earlier) {
      const auto it = e->metrics.find(km.key);
      points.push_back({e->night, e->revision, it == e->metrics.end() ? NAN : it->second});
    }
    const auto it = tonight_metrics.find(km.key);
    points.push_back({tonight, tonight_revision, it == tonight_metrics.end() ? NAN : it->second});
    out.push_back(judge_trend(km, std::move(points), policy));
  }
  return out;
}

void detect_regressions(NightlyResult& r, const std::vector<HistoryEntry>& history,
                        const RegressionPolicy& policy) {
  for (auto& run : r.runs) {
    run.regressions.clear();
    if (run.status == "error") continue;  // nothing measured
    for (const Trend& t :
         scene_trends(run.scene, run.metrics, history, r.night, r.revision, policy))
      if (t.regression) run.regressions.push_back(*t.regression);
  }
}

std::vector<HistoryEntry> history_entries(const NightlyResult& r) {
  std::vector<HistoryEntry> out;
  for (const auto& run : r.runs)
    out.push_back({r.night, run.scene, run.status, r.revision, run.metrics});
  return out;
}

// [labels] ----------------------------------------------------------------------------------

std::string night_folder(const std::string& label) {
  std::string out;
  for (char c : label) {
    const auto u = static_cast<unsigned char>(c);
    out += std::isalnum(u) || c == '.' || c == '_' || c == '-' ? c : '-';
  }
  if (out.empty() || out.front() == '.') out.insert(out.begin(), 'n');
  return out;
}

bool is_valid_night_label(const std::string& label) {
  if (label.empty() || label.size() > 64 ||
      !std::isalnum(static_cast<unsigned char>(label.front())))
    return false;
  return std::all_of(label.begin(), label.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == ':' ||
           c == '+' || c == '-';
  });
}

// [json] ------------------------------------------------------------------------------------
namespace {

json number_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
double number_from(const json& j, const char* key) {
  return j.contains(key) && j.at(key).is_number() ? j.at(key).get<double>() : NAN;
}

}  // namespace

std::string nightly_json(const NightlyResult& r) {
  json j;
  j["night"] = r.night;
  j["folder"] = r.folder;
  j["revision"] = r.revision;
  j["version"] = r.version;
  j["shard"] = r.shard;
  j["seconds"] = r.seconds;
  j["fail_on_regression"] = r.fail_on_regression;
  j["passed"] = r.failed() == 0;
  j["regressions"] = r.regressions();
  j["exit_code"] = r.exit_code();
  json scenes = json::array();
  for (const auto& s : r.scenes) scenes.push_back({{"source", s.source}, {"name", s.name}});
  j["scenes"] = scenes;
  j["missing_shards"] = r.missing_shards;
  j["notes"] = r.notes;
  auto text_or_null = [](const std::string& t) { return t.empty() ? json(nullptr) : json(t); };
  json runs = json::array();
  for (const auto& x : r.runs) {
    json m = json::object();
    for (const auto& [k, v] : x.metrics) m[k] = v;
    json regs = json::array();
    for (const auto& g : x.regressions)
      regs.push_back({{"metric", g.metric},
                      {"from", g.from},
                      {"to", g.to},
                      {"ratio", number_or_null(g.ratio)},
                      {"from_night", g.from_night},
                      {"from_revision", g.from_revision},
                      {"to_night", g.to_night},
                      {"to_revision", g.to_revision},
                      {"text", g.text}});
    json golden = nullptr;
    if (x.golden.compared)
      golden = {{"images", x.golden.images},
                {"failing", x.golden.failing},
                {"diff_page", x.golden.diff_page},
                {"golden_dir", x.golden.golden_dir}};
    runs.push_back({{"scene", x.scene},
                    {"source", x.source},
                    {"title", x.title},
                    {"status", x.status},
                    {"exit_code", x.exit_code},
                    {"message", x.message},
                    {"report", x.report},
                    {"poster", x.poster},
                    {"log", x.log},
                    {"seconds", x.seconds},
                    {"metrics", m},
                    {"paper", x.paper},
                    {"golden", golden},
                    {"workspace", text_or_null(x.workspace.report)},
                    {"workspace_log", text_or_null(x.workspace.log)},
                    {"workspace_error", text_or_null(x.workspace.error)},
                    {"workspace_image", text_or_null(x.workspace.image)},
                    {"regressions", regs}});
  }
  j["runs"] = runs;
  return j.dump(2) + "\n";
}

Result<NightlyResult> parse_nightly_json(std::string_view text) {
  try {
    const json j = json::parse(text);
    NightlyResult r;
    r.night = j.at("night").get<std::string>();
    r.folder = j.value("folder", night_folder(r.night));
    r.revision = j.value("revision", "");
    r.version = j.value("version", "");
    r.shard = j.value("shard", "");
    r.seconds = j.value("seconds", 0.0);
    r.fail_on_regression = j.value("fail_on_regression", false);
    if (j.contains("scenes"))
      for (const auto& s : j.at("scenes"))
        r.scenes.push_back({s.at("source").get<std::string>(), s.at("name").get<std::string>()});
    if (j.contains("missing_shards"))
      r.missing_shards = j.at("missing_shards").get<std::vector<std::string>>();
    if (j.contains("notes")) r.notes = j.at("notes").get<std::vector<std::string>>();
    for (const auto& x : j.at("runs")) {
      NightlyRun run;
      run.scene = x.at("scene").get<std::string>();
      run.source = x.value("source", "");
      run.title = x.value("title", "");
      run.status = x.at("status").get<std::string>();
      run.exit_code = x.value("exit_code", 0);
      run.message = x.value("message", "");
      run.report = x.value("report", "");
      run.poster = x.value("poster", "");
      run.log = x.value("log", "");
      run.seconds = x.value("seconds", 0.0);
      if (x.contains("paper"))
        for (const auto& line : x.at("paper")) run.paper.push_back(line.get<std::string>());
      for (const auto& [k, v] : x.at("metrics").items())
        if (v.is_number()) run.metrics[k] = v.get<double>();
      if (x.contains("golden") && x.at("golden").is_object()) {
        const json& g = x.at("golden");
        run.golden = {true, g.value("images", 0), g.value("failing", 0), g.value("diff_page", ""),
                      g.value("golden_dir", "")};
      }
      auto text_of = [&](const char* key) {
        return x.contains(key) && x.at(key).is_string() ? x.at(key).get<std::string>()
                                                        : std::string();
      };
      run.workspace = {text_of("workspace"), text_of("workspace_log"), text_of("workspace_error"),
                       text_of("workspace_image")};
      if (x.contains("regressions"))
        for (const auto& g : x.at("regressions"))
          run.regressions.push_back(
              {g.at("metric").get<std::string>(), number_from(g, "from"), number_from(g, "to"),
               number_from(g, "ratio"), g.value("from_night", ""), g.value("from_revision", ""),
               g.value("to_night", ""), g.value("to_revision", ""), g.value("text", "")});
      r.runs.push_back(std::move(run));
    }
    return r;
  } catch (const std::exception& e) {
    return invalid_input(std::string("nightly.json: ") + e.what());
  }
}

// [junit] -----------------------------------------------------------------------------------

std::string nightly_junit(const NightlyResult& r) {
  JunitSuite suite;
  suite.name = "softik nightly " + r.night;
  suite.seconds = r.seconds;
  for (const auto& run : r.runs) {
    JunitCase c;
    c.name = run.scene;
    c.classname = "softik.nightly";
    c.seconds = run.seconds;
    using O = JunitCase::Outcome;
    if (run.status == "error") {
      c.outcome = O::Error;
      c.type = run.exit_code < 0                        ? "killed"
               : run.message.rfind("timed out", 0) == 0 ? "timeout"
                                                        : "error";
      c.message = run.message;
    } else if (run.status == "fail") {
      c.outcome = O::Failure;
      c.type = "checks";
      c.message = run.message.empty() ? "checks failed" : run.message;
    } else if (run.status == "visual") {
      c.outcome = O::Failure;
      c.type = "visual regression";
      c.message = run.message;
    } else if (r.fail_on_regression && !run.regressions.empty()) {
      c.outcome = O::Failure;
      c.type = "metric regression";
      c.message = run.regressions.front().text;
    }
    for (const auto& g : run.regressions) c.details += g.text + "\n";
    std::string out =
        "source: " + run.source + "\nreport: " + run.report + "\nlog: " + run.log + "\n";
    for (const auto& [k, v] : run.metrics) out += k + " = " + format_number(v) + "\n";
    for (const auto& g : run.regressions) out += "regression: " + g.text + "\n";
    if (!run.workspace.report.empty())
      out += "workspace: " + run.workspace.report + "\n";
    else if (!run.workspace.error.empty())
      out += "workspace: failed (" + run.workspace.error + "), see " + run.workspace.log + "\n";
    if (run.golden.compared)
      out += "golden frames: " + std::to_string(run.golden.failing) + " of " +
             std::to_string(run.golden.images) + " failing; diff page " + run.golden.diff_page +
             "\n";
    c.system_out = out;
    suite.cases.push_back(std::move(c));
  }
  return junit_xml(suite);
}

}  // namespace softik::report
