// The simulation against a measured record (core/measured.hpp).
#include "core/measured.hpp"

#include <algorithm>
#include <cmath>

namespace softik::core {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

// The record's row pair around t and the weight of the later one (t inside the span).
Eigen::Vector2d interpolate(const MeasuredRecord& r, double t, std::size_t& hint) {
  const std::size_t n = r.t_s.size();
  if (n == 1 || t <= r.t_s.front()) return r.value.front();
  if (t >= r.t_s.back()) return r.value.back();
  if (hint >= n - 1 || r.t_s[hint] > t) hint = 0;
  while (hint + 1 < n - 1 && r.t_s[hint + 1] <= t) ++hint;
  const double w = (t - r.t_s[hint]) / (r.t_s[hint + 1] - r.t_s[hint]);
  return (1.0 - w) * r.value[hint] + w * r.value[hint + 1];
}

}  // namespace

Result<MeasuredComparison> compare_with_measured(const SimLog& log, const PccDynamics& dyn,
                                                 const MeasuredSpec& spec,
                                                 const MeasuredRecord& record) {
  if (record.t_s.empty() || record.value.size() != record.t_s.size())
    return invalid_input("measured record: no rows");
  for (std::size_t i = 1; i < record.t_s.size(); ++i)
    if (!(record.t_s[i] > record.t_s[i - 1]))
      return invalid_input("measured record: times do not increase at row " +
                           std::to_string(i + 1));
  if (spec.segment < 0 || spec.segment >= dyn.segments())
    return invalid_input("measured comparison: segment " + std::to_string(spec.segment + 1) +
                         " does not exist (the robot has " + std::to_string(dyn.segments()) + ")");
  const bool curvature = spec.quantity == MeasuredQuantity::Curvature;
  const int vps = dyn.vars_per_segment(), base = spec.segment * vps;
  const double l0 = dyn.rest_length_m(spec.segment);
  const double c = std::cos(spec.rotation_rad), s = std::sin(spec.rotation_rad);
  const double cp = std::cos(spec.bending_direction_rad), sp = std::sin(spec.bending_direction_rad);
  MeasuredComparison out;
  out.components = curvature ? 2 : 1;
  out.unit = curvature ? "1/m" : "deg";
  const Eigen::Vector2d offset(spec.offsets[0], curvature ? spec.offsets[1] : 0.0);
  // Rows up to one record interval beyond either end hold the end's value (a record written as
  // i * dt may stop one sample short of the run's last row); rows further out are left out.
  const std::size_t n = record.t_s.size();
  const double before = n > 1 ? record.t_s[1] - record.t_s[0] : 0.0;
  const double after = n > 1 ? record.t_s[n - 1] - record.t_s[n - 2] : 0.0;
  double sum2 = 0.0;
  std::size_t hint = 0;
  for (std::size_t i = 0; i < log.size(); ++i) {
    const double t = log.t_s[i];
    if (t < record.t_s.front() - before - 1e-9 || t > record.t_s.back() + after + 1e-9) continue;
    const auto q = log.q[i];
    const double eps = q[base];
    // Planar robots: one curvature k (kx); 3D: kx, ky.
    const double kx = q[base + 1], ky = vps == 3 ? q[base + 2] : 0.0;
    Eigen::Vector2d sim;
    if (curvature)
      sim = Eigen::Vector2d(c * ky + s * kx, s * ky - c * kx);  // Rx(a) [0, ky, -kx], rows 2, 3
    else
      sim = Eigen::Vector2d(l0 * (1.0 + eps) * (cp * kx + sp * ky) * kRadToDeg, 0.0);
    Eigen::Vector2d meas = interpolate(record, t, hint) - offset;
    if (!curvature) meas[1] = 0.0;
    const double e = (sim - meas).norm();
    sum2 += e * e;
    out.max_error = std::max(out.max_error, e);
    out.t_s.push_back(t);
    out.simulated.push_back(sim);
    out.measured.push_back(meas);
  }
  if (out.t_s.empty())
    return invalid_input("measured comparison: no simulated row lies within the record's span [" +
                         std::to_string(record.t_s.front()) + ", " +
                         std::to_string(record.t_s.back()) + "] s");
  out.rms_error = std::sqrt(sum2 / static_cast<double>(out.t_s.size()));
  return out;
}

}  // namespace softik::core
