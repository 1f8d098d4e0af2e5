#pragma once
// PCC dynamics of an extensible soft robot: the authors' model (MATH.md section 8;
// BJCaasenbrood/soft-robot-model-MATLAB, src/Model.m), in its coordinates:
//   M(q) qdd + C(q, qd) qd + G(q) + K(q) q + R qd = tau + Klm lam,   lam_dot = -G1 lam - G2 qd.
// State per segment (SI): 3D q_i = [eps, kx, ky], planar q_i = [eps, k], eps = (l - l0)/l0 (l the
// arc length, l0 the rest length) and the curvature per REST length, kx = cos(phi) theta / l0,
// ky = sin(phi) theta / l0 (1/m; theta the segment's bending angle). The backbone is
// core/dynamics_arc.hpp's arc; frames chain torsion-free (T_i = T_{i-1} [R_i | p_i], MATH.md
// section 5). 3D robots: base frame = world (tangent +z). Planar robots: local z -> world +X, local
// x -> world +Y (bending toward +Y is positive k), motion stays in z = 0. M, C qd and G integrate
// the backbone's mass with Gauss-Legendre quadrature per segment in the chosen MassConvention
// (core/dynamics_params.hpp), each slice a thin disc of the cross-section radius (inertia dm rho (I
// + t t^T), t the tangent, rho = r0^2/4 or the code's r0^2/(4 l)), plus an optional point payload
// at the tip:
//   M = sum dm [Jv^T Jv + Jw^T I Jw],
//   C qd = sum dm [Jv^T (dJv/dt qd) + Jw^T (I (dJw/dt qd) + w x (I w))],  w = Jw qd,
//   G = -sum dm Jv^T g,
// with dm and rho frozen at the current q (the code's C; exact for the conserving convention).
// K(q) q is the secant elastic force of core/elastic.hpp, each segment with the one-link form
// (each segment is a whole actuator module, see docs/MATH.md).
//
// Sections: DynamicsData (results and scratch) - PccDynamics (the constant model).
#include <Eigen/Core>
#include <array>
#include <vector>

#include "core/dynamics_arc.hpp"
#include "core/dynamics_params.hpp"
#include "core/model.hpp"

namespace softik::core {

class PccDynamics;

// What PccDynamics::evaluate computes at one (q, qd), and the scratch its sweeps use: one per
// caller (Pinocchio's Data), sized for one model by the constructor; nothing hidden in the model
// or in thread_local storage. Sizes n = dof().
struct DynamicsData {
  explicit DynamicsData(const PccDynamics& model);

  Eigen::MatrixXd M;            // inertia (n x n), symmetric positive definite [kMass]
  Eigen::VectorXd Mw;           // M(q) w for the w passed [kMassTimes]
  Eigen::VectorXd Cqd;          // Coriolis and centrifugal force C(q, qd) qd [kCoriolis]
  Eigen::VectorXd G;            // gravity force (always)
  Eigen::VectorXd Kq;           // elastic force K(q) q (unless kNoElastic)
  Eigen::MatrixXd dKq;          // its Jacobian d(K(q) q)/dq, block diagonal [kElasticJacobian]
  double kinetic = 0.0;         // 1/2 qd^T M qd (J) [kMass with qd of size n]
  double gravity_energy = 0.0;  // V_g = -sum dm g . p (J), zero at the base height
  double elastic_energy = 0.0;  // U_e of core/elastic.hpp (J), zero at rest

  // Sweep scratch (one entry per column): base-frame and point Jacobian columns of the generic
  // 3D sweep (values, and values with rates), of the planar sweep, and their products.
  struct Scratch {
    std::vector<V3<double>> jbv, jbw, jv, jw;
    std::vector<V3<Dual>> djbv, djbw, djv, djw;
    std::vector<V2<double>> pjbv, pjv;
    std::vector<V2<Dual>> dpjbv, dpjv;
    std::vector<double> pjbw, pjw;
    std::vector<std::array<double, 6>> cols;  // Jv, Jw values at the current point
    std::vector<double> tw;                   // t . Jw_j
  } scratch;
};

class PccDynamics {
 public:
  PccDynamics(const RobotModel& model, const DynamicsConfig& params);

  int dof() const { return n_; }
  int segments() const { return segments_; }
  int vars_per_segment() const { return vps_; }
  bool planar() const { return planar_; }
  const DynamicsConfig& params() const { return params_; }
  double rest_length_m(int segment) const { return l0_[segment]; }

  // Parts of DynamicsData that evaluate fills besides G, Kq and the energies (always, unless
  // kForcesOnly: the energies are then left NaN, for Newton residuals and the controller).
  // kMass: M (and the kinetic energy when qd has size n). kMassTimes: M w for the w given,
  // without M (O(n) per quadrature point instead of O(n^2)). kCoriolis: C(q, qd) qd.
  // kElasticJacobian: dKq too. kNoElastic: Kq, dKq and the elastic energy are not computed
  // (left as they were). qd is read only for kCoriolis and the kinetic energy.
  static constexpr unsigned kMass = 1u, kMassTimes = 2u, kCoriolis = 4u, kForcesOnly = 8u,
                            kElasticJacobian = 16u, kNoElastic = 32u;
  void evaluate(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, unsigned parts,
                DynamicsData& data, const Eigen::VectorXd* w = nullptr) const {
    evaluate_with(q, qd, parts, data, w, true);
  }
  // The same through the generic sweeps only (one 3D segment otherwise takes the four-lane
  // kernel of dynamics_one_segment.cpp): the reference that kernel is tested against.
  void evaluate_generic(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, unsigned parts,
                        DynamicsData& data, const Eigen::VectorXd* w = nullptr) const {
    evaluate_with(q, qd, parts, data, w, false);
  }

  // Elastic force K(q) q (per segment, closed form), its energy U_e (J) and, when given, its
  // Jacobian (block diagonal).
  void elastic(const Eigen::VectorXd& q, Eigen::VectorXd& Kq, double* energy = nullptr,
               Eigen::MatrixXd* jacobian = nullptr) const;

  // Diagonals (size n) of the damping R and of the creep's G1 (decay), G2 (coupling) and Klm
  // (gain); the creep's all zero when params().creep is false.
  const Eigen::VectorXd& damping_diagonal() const { return damping_; }
  const Eigen::VectorXd& creep_decay() const { return creep_decay_; }
  const Eigen::VectorXd& creep_coupling() const { return creep_coupling_; }
  const Eigen::VectorXd& creep_gain() const { return creep_gain_; }
  bool creep() const { return params_.creep; }
  // Per entry, gain / coupling and gain decay / coupling (0 where the coupling is 0): the creep
  // storage 1/2 sum w_s lam^2 and its dissipation rate sum w_d lam^2.
  const Eigen::VectorXd& creep_storage_weight() const { return creep_storage_; }
  const Eigen::VectorXd& creep_dissipation_weight() const { return creep_dissipation_; }
  // Creep storage 1/2 sum_j (gain_j / coupling_j) lam_j^2 (J; entries with zero coupling count 0):
  // with it, T + V_g + U_e + this decreases at the rate qd^T R qd + lam^T Klm G2^-1 G1 lam
  // minus the input power where the model is passive (docs/MATH.md).
  double creep_energy(const Eigen::VectorXd& lam) const;

  // Tip position (m, world frame) of the dynamic model's own backbone.
  Eigen::Vector3d tip_position_m(const Eigen::VectorXd& q) const;

 private:
  friend struct DynamicsData;
  int n_ = 0, segments_ = 0, vps_ = 3;
  bool planar_ = false;
  DynamicsConfig params_;
  std::vector<double> l0_, mass_;        // rest length (m) and mass at rest (kg) per segment
  std::vector<double> nodes_, weights_;  // Gauss-Legendre on [0, 1]
  double c_rot_ = 0.0;                   // r0^2 / 4
  Eigen::Matrix3d base_;                 // local base frame -> world
  Eigen::Vector3d gravity_local_;        // gravity in the base frame
  Eigen::VectorXd damping_, creep_decay_, creep_coupling_, creep_gain_, creep_storage_,
      creep_dissipation_;
  // One 3D segment: the lanes of the four-points-at-a-time kernel (rest arc position sigma l0,
  // body mass at rest (0 for the payload), point mass (the payload's), slice inertia factor
  // before the convention's scaling; padded to a multiple of 4) and the largest arc position.
  // Empty otherwise.
  std::vector<double> lane_s_, lane_dm_, lane_point_, lane_rot_;
  double lane_s_max_ = 0.0;

  // Per-segment factors of the mass convention at strain eps: the body's mass and slice
  // inertia scale by mass_scale(eps) and rot_scale(s, eps) relative to m0 / l0 and r0^2 / 4
  // (the code's m0 / (l0 (1 + eps)) and r0^2 / (4 l0 (1 + eps))).
  double mass_scale(double eps) const {
    return params_.mass_convention == MassConvention::Code ? 1.0 / (1.0 + eps) : 1.0;
  }
  double rot_scale(int segment, double eps) const {
    return params_.mass_convention == MassConvention::Code ? 1.0 / (l0_[segment] * (1.0 + eps))
                                                           : 1.0;
  }
  void evaluate_with(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, unsigned parts,
                     DynamicsData& data, const Eigen::VectorXd* w, bool kernel) const;

  // The sweeps behind evaluate (dynamics_sweep.cpp, dynamics_one_segment.cpp): M / M w / C qd /
  // G and V_g into data.
  void sweep_spatial(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd* w,
                     unsigned parts, DynamicsData& data) const;
  void sweep_planar(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd* w,
                    unsigned parts, DynamicsData& data) const;
  void sweep_one_segment(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                         const Eigen::VectorXd* w, unsigned parts, DynamicsData& data) const;
};

}  // namespace softik::core
