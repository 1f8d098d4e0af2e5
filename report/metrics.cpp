// Checks, the paper's numbers beside ours, and the run summary JSON (summary.json).
#include "report/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "core/enum_names.hpp"

namespace softik::report {
namespace {

using nlohmann::json;

// Optional numbers as JSON null / value.
json opt(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }
std::optional<double> opt_from(const json& j, const char* key) {
  if (!j.contains(key) || j.at(key).is_null()) return std::nullopt;
  return j.at(key).get<double>();
}

}  // namespace

std::vector<PublishedComparison> compare_with_published(const PublishedConfig& p,
                                                        const RunMetrics& m) {
  std::vector<PublishedComparison> out;
  auto add = [&](const char* what, const std::optional<double>& paper, bool measured, double ours,
                 const char* unit) {
    if (paper)
      out.push_back({what, *paper, measured ? std::optional<double>(ours) : std::nullopt, unit});
  };
  const bool ik = m.ik.points > 0, tr = m.sim.has_value();
  const core::SimSummary& t = m.sim ? *m.sim : core::SimSummary{};
  add("mean IK error", p.mean_ik_error_mm, ik, m.ik.mean_error_mm, "mm");
  add("mean IK error (% of robot length)", p.mean_ik_error_pct, ik && m.robot_length_mm > 0,
      100.0 * m.ik.mean_error_mm / std::max(m.robot_length_mm, 1e-300), "%");
  add("IK time per point", p.ms_per_point, ik, m.ik.mean_solve_ms, "ms");
  add("max tracking error (2nd half)", p.max_tracking_error_pct, tr, t.steady_max_error_pct, "%");
  add("max tracking error (2nd half)", p.max_tracking_error_mm, tr, t.steady_max_error_mm, "mm");
  add("max path error (2nd half)", p.max_path_error_mm, tr, t.steady_max_path_error_mm, "mm");
  add("RMS error vs measured", p.rms_error_vs_measured, m.measured.present, m.measured.rms_error,
      m.measured.present ? m.measured.unit.c_str() : "");
  return out;
}

CheckReport evaluate_checks(const ChecksConfig& c, const RunMetrics& m) {
  CheckReport r;
  const bool sim = m.sim.has_value();
  const core::SimSummary& t = m.sim ? *m.sim : core::SimSummary{};
  const bool pressures = sim && t.pressure.present;
  auto add = [&](const char* key, const char* label, const std::optional<double>& threshold,
                 bool at_most, std::optional<double> value, const char* unit) {
    if (!threshold) return;
    CheckOutcome o;
    o.key = key;
    o.label = label;
    o.comparison = at_most ? "<=" : ">=";
    o.threshold = *threshold;
    o.value = value;
    o.unit = unit;
    o.passed =
        value && std::isfinite(*value) && (at_most ? *value <= *threshold : *value >= *threshold);
    r.passed = r.passed && o.passed;
    r.outcomes.push_back(std::move(o));
  };
  auto when = [](bool measured, double v) {
    return measured ? std::optional<double>(v) : std::nullopt;
  };
  const bool ik = m.ik.points > 0;
  add("max_ik_error_mm", "max IK error", c.max_ik_error_mm, true, when(ik, m.ik.max_error_mm),
      "mm");
  add("min_converged_pct", "converged points", c.min_converged_pct, false,
      when(ik, m.ik.converged_pct), "%");
  add("max_tracking_error_pct", "max tracking error", c.max_tracking_error_pct, true,
      when(sim, t.max_error_pct), "%");
  add("max_steady_tracking_error_pct", "max tracking error, second half",
      c.max_steady_tracking_error_pct, true, when(sim, t.steady_max_error_pct), "%");
  add("mean_ik_error_mm", "mean IK error", c.mean_ik_error_mm, true, when(ik, m.ik.mean_error_mm),
      "mm");
  add("max_tracking_error_mm", "max tracking error", c.max_tracking_error_mm, true,
      when(sim, t.max_error_mm), "mm");
  add("max_steady_path_error_mm", "max path error, second half", c.max_steady_path_error_mm, true,
      when(sim, t.steady_max_path_error_mm), "mm");
  add("min_secondary_met_pct", "secondary task met", c.min_secondary_met_pct, false,
      when(ik && m.ik.has_secondary, m.ik.secondary_met_pct), "%");
  add("max_saturation_pct", "pressure saturation", c.max_saturation_pct, true,
      when(pressures, t.pressure.saturated_pct), "%");
  add("max_ms_per_point", "IK time per point", c.max_ms_per_point, true,
      when(ik, m.ik.mean_solve_ms), "ms");
  add("max_rms_error_vs_measured", "RMS error vs measured", c.max_rms_error_vs_measured, true,
      when(m.measured.present, m.measured.rms_error),
      m.measured.present ? m.measured.unit.c_str() : "");
  add("min_condition", "inverse condition along the path (min)", c.min_condition, false,
      when(m.workspace.dexterity, m.workspace.min_inverse_condition), "");
  add("min_clearance_mm", "min clearance to the obstacles", c.min_clearance_mm, false,
      when(ik && m.ik.has_obstacles, m.ik.min_clearance_mm), "mm");
  // A failed simulation fails the run whatever the thresholds say
  if (sim && t.failed) {
    r.passed = false;
    r.notes.push_back("simulation failed: " + t.failure);
  }
  if (!ik && !sim) {  // an open-loop pressure run needs no IK
    r.passed = false;
    r.notes.push_back("the IK produced no points");
  }
  return r;
}

std::string run_summary_json(const RunSummary& s) {
  const auto& m = s.metrics;
  json j;
  j["scene"] = s.scene;
  j["title"] = s.title;
  j["source"] = s.source;
  j["date_utc"] = s.date_utc;
  j["version"] = s.version;
  j["revision"] = s.revision;
  j["passed"] = s.passed;
  j["poster"] = s.poster;
  j["ik"] = {{"points", m.ik.points},
             {"converged", m.ik.converged},
             {"converged_pct", m.ik.converged_pct},
             {"mean_error_mm", m.ik.mean_error_mm},
             {"max_error_mm", m.ik.max_error_mm},
             {"rms_error_mm", m.ik.rms_error_mm},
             {"mean_solve_ms", m.ik.mean_solve_ms},
             {"max_solve_ms", m.ik.max_solve_ms},
             {"total_solve_s", m.ik.total_solve_s},
             {"mean_iterations", m.ik.mean_iterations},
             {"solver", core::name_of(m.ik.solver)},
             {"has_secondary", m.ik.has_secondary},
             {"secondary_met", m.ik.secondary_met},
             {"secondary_met_pct", m.ik.secondary_met_pct},
             {"max_secondary_error_deg", m.ik.max_secondary_error_deg},
             {"global", core::name_of(m.ik.global)},
             {"fallback_points", m.ik.fallback_points},
             {"restarts_total", m.ik.restarts_total},
             {"outside_workspace", m.ik.outside_workspace},
             {"blocked", m.ik.blocked},
             {"iteration_limit", m.ik.iteration_limit},
             {"has_obstacles", m.ik.has_obstacles},
             {"clearance_mm", m.ik.clearance_mm},
             {"min_clearance_mm", m.ik.min_clearance_mm}};
  // Without a simulation the tracking and pressure objects say present = false, with zeros.
  const core::SimSummary& t = m.sim ? *m.sim : core::SimSummary{};
  j["tracking"] = {{"present", m.sim.has_value()},
                   {"steps", t.steps},
                   {"duration_s", t.simulated_s},
                   {"rms_error_mm", t.rms_error_mm},
                   {"max_error_mm", t.max_error_mm},
                   {"final_error_mm", t.final_error_mm},
                   {"reference_mm", t.reference_mm},
                   {"rms_error_pct", t.rms_error_pct},
                   {"max_error_pct", t.max_error_pct},
                   {"steady_max_error_mm", t.steady_max_error_mm},
                   {"steady_max_error_pct", t.steady_max_error_pct},
                   {"steady_rms_error_mm", t.steady_rms_error_mm},
                   {"steady_max_path_error_mm", t.steady_max_path_error_mm},
                   {"steady_rms_path_error_mm", t.steady_rms_path_error_mm},
                   {"warnings", t.warnings},
                   {"failed", t.failed},
                   {"failure", t.failure}};
  const core::PressureSummary& p = t.pressure;
  j["pressure"] = {{"present", p.present},     {"bellows", p.bellows},
                   {"min_kpa", p.min_kpa},     {"max_kpa", p.max_kpa},
                   {"limit_kpa", p.limit_kpa}, {"saturated_pct", p.saturated_pct}};
  j["measured"] = {{"present", m.measured.present},     {"quantity", m.measured.quantity},
                   {"unit", m.measured.unit},           {"samples", m.measured.samples},
                   {"rms_error", m.measured.rms_error}, {"max_error", m.measured.max_error}};
  const WorkspaceMetrics& w = m.workspace;
  j["workspace"] = {{"present", w.present},
                    {"samples", w.samples},
                    {"cell_mm", w.cell_mm},
                    {"targets", w.targets},
                    {"outside", w.outside},
                    {"max_outside_mm", w.max_outside_mm},
                    {"sampled_outside", w.sampled_outside},
                    {"warning", w.warning},
                    {"dexterity", w.dexterity},
                    {"min_manipulability", w.min_manipulability},
                    {"min_inverse_condition", w.min_inverse_condition},
                    {"near_singular", w.near_singular}};
  json stages = json::array();
  for (const auto& [name, sec] : m.stage_seconds)
    stages.push_back({{"stage", name}, {"seconds", sec}});
  j["stages"] = stages;
  j["total_seconds"] = m.total_seconds;
  j["robot_length_mm"] = m.robot_length_mm;
  json checks = json::array();
  for (const auto& o : s.checks.outcomes)
    checks.push_back({{"key", o.key},
                      {"label", o.label},
                      {"comparison", o.comparison},
                      {"threshold", o.threshold},
                      {"value", opt(o.value)},
                      {"unit", o.unit},
                      {"passed", o.passed}});
  j["checks"] = {{"passed", s.checks.passed}, {"outcomes", checks}, {"notes", s.checks.notes}};
  j["published"] = {{"source", s.published.source},
                    {"mean_ik_error_mm", opt(s.published.mean_ik_error_mm)},
                    {"mean_ik_error_pct", opt(s.published.mean_ik_error_pct)},
                    {"ms_per_point", opt(s.published.ms_per_point)},
                    {"max_tracking_error_pct", opt(s.published.max_tracking_error_pct)},
                    {"max_tracking_error_mm", opt(s.published.max_tracking_error_mm)},
                    {"max_path_error_mm", opt(s.published.max_path_error_mm)},
                    {"rms_error_vs_measured", opt(s.published.rms_error_vs_measured)}};
  // Non-finite numbers have no JSON form: dump() writes them as null
  return j.dump(2) + "\n";
}

Result<RunSummary> parse_run_summary(std::string_view text) {
  try {
    const json j = json::parse(text);
    RunSummary s;
    s.scene = j.at("scene").get<std::string>();
    s.title = j.value("title", "");
    s.source = j.value("source", "");
    s.date_utc = j.value("date_utc", "");
    s.version = j.value("version", "");
    s.revision = j.value("revision", "");
    s.passed = j.at("passed").get<bool>();
    s.poster = j.value("poster", "");
    auto num = [](const json& o, const char* k) {
      return o.contains(k) && o.at(k).is_number() ? o.at(k).get<double>() : NAN;
    };
    auto& m = s.metrics;
    const json& ik = j.at("ik");
    m.ik.points = ik.value("points", 0);
    m.ik.converged = ik.value("converged", 0);
    m.ik.converged_pct = num(ik, "converged_pct");
    m.ik.mean_error_mm = num(ik, "mean_error_mm");
    m.ik.max_error_mm = num(ik, "max_error_mm");
    m.ik.rms_error_mm = num(ik, "rms_error_mm");
    m.ik.mean_solve_ms = num(ik, "mean_solve_ms");
    m.ik.max_solve_ms = num(ik, "max_solve_ms");
    m.ik.total_solve_s = num(ik, "total_solve_s");
    m.ik.mean_iterations = num(ik, "mean_iterations");
    m.ik.solver = core::value_of<core::IkSolverKind>(ik.value("solver", ""))
                      .value_or(core::IkSolverKind::Sqp);
    m.ik.has_secondary = ik.value("has_secondary", false);
    m.ik.secondary_met = ik.value("secondary_met", 0);
    m.ik.secondary_met_pct = num(ik, "secondary_met_pct");
    m.ik.max_secondary_error_deg = num(ik, "max_secondary_error_deg");
    m.ik.global = core::value_of<core::GlobalSearch>(ik.value("global", ""))
                      .value_or(core::GlobalSearch::Auto);
    m.ik.fallback_points = ik.value("fallback_points", 0);
    m.ik.restarts_total = ik.value("restarts_total", 0LL);
    m.ik.outside_workspace = ik.value("outside_workspace", 0);
    m.ik.blocked = ik.value("blocked", 0);
    m.ik.iteration_limit = ik.value("iteration_limit", 0);
    m.ik.has_obstacles = ik.value("has_obstacles", false);
    m.ik.clearance_mm = ik.contains("clearance_mm") ? num(ik, "clearance_mm") : 0.0;
    m.ik.min_clearance_mm = num(ik, "min_clearance_mm");  // null (no obstacles): NaN
    const json& tr = j.at("tracking");
    if (tr.value("present", false)) {
      core::SimSummary& t = m.sim.emplace();
      auto steady = [&](const char* k) { return tr.contains(k) ? num(tr, k) : 0.0; };
      t.steps = tr.value("steps", 0);
      t.simulated_s = num(tr, "duration_s");
      t.rms_error_mm = num(tr, "rms_error_mm");
      t.max_error_mm = num(tr, "max_error_mm");
      t.final_error_mm = num(tr, "final_error_mm");
      t.reference_mm = num(tr, "reference_mm");
      t.rms_error_pct = num(tr, "rms_error_pct");
      t.max_error_pct = num(tr, "max_error_pct");
      t.steady_max_error_mm = steady("steady_max_error_mm");
      t.steady_max_error_pct = steady("steady_max_error_pct");
      t.steady_rms_error_mm = steady("steady_rms_error_mm");
      t.steady_max_path_error_mm = steady("steady_max_path_error_mm");
      t.steady_rms_path_error_mm = steady("steady_rms_path_error_mm");
      t.warnings = tr.value("warnings", 0);
      t.failed = tr.value("failed", false);
      t.failure = tr.value("failure", "");
      const json& pr = j.at("pressure");
      t.pressure.present = pr.value("present", false);
      t.pressure.bellows = pr.value("bellows", 0);
      t.pressure.min_kpa = num(pr, "min_kpa");
      t.pressure.max_kpa = num(pr, "max_kpa");
      t.pressure.limit_kpa = num(pr, "limit_kpa");
      t.pressure.saturated_pct = num(pr, "saturated_pct");
    }
    if (j.contains("measured")) {
      const json& me = j.at("measured");
      m.measured.present = me.value("present", false);
      m.measured.quantity = me.value("quantity", "");
      m.measured.unit = me.value("unit", "");
      m.measured.samples = me.value("samples", 0);
      m.measured.rms_error = num(me, "rms_error");
      m.measured.max_error = num(me, "max_error");
    }
    if (j.contains("workspace")) {
      const json& wj = j.at("workspace");
      WorkspaceMetrics& w = m.workspace;
      w.present = wj.value("present", false);
      w.samples = wj.value("samples", std::int64_t{0});
      w.cell_mm = num(wj, "cell_mm");
      w.targets = wj.value("targets", 0);
      w.outside = wj.value("outside", 0);
      w.max_outside_mm = num(wj, "max_outside_mm");
      w.sampled_outside = wj.value("sampled_outside", 0);
      w.warning = wj.value("warning", "");
      w.dexterity = wj.value("dexterity", false);
      w.min_manipulability = num(wj, "min_manipulability");
      w.min_inverse_condition = num(wj, "min_inverse_condition");
      w.near_singular = wj.value("near_singular", 0);
    }
    for (const auto& st : j.at("stages"))
      m.stage_seconds.emplace_back(st.at("stage").get<std::string>(), num(st, "seconds"));
    m.total_seconds = num(j, "total_seconds");
    m.robot_length_mm = num(j, "robot_length_mm");
    const json& ch = j.at("checks");
    s.checks.passed = ch.at("passed").get<bool>();
    for (const auto& o : ch.at("outcomes")) {
      CheckOutcome c;
      c.key = o.value("key", "");
      c.label = o.value("label", "");
      c.comparison = o.value("comparison", "");
      c.threshold = num(o, "threshold");
      c.value = opt_from(o, "value");
      c.unit = o.value("unit", "");
      c.passed = o.value("passed", false);
      s.checks.outcomes.push_back(std::move(c));
    }
    for (const auto& n : ch.at("notes")) s.checks.notes.push_back(n.get<std::string>());
    if (j.contains("published")) {
      const json& p = j.at("published");
      s.published.source = p.value("source", "");
      s.published.mean_ik_error_mm = opt_from(p, "mean_ik_error_mm");
      s.published.mean_ik_error_pct = opt_from(p, "mean_ik_error_pct");
      s.published.ms_per_point = opt_from(p, "ms_per_point");
      s.published.max_tracking_error_pct = opt_from(p, "max_tracking_error_pct");
      if (p.contains("max_tracking_error_mm"))
        s.published.max_tracking_error_mm = opt_from(p, "max_tracking_error_mm");
      s.published.max_path_error_mm = opt_from(p, "max_path_error_mm");
      s.published.rms_error_vs_measured = opt_from(p, "rms_error_vs_measured");
    }
    return s;
  } catch (const std::exception& e) {
    return invalid_input(std::string("run summary: ") + e.what());
  }
}

std::string format_number(double v) {
  if (std::isnan(v)) return "n/a";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  const double a = std::abs(v);
  if (a == 0.0) return "0";
  if (a < 1e-3 || a >= 1e6)
    std::snprintf(buf, sizeof buf, "%.3g", v);
  else if (a >= 100.0)
    std::snprintf(buf, sizeof buf, "%.1f", v);
  else
    std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

}  // namespace softik::report
