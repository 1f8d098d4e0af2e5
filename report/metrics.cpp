// Run metrics, checks and the run summary JSON.
#include "report/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include <nlohmann/json.hpp>

namespace softik::report {
namespace {

using nlohmann::json;

double pct(double part, double whole) { return whole > 0.0 ? 100.0 * part / whole : 0.0; }

// Optional numbers as JSON null / value.
json opt(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }
std::optional<double> opt_from(const json& j, const char* key) {
  if (!j.contains(key) || j.at(key).is_null()) return std::nullopt;
  return j.at(key).get<double>();
}

}  // namespace

IkMetrics ik_metrics(const core::IkTrack& track, bool secondary) {
  IkMetrics m;
  m.solver = core::to_string(track.solver);
  m.has_secondary = secondary;
  m.points = static_cast<int>(track.points.size());
  if (m.points == 0) return m;
  // Sums over points
  double sum_err = 0.0, sum_sq = 0.0, sum_us = 0.0, sum_it = 0.0;
  for (const auto& p : track.points) {
    m.converged += p.converged ? 1 : 0;
    sum_err += p.error_mm;
    sum_sq += p.error_mm * p.error_mm;
    m.max_error_mm = std::max(m.max_error_mm, p.error_mm);
    sum_us += p.solve_us;
    m.max_solve_ms = std::max(m.max_solve_ms, p.solve_us * 1e-3);
    sum_it += p.iterations;
    m.secondary_met += p.secondary_met ? 1 : 0;
    m.max_secondary_error_deg =
        std::max(m.max_secondary_error_deg, std::abs(p.secondary_error) * 180.0 / std::numbers::pi);
  }
  const double n = m.points;
  m.converged_pct = pct(m.converged, n);
  m.mean_error_mm = sum_err / n;
  m.rms_error_mm = std::sqrt(sum_sq / n);
  m.mean_solve_ms = sum_us * 1e-3 / n;
  m.total_solve_s = sum_us * 1e-6;
  m.mean_iterations = sum_it / n;
  m.secondary_met_pct = pct(m.secondary_met, n);
  return m;
}

TrackingMetrics tracking_metrics(const core::SimLog& log, double reference_mm) {
  TrackingMetrics m;
  m.present = true;
  m.steps = static_cast<int>(log.size());
  m.reference_mm = reference_mm;
  m.warnings = static_cast<int>(log.warnings.size());
  m.failed = log.failed;
  m.failure = log.failure;
  const std::size_t n = std::min(log.tip_mm.size(), log.target_mm.size());
  if (n == 0) return m;
  // Tip error per step
  double sum_sq = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double e = (log.tip_mm[i] - log.target_mm[i]).norm();
    sum_sq += e * e;
    m.max_error_mm = std::max(m.max_error_mm, std::isfinite(e) ? e : HUGE_VAL);
  }
  m.rms_error_mm = std::sqrt(sum_sq / static_cast<double>(n));
  // Steady state: the second half of the run by time (at least the last sample)
  const double t_half = log.t_s.size() >= n ? 0.5 * (log.t_s.front() + log.t_s[n - 1]) : 0.0;
  double steady_sq = 0.0, path_sq = 0.0;
  std::size_t steady_n = 0;
  const core::PolylineDistance path_distance(
      std::vector<Eigen::Vector3d>(log.target_mm.begin(), log.target_mm.begin() + static_cast<std::ptrdiff_t>(n)));
  for (std::size_t i = 0; i < n; ++i) {
    if (log.t_s.size() >= n && log.t_s[i] < t_half && i + 1 < n) continue;
    const double e = (log.tip_mm[i] - log.target_mm[i]).norm();
    m.steady_max_error_mm = std::max(m.steady_max_error_mm, std::isfinite(e) ? e : HUGE_VAL);
    steady_sq += e * e;
    const double d = log.tip_mm[i].allFinite() ? path_distance(log.tip_mm[i], i) : HUGE_VAL;
    m.steady_max_path_error_mm = std::max(m.steady_max_path_error_mm, d);
    path_sq += d * d;
    ++steady_n;
  }
  const double steady_count = static_cast<double>(std::max<std::size_t>(1, steady_n));
  m.steady_rms_error_mm = std::sqrt(steady_sq / steady_count);
  m.steady_rms_path_error_mm = std::sqrt(path_sq / steady_count);
  m.steady_max_error_pct = pct(m.steady_max_error_mm, reference_mm);
  m.final_error_mm = (log.tip_mm[n - 1] - log.target_mm[n - 1]).norm();
  if (!log.t_s.empty()) m.duration_s = log.t_s.back() - log.t_s.front();
  m.rms_error_pct = pct(m.rms_error_mm, reference_mm);
  m.max_error_pct = pct(m.max_error_mm, reference_mm);
  return m;
}

PressureMetrics pressure_metrics(const core::SimLog& log, double limit_kpa) {
  PressureMetrics m;
  m.limit_kpa = limit_kpa;
  // Range and saturation over every sample
  long samples = 0, saturated = 0;
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  for (const auto& u : log.u_pa) {
    if (u.size() == 0) continue;
    m.bellows = std::max(m.bellows, static_cast<int>(u.size()));
    for (Eigen::Index i = 0; i < u.size(); ++i) {
      const double kpa = u[i] * 1e-3;
      lo = std::min(lo, kpa);
      hi = std::max(hi, kpa);
      ++samples;
      if (std::abs(kpa) >= 0.999 * limit_kpa) ++saturated;
    }
  }
  if (samples == 0) return m;
  m.present = true;
  m.min_kpa = lo;
  m.max_kpa = hi;
  m.saturated_pct = pct(static_cast<double>(saturated), static_cast<double>(samples));
  return m;
}

std::vector<PublishedComparison> compare_with_published(const Published& p, const RunMetrics& m) {
  std::vector<PublishedComparison> out;
  auto add = [&](const char* what, const std::optional<double>& paper, bool measured, double ours,
                 const char* unit) {
    if (paper) out.push_back({what, *paper, measured ? std::optional<double>(ours) : std::nullopt, unit});
  };
  const bool ik = m.ik.points > 0, tr = m.tracking.present;
  add("mean IK error", p.mean_ik_error_mm, ik, m.ik.mean_error_mm, "mm");
  add("mean IK error (% of robot length)", p.mean_ik_error_pct, ik && m.robot_length_mm > 0,
      100.0 * m.ik.mean_error_mm / std::max(m.robot_length_mm, 1e-300), "%");
  add("IK time per point", p.ms_per_point, ik, m.ik.mean_solve_ms, "ms");
  add("max tracking error (2nd half)", p.max_tracking_error_pct, tr, m.tracking.steady_max_error_pct, "%");
  add("max tracking error (2nd half)", p.max_tracking_error_mm, tr, m.tracking.steady_max_error_mm, "mm");
  add("max path error (2nd half)", p.max_path_error_mm, tr, m.tracking.steady_max_path_error_mm, "mm");
  add("RMS error vs measured", p.rms_error_vs_measured, m.measured.present, m.measured.rms_error,
      m.measured.present ? m.measured.unit.c_str() : "");
  return out;
}

CheckReport evaluate_checks(const Checks& c, const RunMetrics& m) {
  CheckReport r;
  const bool sim = m.tracking.present;
  const bool pressures = m.pressure.present;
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
    o.passed = value && std::isfinite(*value) &&
               (at_most ? *value <= *threshold : *value >= *threshold);
    r.passed = r.passed && o.passed;
    r.outcomes.push_back(std::move(o));
  };
  auto when = [](bool measured, double v) { return measured ? std::optional<double>(v) : std::nullopt; };
  const bool ik = m.ik.points > 0;
  add("max_ik_error_mm", "max IK error", c.max_ik_error_mm, true, when(ik, m.ik.max_error_mm), "mm");
  add("min_converged_pct", "converged points", c.min_converged_pct, false,
      when(ik, m.ik.converged_pct), "%");
  add("max_tracking_error_pct", "max tracking error", c.max_tracking_error_pct, true,
      when(sim, m.tracking.max_error_pct), "%");
  add("max_steady_tracking_error_pct", "max tracking error, second half", c.max_steady_tracking_error_pct,
      true, when(sim, m.tracking.steady_max_error_pct), "%");
  add("mean_ik_error_mm", "mean IK error", c.mean_ik_error_mm, true, when(ik, m.ik.mean_error_mm), "mm");
  add("max_tracking_error_mm", "max tracking error", c.max_tracking_error_mm, true,
      when(sim, m.tracking.max_error_mm), "mm");
  add("max_steady_path_error_mm", "max path error, second half", c.max_steady_path_error_mm, true,
      when(sim, m.tracking.steady_max_path_error_mm), "mm");
  add("min_secondary_met_pct", "secondary task met", c.min_secondary_met_pct, false,
      when(ik && m.ik.has_secondary, m.ik.secondary_met_pct), "%");
  add("max_saturation_pct", "pressure saturation", c.max_saturation_pct, true,
      when(pressures, m.pressure.saturated_pct), "%");
  add("max_ms_per_point", "IK time per point", c.max_ms_per_point, true, when(ik, m.ik.mean_solve_ms), "ms");
  add("max_rms_error_vs_measured", "RMS error vs measured", c.max_rms_error_vs_measured, true,
      when(m.measured.present, m.measured.rms_error), m.measured.present ? m.measured.unit.c_str() : "");
  // A failed simulation fails the run whatever the thresholds say
  if (sim && m.tracking.failed) {
    r.passed = false;
    r.notes.push_back("simulation failed: " + m.tracking.failure);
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
             {"solver", m.ik.solver},
             {"has_secondary", m.ik.has_secondary},
             {"secondary_met", m.ik.secondary_met},
             {"secondary_met_pct", m.ik.secondary_met_pct},
             {"max_secondary_error_deg", m.ik.max_secondary_error_deg}};
  j["tracking"] = {{"present", m.tracking.present},
                   {"steps", m.tracking.steps},
                   {"duration_s", m.tracking.duration_s},
                   {"rms_error_mm", m.tracking.rms_error_mm},
                   {"max_error_mm", m.tracking.max_error_mm},
                   {"final_error_mm", m.tracking.final_error_mm},
                   {"reference_mm", m.tracking.reference_mm},
                   {"rms_error_pct", m.tracking.rms_error_pct},
                   {"max_error_pct", m.tracking.max_error_pct},
                   {"steady_max_error_mm", m.tracking.steady_max_error_mm},
                   {"steady_max_error_pct", m.tracking.steady_max_error_pct},
                   {"steady_rms_error_mm", m.tracking.steady_rms_error_mm},
                   {"steady_max_path_error_mm", m.tracking.steady_max_path_error_mm},
                   {"steady_rms_path_error_mm", m.tracking.steady_rms_path_error_mm},
                   {"warnings", m.tracking.warnings},
                   {"failed", m.tracking.failed},
                   {"failure", m.tracking.failure}};
  j["pressure"] = {{"present", m.pressure.present},
                   {"bellows", m.pressure.bellows},
                   {"min_kpa", m.pressure.min_kpa},
                   {"max_kpa", m.pressure.max_kpa},
                   {"limit_kpa", m.pressure.limit_kpa},
                   {"saturated_pct", m.pressure.saturated_pct}};
  j["measured"] = {{"present", m.measured.present},
                   {"quantity", m.measured.quantity},
                   {"unit", m.measured.unit},
                   {"samples", m.measured.samples},
                   {"rms_error", m.measured.rms_error},
                   {"max_error", m.measured.max_error}};
  json stages = json::array();
  for (const auto& [name, sec] : m.stage_seconds) stages.push_back({{"stage", name}, {"seconds", sec}});
  j["stages"] = stages;
  j["total_seconds"] = m.total_seconds;
  j["robot_length_mm"] = m.robot_length_mm;
  json checks = json::array();
  for (const auto& o : s.checks.outcomes)
    checks.push_back({{"key", o.key}, {"label", o.label}, {"comparison", o.comparison},
                      {"threshold", o.threshold}, {"value", opt(o.value)}, {"unit", o.unit},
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
    m.ik.solver = ik.value("solver", "");
    m.ik.has_secondary = ik.value("has_secondary", false);
    m.ik.secondary_met = ik.value("secondary_met", 0);
    m.ik.secondary_met_pct = num(ik, "secondary_met_pct");
    m.ik.max_secondary_error_deg = num(ik, "max_secondary_error_deg");
    const json& tr = j.at("tracking");
    m.tracking.present = tr.value("present", false);
    m.tracking.steps = tr.value("steps", 0);
    m.tracking.duration_s = num(tr, "duration_s");
    m.tracking.rms_error_mm = num(tr, "rms_error_mm");
    m.tracking.max_error_mm = num(tr, "max_error_mm");
    m.tracking.final_error_mm = num(tr, "final_error_mm");
    m.tracking.reference_mm = num(tr, "reference_mm");
    m.tracking.rms_error_pct = num(tr, "rms_error_pct");
    m.tracking.max_error_pct = num(tr, "max_error_pct");
    m.tracking.steady_max_error_mm = tr.contains("steady_max_error_mm") ? num(tr, "steady_max_error_mm") : 0.0;
    m.tracking.steady_max_error_pct = tr.contains("steady_max_error_pct") ? num(tr, "steady_max_error_pct") : 0.0;
    m.tracking.steady_rms_error_mm = tr.contains("steady_rms_error_mm") ? num(tr, "steady_rms_error_mm") : 0.0;
    m.tracking.steady_max_path_error_mm =
        tr.contains("steady_max_path_error_mm") ? num(tr, "steady_max_path_error_mm") : 0.0;
    m.tracking.steady_rms_path_error_mm =
        tr.contains("steady_rms_path_error_mm") ? num(tr, "steady_rms_path_error_mm") : 0.0;
    m.tracking.warnings = tr.value("warnings", 0);
    m.tracking.failed = tr.value("failed", false);
    m.tracking.failure = tr.value("failure", "");
    const json& pr = j.at("pressure");
    m.pressure.present = pr.value("present", false);
    m.pressure.bellows = pr.value("bellows", 0);
    m.pressure.min_kpa = num(pr, "min_kpa");
    m.pressure.max_kpa = num(pr, "max_kpa");
    m.pressure.limit_kpa = num(pr, "limit_kpa");
    m.pressure.saturated_pct = num(pr, "saturated_pct");
    if (j.contains("measured")) {
      const json& me = j.at("measured");
      m.measured.present = me.value("present", false);
      m.measured.quantity = me.value("quantity", "");
      m.measured.unit = me.value("unit", "");
      m.measured.samples = me.value("samples", 0);
      m.measured.rms_error = num(me, "rms_error");
      m.measured.max_error = num(me, "max_error");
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
      if (p.contains("max_tracking_error_mm")) s.published.max_tracking_error_mm = opt_from(p, "max_tracking_error_mm");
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
