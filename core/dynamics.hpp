#pragma once
// PCC dynamics of an extensible soft robot (MATH.md section 8, after Caasenbrood et al.):
//   M(q) qdd + C(q, qd) qd + G(q) + K(q) + R qd = tau.
// State per segment (SI units): 3D q_i = [eps, kx, ky], planar q_i = [eps, k], with
// eps = (l - l0)/l0 (l the arc length, l0 the rest length), kx = cos(phi) theta / l,
// ky = sin(phi) theta / l (1/m). Segment i's backbone, in its base frame (tangent +z), at arc
// position a = sigma l (sigma in [0, 1]) is the circular arc
//   p = [kx a^2 E2(u), ky a^2 E2(u), a E1(u)],   R = exp([v]x),  v = a (-ky, kx, 0),  u = |v|^2,
// with the entire functions E1(u) = sin(x)/x, E2(u) = (1 - cos x)/x^2, E3(u) = (x - sin x)/x^3
// (x = sqrt(u)), evaluated by series near u = 0: nothing divides by the curvature.
// Frames chain torsion-free (T_i = T_{i-1} [R_i | p_i], MATH.md section 5). 3D robots: base
// frame = world (tangent +z). Planar robots: local z -> world +X, local x -> world +Y (bending
// toward +Y is positive k), motion stays in z = 0.
// M, C and G integrate the backbone's mass along its length with Gauss-Legendre quadrature: line
// density m0/l0 per unit rest length (mass is conserved under stretch), each slice a thin disc of
// the cross-section radius (inertia dm r^2/4 (I + t t^T), t the tangent), plus an optional point
// payload at the tip. C is the Coriolis matrix of that kinetic energy in the form
// C = sum dm [Jv^T dJv/dt + Jw^T (I dJw/dt + [w]x I Jw)], for which Mdot - 2C is skew-symmetric.
#include <Eigen/Core>
#include <array>
#include <vector>

#include "core/model.hpp"

namespace softik::core {

// Published model parameters (MATH.md section 8; BJCaasenbrood/soft-robot-model-MATLAB values for
// the 17.3 g, 64.4 mm three-bellow actuator). SI units.
struct DynamicsParams {
  double line_density_kg_per_m = 0.0173 / 0.0644;  // m0 / l0 per unit rest length
  double radius_m = 0.013;                         // cross-section radius (slice inertia)
  double payload_kg = 0.0;                         // point mass at the robot's tip
  Eigen::Vector3d gravity_mps2{0.0, 0.0, -9.81};   // world frame (planar robots: only x, y act)
  // Elongation stiffness k_e(x) = a1 + a2 (tanh^2(a3 x) - 1), x = l0 eps (m), energy
  // U = int_0^x k_e(s) s ds.
  std::array<double, 3> elongation{223.4, 174.0, -45.55};
  // Bending stiffness k_b(b) = A [a4 + a5 (tanh^2(a6 b) - 1)], b = l0 |kappa| (rad), energy
  // U = A int_0^b (a4 + a5 (tanh^2(a6 s) - 1)) s ds, asymmetry A = 1 + c b (1 + sin(m phi)).
  std::array<double, 3> bending{0.0131, 0.0123, -0.2129};
  double asymmetry = 0.5 * 0.75;  // c (the MATLAB code's 0.5 * 0.75; 0 = symmetric)
  int asymmetry_lobes = 3;        // m (number of bellows)
  // Rayleigh damping per segment: eps, then each curvature (MATH.md: R = diag(0.01, 3.02e-7, 3.02e-7)).
  double damping_elongation = 0.01;
  double damping_bending = 3.02e-7;
  int quadrature_points = 4;  // Gauss-Legendre points per segment, 1..8
};

// Newton settings of the implicit integrator (core/integrator.hpp), kept here so that
// core/simulation.hpp need not include Eigen's solvers.
struct IntegratorOptions {
  // Newton stops when the estimated error of vm_j is <= tolerance (1 + |vm_j|) for all j
  // (core/integrator.hpp).
  double tolerance = 1e-10;
  int max_iterations = 25;   // per step; more means a step failure
};

// Everything the equation of motion needs at one (q, qd). Sizes n = dof().
struct DynamicsTerms {
  Eigen::MatrixXd M;   // inertia (n x n), symmetric positive definite
  Eigen::MatrixXd C;   // Coriolis matrix (n x n); only filled when asked for
  Eigen::VectorXd Cqd; // Coriolis force C(q, qd)^T qd = dT/dq (n); only filled when asked for
  Eigen::VectorXd Mqd; // momentum M(q) qd (n); only filled when asked for
  Eigen::VectorXd G;   // gravity generalized force dV_g/dq (n)
  Eigen::VectorXd K;   // elastic force dU_e/dq (n)
  Eigen::MatrixXd dK;  // its Jacobian, the Hessian of U_e (n x n); only filled when asked for
  double kinetic = 0.0;           // 1/2 qd^T M qd (J)
  double gravity_energy = 0.0;    // V_g (J), zero at the origin height
  double elastic_energy = 0.0;    // U_e (J), zero at rest
};

class PccDynamics {
 public:
  PccDynamics(const RobotModel& model, const DynamicsParams& params);

  int dof() const { return n_; }
  int segments() const { return segments_; }
  int vars_per_segment() const { return vps_; }
  bool planar() const { return planar_; }
  const DynamicsParams& params() const { return params_; }
  double rest_length_m(int segment) const { return l0_[segment]; }

  // M, G, K and the energies at q; C (and the kinetic energy) at (q, qd) when with_coriolis.
  // `out` is resized once and reused: no allocation after the first call.
  void evaluate(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, bool with_coriolis,
                DynamicsTerms& out) const {
    evaluate_parts(q, qd, kMass | (with_coriolis ? kCoriolisMatrix : 0u), out);
  }

  // Parts of DynamicsTerms that evaluate_parts fills besides G, K, gravity_energy and
  // elastic_energy (always, unless kForcesOnly): M (and the kinetic energy when qd has size n),
  // C, and the Coriolis force C^T qd (cheaper than C: O(n) per quadrature point instead of
  // O(n^2)). kMomentum: M qd without M (also O(n) per point). kForcesOnly: skip the energies
  // (the elastic one costs a log per segment; both are left NaN), for Newton residuals and
  // the controller. kElasticHessian: dK = dK/dq too (elastic_jacobian, sharing K's work).
  // kNoElastic: K, dK and the elastic energy are not computed (left as they were; the
  // integrator's later Newton iterates use K's linearization, see integrator.hpp).
  // Planar robots use a 2D sweep of their bending plane unless C is asked for.
  static constexpr unsigned kMass = 1u, kCoriolisMatrix = 2u, kCoriolisForce = 4u, kMomentum = 8u,
                            kForcesOnly = 16u, kElasticHessian = 32u, kNoElastic = 64u;
  void evaluate_parts(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, unsigned parts,
                      DynamicsTerms& out) const;

  // Elastic force K(q) = dU_e/dq (closed form, per segment), its energy U_e (J) and, when dK is
  // given, its Jacobian (block diagonal).
  void elastic(const Eigen::VectorXd& q, Eigen::VectorXd& K, double* energy = nullptr,
               Eigen::MatrixXd* dK = nullptr) const;
  // Hessian of U_e (block diagonal, closed form per segment; see elastic_segment).
  void elastic_jacobian(const Eigen::VectorXd& q, Eigen::MatrixXd& dK) const;
  // Damping force R qd.
  Eigen::VectorXd damping_force(const Eigen::VectorXd& qd) const { return damping_.cwiseProduct(qd); }
  const Eigen::VectorXd& damping_diagonal() const { return damping_; }

  // Tip position (m, world frame) of the dynamic model's own backbone.
  Eigen::Vector3d tip_position_m(const Eigen::VectorXd& q) const;

 private:
  int n_ = 0, segments_ = 0, vps_ = 3;
  bool planar_ = false;
  DynamicsParams params_;
  std::vector<double> l0_, mass_;
  double c_rot_ = 0.0;  // slice rotational inertia per unit mass, r^2 / 4 (thin disc)
  std::vector<double> nodes_, weights_;  // Gauss-Legendre on [0, 1]
  Eigen::Matrix3d base_;                 // local base frame -> world
  Eigen::Vector3d gravity_local_;        // gravity in the base frame
  Eigen::VectorXd damping_;
  // One 3D segment: the lanes of the four-points-at-a-time kernel (arc position sigma l0, mass,
  // rotational factor; padded to a multiple of 4) and the largest sigma l0. Empty otherwise.
  std::vector<double> lane_sg_, lane_dm_, lane_rot_;
  double lane_sg_max_ = 0.0;
  // Segment s's elastic force (vps entries), and when asked for its energy and Hessian
  // (vps x vps, row-major), at (eps, kx, ky).
  void elastic_segment(int s, double eps, double kx, double ky, double* K, double* energy,
                       double* H) const;
};

// Gauss-Legendre nodes and weights on [0, 1] (count 1..8).
void gauss_legendre_01(int count, std::vector<double>& nodes, std::vector<double>& weights);

// The series-safe functions of the arc: E_k(u) = sum_j (-1)^j u^j / (2j + k)!, k = 1, 2, 3, with
// their first and second derivatives in u. e[k-1] = {E_k, E_k', E_k''}.
void arc_functions(double u, std::array<std::array<double, 3>, 3>& e);

}  // namespace softik::core
