#pragma once
// The nightly's pages: OUT/index.html (assets/templates/nightly.mustache: one row per scene,
// tonight's values with their trends as SVG charts, the regressions with what moved) and one
// history page per scene and metric, OUT/history/<scene>/<metric>.html
// (assets/templates/nightly_history.mustache: every night in the history, linking to the nights
// whose run folders are kept in OUT/nights/<folder>/). Every string from the runs is escaped.
#include <set>
#include <string>
#include <vector>

#include "core/status.hpp"
#include "report/history.hpp"
#include "report/nightly.hpp"

namespace softik::report {

// The trend chart: an <svg class="trend"> with a y axis (min / max values, more ticks when
// `large`), an x axis with the first and last nights' labels, the noise band (class "band"),
// the series and one point per night whose <title> says night, revision and value (the hover
// text). In `large` charts point i links to point_links[i] when that is not empty.
// Sizes in CSS px.
std::string svg_trend(const KeyMetric& metric, const Trend& trend, int width, int height,
                      bool large, const std::vector<std::string>& point_links = {});

// Link from the index to a scene's metric history page: "history/<scene>/<metric>.html".
std::string history_page_path(const std::string& scene, const std::string& metric);

// The index page (trends over `history`, judged with `policy`).
Result<std::string> render_nightly_index(const NightlyResult& result,
                                         const std::vector<HistoryEntry>& history,
                                         const RegressionPolicy& policy = {});

struct HistoryPage {
  std::string path;  // relative to OUT, history_page_path()
  std::string html;
};

// The history pages of every scene in `result` and every key metric it has a value for.
Result<std::vector<HistoryPage>> render_history_pages(const NightlyResult& result,
                                                      const std::vector<HistoryEntry>& history,
                                                      const std::set<std::string>& kept_folders,
                                                      const RegressionPolicy& policy = {});

// The nightly stylesheet (assets/nightly.css, after report.css).
std::string nightly_stylesheet();

}  // namespace softik::report
