// The IK's local methods on one workspace: layout, evaluation, damped least squares, SLSQP.
//
// Sections:
//   [Layout]     optimisation variables x (scaled q), bounds, signed theta
//   [Workspace]  cached evaluation of residuals, Jacobians, clearances, static pressures
//   [Refine]     damped least squares with strict-priority null-space secondary task
//   [Sqp]        NLopt LD_SLSQP stages (C API; result codes, not exceptions)
#include "core/ik_local.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>

#include <Eigen/Geometry>
#include <Eigen/LU>

namespace softik::core::ik_detail {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

// ---------------------------------------------------------------------------------------------
// [Layout]

Layout::Layout(const RobotModel& model) {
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

void Layout::to_q(const double* x, Configuration* q) const {
  for (int k = 0; k < m; ++k) (*q)[q_index[static_cast<std::size_t>(k)]] = scale[k] * x[k];
}
void Layout::to_x(const Configuration& q, Eigen::VectorXd* x) const {
  for (int k = 0; k < m; ++k) (*x)[k] = q[q_index[static_cast<std::size_t>(k)]] / scale[k];
}
void Layout::clamp(Eigen::VectorXd* x) const {
  for (int k = 0; k < m; ++k) (*x)[k] = std::clamp((*x)[k], lo[k], hi[k]);
}

void canonicalise(const RobotModel& model, const Layout& layout, Configuration* q) {
  for (int i = 0; i < layout.segments; ++i) {
    if (!layout.signed_theta[static_cast<std::size_t>(i)] || (*q)[3 * i + 1] >= 0.0) continue;
    (*q)[3 * i + 1] = -(*q)[3 * i + 1];
    (*q)[3 * i + 2] += kPi;
    if (model.convention == Convention::Paper && i + 1 < layout.segments)
      (*q)[3 * (i + 1) + 2] -= kPi;
  }
}

// ---------------------------------------------------------------------------------------------
// [Workspace]

Workspace::Workspace(const RobotModel& m, const IkConfig& o) : model(m), options(o), layout(m) {
  secondary = (o.secondary == SecondaryTask::TipAngle && m.planar()) ||
              (o.secondary == SecondaryTask::TipDirection && !m.planar());
  sec_rows = !secondary ? 0 : (m.planar() ? 1 : 3);
  if (secondary && !m.planar()) {
    dir_target = o.secondary_direction.normalized();
    const Eigen::Vector3d seed =
        std::abs(dir_target.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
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
  min_pressure = o.secondary == SecondaryTask::MinPressure;
  if (!o.obstacles.empty()) {
    body = std::make_unique<BodyClearance>(m, o.obstacles, o.clearance_mm);
    clearance_goal_mm = o.clearance_mm + kClearanceMarginMm;
    q_body = Configuration::Zero(kVarsPerSegment * m.segment_count());
    x_body.resize(mm);
    body_grad.resize(body->rows(), mm);
  }
  if (o.static_pressure) {
    pressure = std::make_unique<StaticPressureModel>(m, *o.static_pressure);
    q_pressure = Configuration::Zero(kVarsPerSegment * m.segment_count());
  }
}

void Workspace::evaluate(const double* x) {
  const int mm = layout.m;
  if (have_eval &&
      std::memcmp(x, x_eval.data(), sizeof(double) * static_cast<std::size_t>(mm)) == 0)
    return;
  std::memcpy(x_eval.data(), x, sizeof(double) * static_cast<std::size_t>(mm));
  have_eval = true;
  ++evaluations;
  layout.to_q(x, &q);
  jac.evaluate(model, q, secondary && !model.planar());
  const Eigen::Matrix3Xd& jp = jac.position();
  for (int k = 0; k < mm; ++k)
    J1.col(k) = jp.col(layout.q_index[static_cast<std::size_t>(k)]) * layout.scale[k];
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
    for (int k = 0; k < mm; ++k)
      J2.col(k) = jd.col(layout.q_index[static_cast<std::size_t>(k)]) * layout.scale[k];
    const Eigen::Vector3d& d = jac.direction();
    e2 = dir_target - d;
    sec_error = std::atan2(d.cross(dir_target).norm(), d.dot(dir_target));
  }
}

void Workspace::evaluate_body(const double* x, bool with_gradient) {
  const int mm = layout.m;
  const bool same = have_body && std::memcmp(x, x_body.data(),
                                             sizeof(double) * static_cast<std::size_t>(mm)) == 0;
  if (same && (have_body_grad || !with_gradient)) return;
  std::memcpy(x_body.data(), x, sizeof(double) * static_cast<std::size_t>(mm));
  have_body = true;
  have_body_grad = with_gradient;
  layout.to_q(x, &q_body);
  body->evaluate(model, q_body, with_gradient);
  if (!with_gradient) return;
  const Eigen::MatrixXd& g = body->gradient();
  for (int k = 0; k < mm; ++k)
    body_grad.col(k) = g.col(layout.q_index[static_cast<std::size_t>(k)]) * layout.scale[k];
}

double Workspace::min_gap(const Eigen::VectorXd& x) {
  if (!body) return kInf;
  evaluate_body(x.data(), false);
  return body->min_gap_mm();
}

const Eigen::VectorXd& Workspace::pressures(const Eigen::VectorXd& x) {
  layout.to_q(x.data(), &q_pressure);
  return pressure->evaluate(q_pressure);
}

// ---------------------------------------------------------------------------------------------
// [Refine]

namespace {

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

}  // namespace

int refine(Workspace& w, Eigen::VectorXd& x, int max_iterations, bool use_secondary) {
  int iterations = 0;
  const double pos_goal = 0.5 * w.options.tolerance_mm;
  const double sec_goal = 0.5 * w.options.secondary_tolerance_rad;
  use_secondary = use_secondary && w.secondary;
  double lambda2 = 1e-12;
  int stalls = 0;
  w.evaluate(x.data());
  while (iterations < max_iterations) {
    const double pos = w.pos_error, sec = use_secondary ? w.sec_error : 0.0;
    if (pos <= pos_goal && (!use_secondary || sec <= sec_goal)) break;
    ++iterations;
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
      accept = w.pos_error <= std::max(pos, w.options.tolerance_mm) &&
               (!use_secondary || w.sec_error < sec);
    }
    if (accept) {
      const bool tiny =
          pos_met ? (sec - w.sec_error) <= 1e-3 * sec : (pos - w.pos_error) <= 1e-6 * pos;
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
  return iterations;
}

int refine_collision_free(Workspace& w, Eigen::VectorXd& x, int max_iterations,
                          bool use_secondary) {
  if (!w.body) return refine(w, x, max_iterations, use_secondary);
  const Eigen::VectorXd before = x;
  const int iterations = refine(w, x, max_iterations, use_secondary);
  if (!w.collision_free(x)) {
    x = before;
    w.evaluate(x.data());
  }
  return iterations;
}

void reseed_straight_segments(Workspace& w, Eigen::VectorXd& x) {
  if (w.model.planar()) return;
  const Layout& L = w.layout;
  bool any_straight = false;
  for (int i = 0; i < L.segments; ++i)
    any_straight = any_straight || std::abs(x[L.per * i + 1]) < 1e-6;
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
        if (w.model.convention == Convention::Paper && i + 1 < L.segments)
          q[3 * (i + 1) + 2] -= delta;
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

namespace {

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
void constraint_position(unsigned rows, double* result, unsigned n, const double* x, double* grad,
                         void* data) {
  auto* w = static_cast<Workspace*>(data);
  w->evaluate(x);
  const int pr = w->layout.rows;
  for (int r = 0; r < pr; ++r) {
    result[r] = -w->e1[r];
    if (grad)
      for (unsigned k = 0; k < n; ++k)
        grad[static_cast<unsigned>(r) * n + k] = w->J1(r, static_cast<int>(k));
  }
  if constexpr (with_secondary) {
    if (w->model.planar()) {
      result[pr] = -w->e2.x();
      if (grad)
        for (unsigned k = 0; k < n; ++k)
          grad[static_cast<unsigned>(pr) * n + k] = w->J2(0, static_cast<int>(k));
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

// Inequality constraints: clearance_goal - gap <= 0 for the nearest links of every obstacle.
void constraint_clearance(unsigned rows, double* result, unsigned n, const double* x, double* grad,
                          void* data) {
  auto* w = static_cast<Workspace*>(data);
  w->evaluate_body(x, grad != nullptr);
  const Eigen::VectorXd& gaps = w->body->gaps();
  for (unsigned r = 0; r < rows; ++r) {
    result[r] = w->clearance_goal_mm - gaps[static_cast<int>(r)];
    if (grad)
      for (unsigned k = 0; k < n; ++k)
        grad[r * n + k] = -w->body_grad(static_cast<int>(r), static_cast<int>(k));
  }
}

// Stage P objective: 1/2 |u / 1 kPa|^2 with u the static pressures; central differences in x
// (the dynamics offer no derivative of G), step 1e-6 (x is in rad and fractions of L).
double objective_pressure(unsigned n, const double* x, double* grad, void* data) {
  auto* w = static_cast<Workspace*>(data);
  constexpr double kScale = 1e-3;  // 1/Pa -> 1/kPa
  const auto value = [&](const Eigen::VectorXd& xv) {
    return 0.5 * (kScale * w->pressures(xv)).squaredNorm();
  };
  Eigen::VectorXd xv = Eigen::Map<const Eigen::VectorXd>(x, static_cast<int>(n));
  const double f = value(xv);
  if (grad) {
    constexpr double h = 1e-6;
    for (unsigned k = 0; k < n; ++k) {
      const double keep = xv[static_cast<int>(k)];
      xv[static_cast<int>(k)] = keep + h;
      const double fp = value(xv);
      xv[static_cast<int>(k)] = keep - h;
      const double fm = value(xv);
      xv[static_cast<int>(k)] = keep;
      grad[k] = (fp - fm) / (2 * h);
    }
  }
  return f;
}

// An SLSQP stage minimising `objective` with the position rows as equality constraints (tol:
// their tolerances), on the options' iteration budget.
NloptHandle position_kept_stage(Workspace& w, nlopt_func objective, const double* tol) {
  NloptHandle h(nlopt_create(NLOPT_LD_SLSQP, static_cast<unsigned>(w.layout.m)));
  nlopt_set_min_objective(h.get(), objective, &w);
  nlopt_add_equality_mconstraint(h.get(), static_cast<unsigned>(w.layout.rows),
                                 constraint_position<false>, &w, tol);
  nlopt_set_maxeval(h.get(), w.options.max_iterations);
  return h;
}

}  // namespace

SqpStages::SqpStages(Workspace& w, bool with_obstacles) : w_(w) {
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
    nlopt_add_equality_mconstraint(a_.get(), pr + sec_rows, constraint_position<true>, &w,
                                   tol.data());
  else
    nlopt_add_equality_mconstraint(a_.get(), pr, constraint_position<false>, &w, tol.data());
  nlopt_set_stopval(a_.get(), HUGE_VAL);
  nlopt_set_maxeval(a_.get(), w.options.max_iterations);
  // B: the secondary task yields; position as equality constraints
  if (w.secondary) {
    b_ = position_kept_stage(w, objective_secondary, tol.data());
    nlopt_set_ftol_abs(b_.get(), 1e-20);
    nlopt_set_xtol_rel(b_.get(), 1e-12);
  }
  // C: closest reachable posture, bounds only
  c_.reset(nlopt_create(NLOPT_LD_SLSQP, n));
  nlopt_set_min_objective(c_.get(), objective_position, &w);
  nlopt_set_stopval(c_.get(), 0.5 * pos_tol * pos_tol);
  nlopt_set_ftol_abs(c_.get(), 1e-24);
  nlopt_set_xtol_rel(c_.get(), 1e-13);
  nlopt_set_maxeval(c_.get(), w.options.max_iterations);
  // P: the smallest static pressures; position as equality constraints
  if (w.min_pressure) {
    p_ = position_kept_stage(w, objective_pressure, tol.data());
    nlopt_set_ftol_rel(p_.get(), 1e-10);
    nlopt_set_xtol_rel(p_.get(), 1e-10);
  }
  // M (the global fallback): the posture nearest the reference x_prev that keeps the position
  if (w.options.global != GlobalSearch::Off) {
    m_ = position_kept_stage(w, objective_motion, tol.data());
    nlopt_set_ftol_abs(m_.get(), 1e-16);
    nlopt_set_xtol_rel(m_.get(), 1e-10);
  }
  // Obstacles: inequalities on the nearest links of every obstacle, in every stage
  if (w.body && with_obstacles) {
    const std::vector<double> gap_tol(static_cast<std::size_t>(w.body->rows()),
                                      0.1 * kClearanceMarginMm);
    for (nlopt_opt o : {a_.get(), b_.get(), c_.get(), p_.get(), m_.get()})
      if (o)
        nlopt_add_inequality_mconstraint(o, static_cast<unsigned>(w.body->rows()),
                                         constraint_clearance, &w, gap_tol.data());
  }
  lo_.resize(n);
  hi_.resize(n);
}

int SqpStages::run(char stage, Eigen::VectorXd& x, int max_evaluations) {
  nlopt_opt opt = stage == 'A'   ? a_.get()
                  : stage == 'B' ? b_.get()
                  : stage == 'P' ? p_.get()
                  : stage == 'M' ? m_.get()
                                 : c_.get();
  SOFTIK_CHECK(opt != nullptr, "stage " << stage << " is not set up for these options");
  const Layout& L = w_.layout;
  // Bounds; phi free (never a stall at +-pi), except in stage P: the static pressures are periodic
  // in phi (the bellows' asymmetry, sin(3 phi)), and a free phi lets SLSQP wind it by tens of
  // radians per point into a worse minimum; there phi stays within pi of the start.
  for (int k = 0; k < L.m; ++k) {
    const bool phi = L.is_phi[static_cast<std::size_t>(k)];
    const double span = stage == 'P' ? M_PI : HUGE_VAL;
    lo_[static_cast<std::size_t>(k)] = phi ? x[k] - span : L.lo[k];
    hi_[static_cast<std::size_t>(k)] = phi ? x[k] + span : L.hi[k];
  }
  nlopt_set_lower_bounds(opt, lo_.data());
  nlopt_set_upper_bounds(opt, hi_.data());
  const Eigen::VectorXd start = x;
  double f = 0.0;
  const int before = w_.evaluations;
  if (max_evaluations > 0) nlopt_set_maxeval(opt, max_evaluations);
  const nlopt_result r = nlopt_optimize(opt, x.data(), &f);
  if (max_evaluations > 0) nlopt_set_maxeval(opt, w_.options.max_iterations);
  const int used = std::max(1, w_.evaluations - before);
  if (r < 0 && r != NLOPT_ROUNDOFF_LIMITED && r != NLOPT_FORCED_STOP) {
    // A failed stage leaves x as NLopt found it; fall back to the start when it is unusable
    if (!x.allFinite()) x = start;
  }
  if (!x.allFinite()) x = start;
  w_.evaluate(x.data());
  return used;
}

}  // namespace softik::core::ik_detail
