#pragma once
// Parameters of the PCC dynamic model (MATH.md section 8): the authors' model
// (BJCaasenbrood/soft-robot-model-MATLAB, src/Model.m, with the settings of
// examples/paper/val_1_link_openloop.m) in SI units. Every value is the one that code computes
// with; the forms they enter are in core/dynamics.hpp and core/elastic.hpp.
#include <Eigen/Core>
#include <array>

namespace softik::core {

// How the backbone's mass is distributed along a stretched segment.
enum class MassConvention {
  // The authors' code (the default, for parity): line density m0 / (l0 (1 + eps)) per unit REST
  // length (a segment stretched by eps weighs m0 / (1 + eps)) and slice rotational inertia
  // r0^2 / (4 l) times that, l = l0 (1 + eps) (an extra 1/l); the Coriolis force is that of the
  // kinetic energy with the density frozen at the current q (the density's rate is left out).
  Code,
  // Mass conserved under stretch: line density m0 / l0 per unit rest length, slice inertia
  // r0^2 / 4 per unit mass (a thin disc). A Lagrangian system: M-dot - 2C is skew and G the
  // gradient of the gravity energy.
  Conserving,
};

struct DynamicsConfig {
  double line_density_kg_per_m = 0.017 / 0.064;   // m0 / l0 at rest (the validation scripts')
  double radius_m = 0.013;                        // cross-section radius r0 (slice inertia)
  double payload_kg = 0.0;                        // point mass at the robot's tip
  Eigen::Vector3d gravity_mps2{0.0, 0.0, -9.81};  // world frame (planar robots: only x, y act)
  MassConvention mass_convention = MassConvention::Code;
  // Secant elastic force per segment F = K(q) q, K = diag(k_e, l0 k_b, l0 k_b) (core/elastic.hpp):
  // k_e = a1 + a2 (tanh^2(a3 e) - 1), e = l0 eps (m);
  std::array<double, 3> elongation{223.4, 174.0, -45.55};
  // k_b = A [a4 + a5 (tanh^2(a6 beta) - 1)], beta = l0 |kappa| (rad),
  std::array<double, 3> bending{0.0131, 0.0123, -0.2129};
  // A = 1 + c beta (1 + sin(m phi)), phi = atan2(ky, kx).
  double asymmetry = 0.5 * 0.75;  // c (the code's 0.5 kp, kp = 0.75; 0 = symmetric)
  int asymmetry_lobes = 3;        // m (number of bellows)
  // Damping R = diag(d_e, d_b, d_b) per segment (N s per unit strain, N m s per 1/m).
  double damping_elongation = 0.01;
  double damping_bending = 3.02e-7;
  // Creep (visco-elastic) states lam per segment, one per coordinate:
  //   lam_dot = -G1 lam - G2 qd, force + Klm lam on the equation's right-hand side, with
  //   G1 = diag(decay_e, decay_b, decay_b), G2 = diag(coupling_e, coupling_b, coupling_b),
  //   Klm = diag(gain_e, gain_b, gain_b): the code's gam = (g1..g6) = (decay_e, coupling_e,
  //   decay_b, coupling_b, decay_b, coupling_b) as Model.set installs them with Creep on, and
  //   (mu_e, mu_b) = gain. Off: no creep force (the states stay as they are).
  bool creep = true;
  std::array<double, 2> creep_decay{321.0, 26.356};        // 1/s
  std::array<double, 2> creep_coupling{0.522, 0.0018193};  // dimensionless (lam per q)
  std::array<double, 2> creep_gain{0.523, 0.0153};         // generalized force per unit lam
  int quadrature_points = 4;  // Gauss-Legendre points per segment for M, C, G (1..8)
};

// Newton settings of the implicit integrator (core/integrator.hpp), kept here so that
// core/simulation.hpp need not include Eigen's solvers.
struct IntegratorConfig {
  // Newton stops when the estimated error of the step's end velocity v1_j is
  // <= tolerance (1 + |v1_j|) for all j (core/integrator.hpp).
  double tolerance = 1e-10;
  int max_iterations = 25;  // per step; more means a step failure
};

}  // namespace softik::core
