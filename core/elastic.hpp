#pragma once
// The authors' elastic force of one segment (MATH.md section 8; Model.m, nonlinearStiffnessMat
// with one link), in the code's coordinates q = [eps, kx, ky] (curvature per rest length, 1/m):
//   F = K(q) q,  K = diag(k_e(e), l0 k_b, l0 k_b),  e = l0 eps (m),  beta = l0 |kappa| (rad),
//   k_e = a1 + a2 (tanh^2(a3 e) - 1),   k_b = A(beta, phi) [a4 + a5 (tanh^2(a6 beta) - 1)],
//   A = 1 + c beta (1 + sin(m phi)),    phi = atan2(ky, kx).
// A secant form, not an energy gradient: the asymmetry A enters K without a dA/dphi term. Without
// the asymmetry (c = 0) it is one: F = dU/dq for
//   U = I_e(l0 eps) / l0^2 + I_b(beta) / l0,   I(x) = int_0^x k(s) s ds,
// since F_eps depends on eps alone and F_kappa is radial. With the asymmetry, U_e below keeps the
// form U = I_e / l0^2 + A I_b / l0 (A at the current posture): a storage whose gradient differs
// from F by (I_b / l0) grad A.
// Planar robots: q = [eps, k] (ky = 0, phi = 0 or pi, sin(m phi) = 0 for integer m).
#include "core/dynamics_params.hpp"

namespace softik::core {

// Segment of rest length l0 (m) at (eps, kx, ky), vps = 2 (planar, ky ignored) or 3: writes the
// force F (vps entries) and, when given, the energy U_e (J) and the Jacobian dF/dq (vps x vps,
// row-major).
void secant_elastic_force(const DynamicsConfig& p, double l0, double eps, double kx, double ky,
                          int vps, double* F, double* energy, double* jacobian);

// k(x) = c0 + c1 (tanh^2(c2 x) - 1), its derivative k'(x) when dk is given, and when energy is
// given I(x) = int_0^x k(s) s ds (closed form, or a series where the closed form cancels).
void tanh_stiffness(double x, const std::array<double, 3>& c, double& k, double* dk,
                    double* energy);

}  // namespace softik::core
