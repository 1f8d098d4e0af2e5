#include "core/sim_summary.hpp"

#include <algorithm>
#include <cmath>

#include "core/polyline_distance.hpp"

namespace softik::core {
namespace {

double pct(double part, double whole) { return whole > 0.0 ? 100.0 * part / whole : 0.0; }

PressureSummary summarize_pressures(const SimLog& log, double limit_kpa) {
  PressureSummary m;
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

}  // namespace

SimSummary summarize(const SimLog& log, const SimulationConfig& cfg) {
  SimSummary s;
  s.steps = static_cast<int>(log.size());
  s.reference_mm = log.max_length_mm;
  s.warnings = static_cast<int>(log.warnings.size());
  s.failed = log.failed;
  s.failure = log.failure;
  s.pressure = summarize_pressures(log, 100.0);
  if (log.size() > 1)
    s.newton_iterations_per_step =
        static_cast<double>(log.newton_iterations) / static_cast<double>(log.size() - 1);
  const std::size_t n = std::min({log.t_s.size(), log.tip_mm.size(), log.target_mm.size()});
  if (n == 0) return s;

  // Tip error per step
  s.error_mm.resize(n);
  double sum_sq = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double e = (log.tip_mm[i] - log.target_mm[i]).norm();
    s.error_mm[i] = e;
    sum_sq += e * e;
    s.max_error_mm = std::max(s.max_error_mm, std::isfinite(e) ? e : HUGE_VAL);
  }
  s.rms_error_mm = std::sqrt(sum_sq / static_cast<double>(n));
  s.final_error_mm = s.error_mm[n - 1];
  s.rms_error_pct = pct(s.rms_error_mm, s.reference_mm);
  s.max_error_pct = pct(s.max_error_mm, s.reference_mm);
  s.simulated_s = log.t_s.back() - log.t_s.front();

  // Steady state: the second half of the run by time (at least the last sample)
  const double t_half = 0.5 * (log.t_s.front() + log.t_s[n - 1]);
  double steady_sq = 0.0, path_sq = 0.0;
  std::size_t steady_n = 0;
  const PolylineDistance path_distance(std::vector<Eigen::Vector3d>(
      log.target_mm.begin(), log.target_mm.begin() + static_cast<std::ptrdiff_t>(n)));
  for (std::size_t i = 0; i < n; ++i) {
    if (log.t_s[i] < t_half && i + 1 < n) continue;
    const double e = s.error_mm[i];
    s.steady_max_error_mm = std::max(s.steady_max_error_mm, std::isfinite(e) ? e : HUGE_VAL);
    steady_sq += e * e;
    const double d = log.tip_mm[i].allFinite() ? path_distance(log.tip_mm[i], i) : HUGE_VAL;
    s.steady_max_path_error_mm = std::max(s.steady_max_path_error_mm, d);
    path_sq += d * d;
    ++steady_n;
  }
  const double steady_count = static_cast<double>(std::max<std::size_t>(1, steady_n));
  s.steady_rms_error_mm = std::sqrt(steady_sq / steady_count);
  s.steady_rms_path_error_mm = std::sqrt(path_sq / steady_count);
  s.steady_max_error_pct = pct(s.steady_max_error_mm, s.reference_mm);

  // Settling: the first time after which the error stays within settle_percent
  const double base = s.reference_mm > 0 ? s.reference_mm : 1.0;
  const double tol = cfg.controller.settle_percent / 100.0 * base;
  std::size_t last_bad = n;  // index of the last row above tolerance
  for (std::size_t i = n; i-- > 0;) {
    if (s.error_mm[i] > tol) {
      last_bad = i;
      break;
    }
  }
  if (last_bad == n) {
    s.settling_time_s = log.t_s.front();
  } else if (last_bad + 1 < n) {
    s.settling_time_s = log.t_s[last_bad + 1];
  }

  // Energy bookkeeping of the integrator
  double emin = 1e300, emax = -1e300, worst = 0.0;
  for (std::size_t i = 0; i < log.energy_j.size(); ++i) {
    emin = std::min(emin, log.energy_j[i]);
    emax = std::max(emax, log.energy_j[i]);
    worst = std::max(worst, std::abs(log.energy_balance_j[i]));
  }
  s.energy_drift = log.energy_j.empty() ? 0.0 : worst / std::max(emax - emin, 1e-12);
  s.real_time_factor = log.wall_s > 0 ? s.simulated_s / log.wall_s : 0.0;
  return s;
}

}  // namespace softik::core
