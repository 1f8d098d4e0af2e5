#pragma once
// The workspace sampler's hot loop: configuration n of a low-discrepancy sequence inside the
// bounds, its tip by the IK's forward kinematics (drift compensation included), the position
// Jacobian, and the dexterity measures derived from it. Units: mm and rad; positions in the
// robot's base frame (planar robots: the X-Y plane, z = 0), as core/kinematics.hpp.
//
// One 3D segment and planar chains have their own fused, allocation-free paths (a second
// implementation of core::TipJacobian, each segment's sin/cos computed once, no rotation
// matrices in the plane); 3D chains of two or more segments call core::TipJacobian itself.
// tests/core/workspace_kernel_test.cpp checks every path against core::tip_position and
// core::TipJacobian to rounding.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/jacobian.hpp"
#include "core/model.hpp"

namespace softik::core {

// The configuration variables a sample varies: per segment (dL, theta, phi) in 3D, (dL, theta)
// in the plane (phi stays 0). phi is unbounded in the model: it is sampled over [-pi, pi).
struct SampleSpace {
  std::vector<double> lo, span;  // variable j = lo[j] + u_j * span[j], u_j in [0, 1)
  std::vector<int> slot;         // variable j is q[slot[j]] (q's layout, core/model.hpp)
  int dimension() const { return static_cast<int>(lo.size()); }
};
SampleSpace sample_space(const RobotModel& model);

// The scrambled Halton sequence: coordinate j of point n is the radical inverse of n in the j-th
// prime base with the digits permuted (a fixed permutation per base keeping 0, drawn by
// Fisher-Yates from std::mt19937_64 seeded with the base, so the same on every platform). Each
// coordinate is kept as an exact integer numerator over b^K (K digits, b^K <= 2^53), so point n is
// exact and the same whether computed directly or by stepping a cursor, and independent of how the
// index range is split between threads. b^K >= 2^27 for every
// base used, more than the 10^8 samples a scene may ask for. Projections on pairs of coordinates
// stay uniform in the dimensions used here (tests/core/workspace_kernel_test.cpp, up to 12).
class LowDiscrepancySequence {
 public:
  explicit LowDiscrepancySequence(int dimension);
  int dimension() const { return static_cast<int>(bases_.size()); }
  // u = point n (size dimension()), each in [0, 1).
  void point(std::uint64_t n, double* u) const;

  // Steps through consecutive points from a start index (the sampler's blocks).
  class Cursor {
   public:
    Cursor(const LowDiscrepancySequence& seq, std::uint64_t start);
    // u = the current point; then moves to the next index.
    void next(double* u);

   private:
    void carry(std::size_t dimension);  // the least significant digit wraps: the rare path
    const LowDiscrepancySequence* seq_;
    std::vector<std::uint16_t> digits_;     // K digits per dimension, least significant first
    std::vector<std::uint64_t> numerator_;  // per dimension
    std::vector<std::size_t> offset_;       // where each dimension's digits start
  };

 private:
  struct Base {
    int b = 2, digits = 0;              // K
    double inverse_scale = 0.0;         // 1 / b^K
    std::vector<std::uint64_t> weight;  // b^(K-1-k) for digit k
    std::vector<std::uint16_t> perm;    // digit permutation, perm[0] = 0
    std::vector<std::int64_t> step;     // (perm[d+1] - perm[d]) b^(K-1): digit 0 going d -> d+1
  };
  std::vector<Base> bases_;
};

// Dexterity of a position Jacobian J (3 x 3N in 3D, the x-y rows 2 x 2N in the plane), with
// q's units (mm per mm for dL, mm per rad for theta and phi):
//   manipulability     w = sqrt(det(J J^T))  (Yoshikawa; 3D: product of the 3 singular values)
//   inverse_condition  sigma_min / sigma_max in [0, 1] (0: singular)
struct Dexterity {
  double manipulability = 0.0;
  double inverse_condition = 0.0;
};

// One evaluated sample.
struct TipSample {
  Eigen::Vector3d tip_mm = Eigen::Vector3d::Zero();
  Dexterity dexterity;
};

// Dexterity from the symmetric positive semi-definite A = J J^T (3x3 in 3D, the leading 2x2
// block in the plane) and, when J is square, det_j = det(J) (w = |det J| is then exact near
// singular postures; pass NaN otherwise).
Dexterity dexterity_from_gram(const Eigen::Matrix3d& a, bool planar, double det_j);

// Tip, Jacobian and dexterity of configurations of one robot. The model is copied (constant);
// the per-thread scratch is explicit (Scratch), so one kernel serves every thread.
class WorkspaceKernel {
 public:
  explicit WorkspaceKernel(const RobotModel& model);

  // Per-thread buffers (allocated once by make_scratch()).
  struct Scratch {
    Configuration q;            // the chain path's configuration
    TipJacobian chain;          // the chain path (3D, >= 2 segments): core::TipJacobian itself
    Eigen::Matrix3Xd jacobian;  // 3 x 3N in q's layout (planar: rows x, y, 0), when asked for
    std::vector<double> col_x, col_y;  // the planar path's Jacobian columns (2 per segment)
    std::vector<double> end_x, end_y;  // the planar path's segment ends (mm)
  };
  Scratch make_scratch() const;

  const RobotModel& model() const { return model_; }
  const SampleSpace& space() const { return space_; }

  // q (size 3N, q's layout) -> tip and dexterity. With jacobian = true the position Jacobian is
  // left in scratch.jacobian (the fast paths skip it otherwise).
  TipSample evaluate(const double* q, Scratch& scratch, bool jacobian = false) const;

  // The configuration of sample u (size space().dimension(), each in [0, 1)) into q (size 3N).
  void configuration(const double* u, double* q) const;

 private:
  TipSample one_segment_3d(const double* q, Scratch& s, bool jacobian) const;
  TipSample planar(const double* q, Scratch& s, bool jacobian) const;
  TipSample chain_3d(const double* q, Scratch& s, bool jacobian) const;

  RobotModel model_;
  SampleSpace space_;
};

}  // namespace softik::core
