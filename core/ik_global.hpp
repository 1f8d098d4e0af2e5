#pragma once
// The IK's global fallback (internal to core/ik_solver.cpp; low_discrepancy_point is public).
//
// When the warm-started local solve fails, the point is solved again from well-spread starts,
// each taken to the target (or, for an unreachable target, to its closest posture) by the local
// methods, then pulled to the posture nearest the previous point's that still reaches it (SLSQP,
// stage M). The starts, in order (deterministic, no randomness):
//   1. mirrored bending branches of the previous posture: each segment's bend reversed (planar:
//      theta -> -theta; 3D: phi -> phi + pi), then all at once; a straight segment is bent both
//      ways by half its range instead (the theta = 0 singularity has no preferred side);
//   2. the previous posture perturbed by +-0.5 along each direction of its Jacobian's null space
//      (the self-motions that keep the tip), interleaved with
//   3. the points of a low-discrepancy sequence over the bounds (phi within pi of the previous).
// Among the collision-free postures that reach the target it returns the one nearest the previous
// posture (posture_distance); when none does, the one closest to the target (ties: the nearest).
// It stops after IkConfig::restarts starts, or once restart_solutions starts have reached the
// target (the pull makes starts in one basin agree), or, while none has, after a quarter of the
// budget once restart_solutions starts agree on the closest distance. Starts explore on a
// quarter of the iteration budget; the closest posture of an unreachable target is polished on
// the full one. Every candidate's phi is wrapped
// to within pi of the previous posture's.
#include <Eigen/Core>

#include "core/ik_local.hpp"

namespace softik::core {

// Point k >= 0 of the R_d low-discrepancy sequence in [0, 1)^dim (Roberts 2018: x_k =
// frac(1/2 + k alpha), alpha_j = g^-(j+1), g the root > 1 of g^(dim+1) = g + 1). out: dim values.
void low_discrepancy_point(long k, int dim, double* out);

}  // namespace softik::core

namespace softik::core::ik_detail {

// Weighted joint-space distance of two x: per segment (dL / L)^2 and the bending as a vector,
// planar (theta_a - theta_b)^2, 3D |theta_a (cos phi_a, sin phi_a) - theta_b (cos phi_b, sin
// phi_b)|^2 (so a straight segment's phi, which moves nothing, costs nothing); the square root of
// the sum.
double posture_distance(const Layout& layout, const Eigen::VectorXd& a, const Eigen::VectorXd& b);

struct SearchOutcome {
  Eigen::VectorXd x;        // the chosen posture (variables of the layout)
  int restarts = 0;         // starts tried
  int evaluations = 0;      // residual evaluations spent
  bool local_kept = false;  // the local solve's posture won
};

// x_previous: the previous point's posture (the reference of "nearest"); x_local: the local
// solve's result (a candidate like any other). Uses w's target and options; w.x_prev is left set
// to x_previous.
SearchOutcome global_search(Workspace& w, SqpStages& sqp, const Eigen::VectorXd& x_previous,
                            const Eigen::VectorXd& x_local);

}  // namespace softik::core::ik_detail
