#pragma once
// Simulation of the PCC dynamic model (MATH.md 8-9): closed loop tracking the IK's postures, the
// open-loop replay of a closed loop's inputs, or an open-loop pressure schedule; from a chosen
// initial state (a release from a bent posture: a free oscillation).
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
  double rate_hz = 1000.0;          // control / integration rate
  int substeps = 1;                 // integrator steps per control step (the control is held)
  double hold_s = 0.0;              // simulated time after the track's (or schedule's) end
  bool start_at_reference = false;  // start at q_d(0) at rest; false: straight, unstretched (paper)
  // The state at the start (dynamics coordinates, SI, size dof: per segment [eps, kx, ky] or
  // [eps, k], curvatures per rest length in 1/m), its rates and the creep states; empty: at rest,
  // straight and unstretched (or q_d(0) with start_at_reference), no creep.
  Eigen::VectorXd initial_state, initial_rates, initial_creep;
  // controller.mode == Pressures: the bellows' pressures u(t) (Pa), applied open loop (linear
  // between rows, shifted by the actuator's delay_s, saturated to its range); the run spans the
  // schedule's times plus hold_s and needs no IK track (one, when given, supplies targets drawn
  // for comparison).
  PressureSchedule pressures;
  DynamicsConfig dynamics;
  ControllerConfig controller;
  ActuatorConfig actuator;  // the loader picks Direct for planar robots unless the scene says
  IntegratorConfig integrator;
};

// One row per control step.
struct SimLog {
  std::vector<double> t_s;
  std::vector<Eigen::Vector3d> tip_mm;     // simulated tip
  std::vector<Eigen::Vector3d> target_mm;  // desired tip at that time
  StateRows q, qd, q_d;                    // dynamics state (SI), its rate, and the reference
  StateRows lam;                           // creep states (zero rows when creep is off)
  bool has_reference = true;               // false: no IK track (q_d = q, target = tip)
  StateRows u_pa;                     // bellow pressures (Pa); rows of width 0 when fully actuated
  std::vector<std::string> warnings;  // counted numerical warnings, shown in reports
  bool failed = false;                // NaN / divergence / step failure ended the run early
  std::string failure;                // message when failed
  std::size_t size() const { return t_s.size(); }

  std::vector<double> energy_j;          // T + V_g + U_e + creep storage at each row (J)
  std::vector<double> energy_balance_j;  // E - E_0 - (input work - dissipation) (J)
  int bellows = 0;                       // u columns (0: fully actuated)
  long saturation_count = 0;             // pressure entries clamped to the regulator range
  long saturated_steps = 0;              // control steps with at least one clamped pressure
  long newton_iterations = 0;
  long full_jacobian_steps = 0;  // steps that needed the slow-convergence fallback
  double wall_s = 0.0;           // wall time of the simulation loop
  double max_length_mm = 0.0;    // sum of L + dL_max (the % base of the errors)
  std::string mode;              // "model", "pd", "replay", "pressures"
};

// Simulates the robot following the IK track (times t_s, postures q) under cfg.controller from
// t = first IK time to the last + hold_s (Pressures mode: the schedule's span + hold_s), one row
// per control step (rate_hz). InvalidInput for an empty track (outside Pressures mode), a bad
// schedule or initial state; numerical trouble (NaN, divergence, Newton failure) is not an
// Error: the log ends early with failed = true and keeps every row computed so far.
Result<SimLog> simulate(const RobotModel& model, const SimulationConfig& cfg, const IkTrack& track);
// The figures of a log: core/sim_summary.hpp.

}  // namespace softik::core
