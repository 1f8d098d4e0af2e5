// sim.csv and sim.json (see sim_writer.hpp).
#include "report/sim_writer.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "report/number_text.hpp"

namespace softik::report {

std::vector<std::string> sim_csv_columns(int dof, int bellows) {
  std::vector<std::string> c = {"t", "x", "y", "z", "x_d", "y_d", "z_d", "error_mm"};
  // Appending to a named string, not "prefix" + to_string(j): GCC 12 warns (-Wrestrict, a false
  // positive) on the inlined operator+(const char*, string&&).
  auto name = [](const char* prefix, int j) {
    std::string s = prefix;
    s += std::to_string(j);
    return s;
  };
  for (const char* prefix : {"q", "qd", "q_d"})
    for (int j = 1; j <= dof; ++j) c.push_back(name(prefix, j));
  for (int b = 1; b <= bellows; ++b) c.push_back(name("u", b));
  return c;
}

std::string sim_csv(const core::SimLog& log, const core::SimSummary& summary) {
  const int dof = log.size() ? static_cast<int>(log.q.width()) : 0;
  std::string out;
  const auto cols = sim_csv_columns(dof, log.bellows);
  for (std::size_t i = 0; i < cols.size(); ++i) {
    if (i) out += ',';
    out += cols[i];
  }
  out += '\n';
  out.reserve(log.size() * (8 + 3 * dof + log.bellows) * 14);
  for (std::size_t k = 0; k < log.size(); ++k) {
    append_number(out, log.t_s[k]);
    for (int r = 0; r < 3; ++r) out += ',', append_number(out, log.tip_mm[k][r]);
    for (int r = 0; r < 3; ++r) out += ',', append_number(out, log.target_mm[k][r]);
    out += ',';
    append_number(out, summary.error_mm[k]);
    for (const core::StateRows* rows : {&log.q, &log.qd, &log.q_d}) {
      const core::StateRows::Row v = (*rows)[k];
      for (int j = 0; j < dof; ++j) out += ',', append_number(out, v[j]);
    }
    for (int b = 0; b < log.bellows; ++b) out += ',', append_number(out, log.u_pa[k][b]);
    out += '\n';
  }
  return out;
}

std::string sim_json(const core::SimLog& log, const core::SimSummary& s,
                     const core::SimulationConfig& cfg, const std::string& scene_name,
                     const std::string& scene_title) {
  nlohmann::ordered_json j;
  j["scene"] = {{"name", scene_name}, {"title", scene_title}};
  j["status"] = log.failed ? "failed" : "ok";
  if (log.failed) j["failure"] = log.failure;
  j["mode"] = log.mode;
  j["actuation"] = log.bellows > 0 ? "bellows" : "direct";
  j["rate_hz"] = cfg.rate_hz;
  j["substeps"] = cfg.substeps;
  j["steps"] = log.size();
  j["simulated_s"] = s.simulated_s;
  j["max_length_mm"] = log.max_length_mm;
  j["rms_error_mm"] = s.rms_error_mm;
  j["max_error_mm"] = s.max_error_mm;
  j["rms_error_pct"] = s.rms_error_pct;
  j["max_error_pct"] = s.max_error_pct;
  // After the start transient (runs start from rest): the second half of the run, at the same
  // instant and as the distance to the desired path (core/sim_summary.hpp).
  j["steady_max_error_mm"] = s.steady_max_error_mm;
  j["steady_rms_error_mm"] = s.steady_rms_error_mm;
  j["steady_max_error_pct"] = s.steady_max_error_pct;
  j["steady_max_path_error_mm"] = s.steady_max_path_error_mm;
  j["steady_rms_path_error_mm"] = s.steady_rms_path_error_mm;
  j["settle_percent"] = cfg.controller.settle_percent;
  if (s.settling_time_s >= 0) {
    j["settling_time_s"] = s.settling_time_s;
  } else {
    j["settling_time_s"] = nullptr;
  }
  j["saturation_count"] = log.saturation_count;
  j["saturated_steps"] = log.saturated_steps;
  j["energy_drift"] = s.energy_drift;
  j["wall_s"] = log.wall_s;
  j["real_time_factor"] = s.real_time_factor;
  j["newton_iterations_per_step"] = s.newton_iterations_per_step;
  j["full_jacobian_steps"] = log.full_jacobian_steps;
  j["warnings"] = log.warnings;
  return j.dump(2) + "\n";
}

}  // namespace softik::report
