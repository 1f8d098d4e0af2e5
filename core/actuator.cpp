// Bellow input map, pseudo-inverse, saturation and regulator dead time.
#include "core/actuator.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "core/status.hpp"

namespace softik::core {

Eigen::MatrixXd input_map(const ActuatorConfig& p, int segments, bool planar) {
  const int vps = planar ? 2 : 3;
  const int m = p.bellows;
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(vps * segments, m * segments);
  for (int s = 0; s < segments; ++s) {
    for (int i = 0; i < m; ++i) {
      const double g = i * 2.0 * std::numbers::pi / m;
      H(s * vps, s * m + i) = p.alpha_elongation;
      if (planar) {
        H(s * vps + 1, s * m + i) = p.alpha_bending * std::cos(g);
      } else {
        H(s * vps + 1, s * m + i) = p.alpha_bending * std::sin(g);
        H(s * vps + 2, s * m + i) = -p.alpha_bending * std::cos(g);
      }
    }
  }
  return H;
}

Eigen::MatrixXd pressure_pseudo_inverse(const Eigen::MatrixXd& H) {
  return H.completeOrthogonalDecomposition().pseudoInverse();
}

int saturate_pressures(const ActuatorConfig& p, Eigen::VectorXd& u) {
  int clamped = 0;
  for (Eigen::Index i = 0; i < u.size(); ++i) {
    const double c = std::clamp(u[i], p.pressure_min_pa, p.pressure_max_pa);
    if (c != u[i]) ++clamped;
    u[i] = c;
  }
  return clamped;
}

std::string PressureSchedule::check(int inputs) const {
  std::ostringstream os;
  if (t_s.empty()) return "the pressure schedule has no rows";
  if (u_pa.size() != t_s.size()) {
    os << "the pressure schedule has " << t_s.size() << " times but " << u_pa.size() << " rows";
    return os.str();
  }
  if (u_pa.width() != inputs) {
    os << "the pressure schedule has " << u_pa.width() << " pressure columns, the robot has "
       << inputs << " bellows";
    return os.str();
  }
  for (std::size_t i = 0; i < t_s.size(); ++i) {
    if (!std::isfinite(t_s[i]) || (i > 0 && !(t_s[i] > t_s[i - 1]))) {
      os << "the pressure schedule's times must increase (row " << i + 1 << ")";
      return os.str();
    }
    if (!u_pa[i].allFinite()) {
      os << "the pressure schedule's row " << i + 1 << " is not finite";
      return os.str();
    }
  }
  return {};
}

void PressureSchedule::at(double t, Eigen::VectorXd& u) const {
  const std::size_t n = t_s.size();
  SOFTIK_CHECK(n > 0 && u_pa.size() == n, "a non-empty schedule");
  if (n == 1 || t <= t_s.front()) {
    u = u_pa.front();
    return;
  }
  if (t >= t_s.back()) {
    u = u_pa.back();
    return;
  }
  std::size_t i = std::min(hint_, n - 2);
  if (t_s[i] > t) i = 0;
  while (i + 2 < n && t_s[i + 1] <= t) ++i;
  hint_ = i;
  const double w = (t - t_s[i]) / (t_s[i + 1] - t_s[i]);
  const auto a = u_pa[i], b = u_pa[i + 1];
  u.resize(a.size());
  for (Eigen::Index j = 0; j < a.size(); ++j) u[j] = (1.0 - w) * a[j] + w * b[j];
}

DelayLine::DelayLine(int steps, const Eigen::VectorXd& initial)
    : steps_(steps), line_(initial.size(), std::max(steps, 0)), out_(initial) {}

const Eigen::VectorXd& DelayLine::push(const Eigen::VectorXd& command) {
  SOFTIK_CHECK_SIZE(command.size(), out_.size());
  if (steps_ <= 0) {
    out_ = command;
    return out_;
  }
  auto slot = line_.col(next_);
  if (filled_ == steps_) {
    out_ = slot;  // the command pushed steps_ calls ago
  } else {
    ++filled_;
  }
  slot = command;
  next_ = next_ + 1 == steps_ ? 0 : next_ + 1;
  return out_;
}

}  // namespace softik::core
