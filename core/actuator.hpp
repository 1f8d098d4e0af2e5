#pragma once
// Actuation of the PCC model (MATH.md section 8): tau = H u for m pneumatic bellows per segment,
// or direct generalized forces (fully actuated, e.g. planar robots); a recorded pressure
// schedule u(t) for open-loop runs.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/state_rows.hpp"

namespace softik::core {

enum class ActuationKind { Bellows, Direct };

struct ActuatorConfig {
  ActuationKind kind = ActuationKind::Bellows;  // scene default: Bellows in 3D, Direct in 2D
  int bellows = 3;                    // m per segment, bellow i at gamma_i = (i-1) 2 pi / m
  double alpha_elongation = 2.34e-7;  // a_e, (J per unit strain) / Pa
  double alpha_bending = 1.6e-8;      // a_k, (J m) / Pa (the validation scripts' r1)
  double pressure_min_pa = -100e3;
  double pressure_max_pa = 100e3;
  double delay_s = 0.0;  // regulator dead time (the paper's valves: 100-150 ms)
};

// Input map H (dof x m*segments), block diagonal; per segment the rows are the authors' code's
// (val_1_link_openloop.m, Controller) [a_e ...], [a_k sin gamma_i ...], [-a_k cos gamma_i ...]
// in 3D: bellow i bends toward phi = gamma_i - 90 deg (-90, 30, 150 deg for three, where
// sin(3 phi) = 1: the stiffness asymmetry peaks along the bellows). Planar robots: [a_e ...],
// [a_k cos gamma_i ...], the bellows turned by 90 deg so that bellow 1 bends toward +k and two
// bellows face the plane's two sides.
Eigen::MatrixXd input_map(const ActuatorConfig& params, int segments, bool planar);

// Least-squares pressures u = H^+ tau (Pa) before saturation; `pinv` from pressure_pseudo_inverse.
Eigen::MatrixXd pressure_pseudo_inverse(const Eigen::MatrixXd& H);

// Clamps u to [pressure_min_pa, pressure_max_pa]; returns how many entries were clamped.
int saturate_pressures(const ActuatorConfig& params, Eigen::VectorXd& u);

// Pressures recorded against time (a replayed experiment): rows t_s[i] (s, increasing) of
// u_pa[i] (Pa, one column per bellow of every segment, H's column order). at() interpolates
// linearly between rows and holds the first / last row outside their span.
struct PressureSchedule {
  std::vector<double> t_s;
  StateRows u_pa;
  bool empty() const { return t_s.empty(); }
  // Empty string when the schedule is usable with `inputs` columns; else what is wrong.
  std::string check(int inputs) const;
  void at(double t, Eigen::VectorXd& u) const;

 private:
  mutable std::size_t hint_ = 0;
};

// Fixed dead time of `steps` control steps: push the command, get what reaches the robot now
// (the initial value until the line fills). A ring of `steps` preallocated columns: push()
// allocates nothing. Commands have the initial value's size.
class DelayLine {
 public:
  DelayLine(int steps, const Eigen::VectorXd& initial);
  const Eigen::VectorXd& push(const Eigen::VectorXd& command);

 private:
  int steps_;
  Eigen::MatrixXd line_;  // column `next_` is the oldest command once the line is full
  int next_ = 0;          // the slot the next command goes to
  int filled_ = 0;        // commands in the line (<= steps_)
  Eigen::VectorXd out_;
};

}  // namespace softik::core
