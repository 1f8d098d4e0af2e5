// Nightly results, trends, regressions and the index page.
#include "report/nightly.hpp"

#include <kainjow/mustache.hpp>

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

#include "assets/assets.hpp"
#include "report/html_report.hpp"
#include "report/svg_plot.hpp"

namespace softik::report {
namespace {
using kainjow::mustache::data;
using kainjow::mustache::mustache;
using nlohmann::json;

data cells(std::initializer_list<std::pair<const char*, std::string>> kv) {
  data d;
  for (const auto& [k, v] : kv) d.set(k, v);
  return d;
}

}  // namespace

int NightlyResult::failed() const {
  return static_cast<int>(std::count_if(runs.begin(), runs.end(), [](const NightlyRun& r) { return r.status != "pass"; }));
}

const std::vector<KeyMetric>& key_metric_names() {
  static const std::vector<KeyMetric> k = {
      {"ik_mean_error_mm", "IK mean error (mm)", false, 1.25, 1e-9},
      {"ik_max_error_mm", "IK max error (mm)", false, 1.25, 1e-9},
      {"converged_pct", "converged (%)", true, 1.0, 0.5},
      {"ms_per_point", "IK time per point (ms)", false, 1.5, 0.05},
      {"tracking_steady_max_error_pct", "max tracking error, 2nd half (%)", false, 1.25, 0.01},
      {"total_seconds", "run time (s)", false, 1.5, 0.5},
  };
  return k;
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

bool is_regression(const KeyMetric& m, const std::vector<double>& previous, double current) {
  if (previous.empty() || !std::isfinite(current)) return false;
  if (m.higher_is_better) {
    const double best = *std::max_element(previous.begin(), previous.end());
    return current < best - m.floor;
  }
  const double best = *std::min_element(previous.begin(), previous.end());
  return current > best * m.factor && current - best > m.floor;
}

std::vector<Trend> scene_trends(const std::string& scene, const std::map<std::string, double>& tonight_metrics,
                                const std::vector<HistoryEntry>& history, const std::string& tonight,
                                std::size_t max_nights) {
  // Earlier nights of this scene, oldest first (the last entry per night counts)
  std::vector<const HistoryEntry*> earlier;
  for (const auto& e : history) {
    if (e.scene != scene || e.night == tonight) continue;
    if (!earlier.empty() && earlier.back()->night == e.night) earlier.back() = &e;
    else earlier.push_back(&e);
  }
  if (earlier.size() > max_nights) earlier.erase(earlier.begin(), earlier.end() - static_cast<long>(max_nights));
  std::vector<Trend> out;
  for (const auto& km : key_metric_names()) {
    Trend t;
    t.metric = km.key;
    std::vector<double> previous;
    for (const auto* e : earlier) {
      const auto it = e->metrics.find(km.key);
      const double v = it == e->metrics.end() ? NAN : it->second;
      t.values.push_back(v);
      if (std::isfinite(v)) previous.push_back(v);
    }
    const auto it = tonight_metrics.find(km.key);
    const double now = it == tonight_metrics.end() ? NAN : it->second;
    t.values.push_back(now);
    t.regressed = is_regression(km, previous, now);
    out.push_back(std::move(t));
  }
  return out;
}

std::vector<HistoryEntry> history_entries(const NightlyResult& r) {
  std::vector<HistoryEntry> out;
  for (const auto& run : r.runs) out.push_back({r.night, run.scene, run.status, r.revision, run.metrics});
  return out;
}

std::string nightly_json(const NightlyResult& r) {
  json j;
  j["night"] = r.night;
  j["revision"] = r.revision;
  j["version"] = r.version;
  j["shard"] = r.shard;
  j["seconds"] = r.seconds;
  json runs = json::array();
  for (const auto& x : r.runs) {
    json m = json::object();
    for (const auto& [k, v] : x.metrics) m[k] = v;
    runs.push_back({{"scene", x.scene}, {"source", x.source}, {"title", x.title}, {"status", x.status},
                    {"exit_code", x.exit_code}, {"message", x.message}, {"report", x.report},
                    {"poster", x.poster}, {"log", x.log}, {"seconds", x.seconds}, {"metrics", m},
                    {"paper", x.paper}});
  }
  j["runs"] = runs;
  return j.dump(2) + "\n";
}

Result<NightlyResult> parse_nightly_json(std::string_view text) {
  try {
    const json j = json::parse(text);
    NightlyResult r;
    r.night = j.at("night").get<std::string>();
    r.revision = j.value("revision", "");
    r.version = j.value("version", "");
    r.shard = j.value("shard", "");
    r.seconds = j.value("seconds", 0.0);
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
      r.runs.push_back(std::move(run));
    }
    return r;
  } catch (const std::exception& e) {
    return invalid_input(std::string("nightly.json: ") + e.what());
  }
}

Result<std::string> render_nightly_index(const NightlyResult& r, const std::vector<HistoryEntry>& history) {
  const auto text = assets::find("assets/templates/nightly.mustache");
  if (!text) return runtime_error("report template assets/templates/nightly.mustache is not embedded");
  mustache tmpl{std::string(*text)};
  if (!tmpl.is_valid()) return runtime_error("nightly.mustache: " + tmpl.error_message());

  data d;
  const int failed = r.failed();
  d.set("night", r.night);
  d.set("version", r.version);
  d.set("revision", r.revision);
  d.set("shard", r.shard);
  d.set("has_shard", !r.shard.empty());
  d.set("passed", failed == 0);
  d.set("badge", failed == 0 ? "PASS" : "FAIL");
  d.set("summary", std::to_string(r.runs.size() - failed) + " of " + std::to_string(r.runs.size()) +
                       " runs passed");
  d.set("seconds", format_number(r.seconds));
  // Header of the metric columns
  data heads(data::type::list);
  for (const auto& km : key_metric_names()) heads.push_back(cells({{"label", km.label}}));
  d.set("metric_heads", heads);
  // One row per run, with tonight's values and trends
  data rows(data::type::list);
  int regressions = 0;
  for (const auto& run : r.runs) {
    data row;
    row.set("scene", run.scene);
    row.set("title", run.title);
    row.set("status", run.status);
    row.set("badge", run.status == "pass" ? "pass" : run.status == "fail" ? "fail" : "error");
    row.set("is_pass", run.status == "pass");
    row.set("message", run.message);
    row.set("has_report", is_safe_relative_path(run.report));
    row.set("report", run.report);
    row.set("has_poster", is_safe_relative_path(run.poster));
    row.set("poster", run.poster);
    row.set("has_log", is_safe_relative_path(run.log));
    row.set("log", run.log);
    row.set("seconds", format_number(run.seconds));
    data paper(data::type::list);
    for (const auto& line : run.paper) {
      data l;
      l.set("text", line);
      paper.push_back(l);
    }
    row.set("paper", paper);
    const auto trends = scene_trends(run.scene, run.metrics, history, r.night);
    data mcells(data::type::list);
    bool any_regressed = false;
    for (std::size_t i = 0; i < trends.size(); ++i) {
      const auto& t = trends[i];
      const double now = t.values.back();
      data c;
      c.set("value", std::isfinite(now) ? format_number(now) : std::string("—"));
      c.set("regressed", t.regressed);
      c.set("nights", std::to_string(t.values.size()));
      const bool has_trend = std::count_if(t.values.begin(), t.values.end(), [](double v) { return std::isfinite(v); }) > 1;
      c.set("has_trend", has_trend);
      c.set("spark", has_trend ? svg_sparkline(t.values, t.regressed) : std::string());
      any_regressed = any_regressed || t.regressed;
      regressions += t.regressed ? 1 : 0;
      mcells.push_back(c);
    }
    row.set("metrics", mcells);
    row.set("regressed", any_regressed);
    rows.push_back(row);
  }
  d.set("runs", rows);
  d.set("regressions", std::to_string(regressions));
  d.set("has_regressions", regressions > 0);
  std::string html = tmpl.render(d);
  if (!tmpl.is_valid()) return runtime_error("nightly.mustache: " + tmpl.error_message());
  return html;
}

}  // namespace softik::report
