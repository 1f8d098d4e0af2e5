#pragma once
// Closed-loop simulation of the PCC dynamic model tracking the IK's postures (MATH.md 8-9).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/ik_solver.hpp"
#include "core/model.hpp"

namespace softik::core {

// Everything the scene's [dynamics], [controller] and [actuator] tables say; defaults are the
// published values (MATH.md section 8). Fields are added by the dynamics owner.
struct SimulationConfig {
  double rate_hz = 1000.0;  // control / integration rate
};

// One row per control step.
struct SimLog {
  std::vector<double> t_s;
  std::vector<Eigen::Vector3d> tip_mm;     // simulated tip
  std::vector<Eigen::Vector3d> target_mm;  // desired tip at that time
  std::vector<Eigen::VectorXd> q, qd, q_d; // dynamics state (SI), its rate, and the reference
  std::vector<Eigen::VectorXd> u_pa;       // bellow pressures (Pa); empty vectors when fully actuated
  std::vector<std::string> warnings;       // counted numerical warnings, shown in reports
  bool failed = false;                     // NaN / divergence / step failure ended the run early
  std::string failure;                     // message when failed
  std::size_t size() const { return t_s.size(); }
};

}  // namespace softik::core
