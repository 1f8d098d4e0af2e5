// The nightly index page, the per-metric history pages and their SVG trend charts.
// Sections: [chart] [index] [history pages]
#include "report/nightly_page.hpp"

#include <kainjow/mustache.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "assets/assets.hpp"
#include "report/html_report.hpp"
#include "report/svg_plot.hpp"

namespace softik::report {
namespace {
using kainjow::mustache::data;
using kainjow::mustache::mustache;

std::string px(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", v);
  return buf;
}

// A night label shortened for an axis: "2026-12-13T..." -> "12-13", else its last 8 characters.
std::string short_night(const std::string& night) {
  if (night.size() >= 10 && night[4] == '-' && night[7] == '-') return night.substr(5, 5);
  return night.size() > 8 ? night.substr(night.size() - 8) : night;
}

data text_list(const std::vector<std::string>& lines) {
  data l(data::type::list);
  for (const auto& s : lines) {
    data d;
    d.set("text", s);
    l.push_back(d);
  }
  return l;
}

Result<mustache> load_template(const char* path) {
  const auto text = assets::find(path);
  if (!text) return runtime_error(std::string("report template ") + path + " is not embedded");
  mustache tmpl{std::string(*text)};
  if (!tmpl.is_valid()) return runtime_error(std::string(path) + ": " + tmpl.error_message());
  return tmpl;
}

const char* status_label(const std::string& status) {
  if (status == "pass") return "pass";
  if (status == "fail") return "checks failed";
  if (status == "visual") return "visual regression";
  return "error";
}

}  // namespace

// [chart] -----------------------------------------------------------------------------------

std::string svg_trend(const KeyMetric& m, const Trend& t, int width, int height, bool large,
                      const std::vector<std::string>& point_links) {
  const double left = large ? 70 : 48, right = large ? 12 : 6, top = large ? 10 : 6,
               bottom = large ? 30 : 14;
  const double pw = width - left - right, ph = height - top - bottom;
  // Value range: the points and the finite parts of the band
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  for (const auto& p : t.points)
    if (std::isfinite(p.value)) lo = std::min(lo, p.value), hi = std::max(hi, p.value);
  if (lo > hi) lo = 0.0, hi = 1.0;
  if (std::isfinite(t.band_lo)) lo = std::min(lo, t.band_lo);
  if (std::isfinite(t.band_hi)) hi = std::max(hi, t.band_hi);
  if (hi - lo <= 1e-12 * std::max(1.0, std::abs(hi))) {
    const double pad = std::max(std::abs(hi) * 0.05, 1e-12);
    lo -= pad, hi += pad;
  }
  const double span = hi - lo;
  lo -= 0.08 * span, hi += 0.08 * span;
  const std::size_t n = t.points.size();
  auto x_of = [&](std::size_t i) {
    return n <= 1 ? left + pw / 2 : left + pw * static_cast<double>(i) / static_cast<double>(n - 1);
  };
  auto y_of = [&](double v) { return top + ph - (v - lo) / (hi - lo) * ph; };

  std::ostringstream o;
  const std::string label = std::string(m.label) + (t.regressed ? ": regression" : "");
  o << "<svg class=\"trend" << (large ? " large" : "") << (t.regressed ? " regressed" : "")
    << "\" xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 " << width << ' ' << height
    << "\" width=\"" << width << "\" height=\"" << height << "\" role=\"img\" aria-label=\""
    << xml_escape(label) << "\">";
  o << "<title>" << xml_escape(label + " over " + std::to_string(n) + " nights") << "</title>";
  // Noise band (timing) or the accepted range (accuracy)
  if (t.judged) {
    const double b0 = y_of(std::min(hi, std::isfinite(t.band_hi) ? t.band_hi : hi));
    const double b1 = y_of(std::max(lo, std::isfinite(t.band_lo) ? t.band_lo : lo));
    o << "<rect class=\"band\" x=\"" << px(left) << "\" y=\"" << px(b0) << "\" width=\"" << px(pw)
      << "\" height=\"" << px(std::max(0.0, b1 - b0)) << "\"><title>"
      << xml_escape(
             std::string(m.timing ? "noise band (median ± max(4 robust sigma, 50 %, floor))"
                                  : "not a regression") +
             ": " + (std::isfinite(t.band_lo) ? format_number(t.band_lo) : std::string("-inf")) +
             " … " + (std::isfinite(t.band_hi) ? format_number(t.band_hi) : std::string("+inf")))
      << "</title></rect>";
  }
  // Axes: y with values, x with nights
  o << "<g class=\"axis\"><path d=\"M" << px(left) << ' ' << px(top) << " V" << px(top + ph) << " H"
    << px(left + pw) << "\"/>";
  // Compact: the lowest and highest value; large: five even ticks
  const int yticks = large ? 5 : 2;
  for (int k = 0; k < yticks; ++k) {
    const double v =
        large ? lo + (hi - lo) * k / (yticks - 1) : (k == 0 ? lo + 0.08 * span : hi - 0.08 * span);
    const double y = y_of(v);
    o << "<text x=\"" << px(left - 3) << "\" y=\"" << px(y + 3) << "\" text-anchor=\"end\">"
      << xml_escape(format_number(v)) << "</text>";
    if (large)
      o << "<path class=\"grid\" d=\"M" << px(left) << ' ' << px(y) << " H" << px(left + pw)
        << "\"/>";
  }
  std::vector<std::size_t> labelled;
  const std::size_t step =
      large ? std::max<std::size_t>(1, (n + 7) / 8) : std::max<std::size_t>(1, n - 1);
  for (std::size_t i = 0; i < n; i += step) labelled.push_back(i);
  if (n > 1 && labelled.back() != n - 1) {
    if (n - 1 - labelled.back() < step / 2 + 1 && labelled.size() > 1)
      labelled.back() = n - 1;
    else
      labelled.push_back(n - 1);
  }
  for (std::size_t j : labelled)
    o << "<text x=\"" << px(x_of(j)) << "\" y=\"" << px(top + ph + (large ? 14 : 11))
      << "\" text-anchor=\""
      << (n <= 1       ? "middle"
          : j == 0     ? "start"
          : j == n - 1 ? "end"
                       : "middle")
      << "\">" << xml_escape(short_night(t.points[j].night)) << "</text>";
  if (large)
    o << "<text x=\"" << px(left + pw / 2) << "\" y=\"" << px(height - 3)
      << "\" text-anchor=\"middle\">night</text>";
  o << "</g>";
  // The series and one point per night
  o << "<path class=\"line\" d=\"";
  bool pen = false;
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(t.points[i].value)) {
      pen = false;
      continue;
    }
    o << (pen ? 'L' : 'M') << px(x_of(i)) << ' ' << px(y_of(t.points[i].value)) << ' ';
    pen = true;
  }
  o << "\"/>";
  for (std::size_t i = 0; i < n; ++i) {
    const NightPoint& p = t.points[i];
    if (!std::isfinite(p.value)) continue;
    const bool tonight = i + 1 == n;
    const std::string tip = "night " + p.night + "\nrevision " +
                            (p.revision.empty() ? "unknown" : p.revision) + "\n" + m.label + ": " +
                            format_number(p.value) + (tonight && t.regressed ? "\nregression" : "");
    const bool link = large && i < point_links.size() && !point_links[i].empty();
    if (link) o << "<a href=\"" << xml_escape(point_links[i]) << "\">";
    o << "<circle class=\"pt" << (tonight ? " tonight" : "")
      << (tonight && t.regressed ? " regressed" : "") << "\" cx=\"" << px(x_of(i)) << "\" cy=\""
      << px(y_of(p.value)) << "\" r=\"" << (large ? 4 : (tonight ? 3 : 2.2)) << "\"><title>"
      << xml_escape(tip) << "</title></circle>";
    if (link) o << "</a>";
  }
  o << "</svg>";
  return o.str();
}

std::string history_page_path(const std::string& scene, const std::string& metric) {
  return "history/" + scene + "/" + metric + ".html";
}

std::string nightly_stylesheet() {
  const auto css = assets::find("assets/nightly.css");
  return css ? std::string(*css) : std::string();
}

// [index] -----------------------------------------------------------------------------------

Result<std::string> render_nightly_index(const NightlyResult& r,
                                         const std::vector<HistoryEntry>& history,
                                         const RegressionPolicy& policy) {
  auto tmpl_r = load_template("assets/templates/nightly.mustache");
  if (!tmpl_r.ok()) return tmpl_r.error();
  mustache tmpl = std::move(tmpl_r).value();

  data d;
  const int failed = r.failed(), regressions = r.regressions();
  d.set("night", r.night);
  d.set("version", r.version);
  d.set("revision", r.revision);
  d.set("shard", r.shard);
  d.set("has_shard", !r.shard.empty());
  d.set("badge_class", failed > 0 ? "fail" : regressions > 0 ? "warn" : "pass");
  d.set("badge", failed > 0 ? "FAIL" : regressions > 0 ? "REGRESSION" : "PASS");
  d.set("summary", std::to_string(r.runs.size() - failed) + " of " + std::to_string(r.runs.size()) +
                       " runs passed");
  d.set("seconds", format_number(r.seconds));
  d.set("policy",
        "Timing metrics regress when each of the last " + std::to_string(policy.recent) +
            " nights lies outside the noise band: the median of up to " +
            std::to_string(policy.window) + " earlier nights ± max(" + format_number(policy.mad_k) +
            " × 1.4826 × MAD, 50 %, a floor); accuracy metrics against the best earlier night");
  d.set("exit_rule", r.fail_on_regression
                         ? "--fail-on-regression: a regression fails the nightly (exit 1)"
                         : "regressions are reported; add --fail-on-regression to fail on them");
  d.set("notes", text_list(r.notes));
  d.set("missing_shards", text_list(r.missing_shards));
  d.set("has_missing_shards", !r.missing_shards.empty());
  data heads(data::type::list);
  for (const auto& km : key_metric_names()) {
    data h;
    h.set("label", km.label);
    h.set("kind", km.timing ? "timing" : "accuracy");
    heads.push_back(h);
  }
  d.set("metric_heads", heads);
  // Regressions, one line each
  data regs(data::type::list);
  for (const auto& run : r.runs)
    for (const auto& g : run.regressions) {
      data x;
      x.set("scene", run.scene);
      x.set("text", g.text);
      x.set("history", history_page_path(run.scene, g.metric));
      regs.push_back(x);
    }
  d.set("regression_list", regs);
  d.set("regressions", std::to_string(regressions));
  d.set("has_regressions", regressions > 0);
  // One row per run
  data rows(data::type::list);
  for (const auto& run : r.runs) {
    data row;
    row.set("scene", run.scene);
    row.set("title", run.title);
    row.set("source", run.source);
    row.set("status", run.status);
    row.set("status_label", status_label(run.status));
    row.set("badge", run.status == "pass" ? "pass" : run.status == "visual" ? "warn" : "fail");
    row.set("is_pass", run.status == "pass");
    row.set("message", run.message);
    row.set("has_report", is_safe_relative_path(run.report));
    row.set("report", run.report);
    row.set("has_poster", is_safe_relative_path(run.poster));
    row.set("poster", run.poster);
    row.set("has_log", is_safe_relative_path(run.log));
    row.set("log", run.log);
    row.set("seconds", format_number(run.seconds));
    row.set("has_diff_page", run.golden.compared && is_safe_relative_path(run.golden.diff_page));
    row.set("diff_page", run.golden.diff_page);
    row.set("golden", run.golden.compared ? std::to_string(run.golden.failing) + " of " +
                                                std::to_string(run.golden.images) + " frames differ"
                                          : std::string());
    row.set("has_golden", run.golden.compared);
    // The workspace report: a link and its picture, or why it is missing (never the verdict)
    const NightlyWorkspace& ws = run.workspace;
    const bool has_workspace = is_safe_relative_path(ws.report);
    row.set("has_workspace", has_workspace);
    row.set("workspace", ws.report);
    row.set("has_workspace_image", has_workspace && is_safe_relative_path(ws.image));
    row.set("workspace_image", ws.image);
    row.set("workspace_failed", !has_workspace && ws.requested());
    row.set("workspace_error", ws.error.empty() ? std::string("no report") : ws.error);
    row.set("has_workspace_log", is_safe_relative_path(ws.log));
    row.set("workspace_log", ws.log);
    row.set("paper", text_list(run.paper));
    row.set("has_paper", !run.paper.empty());
    const auto trends = scene_trends(run.scene, run.metrics, history, r.night, r.revision, policy);
    data cells(data::type::list);
    bool any = false;
    for (std::size_t i = 0; i < trends.size(); ++i) {
      const Trend& t = trends[i];
      const KeyMetric& km = key_metric_names()[i];
      const double now = t.points.back().value;
      const bool regressed = std::any_of(run.regressions.begin(), run.regressions.end(),
                                         [&](const Regression& g) { return g.metric == km.key; });
      data c;
      c.set("label", km.label);
      c.set("value", std::isfinite(now) ? format_number(now) : std::string("—"));
      c.set("regressed", regressed);
      c.set("note", t.note);
      const auto finite = std::count_if(t.points.begin(), t.points.end(),
                                        [](const NightPoint& p) { return std::isfinite(p.value); });
      c.set("has_trend", finite > 1);
      c.set("chart", finite > 1 ? svg_trend(km, t, 132, 62, false) : std::string());
      c.set("history", history_page_path(run.scene, km.key));
      c.set("has_history", std::isfinite(now));
      any = any || regressed;
      cells.push_back(c);
    }
    row.set("metrics", cells);
    row.set("regressed", any);
    rows.push_back(row);
  }
  d.set("runs", rows);
  std::string html = tmpl.render(d);
  if (!tmpl.is_valid()) return runtime_error("nightly.mustache: " + tmpl.error_message());
  return html;
}

// [history pages] ---------------------------------------------------------------------------

Result<std::vector<HistoryPage>> render_history_pages(const NightlyResult& r,
                                                      const std::vector<HistoryEntry>& history,
                                                      const std::set<std::string>& kept,
                                                      const RegressionPolicy& policy) {
  auto tmpl_r = load_template("assets/templates/nightly_history.mustache");
  if (!tmpl_r.ok()) return tmpl_r.error();
  mustache tmpl = std::move(tmpl_r).value();
  std::vector<HistoryPage> pages;
  for (const auto& run : r.runs) {
    // Every night of this scene (the last entry per night), then tonight
    std::vector<const HistoryEntry*> nights;
    for (const auto& e : history) {
      if (e.scene != run.scene || e.night == r.night) continue;
      auto it = std::find_if(nights.begin(), nights.end(),
                             [&](const HistoryEntry* x) { return x->night == e.night; });
      if (it != nights.end())
        *it = &e;
      else
        nights.push_back(&e);
    }
    const HistoryEntry tonight{r.night, run.scene, run.status, r.revision, run.metrics};
    nights.push_back(&tonight);
    const auto judged = scene_trends(run.scene, run.metrics, history, r.night, r.revision, policy);
    for (std::size_t mi = 0; mi < key_metric_names().size(); ++mi) {
      const KeyMetric& km = key_metric_names()[mi];
      if (!run.metrics.count(km.key)) continue;
      // All nights, with tonight's band and verdict
      Trend t = judged[mi];
      t.points.clear();
      std::vector<std::string> links;
      data rows(data::type::list);
      double previous = NAN;
      for (const HistoryEntry* e : nights) {
        const auto it = e->metrics.find(km.key);
        const double v = it == e->metrics.end() ? NAN : it->second;
        t.points.push_back({e->night, e->revision, v});
        const std::string folder = night_folder(e->night);
        const bool is_kept = kept.count(folder) > 0;
        const std::string report = "../../nights/" + folder + "/runs/" + run.scene + "/index.html";
        links.push_back(is_kept ? report : std::string());
        data row;
        row.set("night", e->night);
        row.set("revision", e->revision);
        row.set("status", e->status);
        row.set("status_label", status_label(e->status));
        row.set("value", std::isfinite(v) ? format_number(v) : std::string("—"));
        row.set("change", std::isfinite(v) && std::isfinite(previous) && previous != 0.0
                              ? (v >= previous ? "+" : "") +
                                    format_number(100.0 * (v - previous) / previous) + " %"
                              : std::string());
        row.set("kept", is_kept);
        row.set("report", report);
        row.set("tonight", e == &tonight);
        rows.push_back(row);
        if (std::isfinite(v)) previous = v;
      }
      data d;
      d.set("scene", run.scene);
      d.set("title", run.title);
      d.set("metric", km.label);
      d.set("key", km.key);
      d.set("kind", km.timing ? "timing (median and MAD over nights)"
                              : "accuracy (against the best earlier night)");
      d.set("night", r.night);
      d.set("chart", svg_trend(km, t, 960, 300, true, links));
      d.set("verdict", t.regression ? t.regression->text
                       : t.judged   ? std::string("no regression tonight")
                                    : "not judged: " + t.note);
      d.set("regressed", t.regressed);
      d.set("band",
            t.judged
                ? (std::isfinite(t.band_lo) ? format_number(t.band_lo) : std::string("-inf")) +
                      " … " +
                      (std::isfinite(t.band_hi) ? format_number(t.band_hi) : std::string("+inf"))
                : std::string("none"));
      d.set("rows", rows);
      d.set("version", r.version);
      d.set("revision", r.revision);
      std::string html = tmpl.render(d);
      if (!tmpl.is_valid())
        return runtime_error("nightly_history.mustache: " + tmpl.error_message());
      pages.push_back({history_page_path(run.scene, km.key), std::move(html)});
    }
  }
  return pages;
}

}  // namespace softik::report
