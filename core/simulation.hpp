#pragma once
// Closed-loop simulation of the PCC dynamic model tracking the IK's postures (MATH.md 8-9).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/actuator.hpp"
#include "core/controller.hpp"
#include "core/dynamics.hpp"
#include "core/ik_solver.hpp"
#include "core/model.hpp"
#include "core/state_rows.hpp"
#include "core/status.hpp"

namespace softik::core {

// Everything the scene's [dynamics], [controller] and [actuator] tables say; defaults are the
// published values (MATH.md section 8).
struct SimulationConfig {
  double rate_hz = 1000.0;  // control / integration rate
  int substeps = 1;         // integrator steps per control step (the control is held)
  double hold_s = 0.0;      // simulated time after the track's end, holding its last posture
  bool start_at_reference = false;  // start at q_d(0) at rest; false: straight, unstretched (paper)
  DynamicsParams dynamics;
  ControllerParams controller;
  ActuatorParams actuator;  // the loader picks Direct for planar robots unless the scene says
  IntegratorOptions integrator;
};

// One row per control step.
struct SimLog {
  std::vector<double> t_s;
  std::vector<Eigen::Vector3d> tip_mm;     // simulated tip
  std::vector<Eigen::Vector3d> target_mm;  // desired tip at that time
  StateRows q, qd, q_d;                    // dynamics state (SI), its rate, and the reference
  StateRows u_pa;                          // bellow pressures (Pa); rows of width 0 when fully actuated
  std::vector<std::string> warnings;       // counted numerical warnings, shown in reports
  bool failed = false;                     // NaN / divergence / step failure ended the run early
  std::string failure;                     // message when failed
  std::size_t size() const { return t_s.size(); }

  std::vector<double> energy_j;            // T + V_g + U_e at each row (J)
  std::vector<double> energy_balance_j;    // E - E_0 - (input work - dissipation) (J)
  int bellows = 0;                         // u columns (0: fully actuated)
  long saturation_count = 0;               // pressure entries clamped to the regulator range
  long saturated_steps = 0;                // control steps with at least one clamped pressure
  long newton_iterations = 0;
  long full_jacobian_steps = 0;            // steps that needed the slow-convergence fallback
  double wall_s = 0.0;                     // wall time of the simulation loop
  double max_length_mm = 0.0;              // sum of L + dL_max (the % base of the errors)
  std::string mode;                        // "model", "pd", "replay"
};

// Simulates the robot following the IK track (times t_s, postures q) under cfg.controller from
// t = first IK time to the last + hold_s, one row per control step (rate_hz). InvalidInput for an
// empty track; numerical trouble (NaN, divergence, Newton failure) is not an Error: the log ends
// early with failed = true and keeps every row computed so far.
Result<SimLog> simulate(const RobotModel& model, const SimulationConfig& cfg, const IkTrack& track);
// The figures of a log: core/sim_summary.hpp.

}  // namespace softik::core
