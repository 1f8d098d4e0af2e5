// Bellow input map, pseudo-inverse, saturation and regulator dead time.
#include "core/actuator.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/status.hpp"

namespace softik::core {

Eigen::MatrixXd input_map(const ActuatorParams& p, int segments, bool planar) {
  const int vps = planar ? 2 : 3;
  const int m = p.bellows;
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(vps * segments, m * segments);
  for (int s = 0; s < segments; ++s) {
    for (int i = 0; i < m; ++i) {
      const double g = i * 2.0 * std::numbers::pi / m;
      H(s * vps, s * m + i) = p.alpha_elongation;
      H(s * vps + 1, s * m + i) = -p.alpha_bending * std::cos(g);
      if (!planar) H(s * vps + 2, s * m + i) = p.alpha_bending * std::sin(g);
    }
  }
  return H;
}

Eigen::MatrixXd pressure_pseudo_inverse(const Eigen::MatrixXd& H) {
  return H.completeOrthogonalDecomposition().pseudoInverse();
}

int saturate_pressures(const ActuatorParams& p, Eigen::VectorXd& u) {
  int clamped = 0;
  for (Eigen::Index i = 0; i < u.size(); ++i) {
    const double c = std::clamp(u[i], p.pressure_min_pa, p.pressure_max_pa);
    if (c != u[i]) ++clamped;
    u[i] = c;
  }
  return clamped;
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
