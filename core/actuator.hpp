#pragma once
// Actuation of the PCC model (MATH.md section 8): tau = H u for m pneumatic bellows per segment,
// or direct generalized forces (fully actuated, e.g. planar robots).
#include <Eigen/Core>

namespace softik::core {

enum class ActuationKind { Bellows, Direct };

struct ActuatorParams {
  ActuationKind kind = ActuationKind::Bellows;  // scene default: Bellows in 3D, Direct in 2D
  int bellows = 3;                // m per segment, bellow i at gamma_i = (i-1) 2 pi / m
  double alpha_elongation = 2.34e-7;  // a_e, (J per unit strain) / Pa
  double alpha_bending = 1.61e-8;     // a_k, (J m) / Pa
  double pressure_min_pa = -100e3;
  double pressure_max_pa = 100e3;
  double delay_s = 0.0;           // regulator dead time (the paper's valves: 100-150 ms)
};

// Input map H (dof x m*segments), block diagonal; per segment the rows are
// [a_e ...], [-a_k cos gamma_i ...], [a_k sin gamma_i ...] (3D; the printed paper's row 3 "cos"
// is the misprint MATH.md corrects) and the first two rows for planar robots.
Eigen::MatrixXd input_map(const ActuatorParams& params, int segments, bool planar);

// Least-squares pressures u = H^+ tau (Pa) before saturation; `pinv` from pressure_pseudo_inverse.
Eigen::MatrixXd pressure_pseudo_inverse(const Eigen::MatrixXd& H);

// Clamps u to [pressure_min_pa, pressure_max_pa]; returns how many entries were clamped.
int saturate_pressures(const ActuatorParams& params, Eigen::VectorXd& u);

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
