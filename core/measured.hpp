#pragma once
// A simulated run against a measured record of the real robot (MATH.md section 8, "Measured
// data"): the model's curvature or bending angle mapped to the sensor's frame the way the model
// authors compare (examples/paper/val_1_link_openloop.m, val_1_link_natural.m), the record
// interpolated linearly to the simulation's rows, and the RMS and max of the error norm.
//   Curvature (1/m, 2 components): the model's (kx, ky) of one segment (per rest length) maps to
//     Rx(rotation) [0, ky, -kx], components 2 and 3; measured: (c1 - offset1, c2 - offset2).
//     The authors: rotation -0.5 rad, offsets (0.36, 0.1).
//   Bending angle (deg, 1 component): l0 (1 + eps) (cos(psi) kx + sin(psi) ky) in degrees, psi
//     the bending plane's direction (the authors: ky, psi = 90 deg); measured: c1 - offset1.
// No I/O: the record comes in as numbers (app/ reads the CSV).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/simulation.hpp"

namespace softik::core {

enum class MeasuredQuantity { Curvature, BendingAngle };

struct MeasuredSpec {
  MeasuredQuantity quantity = MeasuredQuantity::Curvature;
  int segment = 0;                  // which segment's state is compared (0-based)
  double rotation_rad = -0.5;       // Curvature: the sensor frame's Rx angle
  double offsets[2] = {0.36, 0.1};  // subtracted from the measured columns (1/m or deg)
  double bending_direction_rad = 1.5707963267948966;  // BendingAngle: psi
};

// The measured record: times (s, increasing) and one row of 2 (Curvature) or 1 (BendingAngle)
// values per time, as read (before the offsets).
struct MeasuredRecord {
  std::vector<double> t_s;
  std::vector<Eigen::Vector2d> value;  // BendingAngle: value[i][0]
};

struct MeasuredComparison {
  int components = 0;                      // 2 (curvature) or 1 (bending angle)
  std::string unit;                        // "1/m" or "deg"
  std::vector<double> t_s;                 // the simulation's rows inside the record's span
                                           // (and up to one record interval beyond its ends)
  std::vector<Eigen::Vector2d> simulated;  // mapped to the sensor's frame
  std::vector<Eigen::Vector2d> measured;   // offsets applied, interpolated to t_s
  double rms_error = 0.0;                  // sqrt(mean |simulated - measured|^2)
  double max_error = 0.0;                  // max |simulated - measured|
};

// InvalidInput when the record is empty, its times do not increase, the segment does not exist
// or no simulated row lies within the record's span.
Result<MeasuredComparison> compare_with_measured(const SimLog& log, const PccDynamics& dynamics,
                                                 const MeasuredSpec& spec,
                                                 const MeasuredRecord& record);

}  // namespace softik::core
