#pragma once
// A three-point IK track with hand-checkable figures, shared by the IK summary's tests
// (tests/core/ik_summary_test.cpp) and the checks' (tests/report/metrics_test.cpp): errors 1, 2,
// 3 mm; solve times 1, 2, 3 ms; iterations 10, 20, 30; the first two converged; the first meets
// the secondary task; secondary errors 0, 0.1, 0.2 rad.
#include "core/ik_solver.hpp"

namespace softik::testing {

inline core::IkTrack three_point_track() {
  core::IkTrack t;
  t.solver = core::IkSolverKind::Sqp;
  const double errors[] = {1.0, 2.0, 3.0};
  const double us[] = {1000.0, 2000.0, 3000.0};
  for (int i = 0; i < 3; ++i) {
    core::IkPoint p;
    p.t_s = i;
    p.error_mm = errors[i];
    p.solve_us = us[i];
    p.iterations = 10 * (i + 1);
    p.converged = i != 2;
    p.secondary_met = i == 0;
    p.secondary_error = i * 0.1;
    p.q = Eigen::VectorXd::Zero(3);
    t.points.push_back(p);
  }
  return t;
}

}  // namespace softik::testing
