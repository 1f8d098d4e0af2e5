#pragma once
// Internals of the IK shared by the track driver (core/ik_solver.cpp) and the global fallback
// (core/ik_global.cpp); not a public API. One Workspace per track (Pinocchio's Data): the
// variable layout, the cached evaluation of residuals, Jacobians, clearances and static
// pressures, and the buffers of the two local methods:
//   refine()    damped least squares with a strict-priority null-space secondary task
//   SqpStages   NLopt LD_SLSQP stages (C API; result codes, not exceptions):
//               A reach with the least motion, B the secondary task yields, C the closest
//               reachable posture, P the smallest static pressures (min_pressure), M the
//               posture nearest a reference that keeps the position (the global fallback)
// Variables: per segment x = (dL / L, theta, phi) (planar: (dL / L, theta)), so every column of
// the Jacobian is in mm per unit and of similar size. A 3D segment whose bending range starts at
// 0 is solved with a signed theta in [-max, max]: (theta, phi) and (-theta, phi + pi) are the same
// posture, so a path through the base axis does not hit the theta = 0 bound, and the bending plane
// never has to jump. Results are mapped back to theta >= 0 (canonical), phi unwrapped.
#include <nlopt.h>

#include <Eigen/Core>
#include <memory>
#include <type_traits>
#include <vector>

#include "core/clearance.hpp"
#include "core/ik_solver.hpp"
#include "core/jacobian.hpp"
#include "core/static_pressure.hpp"

namespace softik::core::ik_detail {

// Variables of the optimisation and their bounds.
struct Layout {
  int segments = 0;
  int per = 3;                     // variables per segment (planar: 2)
  int m = 0;                       // number of variables
  int rows = 3;                    // position residual rows (planar: 2)
  std::vector<int> q_index;        // x_k -> q index
  Eigen::VectorXd scale;           // q[q_index[k]] = scale[k] * x[k]
  Eigen::VectorXd lo, hi;          // bounds of x (phi: +-inf)
  std::vector<bool> signed_theta;  // per segment: theta solved in [-max, max]
  std::vector<bool> is_phi;        // per variable
  std::vector<bool> is_theta;

  explicit Layout(const RobotModel& model);
  void to_q(const double* x, Configuration* q) const;
  void to_x(const Configuration& q, Eigen::VectorXd* x) const;
  void clamp(Eigen::VectorXd* x) const;
};

// Maps signed thetas to theta >= 0 (theta -> -theta, phi -> phi + pi). Under the paper's
// chaining the flip also twists the next segment's frame by pi, so its phi moves by -pi.
void canonicalise(const RobotModel& model, const Layout& layout, Configuration* q);

// The obstacles' inequality margin: SLSQP aims at a gap of clearance_mm + this, so that the
// constraint tolerance and the Newton polish never take a returned posture below clearance_mm.
inline constexpr double kClearanceMarginMm = 1e-7;

struct Workspace {
  const RobotModel& model;
  const IkConfig& options;
  Layout layout;
  bool secondary = false;     // a residual secondary task (tip angle / tip direction)
  bool min_pressure = false;  // the min_pressure task (stage P)
  int sec_rows = 0;           // secondary residual rows in refine (planar 1, 3D 3)

  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  Eigen::Vector3d dir_target = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d b1 = Eigen::Vector3d::UnitX(),
                  b2 = Eigen::Vector3d::UnitY();  // span of dir_target's complement
  Eigen::VectorXd x_prev;  // reference of the least-motion objective (stage A)

  // Evaluation cache
  Configuration q;
  TipJacobian jac;
  Eigen::VectorXd x_eval;
  bool have_eval = false;
  Eigen::Vector3d e1 = Eigen::Vector3d::Zero();  // target - tip (planar: z = 0)
  Eigen::Matrix3Xd J1;                           // d tip / d x (rows beyond `rows` are zero)
  Eigen::Vector3d e2 =
      Eigen::Vector3d::Zero();  // secondary residual (planar: [alpha - sum theta, 0, 0])
  Eigen::Matrix3Xd J2;          // d (secondary quantity) / d x
  double pos_error = 0.0, sec_error = 0.0;

  // Refine buffers
  Eigen::VectorXd step, fixed_step, x_try, free_mask;
  Eigen::MatrixXd P;
  Eigen::Matrix3Xd J1f, J2P;

  // Obstacles (null without): gaps of the nearest links and their gradient in x (rows x m), cached
  // by x
  std::unique_ptr<BodyClearance> body;
  double clearance_goal_mm = 0.0;  // options.clearance_mm + kClearanceMarginMm
  Configuration q_body;
  Eigen::VectorXd x_body;
  bool have_body = false, have_body_grad = false;
  Eigen::MatrixXd body_grad;

  // Static pressures (null without a static model)
  std::unique_ptr<StaticPressureModel> pressure;
  Configuration q_pressure;

  int evaluations = 0;

  Workspace(const RobotModel& m, const IkConfig& o);

  // Evaluates residuals and Jacobians at x (cached by value).
  void evaluate(const double* x);
  void invalidate() { have_eval = false; }
  // Gaps at x (and their x-gradient when asked); only with obstacles.
  void evaluate_body(const double* x, bool with_gradient);
  // Smallest gap at x (mm; +inf without obstacles).
  double min_gap(const Eigen::VectorXd& x);
  bool collision_free(const Eigen::VectorXd& x) { return min_gap(x) >= options.clearance_mm; }
  // Static pressures at x (Pa); only with a static model.
  const Eigen::VectorXd& pressures(const Eigen::VectorXd& x);
};

// Damped least squares from x (in place): position first, the secondary task in the null space.
// Stops when the position (and, if asked, the secondary task) is met, or when it stalls.
// Returns the iterations taken.
int refine(Workspace& w, Eigen::VectorXd& x, int max_iterations, bool use_secondary);

// refine(), undone when the result collides (obstacles only; otherwise exactly refine()).
int refine_collision_free(Workspace& w, Eigen::VectorXd& x, int max_iterations, bool use_secondary);

// Moves the bending plane of straight segments toward the target. At theta = 0 phi has no
// effect (its Jacobian column vanishes), so the solver cannot find the right plane by itself.
void reseed_straight_segments(Workspace& w, Eigen::VectorXd& x);

struct NloptDeleter {
  void operator()(nlopt_opt o) const { nlopt_destroy(o); }
};
using NloptHandle = std::unique_ptr<std::remove_pointer_t<nlopt_opt>, NloptDeleter>;

class SqpStages {
 public:
  // with_obstacles = false: the stages ignore the workspace's obstacles (a lazy first try).
  explicit SqpStages(Workspace& w, bool with_obstacles = true);

  // Runs one stage ('A', 'B', 'C', 'P' or 'M') from x (in place); returns the evaluation count.
  // NLopt's result code is not trusted either way (2.7.1 reports roundoff_limited with a
  // usable x): the caller measures x. max_evaluations > 0: this run's budget instead of
  // options.max_iterations.
  int run(char stage, Eigen::VectorXd& x, int max_evaluations = 0);

 private:
  Workspace& w_;
  NloptHandle a_, b_, c_, p_, m_;
  std::vector<double> lo_, hi_;
};

}  // namespace softik::core::ik_detail
