// Inverse kinematics along a trajectory (MATH.md section 7).
//
// Sections:
//   [Layout]     optimisation variables x (scaled q), bounds, signed theta
//   [Workspace]  cached evaluation of residuals and Jacobians at x
//   [Refine]     damped least squares with strict-priority null-space secondary task
//   [Sqp]        NLopt LD_SLSQP stages (C API; result codes, not exceptions)
//   [Track]      per-point driver: warm start, solver choice, bookkeeping
//
// Variables: per segment x = (dL / L, theta, phi) (planar: (dL / L, theta)), so every column of
// the Jacobian is in mm per unit and of similar size. A 3D segment whose bending range starts at
// 0 is solved with a signed theta in [-max, max]: (theta, phi) and (-theta, phi + pi) are the same
// posture, so a path through the base axis does not hit the theta = 0 bound, and the bending plane
// never has to jump. Results are mapped back to theta >= 0 (canonical), phi unwrapped.
#include "core/ik_solver.hpp"

#include <nlopt.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <numbers>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include "core/enum_names.hpp"
#include "core/jacobian.hpp"
#include "core/kinematics.hpp"

namespace softik::core {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kInf = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------------------------
// [Layout]

struct Layout {
  int segments = 0;
  int per = 3;  // variables per segment (planar: 2)
  int m = 0;    // number of variables
  int rows = 3; // position residual rows (planar: 2)
  std::vector<int> q_index;       // x_k -> q index
  Eigen::VectorXd scale;          // q[q_index[k]] = scale[k] * x[k]
  Eigen::VectorXd lo, hi;         // bounds of x (phi: +-inf)
  std::vector<bool> signed_theta; // per segment: theta solved in [-max, max]
  std::vector<bool> is_phi;       // per variable
  std::vector<bool> is_theta;

  Layout(const RobotModel& model) {
    segments = model.segment_count();
    per = model.planar() ? 2 : 3;
    rows = model.planar() ? 2 : 3;
    m = segments * per;
    q_index.resize(static_cast<std::size_t>(m));
    scale.resize(m);
    lo.resize(m);
    hi.resize(m);
    is_phi.assign(static_cast<std::size_t>(m), false);
    is_theta.assign(static_cast<std::size_t>(m), false);
    signed_theta.assign(static_cast<std::size_t>(segments), false);
    for (int i = 0; i < segments; ++i) {
      const SegmentSpec& s = model.segments[static_cast<std::size_t>(i)];
      const int k = per * i;
      q_index[static_cast<std::size_t>(k)] = 3 * i;
      scale[k] = s.length_mm;
      lo[k] = s.extension_min_mm / s.length_mm;
      hi[k] = s.extension_max_mm / s.length_mm;
      q_index[static_cast<std::size_t>(k + 1)] = 3 * i + 1;
      scale[k + 1] = 1.0;
      is_theta[static_cast<std::size_t>(k + 1)] = true;
      const bool signed_ok = !model.planar() && s.bending_min_rad == 0.0;
      signed_theta[static_cast<std::size_t>(i)] = signed_ok;
      lo[k + 1] = signed_ok ? -s.bending_max_rad : s.bending_min_rad;
      hi[k + 1] = s.bending_max_rad;
      if (per == 3) {
        q_index[static_cast<std::size_t>(k + 2)] = 3 * i + 2;
        scale[k + 2] = 1.0;
        lo[k + 2] = -kInf;
        hi[k + 2] = kInf;
        is_phi[static_cast<std::size_t>(k + 2)] = true;
      }
    }
  }

  void to_q(const double* x, Configuration* q) const {
    for (int k = 0; k < m; ++k) (*q)[q_index[static_cast<std::size_t>(k)]] = scale[k] * x[k];
  }
  void to_x(const Configuration& q, Eigen::VectorXd* x) const {
    for (int k = 0; k < m; ++k) (*x)[k] = q[q_index[static_cast<std::size_t>(k)]] / scale[k];
  }
  void clamp(Eigen::VectorXd* x) const {
    for (int k = 0; k < m; ++k) (*x)[k] = std::clamp((*x)[k], lo[k], hi[k]);
  }
};

// Maps signed thetas to theta >= 0 (theta -> -theta, phi -> phi + pi). Under the paper's
// chaining the flip also twists the next segment's frame by pi, so its phi moves by -pi.
void canonicalise(const RobotModel& model, const Layout& layout, Configuration* q) {
  for (int i = 0; i < layout.segments; ++i) {
    if (!layout.signed_theta[static_cast<std::size_t>(i)] || (*q)[3 * i + 1] >= 0.0) continue;
    (*q)[3 * i + 1] = -(*q)[3 * i + 1];
    (*q)[3 * i + 2] += kPi;
    if (model.convention == Convention::Paper && i + 1 < layout.segments) (*q)[3 * (i + 1) + 2] -= kPi;
  }
}

// ---------------------------------------------------------------------------------------------
// [Workspace]

struct Workspace {
  const RobotModel& model;
  const IkOptions& options;
  Layout layout;
  bool secondary = false;
  int sec_rows = 0;  // secondary residual rows in refine (planar 1, 3D 3)

  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  Eigen::Vector3d dir_target = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d b1 = Eigen::Vector3d::UnitX(), b2 = Eigen::Vector3d::UnitY();  // span of dir_target's complement
  Eigen::VectorXd x_prev;  // warm start of the current point (objective of SQP stage A)

  // Evaluation cache
  Configuration q;
  TipJacobian jac;
  Eigen::VectorXd x_eval;
  bool have_eval = false;
  Eigen::Vector3d e1 = Eigen::Vector3d::Zero();  // target - tip (planar: z = 0)
  Eigen::Matrix3Xd J1;                           // d tip / d x (rows beyond `rows` are zero)
  Eigen::Vector3d e2 = Eigen::Vector3d::Zero();  // secondary residual (planar: [alpha - sum theta, 0, 0])
  Eigen::Matrix3Xd J2;                           // d (secondary quantity) / d x
  double pos_error = 0.0, sec_error = 0.0;

  // Refine buffers
  Eigen::VectorXd step, fixed_step, x_try, free_mask;
  Eigen::MatrixXd P;
  Eigen::Matrix3Xd J1f, J2P;

  int evaluations = 0;

  Workspace(const RobotModel& m, const IkOptions& o) : model(m), options(o), layout(m) {
    secondary = (o.secondary == SecondaryTask::TipAngle && m.planar()) ||
                (o.secondary == SecondaryTask::TipDirection && !m.planar());
    sec_rows = !secondary ? 0 : (m.planar() ? 1 : 3);
    if (secondary && !m.planar()) {
      dir_target = o.secondary_direction.normalized();
      const Eigen::Vector3d seed = std::abs(dir_target.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
      b1 = (seed - seed.dot(dir_target) * dir_target).normalized();
      b2 = dir_target.cross(b1);
    }
    const int mm = layout.m;
    q = Configuration::Zero(kVarsPerSegment * m.segment_count());
    x_eval.resize(mm);
    x_prev = Eigen::VectorXd::Zero(mm);
    J1.resize(3, mm);
    J2.resize(3, mm);
    J1f.resize(3, mm);
    J2P.resize(3, mm);
    step.resize(mm);
    fixed_step.resize(mm);
    x_try.resize(mm);
    free_mask.resize(mm);
    P.resize(mm, mm);
  }

  // Evaluates residuals and Jacobians at x (cached by value).
  void evaluate(const double* x) {
    const int mm = layout.m;
    if (have_eval && std::memcmp(x, x_eval.data(), sizeof(double) * static_cast<std::size_t>(mm)) == 0) return;
    std::memcpy(x_eval.data(), x, sizeof(double) * static_cast<std::size_t>(mm));
    have_eval = true;
    ++evaluations;
    layout.to_q(x, &q);
    jac.evaluate(model, q, secondary && !model.planar());
    const Eigen::Matrix3Xd& jp = jac.position();
    for (int k = 0; k < mm; ++k) J1.col(k) = jp.col(layout.q_index[static_cast<std::size_t>(k)]) * layout.scale[k];
    e1 = target - jac.tip();
    if (model.planar()) {
      e1.z() = 0.0;
      J1.row(2).setZero();
    }
    pos_error = e1.norm();
    if (!secondary) return;
    if (model.planar()) {
      double sum = 0.0;
      J2.setZero();
      for (int k = 0; k < mm; ++k)
        if (layout.is_theta[static_cast<std::size_t>(k)]) {
          sum += x[k];
          J2(0, k) = 1.0;
        }
      e2 = Eigen::Vector3d(options.secondary_angle_rad - sum, 0.0, 0.0);
      sec_error = std::abs(e2.x());
    } else {
      const Eigen::Matrix3Xd& jd = jac.direction_jacobian();
      for (int k = 0; k < mm; ++k) J2.col(k) = jd.col(layout.q_index[static_cast<std::size_t>(k)]) * layout.scale[k];
      const Eigen::Vector3d& d = jac.direction();
      e2 = dir_target - d;
      sec_error = std::atan2(d.cross(dir_target).norm(), d.dot(dir_target));
    }
  }
  void invalidate() { have_eval = false; }
};

// ---------------------------------------------------------------------------------------------
// [Refine]

struct RefineResult {
  int iterations = 0;
};

// Computes a strict-priority damped least-squares step at the current evaluation, freezing
// variables that would leave their bounds (they move exactly onto the bound instead).
void compute_step(Workspace& w, const Eigen::VectorXd& x, double lambda2, bool use_secondary) {
  const Layout& L = w.layout;
  const int m = L.m;
  w.free_mask.setOnes();
  w.fixed_step.setZero();
  for (int round = 0; round <= m; ++round) {
    // Residuals corrected for the frozen variables' moves onto their bounds
    const Eigen::Vector3d e1 = w.e1 - w.J1 * w.fixed_step;
    w.J1f = w.J1 * w.free_mask.asDiagonal();
    Eigen::Matrix3d A = w.J1f * w.J1f.transpose();
    const double tr = A.trace();
    A.diagonal().array() += lambda2 * (tr > 0 ? tr : 1.0) + 1e-300;
    if (w.layout.rows == 2) A(2, 2) = 1.0;
    const Eigen::Matrix3d Ainv = A.inverse();
    const Eigen::Vector3d y1 = Ainv * e1;
    w.step.noalias() = w.J1f.transpose() * y1;
    if (use_secondary) {
      // Null-space projector of the primary task on the free variables
      w.P.noalias() = -(w.J1f.transpose() * (Ainv * w.J1f));
      w.P.diagonal() += w.free_mask;
      const Eigen::Vector3d r2 = w.e2 - w.J2 * w.fixed_step - w.J2 * w.step;
      w.J2P.noalias() = w.J2 * w.P;
      Eigen::Matrix3d B = w.J2P * w.J2P.transpose();
      B.diagonal().array() += 1e-10 * std::max(1.0, B.trace());
      if (w.sec_rows == 1) {
        B(1, 1) = 1.0;
        B(2, 2) = 1.0;
      }
      const Eigen::Vector3d y2 = B.inverse() * r2;
      w.step.noalias() += w.J2P.transpose() * y2;
    }
    w.step += w.fixed_step;
    // Freeze the variables that would cross a bound, at the bound
    bool changed = false;
    for (int k = 0; k < m; ++k) {
      if (w.free_mask[k] == 0.0) continue;
      const double next = x[k] + w.step[k];
      if (next < L.lo[k] || next > L.hi[k]) {
        w.free_mask[k] = 0.0;
        w.fixed_step[k] = std::clamp(next, L.lo[k], L.hi[k]) - x[k];
        changed = true;
      }
    }
    if (!changed) return;
  }
}

// Damped least squares from x (in place): position first, the secondary task in the null space.
// Stops when the position (and, if asked, the secondary task) is met, or when it stalls.
RefineResult refine(Workspace& w, Eigen::VectorXd& x, int max_iterations, bool use_secondary) {
  RefineResult out;
  const double pos_goal = 0.5 * w.options.tolerance_mm;
  const double sec_goal = 0.5 * w.options.secondary_tolerance_rad;
  use_secondary = use_secondary && w.secondary;
  double lambda2 = 1e-12;
  int stalls = 0;
  w.evaluate(x.data());
  while (out.iterations < max_iterations) {
    const double pos = w.pos_error, sec = use_secondary ? w.sec_error : 0.0;
    if (pos <= pos_goal && (!use_secondary || sec <= sec_goal)) break;
    ++out.iterations;
    compute_step(w, x, lambda2, use_secondary);
    w.x_try = x + w.step;
    w.layout.clamp(&w.x_try);
    w.evaluate(w.x_try.data());
    // Accept: the position improves, or it stays met while the secondary improves
    const bool pos_met = pos <= w.options.tolerance_mm;
    bool accept;
    if (!pos_met) {
      accept = w.pos_error < pos;
    } else {
      accept = w.pos_error <= std::max(pos, w.options.tolerance_mm) && (!use_secondary || w.sec_error < sec);
    }
    if (accept) {
      const bool tiny = pos_met ? (sec - w.sec_error) <= 1e-3 * sec : (pos - w.pos_error) <= 1e-6 * pos;
      stalls = tiny ? stalls + 1 : 0;
      x.swap(w.x_try);
      lambda2 = std::max(lambda2 * 0.1, 1e-14);
      if (stalls >= 4) break;
    } else {
      w.evaluate(x.data());
      lambda2 *= 100.0;
      if (lambda2 > 1e6) break;
    }
  }
  w.evaluate(x.data());
  return out;
}

// Moves the bending plane of straight segments toward the target. At theta = 0 phi has no
// effect (its Jacobian column vanishes), so the solver cannot find the right plane by itself.
void reseed_straight_segments(Workspace& w, Eigen::VectorXd& x) {
  if (w.model.planar()) return;
  const Layout& L = w.layout;
  bool any_straight = false;
  for (int i = 0; i < L.segments; ++i) any_straight = any_straight || std::abs(x[L.per * i + 1]) < 1e-6;
  if (!any_straight) return;
  Configuration q(kVarsPerSegment * L.segments);
  L.to_q(x.data(), &q);
  // Base frames of the segments
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rot = Eigen::Matrix3d::Identity();
  SegmentLocal s;
  bool changed = false;
  for (int i = 0; i < L.segments; ++i) {
    if (std::abs(q[3 * i + 1]) < 1e-6) {
      const Eigen::Vector3d local = rot.transpose() * (w.target - pos);
      if (std::hypot(local.x(), local.y()) > 1e-9) {
        double phi = std::atan2(local.y(), local.x());
        // Stay within pi of the old value (continuity of the unwrapped angle)
        phi += 2 * kPi * std::round((q[3 * i + 2] - phi) / (2 * kPi));
        const double delta = phi - q[3 * i + 2];
        q[3 * i + 2] = phi;
        // Under the paper's chaining phi also twists the next frame: compensate
        if (w.model.convention == Convention::Paper && i + 1 < L.segments) q[3 * (i + 1) + 2] -= delta;
        changed = true;
      }
    }
    segment_local(w.model, i, q[3 * i], q[3 * i + 1], q[3 * i + 2], false, &s);
    pos += rot * s.p;
    rot = rot * s.R;
  }
  if (changed) L.to_x(q, &x);
}

// ---------------------------------------------------------------------------------------------
// [Sqp]

struct NloptDeleter {
  void operator()(nlopt_opt o) const { nlopt_destroy(o); }
};
using NloptHandle = std::unique_ptr<std::remove_pointer_t<nlopt_opt>, NloptDeleter>;

// Stage A objective: minimal motion from the warm start, 1/2 |x - x_prev|^2.
double objective_motion(unsigned n, const double* x, double* grad, void* data) {
  auto* w = static_cast<Workspace*>(data);
  double f = 0.0;
  for (unsigned k = 0; k < n; ++k) {
    const double d = x[k] - w->x_prev[static_cast<int>(k)];
    f += 0.5 * d * d;
    if (grad) grad[k] = d;
  }
  return f;
}

// Stage B objective: the secondary task's squared residual (it yields to the position).
double objective_secondary(unsigned n, const double* x, double* grad, void* data) {
  auto* w = static_cast<Workspace*>(data);
  w->evaluate(x);
  if (grad)
    for (unsigned k = 0; k < n; ++k) grad[k] = -w->e2.dot(w->J2.col(static_cast<int>(k)));
  return 0.5 * w->e2.squaredNorm();
}

// Stage C objective: the squared position error (closest reachable posture).
double objective_position(unsigned n, const double* x, double* grad, void* data) {
  auto* w = static_cast<Workspace*>(data);
  w->evaluate(x);
  if (grad)
    for (unsigned k = 0; k < n; ++k) grad[k] = -w->e1.dot(w->J1.col(static_cast<int>(k)));
  return 0.5 * w->e1.squaredNorm();
}

// Equality constraints: tip - target (rows), then the secondary rows when `with_secondary`.
template <bool with_secondary>
void constraint_position(unsigned rows, double* result, unsigned n, const double* x, double* grad, void* data) {
  auto* w = static_cast<Workspace*>(data);
  w->evaluate(x);
  const int pr = w->layout.rows;
  for (int r = 0; r < pr; ++r) {
    result[r] = -w->e1[r];
    if (grad)
      for (unsigned k = 0; k < n; ++k) grad[static_cast<unsigned>(r) * n + k] = w->J1(r, static_cast<int>(k));
  }
  if constexpr (with_secondary) {
    if (w->model.planar()) {
      result[pr] = -w->e2.x();
      if (grad)
        for (unsigned k = 0; k < n; ++k) grad[static_cast<unsigned>(pr) * n + k] = w->J2(0, static_cast<int>(k));
    } else {
      // Components of the tip direction orthogonal to the wanted one
      const Eigen::Vector3d& d = w->jac.direction();
      result[pr] = w->b1.dot(d);
      result[pr + 1] = w->b2.dot(d);
      if (grad)
        for (unsigned k = 0; k < n; ++k) {
          grad[static_cast<unsigned>(pr) * n + k] = w->b1.dot(w->J2.col(static_cast<int>(k)));
          grad[static_cast<unsigned>(pr + 1) * n + k] = w->b2.dot(w->J2.col(static_cast<int>(k)));
        }
    }
  }
  (void)rows;
}

class SqpStages {
 public:
  SqpStages(Workspace& w) : w_(w) {
    const auto n = static_cast<unsigned>(w.layout.m);
    const auto pr = static_cast<unsigned>(w.layout.rows);
    const double pos_tol = 0.25 * w.options.tolerance_mm;
    const double sec_tol = 0.25 * w.options.secondary_tolerance_rad;
    // A: reach the target (and the secondary task) with the least motion; stop at the first
    // feasible point (stopval = +inf: any feasible objective value is "good enough")
    a_.reset(nlopt_create(NLOPT_LD_SLSQP, n));
    nlopt_set_min_objective(a_.get(), objective_motion, &w);
    const unsigned sec_rows = w.secondary ? (w.model.planar() ? 1u : 2u) : 0u;
    std::vector<double> tol(pr + sec_rows, pos_tol);
    for (unsigned r = pr; r < pr + sec_rows; ++r) tol[r] = sec_tol;
    if (w.secondary)
      nlopt_add_equality_mconstraint(a_.get(), pr + sec_rows, constraint_position<true>, &w, tol.data());
    else
      nlopt_add_equality_mconstraint(a_.get(), pr, constraint_position<false>, &w, tol.data());
    nlopt_set_stopval(a_.get(), HUGE_VAL);
    nlopt_set_maxeval(a_.get(), w.options.max_iterations);
    // B: the secondary task yields; position as equality constraints
    if (w.secondary) {
      b_.reset(nlopt_create(NLOPT_LD_SLSQP, n));
      nlopt_set_min_objective(b_.get(), objective_secondary, &w);
      nlopt_add_equality_mconstraint(b_.get(), pr, constraint_position<false>, &w, tol.data());
      nlopt_set_ftol_abs(b_.get(), 1e-20);
      nlopt_set_xtol_rel(b_.get(), 1e-12);
      nlopt_set_maxeval(b_.get(), w.options.max_iterations);
    }
    // C: closest reachable posture, bounds only
    c_.reset(nlopt_create(NLOPT_LD_SLSQP, n));
    nlopt_set_min_objective(c_.get(), objective_position, &w);
    nlopt_set_stopval(c_.get(), 0.5 * pos_tol * pos_tol);
    nlopt_set_ftol_abs(c_.get(), 1e-24);
    nlopt_set_xtol_rel(c_.get(), 1e-13);
    nlopt_set_maxeval(c_.get(), w.options.max_iterations);
    lo_.resize(n);
    hi_.resize(n);
  }

  // Runs one stage from x (in place); returns the evaluation count. NLopt's result code is not
  // trusted either way (2.7.1 reports roundoff_limited with a usable x): the caller measures x.
  int run(char stage, Eigen::VectorXd& x) {
    nlopt_opt opt = stage == 'A' ? a_.get() : stage == 'B' ? b_.get() : c_.get();
    const Layout& L = w_.layout;
    // Bounds; phi within 2 pi of the start (never a stall at +-pi)
    for (int k = 0; k < L.m; ++k) {
      const bool phi = L.is_phi[static_cast<std::size_t>(k)];
      lo_[static_cast<std::size_t>(k)] = phi ? -HUGE_VAL : L.lo[k];
      hi_[static_cast<std::size_t>(k)] = phi ? HUGE_VAL : L.hi[k];
    }
    nlopt_set_lower_bounds(opt, lo_.data());
    nlopt_set_upper_bounds(opt, hi_.data());
    const Eigen::VectorXd start = x;
    double f = 0.0;
    const int before = w_.evaluations;
    const nlopt_result r = nlopt_optimize(opt, x.data(), &f);
    const int used = std::max(1, w_.evaluations - before);
    if (r < 0 && r != NLOPT_ROUNDOFF_LIMITED && r != NLOPT_FORCED_STOP) {
      // A failed stage leaves x as NLopt found it; fall back to the start when it is unusable
      if (!x.allFinite()) x = start;
    }
    if (!x.allFinite()) x = start;
    w_.evaluate(x.data());
    return used;
  }

 private:
  Workspace& w_;
  NloptHandle a_, b_, c_;
  std::vector<double> lo_, hi_;
};

// ---------------------------------------------------------------------------------------------
// [Track]

Configuration rest_posture(const RobotModel& model) {
  Configuration q = Configuration::Zero(kVarsPerSegment * model.segment_count());
  for (int i = 0; i < model.segment_count(); ++i) {
    const SegmentSpec& s = model.segments[static_cast<std::size_t>(i)];
    q[3 * i] = std::clamp(0.0, s.extension_min_mm, s.extension_max_mm);
    q[3 * i + 1] = std::clamp(0.0, s.bending_min_rad, s.bending_max_rad);
  }
  return q;
}

}  // namespace

const char* to_string(IkSolverKind kind) { return name_of(kind); }

Status validate_ik(const RobotModel& model, const IkOptions& o) {
  if (model.segment_count() < 1) return invalid_input("robot.segments: at least one segment is needed");
  if (o.solver == IkSolverKind::Analytic && model.segment_count() != 1)
    return invalid_input("ik.solver: \"analytic\" is the closed form of one segment, the robot has " +
                         std::to_string(model.segment_count()) + " (expected sqp or dls)");
  if (o.secondary == SecondaryTask::TipAngle && !model.planar())
    return invalid_input("ik.secondary.kind: tip_angle needs a planar robot (dimension = 2; expected tip_direction)");
  if (o.secondary == SecondaryTask::TipDirection && model.planar())
    return invalid_input("ik.secondary.kind: tip_direction needs a spatial robot (dimension = 3; expected tip_angle)");
  if (o.secondary == SecondaryTask::TipDirection && !(o.secondary_direction.norm() > 0.0))
    return invalid_input("ik.secondary.direction: must be a non-zero vector");
  if (!(o.tolerance_mm > 0.0)) return invalid_input("ik.tolerance_mm: must be > 0");
  if (o.max_iterations < 1) return invalid_input("ik.max_iterations: must be >= 1");
  return Status::success();
}

bool closed_form_ik(const RobotModel& model, const Eigen::Vector3d& target, double phi_near, Configuration* q) {
  SOFTIK_CHECK(model.segment_count() == 1, "expected 1 segment, got " << model.segment_count());
  const SegmentSpec& s = model.segments[0];
  *q = Configuration::Zero(3);
  double theta, l, phi;
  if (model.planar()) {
    // Planar: internal frame x = Y (bending), z = X (tangent); theta signed
    const double X = target.x(), Y = target.y();
    theta = 2.0 * std::atan2(Y, X);
    l = std::abs(Y) < 1e-300 ? X : (X * X + Y * Y) / (2.0 * Y) * theta;
    phi = 0.0;
  } else {
    const double r = std::hypot(target.x(), target.y()), z = target.z();
    if (r < 1e-300) {
      theta = 0.0;
      l = z;
      phi = phi_near;
    } else {
      theta = 2.0 * std::atan2(r, z);
      l = (r * r + z * z) / (2.0 * r) * theta;
      phi = std::atan2(target.y(), target.x());
      phi += 2 * kPi * std::round((phi_near - phi) / (2 * kPi));
    }
  }
  // With compensation dL extends the arc; without it, L + dL is the chord sum l / c(theta, n)
  const double dL = model.compensate_drift ? l - s.length_mm : l / drift_factor(theta, model.links) - s.length_mm;
  (*q) << dL, theta, phi;
  const double eps = 1e-12;
  return std::isfinite(dL) && l > 0.0 && dL >= s.extension_min_mm - eps && dL <= s.extension_max_mm + eps &&
         theta >= s.bending_min_rad - eps && theta <= s.bending_max_rad + eps;
}

IkTrack solve_track(const RobotModel& model, const IkOptions& options, const Trajectory& path,
                    const Configuration& initial) {
  SOFTIK_CHECK(validate_ik(model, options).ok(), validate_ik(model, options).error().message);
  SOFTIK_CHECK_SIZE(path.t_s.size(), path.p_mm.size());
  IkTrack track;
  track.solver = options.solver;
  track.points.resize(path.size());
  Workspace w(model, options);
  const Layout& L = w.layout;
  std::unique_ptr<SqpStages> sqp;
  if (options.solver == IkSolverKind::Sqp) sqp = std::make_unique<SqpStages>(w);

  // Warm start: the given configuration or the straight rest posture, in bounds
  Configuration q0 = initial.size() == kVarsPerSegment * model.segment_count() ? initial : rest_posture(model);
  Eigen::VectorXd x(L.m);
  L.to_x(q0, &x);
  L.clamp(&x);
  // The two previous solutions (for the first-order predictor of the warm start)
  Eigen::VectorXd x_last = x, x_last2 = x;
  int solved_in_a_row = 0;

  const std::size_t total = path.size();
  const std::size_t report_every = std::max<std::size_t>(1, (total + 99) / 100);
  const int polish_iterations = std::max(20, options.max_iterations / 4);

  for (std::size_t i = 0; i < total; ++i) {
    const auto start = std::chrono::steady_clock::now();
    IkPoint& pt = track.points[i];
    pt.t_s = path.t_s[i];
    pt.target_mm = path.p_mm[i];
    if (model.planar()) pt.target_mm.z() = 0.0;
    w.target = pt.target_mm;
    w.invalidate();
    int iterations = 0;
    // Warm start: the previous solution, extrapolated along the path when the two previous
    // points converged (x_k ~ 2 x_{k-1} - x_{k-2}: the targets move smoothly)
    if (options.extrapolate_warm_start && solved_in_a_row >= 2) {
      x = 2.0 * x_last - x_last2;
      L.clamp(&x);
    }

    bool closed_form_done = false;
    if (options.solver == IkSolverKind::Analytic) {
      // Closed form; out of bounds falls back to the closest reachable posture (DLS)
      Configuration qc;
      L.to_q(x.data(), &w.q);
      if (closed_form_ik(model, w.target, model.planar() ? 0.0 : w.q[2], &qc)) {
        L.to_x(qc, &x);
        L.clamp(&x);
        iterations = 1;
        closed_form_done = true;
        w.evaluate(x.data());
      }
    }
    if (!closed_form_done) {
      reseed_straight_segments(w, x);
      w.x_prev = x;
      w.evaluate(x.data());
      const double tol = options.tolerance_mm;
      const bool pos_done = w.pos_error <= tol;
      if (options.solver == IkSolverKind::Sqp) {
        // A: reach (with the secondary task), then polish the last digits by Newton steps
        if (!(pos_done && (!w.secondary || w.sec_error <= options.secondary_tolerance_rad)))
          iterations += sqp->run('A', x);
        iterations += refine(w, x, polish_iterations, true).iterations;
        // C: not reached: closest reachable posture
        if (w.pos_error > tol) {
          iterations += sqp->run('C', x);
          iterations += refine(w, x, polish_iterations, false).iterations;
        }
        // B: position met but the secondary task not: let it yield as little as possible
        if (w.secondary && w.pos_error <= tol && w.sec_error > options.secondary_tolerance_rad) {
          iterations += sqp->run('B', x);
          iterations += refine(w, x, polish_iterations, true).iterations;
        }
      } else {
        // DLS: both tasks; if the position is not met, position alone; then the secondary task
        // again in the position's null space (it only accepts steps that keep the position)
        iterations += refine(w, x, options.max_iterations, true).iterations;
        if (w.secondary && w.pos_error > tol) {
          iterations += refine(w, x, options.max_iterations, false).iterations;
          if (w.pos_error <= tol) iterations += refine(w, x, options.max_iterations, true).iterations;
        }
      }
    }

    // Bookkeeping (reported q canonical: theta >= 0 where the bounds say so)
    w.evaluate(x.data());
    solved_in_a_row = w.pos_error <= options.tolerance_mm ? solved_in_a_row + 1 : 0;
    x_last2.swap(x_last);
    x_last = x;
    pt.q = Configuration(kVarsPerSegment * model.segment_count());
    pt.q.setZero();
    L.to_q(x.data(), &pt.q);
    canonicalise(model, L, &pt.q);
    pt.tip_mm = w.jac.tip();
    if (model.planar()) pt.tip_mm.z() = 0.0;
    pt.error_mm = (pt.target_mm - pt.tip_mm).norm();
    pt.converged = std::isfinite(pt.error_mm) && pt.error_mm <= options.tolerance_mm;
    pt.iterations = iterations;
    pt.secondary_error = w.secondary ? w.sec_error : 0.0;
    pt.secondary_met = !w.secondary || w.sec_error <= options.secondary_tolerance_rad;
    pt.solve_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
    if (options.on_progress && ((i + 1) % report_every == 0 || i + 1 == total)) options.on_progress(i + 1, total);
  }
  return track;
}

}  // namespace softik::core
