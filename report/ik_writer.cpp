#include "report/ik_writer.hpp"

#include <nlopt.h>

#include <Eigen/Core>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string_view>

#include "core/enum_names.hpp"
#include "core/kinematics.hpp"
#include "report/number_text.hpp"
#include "softik/version.hpp"

namespace softik::report {

std::vector<std::string> ik_csv_columns(int segments, int static_pressures) {
  std::vector<std::string> c = {"index",      "t",        "x_d",      "y_d",          "z_d",
                                "x",          "y",        "z",        "error_mm",     "converged",
                                "iterations", "solve_us", "restarts", "clearance_mm", "reason"};
  for (int k = 1; k <= segments; ++k) {
    for (std::string_view name : {"dL", "theta", "phi", "length", "chord_length"}) {
      std::ostringstream col;  // (not "s" + std::to_string(k): a GCC 12 -Wrestrict false positive)
      col << 's' << k << '_' << name;
      c.push_back(col.str());
    }
  }
  c.push_back("secondary_met");
  c.push_back("secondary_error");
  for (int j = 1; j <= static_pressures; ++j) {
    std::ostringstream col;
    col << 'u' << j << "_static_kpa";
    c.push_back(col.str());
  }
  return c;
}

std::string ik_csv(const core::RobotModel& model, const core::IkTrack& track) {
  std::string out;
  const int segments = model.segment_count();
  // Header
  // Static pressures (min_pressure): as many columns as the first point has.
  const int pressures =
      track.points.empty() ? 0 : static_cast<int>(track.points.front().static_pressure_pa.size());
  const auto columns = ik_csv_columns(segments, pressures);
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (i) out += ',';
    out += columns[i];
  }
  out += '\n';
  out.reserve(out.size() * (track.points.size() + 1) * 4);
  // One row per point
  for (std::size_t i = 0; i < track.points.size(); ++i) {
    const core::IkPoint& p = track.points[i];
    const double z_d = model.planar() ? 0.0 : p.target_mm.z();
    const double z = model.planar() ? 0.0 : p.tip_mm.z();
    append_int(out, static_cast<long long>(i));
    for (double v : {p.t_s, p.target_mm.x(), p.target_mm.y(), z_d, p.tip_mm.x(), p.tip_mm.y(), z,
                     p.error_mm}) {
      out += ',';
      append_number(out, v);
    }
    out += p.converged ? ",1," : ",0,";
    append_int(out, p.iterations);
    out += ',';
    append_number(out, p.solve_us);
    out += ',';
    append_int(out, p.restarts);
    out += ',';
    if (std::isfinite(p.clearance_mm)) append_number(out, p.clearance_mm);  // empty: no obstacles
    out += ',';
    out += core::name_of(p.reason);
    for (int k = 0; k < segments; ++k) {
      const bool has_q = p.q.size() >= core::kVarsPerSegment * (k + 1);
      const double dL = has_q ? p.q[core::kVarsPerSegment * k] : 0.0;
      const double theta = has_q ? p.q[core::kVarsPerSegment * k + 1] : 0.0;
      const double phi = has_q && !model.planar() ? p.q[core::kVarsPerSegment * k + 2] : 0.0;
      const double length = has_q ? core::arc_length_mm(model, p.q, k) : 0.0;
      const double chord = has_q ? core::chord_length_mm(model, p.q, k) : 0.0;
      for (double v : {dL, theta, phi, length, chord}) {
        out += ',';
        append_number(out, v);
      }
    }
    out += p.secondary_met ? ",1," : ",0,";
    append_number(out, p.secondary_error);
    for (int j = 0; j < pressures; ++j) {
      out += ',';
      if (j < p.static_pressure_pa.size()) append_number(out, p.static_pressure_pa[j] * 1e-3);
    }
    out += '\n';
  }
  return out;
}

std::string ik_json(const core::RobotModel& model, const core::IkSummary& s,
                    const IkRunInfo& info) {
  int nlopt_major = 0, nlopt_minor = 0, nlopt_bugfix = 0;
  nlopt_version(&nlopt_major, &nlopt_minor, &nlopt_bugfix);
  nlohmann::ordered_json j;
  j["scene"] = {{"name", info.scene_name}, {"title", info.scene_title}};
  j["robot"] = {{"dimension", model.dimension},
                {"segments", model.segment_count()},
                {"links", model.links},
                {"convention", core::name_of(model.convention)},
                {"compensate_drift", model.compensate_drift}};
  j["solver"] = core::name_of(s.solver);
  j["points"] = s.points;
  j["converged"] = s.converged;
  j["mean_error_mm"] = s.mean_error_mm;
  j["max_error_mm"] = s.max_error_mm;
  j["mean_solve_us"] = s.mean_solve_ms * 1e3;
  j["median_solve_us"] = s.median_solve_ms * 1e3;
  j["secondary"] = {{"kind", info.secondary}, {"met", s.secondary_met}};
  // The global fallback and the obstacles (issue 11)
  j["global"] = core::name_of(s.global);
  j["fallback_points"] = s.fallback_points;
  j["restarts_total"] = s.restarts_total;
  j["reasons"] = {{"outside_workspace", s.outside_workspace},
                  {"blocked", s.blocked},
                  {"iteration_limit", s.iteration_limit}};
  j["min_clearance_mm"] = std::isfinite(s.min_clearance_mm)
                              ? nlohmann::ordered_json(s.min_clearance_mm)
                              : nlohmann::ordered_json(nullptr);
  j["clearance_mm"] = s.clearance_mm;
  j["versions"] = {
      {"softik", softik::kVersion},
      {"git_revision", softik::kGitRevision},
      {"eigen", std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) +
                    "." + std::to_string(EIGEN_MINOR_VERSION)},
      {"nlopt", std::to_string(nlopt_major) + "." + std::to_string(nlopt_minor) + "." +
                    std::to_string(nlopt_bugfix)}};
  return j.dump(2) + "\n";
}

}  // namespace softik::report
